#include "app/panels/segmentation_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "app/shell/help_button.h"
#include "core/dataset/image_sets.h"
#include "core/seg/preset_io.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

// Line colours, one per method, used by the overlay, the readouts and the stability plots.
ImU32 method_colour(seg::NavMethod m) {
  switch (m) {
    case seg::NavMethod::Triangle: return IM_COL32(255, 170, 40, 255);
    case seg::NavMethod::LeastSquares: return IM_COL32(70, 200, 255, 255);
    case seg::NavMethod::Hough: return IM_COL32(235, 90, 220, 255);
  }
  return IM_COL32_WHITE;
}
constexpr ImU32 kTriangleColour = IM_COL32(255, 235, 80, 255);
constexpr ImU32 kBoundaryColour = IM_COL32(255, 255, 255, 200);
constexpr ImU32 kTruthColour = IM_COL32(160, 160, 160, 255);
// Crop rows: cyan rows, the navigation line between them in orange-red (apart from the green
// mask, the grey truth line and each other).
constexpr ImU32 kRowColour = IM_COL32(40, 230, 255, 255);
constexpr ImU32 kRowNavColour = IM_COL32(255, 80, 30, 255);

const char* series_label(const seg::SequenceSeries& s);
ImU32 series_colour(const seg::SequenceSeries& s);

const char* method_label(seg::NavMethod m) {
  switch (m) {
    case seg::NavMethod::Triangle: return "Triangle";
    case seg::NavMethod::LeastSquares: return "Least squares";
    case seg::NavMethod::Hough: return "Hough";
  }
  return "?";
}

std::vector<seg::NavMethod> methods_of(LineChoice c) {
  switch (c) {
    case LineChoice::Triangle: return {seg::NavMethod::Triangle};
    case LineChoice::LeastSquares: return {seg::NavMethod::LeastSquares};
    case LineChoice::Hough: return {seg::NavMethod::Hough};
    case LineChoice::All: break;
  }
  return {seg::NavMethod::Triangle, seg::NavMethod::LeastSquares, seg::NavMethod::Hough};
}

const char* series_label(const seg::SequenceSeries& s) { return s.rows ? "Crop rows" : method_label(s.method); }
ImU32 series_colour(const seg::SequenceSeries& s) { return s.rows ? kRowNavColour : method_colour(s.method); }

double now_s() { return ImGui::GetTime(); }

float ui(float px) { return px * ImGui::GetFontSize() / 15.0f; }

void help(const char* text) {
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 26.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// A label column on the left, the widget filling the rest: the parameter grid of the side bar.
void row_label(const char* label) {
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label);
  ImGui::SameLine(ui(112));
  ImGui::SetNextItemWidth(-1);
}

void section(const char* title) {
  ImGui::Spacing();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
  ImGui::TextUnformatted(title);
  ImGui::PopStyleColor();
  ImGui::Separator();
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string sanitize_file_name(const std::string& name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out.empty() ? std::string("preset") : out;
}

int preset_index_of(const seg::Factor& f) {
  const std::vector<seg::Factor> ps = seg::presets();
  for (size_t i = 0; i < ps.size(); ++i)
    if (ps[i].kind == f.kind && (f.kind == seg::FactorKind::GreenDominant ||
                                 (ps[i].r == f.r && ps[i].g == f.g && ps[i].b == f.b && ps[i].offset == f.offset)))
      return static_cast<int>(i);
  return -1;
}

}  // namespace

SegmentationPanel::SegmentationPanel()
    : reader_(std::make_unique<dataset::AsyncReader>()), view_(std::make_unique<widgets::ImageView>()) {}

SegmentationPanel::~SegmentationPanel() = default;

bool SegmentationPanel::can_open(const io::Workspace& workspace, const io::Dataset& d) const {
  // Only segmentation sets (with masks) and videos: plain image sets stay with the Images panel.
  return dataset::is_segmentation_dataset(workspace, d);
}

void SegmentationPanel::set_options(const SegPanelOptions& options) {
  options_ = options;
  dirty_ = true;
}

std::string SegmentationPanel::settings_key() const {
  const seg::SegmentOptions& so = options_.segment;
  return seg::factor_to_string(so.factor) + "|" + seg::to_string(so.range) + "|" + seg::to_string(so.threshold) + "|" +
         seg::to_string(so.morphology) + std::to_string(so.morph_kernel_px) + "|" + fmt("%.1f", so.flatten_light_sigma_px) +
         fmt("s%.2f", so.smooth_sigma_px) + "|" + std::to_string(int(options_.lines)) +
         "|" + fmt("%.4f", options_.camera_height_m) + fmt("%.3f", options_.tilt_deg) + "|" +
         seg::to_string(options_.navigation) + std::to_string(int(options_.row_nav)) + seg::to_string(options_.row_stems) +
         (options_.curved_rows ? "c" : "");
}

seg::SequenceOptions SegmentationPanel::analysis_options() const {
  seg::SequenceOptions a;
  a.segment = options_.segment;
  a.methods = methods_of(options_.lines);
  a.navigation = options_.navigation;
  a.rows.nav = options_.row_nav;
  a.rows.stems = options_.row_stems;
  a.rows.curved = options_.curved_rows;
  a.camera_height_m = options_.camera_height_m;
  a.tilt_deg = options_.tilt_deg;
  a.max_width_px = std::min(options_.max_width_px, live_max_width_px_);
  return a;
}

void SegmentationPanel::set_factor_preset(int index) {
  const std::vector<seg::Factor> ps = seg::presets();
  if (index < 0 || index >= static_cast<int>(ps.size())) return;
  options_.preset = index;
  options_.segment.factor = ps[static_cast<size_t>(index)];
  dirty_ = true;
}

void SegmentationPanel::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  searched_count_ = context.workspace.datasets.size();
  if (dataset_index >= context.workspace.datasets.size()) return;
  dataset_ = dataset_index;
  const dataset::CaptureSpec spec = dataset::capture_spec(context.workspace, context.workspace.datasets[dataset_index]);
  if (!spec.factor.empty()) {
    try {
      options_.segment.factor = seg::parse_factor(spec.factor);
      options_.preset = preset_index_of(options_.segment.factor);
    } catch (const Error& e) {
      context.log.warn("dataset " + context.workspace.datasets[dataset_index].name + ": " + e.what());
    }
  }
  open_source(context, spec);
}

void SegmentationPanel::open_source(AppContext& context, const dataset::CaptureSpec& spec) {
  spec_ = spec;
  true_lines_.clear();
  for (const seg::TruePose& p : seg::read_true_poses(spec.truth))
    if (p.has_line) true_lines_[p.stem] = p.nav_line_px;
  // A simulated scene says what it is: crop rows or an aisle, and where its camera sits.
  if (const std::optional<seg::SceneSetup> scene = seg::read_scene_setup(spec.truth)) {
    options_.navigation = scene->navigation();
    options_.curved_rows = scene->curvature_per_m != 0;
    if (scene->camera_height_m > 0) options_.camera_height_m = scene->camera_height_m, options_.tilt_deg = scene->tilt_deg;
  }
  reader_->open(spec);
  current_ = 0;
  requested_ = -1;
  frame_.reset();
  analysis_.reset();
  camera_.reset();
  sequence_.reset();
  tune_.reset();
  frame_error_.clear();
  live_max_width_px_ = options_.max_width_px;
  playing_ = spec.kind == dataset::CaptureSpec::Kind::Camera;
  view_->clear_image();
  view_->clear_mask();
  view_->clear_layers();
  request_frame(0);
  if (context.headless) receive_frames(context);  // screenshots show the first frame at once
}

void SegmentationPanel::request_frame(int index) {
  reader_->request(index);
  requested_ = index;
}

void SegmentationPanel::step(AppContext&, int delta) {
  const int n = reader_->frame_count();
  if (spec_.kind == dataset::CaptureSpec::Kind::Camera || n <= 0) return;
  playing_ = false;
  current_ = ((current_ + delta) % n + n) % n;
  request_frame(current_);
}

void SegmentationPanel::receive_frames(AppContext& context) {
  std::optional<dataset::AsyncReader::Result> f =
      context.headless && reader_->busy() ? reader_->wait(10000) : reader_->poll();
  if (!f) return;
  if (f->image.empty()) {
    frame_error_ = f->error;
    if (!f->error.empty() && spec_.kind != dataset::CaptureSpec::Kind::Camera) context.log.error(f->error);
    playing_ = false;
    return;
  }
  frame_error_.clear();  // a frame with an image read cleanly (a bad mask fails the whole frame, naming the mask)
  if (spec_.kind != dataset::CaptureSpec::Kind::Camera) current_ = f->index;
  if (!camera_ || camera_->size != f->image.size()) camera_ = seg::floor_camera_for(spec_.truth, f->image.size());
  frame_ = std::move(f);
  dirty_ = true;
}

void SegmentationPanel::recompute(AppContext& context) {
  if (!frame_ || !dirty_) return;
  dirty_ = false;
  try {
    // The first call on a new source pays page faults and thread start-up: run it once more so
    // the timings shown are the steady-state ones.
    if (!analysis_) seg::analyse_scaled_frame(frame_->image, frame_->truth, analysis_options(), *camera_);
    seg::ScaledFrameAnalysis a = seg::analyse_scaled_frame(frame_->image, frame_->truth, analysis_options(), *camera_);
    // Keep the live path within a frame: a slow frame (a 4K camera) halves the preview width.
    // (Three slow frames in a row, so a cold first call or a busy machine does not shrink it.)
    slow_frames_ = a.total_ms > options_.live_budget_ms ? slow_frames_ + 1 : 0;
    if (slow_frames_ >= 3 && a.image.cols > 480) {
      live_max_width_px_ = std::max(480, a.image.cols / 2);
      slow_frames_ = 0;
      context.log.info("segmentation preview reduced to " + std::to_string(live_max_width_px_) +
                       " px wide to stay within a frame");
    }
    const bool new_image = !analysis_ || analysis_->image.data != a.image.data || view_->image().size() != a.image.size() ||
                           options_.show_index != shown_index_;
    analysis_ = std::move(a);
    if (options_.show_index && !analysis_->segment.index_image.empty())
      view_->set_image(analysis_->segment.index_image);
    else if (new_image)
      view_->set_image(analysis_->image);
    shown_index_ = options_.show_index;
    update_overlays();
  } catch (const std::exception& e) {
    analysis_.reset();
    frame_error_ = e.what();
    context.log.error(std::string("segmentation: ") + e.what());
  }
}

void SegmentationPanel::update_overlays() {
  if (!analysis_) return;
  const seg::ScaledFrameAnalysis& a = *analysis_;
  const ImU32 colour = IM_COL32(int(options_.mask_colour[0] * 255), int(options_.mask_colour[1] * 255),
                                int(options_.mask_colour[2] * 255), 255);
  view_->set_mask(a.segment.mask, colour, options_.mask_alpha, "mask");
  view_->set_mask_visible(options_.show_mask);
  applied_show_mask_ = options_.show_mask;

  widgets::OverlayLayer& region = view_->layer("region");
  region.clear();
  region.visible = options_.show_region;
  widgets::OverlayLayer& truth = view_->layer("truth");
  truth.clear();
  if (frame_) {
    auto it = true_lines_.find(frame_->name);
    if (it != true_lines_.end()) {
      // The simulator's centre line (floor points 1 m and 5 m ahead), extended to the bottom row.
      const cv::Vec4d& l = it->second;
      const double s = a.scale, dy = l[3] - l[1];
      if (std::abs(dy) > 1e-6) {
        const double k = (l[2] - l[0]) / dy;
        const double yb = frame_->image.rows - 0.5;
        truth.add_segment({float(l[2] * s), float(l[3] * s)}, {float((l[0] + k * (yb - l[1])) * s), float(yb * s)},
                          IM_COL32(230, 230, 230, 150), 1.0f);
      }
    }
  }
  widgets::OverlayLayer& lines = view_->layer("lines");
  lines.clear();
  lines.visible = options_.show_lines;
  const float bottom = static_cast<float>(a.image.rows) - 0.5f;
  if (a.rows) {
    // Each row as its polyline with its index (0 = leftmost) at the near end; the navigation
    // line thicker, in its own colour.
    for (size_t k = 0; k < a.rows->rows.size(); ++k) {
      const seg::CropRow& row = a.rows->rows[k];
      std::vector<cv::Point2f> pts(row.polyline_px.begin(), row.polyline_px.end());
      lines.add_polyline(pts, kRowColour, 2.0f);
      const float lx = std::clamp(float(row.bottom_px.x) + 3.0f, 0.0f, float(a.image.cols) - 12.0f);
      const float ly = std::clamp(float(row.bottom_px.y) - 16.0f, 0.0f, float(a.image.rows) - 14.0f);
      lines.add_label({lx, ly}, std::to_string(k), kRowColour);
    }
    if (a.rows->found) {
      std::vector<cv::Point2f> nav(a.rows->nav.polyline_px.begin(), a.rows->nav.polyline_px.end());
      lines.add_polyline(nav, kRowNavColour, 3.5f);
    }
  }
  for (const seg::MethodLine& ml : a.lines) {
    const seg::NavLineResult& r = ml.line;
    if (!r.found) continue;
    if (!r.region.empty() && ml.method == a.lines.front().method) {
      std::vector<cv::Point2f> pts(r.region.begin(), r.region.end());
      region.add_polyline(pts, IM_COL32(255, 255, 255, 160), 1.0f, true);
    }
    const ImU32 c = method_colour(ml.method);
    if (ml.method == seg::NavMethod::Triangle) {
      lines.add_polyline(r.triangle, kTriangleColour, 1.5f, true);
      const float ay = static_cast<float>(r.apex.y);
      lines.add_segment({float(r.left_boundary.x_at(ay)), ay}, {float(r.left_boundary.x_at(bottom)), bottom}, kBoundaryColour, 1.5f);
      lines.add_segment({float(r.right_boundary.x_at(ay)), ay}, {float(r.right_boundary.x_at(bottom)), bottom}, kBoundaryColour, 1.5f);
      lines.add_segment({float(r.line.x_at(ay)), ay}, {float(r.line.x_at(bottom)), bottom}, c, 3.0f);
      lines.add_point({float(r.apex.x), float(r.apex.y)}, 4.0f, kTriangleColour);
    } else {
      float y0 = bottom * 0.45f;
      if (!r.midpoints.empty()) {
        y0 = static_cast<float>(r.midpoints.front().y);
        for (const cv::Point2d& p : r.midpoints) y0 = std::min(y0, static_cast<float>(p.y));
      }
      lines.add_segment({float(r.line.x_at(y0)), y0}, {float(r.line.x_at(bottom)), bottom}, c, 2.5f);
    }
  }
}

void SegmentationPanel::tick_playback() {
  if (!playing_ || reader_->busy()) return;
  const bool camera = spec_.kind == dataset::CaptureSpec::Kind::Camera;
  const double fps = camera ? 240.0 : (reader_->fps() > 0 ? reader_->fps() : options_.playback_fps);
  if (now_s() - last_advance_s_ < 1.0 / std::max(0.5, fps)) return;
  last_advance_s_ = now_s();
  if (camera) {
    request_frame(0);
    return;
  }
  const int n = reader_->frame_count();
  if (n <= 0) return;
  int next = current_ + 1;
  if (next >= n) {
    if (!options_.loop) {
      playing_ = false;
      return;
    }
    next = 0;
  }
  request_frame(next);
}

void SegmentationPanel::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) {
    generation_ = context.workspace_generation;
    searched_count_ = static_cast<size_t>(-1);
    dataset_.reset();
    reader_->close();
    spec_ = {};
    frame_.reset();
    analysis_.reset();
    view_->clear_image();
    view_->clear_mask();
    view_->clear_layers();
  }
  // Look again whenever datasets come or go (the demo adds its simulated ones in a job).
  if (spec_.kind == dataset::CaptureSpec::Kind::None && searched_count_ != context.workspace.datasets.size()) {
    searched_count_ = context.workspace.datasets.size();
    open_first_dataset(context);
  }
  if (dataset_ && *dataset_ >= context.workspace.datasets.size()) {
    dataset_.reset();
    reader_->close();
    spec_ = {};
  }
  receive_frames(context);
  tick_playback();
  recompute(context);

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float controls_w = std::clamp(avail.x * 0.27f, ui(300), ui(400));
  const float viewer_w = avail.x - controls_w - ImGui::GetStyle().ItemSpacing.x;
  ImGui::BeginChild("##seg_viewer", ImVec2(viewer_w, avail.y), false, ImGuiWindowFlags_NoScrollbar);
  draw_viewer(context, viewer_w, avail.y);
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("##seg_controls", ImVec2(controls_w, avail.y), true);
  draw_controls(context);
  ImGui::EndChild();
}

void SegmentationPanel::draw_viewer(AppContext& context, float width, float height) {
  draw_source_bar(context);
  if (spec_.kind == dataset::CaptureSpec::Kind::None) {
    ImGui::Spacing();
    ImGui::TextWrapped("No segmentation dataset in this workspace.");
    ImGui::Spacing();
    ImGui::PushTextWrapPos(width - ui(20));
    ImGui::TextDisabled(
        "Add an image folder that has a masks/ folder beside it (images/NNN.png <-> masks/NNN.png, matched by file "
        "stem) or a video with File > Add files, then select it in the Workspace column. To try the panel, generate a "
        "simulated poultry-house aisle:");
    ImGui::PopTextWrapPos();
    ImGui::TextUnformatted("    furrow synth aisle --out aisle --views 24");
    ImGui::TextDisabled("and drop its images/ folder on the window, or use File > Open demo workspace (it has one).");
    ImGui::TextDisabled("A V4L2 camera can be opened from the bar above.");
    return;
  }
  const float strip_h = std::clamp(height * 0.30f, ui(215), ui(280));
  const float bar_h = ImGui::GetFrameHeightWithSpacing();
  const float image_h = std::max(ui(120), ImGui::GetContentRegionAvail().y - strip_h - bar_h - ImGui::GetStyle().ItemSpacing.y);
  if (options_.show_mask != applied_show_mask_) {
    view_->set_mask_visible(options_.show_mask);
    applied_show_mask_ = options_.show_mask;
  }
  if (widgets::OverlayLayer* l = view_->find_layer("lines")) l->visible = options_.show_lines;
  if (widgets::OverlayLayer* l = view_->find_layer("region")) l->visible = options_.show_region;
  if (analysis_) {
    view_->draw("##seg_image", ImVec2(width, image_h));
    // The toolbar's layer strip toggles them too: keep the options in step.
    options_.show_mask = applied_show_mask_ = view_->mask_visible();
    if (widgets::OverlayLayer* l = view_->find_layer("lines")) options_.show_lines = l->visible;
    if (widgets::OverlayLayer* l = view_->find_layer("region")) options_.show_region = l->visible;
  } else {
    ImGui::BeginChild("##seg_wait", ImVec2(width, image_h), true);
    if (!frame_error_.empty())
      ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.35f, 1), "%s  %s", ICON_WARNING, frame_error_.c_str());
    else if (!reader_->status().empty())
      ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.35f, 1), "%s  %s", ICON_WARNING, reader_->status().c_str());
    else
      ImGui::TextDisabled("Reading the first frame...");
    ImGui::EndChild();
  }
  draw_playback_bar(context);
  ImGui::BeginChild("##seg_strip", ImVec2(width, 0), false);
  if (ImGui::BeginTabBar("##seg_strip_tabs")) {
    if (ImGui::BeginTabItem(ICON_CROSSHAIRS "  Frame", nullptr, tab_request_ == 0 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_measurements(context);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem(ICON_BAR_CHART "  Stability", nullptr, tab_request_ == 1 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_stability(context);
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem(ICON_FLASK "  Auto-tune", nullptr, tab_request_ == 2 ? ImGuiTabItemFlags_SetSelected : 0)) {
      draw_autotune(context);
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
    tab_request_ = -1;
  }
  ImGui::EndChild();
}

void SegmentationPanel::draw_source_bar(AppContext& context) {
  // Source: a segmentation dataset of the workspace or a camera.
  std::string current = "(none)";
  if (spec_.kind == dataset::CaptureSpec::Kind::Camera)
    current = std::string(ICON_CAMERA "  camera /dev/video") + std::to_string(spec_.camera_index);
  else if (dataset_ && *dataset_ < context.workspace.datasets.size())
    current = std::string(spec_.kind == dataset::CaptureSpec::Kind::Video ? ICON_VIDEO "  " : ICON_PICTURE "  ") +
              context.workspace.datasets[*dataset_].name;
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Source");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ui(260));
  if (ImGui::BeginCombo("##seg_source", current.c_str())) {
    for (size_t i = 0; i < context.workspace.datasets.size(); ++i) {
      const io::Dataset& d = context.workspace.datasets[i];
      if (!dataset::is_segmentation_dataset(context.workspace, d)) continue;
      const std::string label = std::string(d.kind == io::DatasetKind::Video ? ICON_VIDEO "  " : ICON_PICTURE "  ") +
                                d.name + "##ds" + std::to_string(i);
      if (ImGui::Selectable(label.c_str(), dataset_ == i && spec_.kind != dataset::CaptureSpec::Kind::Camera)) open_dataset(context, i);
    }
    ImGui::EndCombo();
  }
  help("Image sets with ground-truth masks (a masks/ folder beside the images, or meta \"masks\"), mask sets and videos of the workspace.");
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
  ImGui::TextUnformatted(ICON_CAMERA);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ui(80));
  ImGui::InputInt("##camidx", &camera_index_);
  camera_index_ = std::clamp(camera_index_, 0, 63);
  help("V4L2 camera index: /dev/video<index>.");
  ImGui::SameLine();
  if (ImGui::Button("Open camera")) {
    dataset_.reset();
    open_source(context, dataset::camera_spec(camera_index_));
  }
  help("Opens the camera through V4L2 (core/dataset) and segments its frames live.");
  if (spec_.kind != dataset::CaptureSpec::Kind::None) {
    ImGui::SameLine();
    std::string info;
    if (spec_.kind == dataset::CaptureSpec::Kind::Images)
      info = std::to_string(spec_.images.size()) + " images, " + std::to_string(spec_.masks_found) + " with masks";
    else if (spec_.kind == dataset::CaptureSpec::Kind::Video)
      info = spec_.video.filename().string();
    ImGui::TextDisabled("%s", info.c_str());
  }
}

void SegmentationPanel::draw_playback_bar(AppContext& context) {
  const bool camera = spec_.kind == dataset::CaptureSpec::Kind::Camera;
  const int n = reader_->frame_count();
  if (ImGui::Button(ICON_STEP_BACKWARD)) step(context, -1);
  help("Previous frame (PageUp)");
  ImGui::SameLine();
  if (ImGui::Button(playing_ ? ICON_PAUSE : ICON_PLAY, ImVec2(ui(34), 0))) {
    playing_ = !playing_;
    last_advance_s_ = 0;
  }
  help(playing_ ? "Pause" : "Play");
  ImGui::SameLine();
  if (ImGui::Button(ICON_STEP_FORWARD)) step(context, +1);
  help("Next frame (PageDown)");
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &options_.loop);
  help("Start again at the first frame after the last one.");
  ImGui::SameLine();
  const std::string status = reader_->status();
  if (camera || n <= 0) {
    ImGui::AlignTextToFramePadding();
    if (!status.empty())
      ImGui::TextColored(ImVec4(1.0f, 0.55f, 0.35f, 1), "%s  %s", ICON_WARNING, status.c_str());
    else
      ImGui::TextDisabled("%s", frame_ ? frame_->name.c_str() : "waiting for a frame");
    return;
  }
  const float right = ui(spec_.kind == dataset::CaptureSpec::Kind::Images ? 190 : 90);
  ImGui::SetNextItemWidth(std::max(ui(80), ImGui::GetContentRegionAvail().x - right));
  int shown = current_ + 1;
  const std::string slider_format = "frame %d of " + std::to_string(n);
  if (ImGui::SliderInt("##frame", &shown, 1, n, slider_format.c_str())) {
    playing_ = false;
    current_ = std::clamp(shown - 1, 0, n - 1);
    request_frame(current_);
  }
  help("Frame of the sequence (drag to scrub; decoded off the UI thread).");
  ImGui::SameLine();
  ImGui::AlignTextToFramePadding();
  ImGui::TextDisabled("%s", frame_ ? frame_->name.c_str() : "");
  if (spec_.kind == dataset::CaptureSpec::Kind::Images) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderFloat("##fps", &options_.playback_fps, 1, 60, "%.0f fps");
    help("Playback rate for image folders (videos play at their own rate).");
  }
}

void SegmentationPanel::draw_measurements(AppContext&) {
  if (!analysis_) {
    ImGui::TextDisabled("No frame analysed yet.");
    return;
  }
  const seg::ScaledFrameAnalysis& a = *analysis_;
  const ImGuiTableFlags flags = ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
  if (!ImGui::BeginTable("##meas", 3, flags)) return;
  ImGui::TableSetupColumn("nav", ImGuiTableColumnFlags_WidthStretch, 1.25f);
  ImGui::TableSetupColumn("metrics", ImGuiTableColumnFlags_WidthStretch, 0.85f);
  ImGui::TableSetupColumn("timings", ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableNextRow();

  // Navigation line on the floor.
  ImGui::TableNextColumn();
  ImGui::TextDisabled("NAVIGATION LINE  (camera %.2f m, tilt %.1f deg)", options_.camera_height_m, options_.tilt_deg);
  if (ImGui::BeginTable("##nav", 3, ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("method", ImGuiTableColumnFlags_WidthStretch, 1.2f);
    ImGui::TableSetupColumn("lateral", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableSetupColumn("heading", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextDisabled("method");
    ImGui::TableNextColumn();
    ImGui::TextDisabled("lateral");
    ImGui::TableNextColumn();
    ImGui::TextDisabled("heading");
    if (a.rows) {
      // Crop rows: one navigation line, between the rows either side of the camera (or along one).
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float h = ImGui::GetTextLineHeight();
      ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + h * 0.3f), ImVec2(p.x + h * 0.9f, p.y + h * 0.7f),
                                                kRowNavColour, 2);
      ImGui::Dummy(ImVec2(h, h));
      ImGui::SameLine();
      ImGui::TextUnformatted("Crop rows");
      ImGui::TableNextColumn();
      if (a.rows->found) {
        ImGui::PushFont(ImGui::GetIO().Fonts->Fonts.size() > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr);
        ImGui::Text("%+.3f m", a.rows->ground.lateral_m);
        help("lateral_m");
        ImGui::TableNextColumn();
        ImGui::Text("%+.2f deg", a.rows->ground.heading_deg);
        help("heading_deg");
        ImGui::PopFont();
      } else {
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.35f, 1), "no line");
        help(a.rows->reason.c_str());
        ImGui::TableNextColumn();
      }
    } else if (options_.navigation == seg::Navigation::Rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.35f, 1), "crop rows need a camera model");
    }
    for (const seg::MethodLine& ml : a.lines) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float h = ImGui::GetTextLineHeight();
      ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + h * 0.3f), ImVec2(p.x + h * 0.9f, p.y + h * 0.7f),
                                                method_colour(ml.method), 2);
      ImGui::Dummy(ImVec2(h, h));
      ImGui::SameLine();
      ImGui::TextUnformatted(method_label(ml.method));
      if (ml.ground.valid) {
        ImGui::TableNextColumn();
        ImGui::PushFont(ImGui::GetIO().Fonts->Fonts.size() > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr);
        ImGui::Text("%+.3f m", ml.ground.lateral_m);
        ImGui::TableNextColumn();
        ImGui::Text("%+.2f deg", ml.ground.heading_deg);
        ImGui::PopFont();
      } else {
        ImGui::TableNextColumn();
        ImGui::TextColored(ImVec4(1.0f, 0.6f, 0.35f, 1), "%s", ml.line.found ? "line misses the floor" : "no line");
        if (!ml.ground.reason.empty()) help(ml.ground.reason.c_str());
        ImGui::TableNextColumn();
      }
    }
    ImGui::EndTable();
  }
  if (a.rows && !a.rows->rows.empty()) {
    const seg::RowsResult& r = *a.rows;
    if (r.left_row >= 0 && r.left_row == r.right_row)
      ImGui::TextDisabled("%d rows, spacing %.3f m; along row %d", int(r.rows.size()), r.spacing_m, r.left_row);
    else if (r.left_row >= 0 && r.right_row >= 0)
      ImGui::TextDisabled("%d rows, spacing %.3f m; between rows %d and %d", int(r.rows.size()), r.spacing_m, r.left_row,
                          r.right_row);
    else if (r.found && r.filled_rows == 1)  // a row beside the line was not seen: placed from the others' pitch
      ImGui::TextDisabled("%d rows, spacing %.3f m; between row %d and one filled in from the pitch", int(r.rows.size()),
                          r.spacing_m, std::max(r.left_row, r.right_row));
    else if (r.found)
      ImGui::TextDisabled("%d rows, spacing %.3f m; between two rows filled in from the pitch", int(r.rows.size()),
                          r.spacing_m);
    else
      ImGui::TextDisabled("%d rows, spacing %.3f m", int(r.rows.size()), r.spacing_m);
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("fitted to the %s (%s; %.2f cm a pixel 4.5 m ahead)", r.used_stems ? "stems" : "leaf mass",
                        seg::to_string(options_.row_stems).c_str(), 100 * r.stem_pixel_m);
    ImGui::PopTextWrapPos();
  }
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("lateral > 0: camera right of the line; heading > 0: camera turned right of it");
  ImGui::PopTextWrapPos();
  if (camera_) {
    ImGui::TextDisabled("intrinsics: %s", camera_->source.c_str());
    help_button(camera_->source);  // "?" when the intrinsics were assumed (seg.assumed-fov)
  }

  // Metrics against the ground truth.
  ImGui::TableNextColumn();
  ImGui::TextDisabled("METRICS  (vs. ground truth)");
  if (a.has_truth) {
    ImFont* mono = ImGui::GetIO().Fonts->Fonts.size() > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr;
    const std::pair<const char*, double> rows[] = {{"PA", a.metrics.pa}, {"CPA", a.metrics.cpa}, {"MPA", a.metrics.mpa},
                                                   {"IoU", a.metrics.iou}, {"MIoU", a.metrics.miou}};
    const char* tips[] = {"pixel accuracy: (TP + TN) / all pixels", "class pixel accuracy of the road/crop class: TP / (TP + FP)",
                          "mean pixel accuracy over the two classes", "intersection over union of the class: TP / (TP + FP + FN)",
                          "mean IoU over the two classes"};
    for (size_t i = 0; i < 5; ++i) {
      ImGui::TextUnformatted(rows[i].first);
      help(tips[i]);
      ImGui::SameLine(ui(52));
      ImGui::PushFont(mono);
      ImGui::Text("%.4f", rows[i].second);
      ImGui::PopFont();
      ImGui::SameLine();
      const float w = std::max(ui(20), ImGui::GetContentRegionAvail().x - ui(6));
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float h = ImGui::GetTextLineHeight();
      ImDrawList* dl = ImGui::GetWindowDrawList();
      dl->AddRectFilled(ImVec2(p.x, p.y + h * 0.25f), ImVec2(p.x + w, p.y + h * 0.75f), IM_COL32(128, 128, 128, 50), 2);
      dl->AddRectFilled(ImVec2(p.x, p.y + h * 0.25f), ImVec2(p.x + w * float(std::clamp(rows[i].second, 0.0, 1.0)), p.y + h * 0.75f),
                        IM_COL32(90, 170, 110, 220), 2);
      ImGui::Dummy(ImVec2(w, h));
    }
    ImGui::TextDisabled("class share %.1f %% predicted", 100.0 * a.segment.class_fraction);
  } else {
    ImGui::TextWrapped("No ground-truth mask for this frame.");
    ImGui::TextDisabled("Masks are matched by file stem (masks/NNN.png).");
    ImGui::TextDisabled("class share %.1f %% predicted", 100.0 * a.segment.class_fraction);
  }

  // Per-stage timings.
  ImGui::TableNextColumn();
  ImGui::TextDisabled("TIMINGS  %dx%d%s", a.image.cols, a.image.rows, a.scale < 1.0 ? " (reduced)" : "");
  ImGui::SameLine();
  ImGui::Text("total %.2f ms", a.total_ms);
  help(("segmentation " + fmt("%.2f", a.segment.total_ms) + " ms + navigation lines and floor conversion " +
        fmt("%.2f", a.nav_ms) + " ms")
           .c_str());
  std::vector<std::pair<std::string, double>> stages;
  for (const seg::StageTiming& t : a.segment.timings) stages.push_back({t.stage, t.ms});
  if (a.rows)
    for (const seg::StageTiming& t : a.rows->timings) stages.push_back({"rows: " + t.stage, t.ms});
  if (!a.lines.empty()) {
    std::map<std::string, double> nav;  // summed over the methods shown
    std::vector<std::string> order;
    for (const seg::MethodLine& ml : a.lines)
      for (const seg::StageTiming& t : ml.line.timings) {
        if (!nav.count(t.stage)) order.push_back(t.stage);
        nav[t.stage] += t.ms;
      }
    for (const std::string& s : order) stages.push_back({s, nav[s]});
  }
  double peak = 0.05;
  for (const auto& s : stages) peak = std::max(peak, s.second);
  ImFont* mono = ImGui::GetIO().Fonts->Fonts.size() > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr;
  for (const auto& s : stages) {
    ImGui::TextUnformatted(s.first.c_str());
    ImGui::SameLine(ui(118));
    ImGui::PushFont(mono);
    ImGui::Text("%6.2f ms", s.second);
    ImGui::PopFont();
    ImGui::SameLine();
    const float w = std::max(ui(10), ImGui::GetContentRegionAvail().x - ui(6));
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetTextLineHeight();
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + h * 0.3f),
                                              ImVec2(p.x + std::max(1.0f, w * float(s.second / peak)), p.y + h * 0.7f),
                                              IM_COL32(90, 140, 200, 230), 2);
    ImGui::Dummy(ImVec2(w, h));
  }
  ImGui::EndTable();
}

void SegmentationPanel::start_sequence_job(AppContext& context) {
  const dataset::CaptureSpec spec = spec_;
  seg::SequenceOptions options = analysis_options();
  // The live budget shrinks only the preview, which runs on the UI thread; this job runs off it,
  // at the width the CLI (`--max-width`) would use, whatever the preview came down to.
  options.max_width_px = options_.max_width_px;
  const int generation = context.workspace_generation;
  std::weak_ptr<int> alive = alive_;
  const std::string key = settings_key();
  sequence_job_ = context.jobs.submit("Navigation-line stability", [this, spec, options, generation, alive, key, &context](const Progress& p) {
    const std::unique_ptr<dataset::Capture> capture = dataset::open_capture(spec);
    auto result = std::make_shared<seg::SequenceResult>(seg::analyse_sequence(*capture, spec.truth, options, 0, p));
    return JobRunner::UiContinuation([this, result, generation, alive, key, &context] {
      if (alive.expired() || generation != context.workspace_generation) return;
      sequence_ = std::move(*result);
      sequence_settings_ = key;
      context.log.info("stability over " + std::to_string(sequence_->frames) + " frames, " +
                       fmt("%.2f", sequence_->ms_per_frame) + " ms a frame");
    });
  });
}

void SegmentationPanel::draw_stability(AppContext& context) {
  const bool camera = spec_.kind == dataset::CaptureSpec::Kind::Camera;
  std::optional<JobInfo> job;
  for (const JobInfo& j : context.jobs.snapshot())
    if (j.id == sequence_job_ && (j.state == JobState::Queued || j.state == JobState::Running)) job = j;
  ImGui::BeginDisabled(camera || job.has_value());
  if (ImGui::Button(ICON_BAR_CHART "  Compute over the sequence")) start_sequence_job(context);
  ImGui::EndDisabled();
  help("Segments every frame with the current settings and fits all selected navigation lines, as a background job.");
  ImGui::SameLine();
  if (job) {
    ImGui::ProgressBar(static_cast<float>(job->progress), ImVec2(ui(220), 0), job->stage.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) context.jobs.cancel(job->id);
  } else if (sequence_) {
    ImGui::TextDisabled("%d frames, %.2f ms a frame%s", sequence_->frames, sequence_->ms_per_frame,
                        sequence_->true_lateral_m.empty() ? "" : "; grey: simulator truth");
    if (sequence_settings_ != settings_key()) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "%s  settings changed since: compute again", ICON_WARNING);
      help_button("settings changed since: compute again");
    }
  } else {
    ImGui::TextDisabled(camera ? "A live camera has no fixed sequence." : "Not computed yet for these settings.");
  }
  if (!sequence_) return;
  // The numbers `furrow navline` prints for the same frames and settings (core/seg/sequence.h).
  for (const seg::SequenceSeries& s : sequence_->series) {
    const seg::StabilityStats st = seg::stability_stats(s);
    if (st.on_floor > 0)
      ImGui::TextDisabled("%s: line in %d of %d frames; lateral %.4f +- %.4f m, heading %.3f +- %.3f deg",
                          series_label(s), st.found, st.frames, st.lateral_mean_m, st.lateral_std_m,
                          st.heading_mean_deg, st.heading_std_deg);
    else
      ImGui::TextDisabled("%s: line in %d of %d frames; none reaches the floor", series_label(s), st.found, st.frames);
  }
  std::vector<widgets::PlotSeries> lat, head;
  for (const seg::SequenceSeries& s : sequence_->series) {
    lat.push_back({series_label(s), sequence_->frame, s.lateral_m, series_colour(s)});
    head.push_back({series_label(s), sequence_->frame, s.heading_deg, series_colour(s)});
  }
  if (!sequence_->true_lateral_m.empty()) {
    lat.push_back({"truth", sequence_->frame, sequence_->true_lateral_m, kTruthColour, 1.2f});
    head.push_back({"truth", sequence_->frame, sequence_->true_heading_deg, kTruthColour, 1.2f});
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float w = (avail.x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
  widgets::LinePlotOptions o;
  o.include_zero = true;
  o.x_label = "frame";
  o.marker_x = current_;
  o.title = "lateral deviation (m)";
  o.y_format = "%.2f";
  double hx = NAN;
  const bool h1 = widgets::line_plot("##lat", lat, ImVec2(w, avail.y), o, &hx);
  ImGui::SameLine();
  o.title = "heading (deg)";
  o.y_format = "%.1f";
  double hx2 = NAN;
  const bool h2 = widgets::line_plot("##head", head, ImVec2(w, avail.y), o, &hx2);
  // Click on a plot: jump to that frame.
  if ((h1 || h2) && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const double x = h1 ? hx : hx2;
    const int n = reader_->frame_count();
    if (std::isfinite(x) && n > 0) {
      current_ = std::clamp(static_cast<int>(std::lround(x)), 0, n - 1);
      playing_ = false;
      request_frame(current_);
    }
  }
}

void SegmentationPanel::start_tune_job(AppContext& context) {
  const dataset::CaptureSpec spec = spec_;
  seg::RecipeTuneOptions options;  // cross-validated by image, as `furrow segment tune`
  const int generation = context.workspace_generation;
  std::weak_ptr<int> alive = alive_;
  tune_job_ = context.jobs.submit("Auto-tune recipe (cross-validated)", [this, spec, options, generation, alive, &context](const Progress& p) {
    // Only the frames that have a mask: the others cannot score a factor.
    std::vector<std::filesystem::path> with_mask, mask_files;
    for (size_t i = 0; i < spec.images.size() && i < spec.masks.size(); ++i)
      if (!spec.masks[i].empty()) with_mask.push_back(spec.images[i]), mask_files.push_back(spec.masks[i]);
    require(!with_mask.empty(), "auto-tune needs images with ground-truth masks (masks/NNN.png beside images/NNN.png)");
    dataset::MaskSetOptions mo;
    mo.positive = spec.mask_positive;
    dataset::ImageMaskSet set(with_mask, mask_files, spec.where, mo);
    std::vector<cv::Mat> images, masks;
    for (size_t i = 0; i < with_mask.size(); ++i) {
      p.check();
      dataset::Frame f = set.read(static_cast<std::int64_t>(i));
      images.push_back(std::move(f.image));
      masks.push_back(std::move(f.truth));
      p.report(0.2 * static_cast<double>(i + 1) / static_cast<double>(with_mask.size()), "reading " + with_mask[i].filename().string());
    }
    require(!images.empty(), "auto-tune needs images with ground-truth masks (masks/NNN.png beside images/NNN.png)");
    auto result = std::make_shared<seg::RecipeTuneResult>(seg::tune_recipe(images, masks, options, p.sub(0.2, 1.0)));
    return JobRunner::UiContinuation([this, result, generation, alive, &context] {
      if (alive.expired() || generation != context.workspace_generation) return;
      tune_ = std::move(*result);
      context.log.info("auto-tune: best " + tune_->best.label + ", held-out IoU " + fmt("%.4f", tune_->best.held_out.iou) +
                       " (in-sample " + fmt("%.4f", tune_->best.in_sample.iou) + ")");
    });
  });
}

void SegmentationPanel::draw_autotune(AppContext& context) {
  const bool have_masks = spec_.kind == dataset::CaptureSpec::Kind::Images && spec_.masks_found > 0;
  std::optional<JobInfo> job;
  for (const JobInfo& j : context.jobs.snapshot())
    if (j.id == tune_job_ && (j.state == JobState::Queued || j.state == JobState::Running)) job = j;
  ImGui::BeginDisabled(!have_masks || job.has_value());
  if (ImGui::Button(ICON_FLASK "  Auto-tune recipe")) start_tune_job(context);
  ImGui::EndDisabled();
  help("Cross-validation by image: every candidate (presets, fitted integer, zero-sum and chromatic weights; range x "
       "threshold; smoothing; morphology) is fitted without the fold it is scored on. IoU held = pooled over the "
       "held-out folds, IoU in = fitted and scored on all images; the choice is by IoU held (see docs/segmentation.md).");
  ImGui::SameLine();
  if (job) {
    ImGui::ProgressBar(static_cast<float>(job->progress), ImVec2(ui(220), 0), job->stage.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel##tune")) context.jobs.cancel(job->id);
  } else if (!have_masks) {
    ImGui::TextDisabled("needs images with ground-truth masks");
  } else if (tune_) {
    ImGui::TextDisabled("%d images, %d folds by image, %.0f ms", tune_->images, tune_->folds, tune_->ms);
  } else {
    ImGui::TextDisabled("cross-validates presets and fitted recipes over %zu images", spec_.masks_found);
  }
  if (!tune_) return;
  ImGui::TextWrapped("%s", tune_->why.c_str());
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_SizingStretchProp;
  if (!ImGui::BeginTable("##tune", 6, flags)) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("stage", ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableSetupColumn("factor | range | threshold | morphology", ImGuiTableColumnFlags_WidthStretch, 3.0f);
  for (const char* c : {"IoU in", "IoU held", "PA held"}) ImGui::TableSetupColumn(c, ImGuiTableColumnFlags_WidthStretch, 0.8f);
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, ui(60));
  ImGui::TableHeadersRow();
  ImFont* mono = ImGui::GetIO().Fonts->Fonts.size() > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr;
  for (size_t i = 0; i < tune_->candidates.size(); ++i) {
    const seg::CandidateScore& s = tune_->candidates[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(s.stage.c_str());
    ImGui::TableNextColumn();
    const bool best = s.stage == tune_->best.stage && s.label == tune_->best.label;
    if (s.candidate.source != seg::FactorSource::Preset)
      ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "%s  %s%s", ICON_FLASK, s.label.c_str(), s.chromatic_input ? " (*)" : "");
    else
      ImGui::TextUnformatted(s.label.c_str());
    if (best) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(0.4f, 0.85f, 0.5f, 1), ICON_CHECK " best");
    }
    ImGui::PushFont(mono);
    for (double v : {s.in_sample.iou, s.held_out.iou, s.held_out.pa}) {
      ImGui::TableNextColumn();
      ImGui::Text("%.4f", v);
    }
    ImGui::PopFont();
    ImGui::TableNextColumn();
    ImGui::PushID(static_cast<int>(i));
    ImGui::BeginDisabled(s.chromatic_input);
    if (ImGui::SmallButton("Apply")) {
      options_.segment.factor = s.recipe.factor;
      options_.segment.range = s.recipe.range;
      options_.segment.threshold = s.recipe.threshold;
      options_.segment.morphology = s.recipe.morphology;
      options_.segment.morph_kernel_px = s.recipe.morph_kernel_px;
      options_.segment.flatten_light_sigma_px = s.recipe.flatten_light_sigma_px;
      options_.segment.smooth_sigma_px = s.recipe.smooth_sigma_px;
      options_.preset = preset_index_of(s.recipe.factor);
      dirty_ = true;
    }
    ImGui::EndDisabled();
    help(s.chromatic_input ? "(*) needs chromatic input r,g,b = R/(R+G+B): reported, not applicable."
                           : "Use this recipe (factor, range, threshold, morphology, light flattening, smoothing) in the live view.");
    ImGui::PopID();
  }
  ImGui::EndTable();
}

void SegmentationPanel::draw_histogram() {
  const bool rule = options_.segment.factor.kind == seg::FactorKind::GreenDominant;
  const float h = ui(150);
  if (!analysis_ || rule) {
    ImGui::BeginChild("##hist_empty", ImVec2(-1, h), true);
    ImGui::TextDisabled(rule ? "G>R and G>B is a rule: no index, no threshold." : "No frame yet.");
    ImGui::EndChild();
    histogram_frame_ = {};
    return;
  }
  const seg::ScaledFrameAnalysis& a = *analysis_;
  int t = options_.segment.threshold.kind == seg::ThresholdKind::Fixed ? options_.segment.threshold.fixed_value
                                                                        : a.segment.threshold;
  widgets::HistogramOptions ho;
  ho.title = options_.segment.threshold.kind == seg::ThresholdKind::Fixed ? "index histogram  -  fixed T"
                                                                          : "index histogram  -  Otsu";
  ho.x_label = "8-bit index";
  ho.y_label = nullptr;
  ho.shade_below = true;
  ho.log_counts = false;
  ho.frame_out = &histogram_frame_;
  const std::span<const double> counts(a.segment.histogram.data(), a.segment.histogram.size());
  if (widgets::histogram("##seg_hist", counts, 0, 256, t, ImVec2(-1, h), ho)) {
    options_.segment.threshold.kind = seg::ThresholdKind::Fixed;
    options_.segment.threshold.fixed_value = std::clamp(t, 0, 255);
    dirty_ = true;
  }
  help("Histogram of the 8-bit colour index; pixels above the marker are the class. Click or drag to set a fixed threshold.");
}

void SegmentationPanel::draw_controls(AppContext& context) {
  draw_histogram();
  if (analysis_ && options_.segment.factor.kind == seg::FactorKind::Linear) {
    ImGui::TextDisabled("T = %d  (class: index > T)%s", analysis_->segment.threshold,
                        analysis_->segment.quantised_weights ? "   weights rounded" : "");
    help(("Raw index range of this frame: " + fmt("%.0f", analysis_->segment.index_min) + " .. " +
          fmt("%.0f", analysis_->segment.index_max) +
          (analysis_->segment.quantised_weights ? ". Non-integer weights are rounded by the fast path." : ".") +
          (analysis_->segment.kernels.empty() ? "" : " Row kernels: " + analysis_->segment.kernels + "."))
             .c_str());
  }
  seg::SegmentOptions& so = options_.segment;
  bool changed = false;

  section("COLOUR INDEX");
  const std::vector<std::string> names = seg::preset_names();
  row_label("Factor");
  const std::string current = options_.preset >= 0 ? names[static_cast<size_t>(options_.preset)]
                                                   : "custom: " + seg::factor_to_string(so.factor);
  if (ImGui::BeginCombo("##factor", current.c_str())) {
    for (size_t i = 0; i < names.size(); ++i)
      if (ImGui::Selectable(names[i].c_str(), options_.preset == static_cast<int>(i))) set_factor_preset(static_cast<int>(i));
    ImGui::EndCombo();
  }
  help("Colour index a*R + b*G + c*B whose high side is the road or crop. 4B-3R-2G: concrete aisles (poultry-house "
       "paper); 2G-R-B: excess green; ExG-ExR and CIVE for plants; G>R and G>B: a binary rule without threshold.");
  ImGui::BeginDisabled(so.factor.kind != seg::FactorKind::Linear);
  float w[3] = {static_cast<float>(so.factor.r), static_cast<float>(so.factor.g), static_cast<float>(so.factor.b)};
  const char* wl[3] = {"a  (R)", "b  (G)", "c  (B)"};
  const char* wt[3] = {"Weight a of the red channel. Ctrl+click to type a value.", "Weight b of the green channel.",
                       "Weight c of the blue channel."};
  for (int k = 0; k < 3; ++k) {
    row_label(wl[k]);
    const std::string id = std::string("##w") + std::to_string(k);
    if (ImGui::SliderFloat(id.c_str(), &w[k], -8.0f, 8.0f, "%.2f")) {
      so.factor.kind = seg::FactorKind::Linear;
      so.factor.r = w[0], so.factor.g = w[1], so.factor.b = w[2];
      so.factor.offset = 0;
      // Whole numbers stay exact (the fast path's exact domain); the slider snaps to 0.05.
      for (double* v : {&so.factor.r, &so.factor.g, &so.factor.b}) *v = std::round(*v * 20.0) / 20.0;
      so.factor.name = seg::factor_to_string(so.factor);
      options_.preset = preset_index_of(so.factor);
      changed = true;
    }
    help(wt[k]);
  }
  ImGui::EndDisabled();
  row_label("Range");
  int range = so.range == seg::RangeMode::MinMax ? 0 : 1;
  if (ImGui::Combo("##range", &range, "min-max normalise\0clamp to 0..255\0")) {
    so.range = range == 0 ? seg::RangeMode::MinMax : seg::RangeMode::Clamp;
    changed = true;
  }
  help("How the raw index becomes 8-bit: min-max stretches this frame's range to 0..255 (paper eq. 7); clamp "
       "saturates it (eq. 6).");
  row_label("Flatten light");
  float flatten = static_cast<float>(so.flatten_light_sigma_px);
  if (ImGui::SliderFloat("##flatten", &flatten, 0.0f, 128.0f, flatten > 0 ? "sigma %.0f px" : "off"))
    so.flatten_light_sigma_px = std::round(flatten), changed = true;
  help("Divide each pixel by the brightness of its neighbourhood (Gaussian blur of this sigma) before the index, so "
       "cast shadows do not move it; 0 = off. The auto-tune chooses it when it wins on held-out images.");
  row_label("Smooth");
  float smooth = static_cast<float>(so.smooth_sigma_px);
  if (ImGui::SliderFloat("##smooth", &smooth, 0.0f, 3.0f, smooth > 0 ? "sigma %.1f px" : "off"))
    so.smooth_sigma_px = std::round(smooth * 10.0f) / 10.0, changed = true;
  help("Gaussian blur of the frame (this sigma) after flattening, before the index: averages sensor noise out of the "
       "mixed pixels at leaf edges; 0 = off. Half a pixel helps thin maize leaves; past a pixel plants blur into soil.");

  section("THRESHOLD");
  row_label("Mode");
  int mode = static_cast<int>(so.threshold.kind);
  if (ImGui::Combo("##tmode", &mode, "Otsu\0fixed T\0local K x L\0")) {
    so.threshold.kind = static_cast<seg::ThresholdKind>(mode);
    if (so.threshold.kind == seg::ThresholdKind::Fixed && analysis_ && analysis_->segment.threshold >= 0)
      so.threshold.fixed_value = analysis_->segment.threshold;  // start where Otsu was
    changed = true;
  }
  help("Otsu: maximum between-class variance per frame. Fixed: index > T. Local: the binocular paper's statistical "
       "filter on top of the Otsu mask (keep a pixel when the white share of its K x L window exceeds gain x the "
       "image's white share).");
  if (so.threshold.kind == seg::ThresholdKind::Fixed) {
    row_label("T");
    changed |= ImGui::SliderInt("##T", &so.threshold.fixed_value, 0, 255, "%d");
    help("Fixed threshold on the 8-bit index: pixels with index > T are the class. Dragging the histogram marker sets it too.");
  }
  if (so.threshold.kind == seg::ThresholdKind::Local) {
    row_label("Window K");
    changed |= ImGui::SliderInt("##K", &so.threshold.window_cols, 3, 101, "%d px");
    help("Window width K of the statistical filter, pixels.");
    row_label("Window L");
    changed |= ImGui::SliderInt("##L", &so.threshold.window_rows, 3, 101, "%d px");
    help("Window height L of the statistical filter, pixels.");
    row_label("Gain");
    float gain = static_cast<float>(so.threshold.local_gain);
    if (ImGui::SliderFloat("##gain", &gain, 0.2f, 3.0f, "x %.2f")) so.threshold.local_gain = gain, changed = true;
    help("Keep a pixel when its window's white share exceeds gain x the image's white share.");
  }

  section("MORPHOLOGY");
  row_label("Operation");
  int morph = static_cast<int>(so.morphology);
  if (ImGui::Combo("##morph", &morph, "none\0open\0close\0open, then close\0")) {
    so.morphology = static_cast<seg::Morphology>(morph);
    changed = true;
  }
  help("Clean-up after thresholding: open removes specks, close fills holes.");
  ImGui::BeginDisabled(so.morphology == seg::Morphology::None);
  row_label("Kernel");
  changed |= ImGui::SliderInt("##kernel", &so.morph_kernel_px, 1, 31, "%d px");
  help("Side of the square structuring element, pixels.");
  ImGui::EndDisabled();

  section("NAVIGATION LINE");
  row_label("Navigation");
  int nav = options_.navigation == seg::Navigation::Rows ? 1 : 0;
  if (ImGui::Combo("##navigation", &nav, "aisle (one road)\0crop rows\0")) {
    options_.navigation = nav == 1 ? seg::Navigation::Rows : seg::Navigation::Aisle;
    changed = true;
  }
  help("Aisle: the line of one road region between two boundaries. Crop rows: every row from the mask on the floor, "
       "the line between the rows either side of the camera. Set from the scene of a simulated dataset.");
  if (options_.navigation == seg::Navigation::Rows) {
    row_label("Follow");
    int rn = options_.row_nav == seg::RowNavMode::Straddle ? 1 : 0;
    if (ImGui::Combo("##rownav", &rn, "between two rows\0along one row (straddle)\0")) {
      options_.row_nav = rn == 1 ? seg::RowNavMode::Straddle : seg::RowNavMode::Between;
      changed = true;
    }
    help("Between: centre line of the nearest rows left and right of the camera. Straddle: the row nearest the camera.");
    row_label("Fit to");
    const seg::RowStems modes[3] = {seg::RowStems::Auto, seg::RowStems::On, seg::RowStems::Off};
    int sm = options_.row_stems == seg::RowStems::On ? 1 : options_.row_stems == seg::RowStems::Off ? 2 : 0;
    if (ImGui::Combo("##rowstems", &sm, "auto (by resolution)\0stems\0leaf mass\0")) {
      options_.row_stems = modes[std::clamp(sm, 0, 2)];
      changed = true;
    }
    help("Stems: fit the rows to the plants' stems up to 4.5 m ahead, found by votes along the blades (rosette crops "
         "such as maize). Leaf mass: to the plant cells themselves. Auto: the stems where one pixel spans at most 6 mm "
         "of floor 4.5 m ahead (about 1280 x 720 from the maize rig) and the plants are blades, not solid heads such as "
         "lettuce; the leaf mass otherwise, where the stems are worse. A preview reduced for speed switches to the leaf "
         "mass (docs/segmentation.md).");
    row_label("Bend");
    if (ImGui::Checkbox("curved rows##rowcurved", &options_.curved_rows)) changed = true;
    help("Let the rows bend: one bend for all rows over a floor 12 m deep and 2.5 m either side, kept when it is real "
         "(its sagitta at least 5 % of the spacing), and the line's heading taken from its tangent at the camera. Set "
         "from a simulated dataset whose rows bend.");
  } else {
    row_label("Method");
    int lc = static_cast<int>(options_.lines);
    if (ImGui::Combo("##method", &lc, "triangle (paper)\0least squares\0Hough\0all three overlaid\0")) {
      options_.lines = static_cast<LineChoice>(lc);
      changed = true;
    }
    help("Triangle: minimum enclosing triangle of the largest region; the line through its apex with the mean slope of "
         "the left and right boundaries (poultry-house paper). Least squares and Hough fit the row midpoints.");
  }
  row_label("Height");
  float hm = static_cast<float>(options_.camera_height_m);
  if (ImGui::SliderFloat("##camh", &hm, 0.10f, 3.0f, "%.3f m")) options_.camera_height_m = hm, changed = true;
  help("Camera optical centre above the floor, metres (default 0.45 m).");
  row_label("Tilt");
  float tilt = static_cast<float>(options_.tilt_deg);
  if (ImGui::SliderFloat("##tilt", &tilt, -10.0f, 60.0f, "%.1f deg")) options_.tilt_deg = tilt, changed = true;
  help("Optical axis below the horizontal, degrees (default 8 deg).");
  const bool rows_mode = options_.navigation == seg::Navigation::Rows;
  if (ImGui::SmallButton("Defaults##cam")) {
    options_.camera_height_m = rows_mode ? 1.0 : 0.45;  // the simulator's maize camera, or the aisle's
    options_.tilt_deg = rows_mode ? 25.0 : 8.0;
    changed = true;
  }
  help(rows_mode ? "Camera height 1.0 m, tilt 25 deg (as `furrow rows`)." : "Camera height 0.45 m, tilt 8 deg.");

  section("VIEW AND OVERLAY");
  row_label("Show");
  int show = options_.show_index ? 1 : 0;
  if (ImGui::Combo("##show", &show, "colour frame\0colour index (8-bit)\0")) {
    options_.show_index = show == 1;
    changed = true;
  }
  help("The camera frame, or the 8-bit colour index the threshold is applied to.");
  ImGui::Checkbox("Mask", &options_.show_mask);
  help("Show the predicted class mask over the image.");
  ImGui::SameLine();
  bool restyle = ImGui::ColorEdit3("##maskcol", options_.mask_colour, ImGuiColorEditFlags_NoInputs);
  help("Mask colour.");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  restyle |= ImGui::SliderFloat("##alpha", &options_.mask_alpha, 0.05f, 1.0f, "alpha %.2f");
  help("Mask opacity.");
  if (restyle)
    view_->set_mask_style(IM_COL32(int(options_.mask_colour[0] * 255), int(options_.mask_colour[1] * 255),
                                   int(options_.mask_colour[2] * 255), 255),
                          options_.mask_alpha);
  ImGui::Checkbox("Lines and triangle", &options_.show_lines);
  help("Navigation line(s), the minimum enclosing triangle and the left/right boundaries; for crop rows every "
       "detected row with its index (0 leftmost) and the navigation line between them.");
  ImGui::SameLine();
  ImGui::Checkbox("Region", &options_.show_region);
  help("Outline of the largest region the line is fitted to.");

  draw_preset_section(context);
  if (changed) dirty_ = true;
}

void SegmentationPanel::set_preset_name(const std::string& name) {
  std::snprintf(preset_name_, sizeof preset_name_, "%s", name.c_str());
}

void SegmentationPanel::save_preset(AppContext& context) {
  try {
    const fs::path dir = context.workspace.root() / "presets";
    fs::create_directories(dir);
    const std::string stem = sanitize_file_name(preset_name_);
    fs::path file = dir / (stem + ".yaml");
    for (int k = 2; fs::exists(file); ++k) file = dir / (stem + "-" + std::to_string(k) + ".yaml");
    seg::save_preset(file, options_.segment);
    io::ResultItem item;
    item.name = preset_name_[0] ? preset_name_ : "segmentation preset";
    item.kind = io::ResultKind::Preset;
    item.file = context.workspace.relative(file);
    item.summary = {{"factor", seg::factor_to_string(options_.segment.factor)},
                    {"range", seg::to_string(options_.segment.range)},
                    {"threshold", seg::to_string(options_.segment.threshold)},
                    {"morphology", seg::to_string(options_.segment.morphology)}};
    if (analysis_ && analysis_->has_truth) item.summary["IoU_frame"] = analysis_->metrics.iou;
    const std::string name = context.workspace.add_result(item).name;
    context.selected_result = context.workspace.results.size() - 1;
    if (fs::exists(context.workspace.manifest_path())) context.workspace.save();
    preset_message_ = "saved " + item.file;
    context.log.info("saved segmentation preset '" + name + "' to " + file.string());
  } catch (const std::exception& e) {
    preset_message_ = e.what();
    context.log.error(std::string("cannot save the preset: ") + e.what());
  }
}

void SegmentationPanel::load_preset(AppContext& context, const fs::path& path) {
  try {
    options_.segment = seg::load_preset(path);
    options_.preset = preset_index_of(options_.segment.factor);
    dirty_ = true;
    preset_message_ = "loaded " + path.filename().string();
    context.log.info("loaded segmentation preset " + path.string());
  } catch (const std::exception& e) {
    preset_message_ = e.what();
    context.log.error(std::string("cannot load the preset: ") + e.what());
  }
}

void SegmentationPanel::draw_preset_section(AppContext& context) {
  section("PRESET  (YAML for the robot)");
  row_label("Name");
  ImGui::InputText("##pname", preset_name_, sizeof preset_name_);
  help("Name of the result in the workspace; the file goes to presets/<name>.yaml.");
  if (ImGui::Button(ICON_SAVE "  Save preset")) save_preset(context);
  help("Writes factor, range, threshold and morphology as OpenCV YAML (atomic) into the workspace and lists it under Results.");
  ImGui::SameLine();
  const io::ResultItem* sel = nullptr;
  if (context.selected_result && *context.selected_result < context.workspace.results.size() &&
      context.workspace.results[*context.selected_result].kind == io::ResultKind::Preset)
    sel = &context.workspace.results[*context.selected_result];
  ImGui::BeginDisabled(sel == nullptr);
  if (ImGui::Button(ICON_FOLDER_OPEN "  Load selected") && sel) load_preset(context, context.workspace.resolve(sel->file));
  ImGui::EndDisabled();
  help(sel ? ("Loads the preset result '" + sel->name + "'.").c_str() : "Select a preset under Results in the Workspace column first.");
  row_label("Path");
  ImGui::InputTextWithHint("##ppath", "preset.yaml", preset_path_, sizeof preset_path_);
  help("A preset YAML anywhere on disk (relative paths are inside the workspace folder).");
  if (ImGui::Button("Load from path") && preset_path_[0]) load_preset(context, context.workspace.resolve(preset_path_));
  if (!preset_message_.empty()) {
    ImGui::PushTextWrapPos(0);
    ImGui::TextDisabled("%s", preset_message_.c_str());
    ImGui::PopTextWrapPos();
  }
}

}  // namespace furrow::app
