// ImageView implementation: texture caching by generation, view transform, overlays, inspector.
#include "widgets/image_view.h"

#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "widgets/gl/texture.h"

namespace furrow::widgets {

namespace {

ImVec2 add(ImVec2 a, ImVec2 b) { return ImVec2(a.x + b.x, a.y + b.y); }
ImVec2 sub(ImVec2 a, ImVec2 b) { return ImVec2(a.x - b.x, a.y - b.y); }

ImU32 with_alpha(ImU32 colour, float alpha) {
  const int a = std::clamp(int(std::lround(alpha * 255.0f)), 0, 255);
  return (colour & ~IM_COL32_A_MASK) | (ImU32(a) << IM_COL32_A_SHIFT);
}

// Maps a float/16-bit image to 8-bit gray with [lo, hi] -> [0, 255]; lo == hi uses the image's range.
cv::Mat to_display(const cv::Mat& image, double lo, double hi) {
  if (image.depth() == CV_8U) return image;
  cv::Mat single = image;
  if (lo == hi) {
    cv::minMaxLoc(single, &lo, &hi, nullptr, nullptr, single == single);  // NaN-safe: NaN != NaN
    if (lo == hi) hi = lo + 1;
  }
  cv::Mat out;
  single.convertTo(out, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return out;
}

const char* type_name(int type) {
  switch (type) {
    case CV_8UC1: return "8-bit gray";
    case CV_8UC3: return "8-bit BGR";
    case CV_8UC4: return "8-bit BGRA";
    case CV_16UC1: return "16-bit gray";
    case CV_32FC1: return "float";
    case CV_64FC1: return "double";
    default: return "";
  }
}

std::string format_value(const cv::Mat& m, int row, int col) {
  char buf[96];
  switch (m.type()) {
    case CV_8UC1:
      std::snprintf(buf, sizeof buf, "value %d", m.at<uint8_t>(row, col));
      break;
    case CV_8UC3: {
      const auto v = m.at<cv::Vec3b>(row, col);
      std::snprintf(buf, sizeof buf, "R %3d  G %3d  B %3d", v[2], v[1], v[0]);
      break;
    }
    case CV_8UC4: {
      const auto v = m.at<cv::Vec4b>(row, col);
      std::snprintf(buf, sizeof buf, "R %3d  G %3d  B %3d  A %3d", v[2], v[1], v[0], v[3]);
      break;
    }
    case CV_16UC1:
      std::snprintf(buf, sizeof buf, "value %d", m.at<uint16_t>(row, col));
      break;
    case CV_32FC1:
      std::snprintf(buf, sizeof buf, "value %.6g", double(m.at<float>(row, col)));
      break;
    case CV_64FC1:
      std::snprintf(buf, sizeof buf, "value %.6g", m.at<double>(row, col));
      break;
    default:
      buf[0] = 0;
  }
  return buf;
}

void draw_arrow_head(ImDrawList* dl, ImVec2 from, ImVec2 to, ImU32 colour, float thickness) {
  const float dx = to.x - from.x, dy = to.y - from.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len < 1e-3f) return;
  const float ux = dx / len, uy = dy / len;
  const float head = std::min(len * 0.5f, std::max(6.0f, thickness * 4.0f));
  const ImVec2 base(to.x - ux * head, to.y - uy * head);
  const ImVec2 left(base.x - uy * head * 0.5f, base.y + ux * head * 0.5f);
  const ImVec2 right(base.x + uy * head * 0.5f, base.y - ux * head * 0.5f);
  dl->AddTriangleFilled(to, left, right, colour);
}

}  // namespace

// ---- OverlayLayer ----

void OverlayLayer::clear() {
  points.clear();
  polylines.clear();
  polygons.clear();
  labels.clear();
  segments.clear();
}

OverlayLayer& OverlayLayer::add_point(cv::Point2f p, float radius_px, ImU32 colour) {
  points.push_back({p, radius_px, colour, true});
  return *this;
}
OverlayLayer& OverlayLayer::add_polyline(std::vector<cv::Point2f> pts, ImU32 colour, float thickness_px, bool closed) {
  polylines.push_back({std::move(pts), colour, thickness_px, closed});
  return *this;
}
OverlayLayer& OverlayLayer::add_polygon(std::vector<cv::Point2f> pts, ImU32 fill, ImU32 outline) {
  polygons.push_back({std::move(pts), fill, outline, 1.5f});
  return *this;
}
OverlayLayer& OverlayLayer::add_label(cv::Point2f top_left, std::string text, ImU32 colour) {
  labels.push_back({top_left, std::move(text), colour, true});
  return *this;
}
OverlayLayer& OverlayLayer::add_segment(cv::Point2f from, cv::Point2f to, ImU32 colour, float thickness_px) {
  segments.push_back({from, to, colour, thickness_px, false, 1.0f});
  return *this;
}
OverlayLayer& OverlayLayer::add_arrow(cv::Point2f from, cv::Point2f to, ImU32 colour, float length_scale,
                                      float thickness_px) {
  segments.push_back({from, to, colour, thickness_px, true, length_scale});
  return *this;
}

// ---- ImageView ----

struct ImageView::Impl {
  ImageViewOptions options;
  cv::Mat image;    // as given (for the inspector)
  cv::Mat display;  // 8-bit version for the texture
  double min_value = 0, max_value = 0;
  uint64_t generation = 0, uploaded_generation = 0, uploads = 0;
  gl::Texture texture;

  cv::Mat mask;
  std::string mask_name = "mask";
  ImU32 mask_colour = IM_COL32(255, 0, 0, 255);
  float mask_alpha = 0.5f;
  bool mask_visible = true;
  uint64_t mask_generation = 0, mask_uploaded_generation = 0;
  gl::Texture mask_texture;

  std::vector<std::unique_ptr<OverlayLayer>> layers;

  double scale = 1.0;
  ImVec2 origin{0, 0};  // screen offset of the image's outer corner (-0.5, -0.5) from the canvas corner
  ImVec2 canvas_min{0, 0}, canvas_size{0, 0};
  bool has_canvas = false;
  bool fit_pending = true;
  bool auto_fit = true;  // still showing a fit (no zoom/pan since): refit when the canvas resizes
  bool pressed_in_canvas = false;
  bool dragged = false;
  ImVec2 press_pos{0, 0};

  ImVec2 snapped_origin() const {
    return ImVec2(std::floor(canvas_min.x + origin.x + 0.5f), std::floor(canvas_min.y + origin.y + 0.5f));
  }
  void apply_fit() {
    if (image.empty() || !has_canvas) {
      fit_pending = true;
      return;
    }
    scale = std::min(canvas_size.x / image.cols, canvas_size.y / image.rows);
    scale = std::clamp(scale, options.min_scale, options.max_scale);
    origin = ImVec2(float((canvas_size.x - image.cols * scale) * 0.5), float((canvas_size.y - image.rows * scale) * 0.5));
    fit_pending = false;
    auto_fit = true;
  }
  void zoom_at(ImVec2 anchor, double factor) {
    const double new_scale = std::clamp(scale * factor, options.min_scale, options.max_scale);
    const double f = new_scale / scale;
    const ImVec2 rel = sub(anchor, canvas_min);
    origin = ImVec2(float(rel.x - (rel.x - origin.x) * f), float(rel.y - (rel.y - origin.y) * f));
    scale = new_scale;
    fit_pending = false;
    auto_fit = false;
  }
};

ImageView::ImageView(ImageViewOptions options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }
ImageView::~ImageView() = default;

ImageViewOptions& ImageView::options() { return impl_->options; }

void ImageView::set_image(const cv::Mat& image) { set_image(image, impl_->min_value, impl_->max_value); }

void ImageView::set_image(const cv::Mat& image, double min_value, double max_value) {
  const int t = image.type();
  require(t == CV_8UC1 || t == CV_8UC3 || t == CV_8UC4 || t == CV_16UC1 || t == CV_32FC1 || t == CV_64FC1,
          "ImageView shows 8-bit gray/BGR/BGRA, 16-bit gray or float gray images; got OpenCV type " +
              std::to_string(t) + " (convert it first)");
  const bool new_size = image.size() != impl_->image.size();
  impl_->image = image.clone();
  impl_->min_value = min_value;
  impl_->max_value = max_value;
  impl_->display = to_display(impl_->image, min_value, max_value);
  ++impl_->generation;
  if (new_size && (impl_->options.fit_on_new_size || impl_->fit_pending)) impl_->fit_pending = true;
}

void ImageView::set_value_range(double min_value, double max_value) {
  impl_->min_value = min_value;
  impl_->max_value = max_value;
  if (!impl_->image.empty() && impl_->image.depth() != CV_8U) {
    impl_->display = to_display(impl_->image, min_value, max_value);
    ++impl_->generation;
  }
}

void ImageView::clear_image() {
  impl_->image.release();
  impl_->display.release();
  impl_->texture.destroy();
  ++impl_->generation;
  impl_->uploaded_generation = impl_->generation;
  impl_->fit_pending = true;
}

const cv::Mat& ImageView::image() const { return impl_->image; }
uint64_t ImageView::generation() const { return impl_->generation; }
uint64_t ImageView::uploads() const { return impl_->uploads; }

OverlayLayer& ImageView::layer(const std::string& name) {
  if (auto* l = find_layer(name)) return *l;
  impl_->layers.push_back(std::make_unique<OverlayLayer>());
  impl_->layers.back()->name = name;
  return *impl_->layers.back();
}

OverlayLayer* ImageView::find_layer(const std::string& name) {
  for (auto& l : impl_->layers)
    if (l->name == name) return l.get();
  return nullptr;
}

void ImageView::remove_layer(const std::string& name) {
  std::erase_if(impl_->layers, [&](const auto& l) { return l->name == name; });
}
void ImageView::clear_layers() { impl_->layers.clear(); }

void ImageView::set_mask(const cv::Mat& mask, ImU32 colour, float alpha, const std::string& name) {
  require(mask.empty() || mask.type() == CV_8UC1, "ImageView mask must be 8-bit single channel (CV_8UC1)");
  impl_->mask = mask > 0;  // binary 0/255: the texture's alpha
  impl_->mask_colour = colour;
  impl_->mask_alpha = alpha;
  impl_->mask_name = name;
  ++impl_->mask_generation;
}
void ImageView::set_mask_style(ImU32 colour, float alpha) {
  impl_->mask_colour = colour;
  impl_->mask_alpha = alpha;
}
void ImageView::clear_mask() {
  impl_->mask.release();
  impl_->mask_texture.destroy();
  ++impl_->mask_generation;
  impl_->mask_uploaded_generation = impl_->mask_generation;
}
bool ImageView::mask_visible() const { return impl_->mask_visible; }
void ImageView::set_mask_visible(bool visible) { impl_->mask_visible = visible; }

void ImageView::fit() { impl_->apply_fit(); }

void ImageView::set_scale(double scale) {
  if (!impl_->has_canvas) {
    impl_->scale = std::clamp(scale, impl_->options.min_scale, impl_->options.max_scale);
    impl_->fit_pending = false;
    impl_->auto_fit = false;
    return;
  }
  const ImVec2 centre(impl_->canvas_min.x + impl_->canvas_size.x * 0.5f,
                      impl_->canvas_min.y + impl_->canvas_size.y * 0.5f);
  impl_->zoom_at(centre, scale / impl_->scale);
}

void ImageView::zoom_at(ImVec2 screen_anchor, double factor) { impl_->zoom_at(screen_anchor, factor); }

void ImageView::pan(ImVec2 d) {
  impl_->origin = add(impl_->origin, d);
  impl_->fit_pending = false;
  impl_->auto_fit = false;
}

double ImageView::scale() const { return impl_->scale; }

ImVec2 ImageView::image_to_screen(cv::Point2d p) const {
  const ImVec2 o = impl_->snapped_origin();
  return ImVec2(float(o.x + (p.x + 0.5) * impl_->scale), float(o.y + (p.y + 0.5) * impl_->scale));
}

cv::Point2d ImageView::screen_to_image(ImVec2 s) const {
  const ImVec2 o = impl_->snapped_origin();
  return {(s.x - o.x) / impl_->scale - 0.5, (s.y - o.y) / impl_->scale - 0.5};
}

ImageViewState ImageView::view_state() const {
  const ImVec2 c(impl_->canvas_min.x + impl_->canvas_size.x * 0.5f, impl_->canvas_min.y + impl_->canvas_size.y * 0.5f);
  return {impl_->scale, screen_to_image(c)};
}

void ImageView::set_view_state(const ImageViewState& st) {
  Impl& s = *impl_;
  s.scale = std::clamp(st.scale, s.options.min_scale, s.options.max_scale);
  // origin is the screen offset of the image corner (-0.5, -0.5) from the canvas corner.
  s.origin = ImVec2(float(s.canvas_size.x * 0.5 - (st.centre_image.x + 0.5) * s.scale),
                    float(s.canvas_size.y * 0.5 - (st.centre_image.y + 0.5) * s.scale));
  s.fit_pending = false;
  s.auto_fit = false;
}

ImVec2 ImageView::canvas_min() const { return impl_->canvas_min; }
ImVec2 ImageView::canvas_max() const { return add(impl_->canvas_min, impl_->canvas_size); }

ImageViewEvents ImageView::draw(const char* id, ImVec2 size) {
  Impl& s = *impl_;
  ImageViewEvents ev;
  ImGui::PushID(id);
  ImGuiIO& io = ImGui::GetIO();
  const ImGuiStyle& style = ImGui::GetStyle();

  ImVec2 avail = ImGui::GetContentRegionAvail();
  ImVec2 total(size.x > 0 ? size.x : avail.x, size.y > 0 ? size.y : avail.y);
  const ImVec2 start = ImGui::GetCursorScreenPos();

  // Upload only when the image or mask changed.
  if (s.uploaded_generation != s.generation && !s.display.empty()) {
    s.texture.upload(s.display);
    s.uploaded_generation = s.generation;
    ++s.uploads;
  }
  if (s.mask_uploaded_generation != s.mask_generation && !s.mask.empty()) {
    s.mask_texture.upload(s.mask, gl::GrayMode::AlphaMask);
    s.mask_uploaded_generation = s.mask_generation;
  }

  // Toolbar: view buttons, zoom read-out, layer toggles.
  float toolbar_h = 0;
  if (s.options.show_toolbar) {
    ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(6, 2));
    if (ImGui::Button("Fit")) s.apply_fit();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Fit the whole image in the view (F)");
    ImGui::SameLine();
    bool one_to_one = ImGui::Button("1:1");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("One image pixel per screen pixel (1)");
    ImGui::SameLine();
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("%5.0f%%", s.scale * 100.0);
    const bool has_mask = !s.mask.empty();
    if (has_mask || !s.layers.empty()) {
      ImGui::SameLine();
      ImGui::TextDisabled("|");
    }
    if (has_mask) {
      ImGui::SameLine();
      ImGui::Checkbox(s.mask_name.c_str(), &s.mask_visible);
    }
    for (auto& l : s.layers) {
      ImGui::SameLine();
      ImGui::Checkbox(l->name.c_str(), &l->visible);
    }
    ImGui::PopStyleVar();
    toolbar_h = ImGui::GetCursorScreenPos().y - start.y;
    if (one_to_one && s.has_canvas) {
      const ImVec2 c(s.canvas_min.x + s.canvas_size.x * 0.5f, s.canvas_min.y + s.canvas_size.y * 0.5f);
      s.zoom_at(c, 1.0 / s.scale);
      ev.view_changed = true;
    }
  }
  const float inspector_h = s.options.show_inspector ? ImGui::GetTextLineHeightWithSpacing() : 0.0f;
  ImVec2 canvas_size(std::max(total.x, 16.0f), std::max(total.y - toolbar_h - inspector_h, 16.0f));

  ImGui::SetCursorScreenPos(ImVec2(start.x, start.y + toolbar_h));
  const ImVec2 canvas_min = ImGui::GetCursorScreenPos();
  const bool canvas_resized = !s.has_canvas || canvas_size.x != s.canvas_size.x || canvas_size.y != s.canvas_size.y;
  s.canvas_min = canvas_min;
  s.canvas_size = canvas_size;
  s.has_canvas = true;
  if (s.fit_pending || (canvas_resized && s.auto_fit)) s.apply_fit();

  ImGui::InvisibleButton("canvas", canvas_size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  ImGui::SetItemUsingMouseWheel();
  ev.hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  const ImVec2 canvas_max = add(canvas_min, canvas_size);

  // Interaction.
  if (ImGui::IsItemActivated()) {
    s.pressed_in_canvas = true;
    s.dragged = false;
    s.press_pos = io.MousePos;
  }
  if (active && s.pressed_in_canvas) {
    const ImVec2 d = sub(io.MousePos, s.press_pos);
    if (d.x * d.x + d.y * d.y > io.MouseDragThreshold * io.MouseDragThreshold) s.dragged = true;
    if (s.dragged && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      s.origin = add(s.origin, io.MouseDelta);
      s.fit_pending = false;
      s.auto_fit = false;
      ev.view_changed = true;
    }
  }
  if (ImGui::IsItemDeactivated() && s.pressed_in_canvas) {
    if (!s.dragged && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      ev.clicked = true;
      ev.click_image = screen_to_image(io.MousePos);
    }
    s.pressed_in_canvas = false;
  }
  if (ev.hovered) {
    if (io.MouseWheel != 0) {
      s.zoom_at(io.MousePos, std::pow(s.options.wheel_zoom_factor, double(io.MouseWheel)));
      ev.view_changed = true;
    }
    if (!io.WantTextInput) {
      for (ImWchar c : io.InputQueueCharacters) {
        if (c == 'f' || c == 'F') {
          s.apply_fit();
        } else if (c == '1') {
          s.zoom_at(io.MousePos, 1.0 / s.scale);
        } else if (c == '+' || c == '=') {
          s.zoom_at(io.MousePos, s.options.wheel_zoom_factor);
        } else if (c == '-' || c == '_') {
          s.zoom_at(io.MousePos, 1.0 / s.options.wheel_zoom_factor);
        } else {
          continue;
        }
        ev.view_changed = true;
      }
    }
  }

  // Drawing.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->PushClipRect(canvas_min, canvas_max, true);
  dl->AddRectFilled(canvas_min, canvas_max, s.options.background);
  if (!s.image.empty() && s.texture.valid()) {
    const ImVec2 p0 = image_to_screen({-0.5, -0.5});
    const ImVec2 p1 = image_to_screen({s.image.cols - 0.5, s.image.rows - 0.5});
    dl->AddImage(s.texture.imgui_id(), p0, p1);
    if (s.mask_visible && s.mask_texture.valid() && s.mask.size() == s.image.size())
      dl->AddImage(s.mask_texture.imgui_id(), p0, p1, ImVec2(0, 0), ImVec2(1, 1),
                   with_alpha(s.mask_colour, s.mask_alpha));
  }
  auto to_screen = [&](cv::Point2f p) { return image_to_screen(cv::Point2d(p.x, p.y)); };
  for (const auto& l : s.layers) {
    if (!l->visible) continue;
    for (const auto& poly : l->polygons) {
      std::vector<ImVec2> pts;
      pts.reserve(poly.points.size());
      for (auto p : poly.points) pts.push_back(to_screen(p));
      if (pts.size() >= 3) {
        dl->AddConvexPolyFilled(pts.data(), int(pts.size()), poly.fill_colour);
        dl->AddPolyline(pts.data(), int(pts.size()), poly.outline_colour, ImDrawFlags_Closed, poly.thickness_px);
      }
    }
    for (const auto& line : l->polylines) {
      std::vector<ImVec2> pts;
      pts.reserve(line.points.size());
      for (auto p : line.points) pts.push_back(to_screen(p));
      if (pts.size() >= 2)
        dl->AddPolyline(pts.data(), int(pts.size()), line.colour, line.closed ? ImDrawFlags_Closed : 0,
                        line.thickness_px);
    }
    for (const auto& seg : l->segments) {
      const cv::Point2f end = seg.from + (seg.to - seg.from) * seg.length_scale;
      const ImVec2 a = to_screen(seg.from), b = to_screen(end);
      dl->AddLine(a, b, seg.colour, seg.thickness_px);
      if (seg.arrow_head) draw_arrow_head(dl, a, b, seg.colour, seg.thickness_px);
    }
    for (const auto& pt : l->points) {
      const ImVec2 c = to_screen(pt.position);
      if (pt.filled)
        dl->AddCircleFilled(c, pt.radius_px, pt.colour, 16);
      else
        dl->AddCircle(c, pt.radius_px, pt.colour, 16, 1.5f);
    }
    for (const auto& label : l->labels) {
      const ImVec2 p = to_screen(label.position);
      if (label.background) {
        const ImVec2 ts = ImGui::CalcTextSize(label.text.c_str());
        dl->AddRectFilled(ImVec2(p.x - 2, p.y - 1), ImVec2(p.x + ts.x + 2, p.y + ts.y + 1), IM_COL32(0, 0, 0, 160),
                          2.0f);
      }
      dl->AddText(p, label.colour, label.text.c_str());
    }
  }
  dl->PopClipRect();

  // Inspector.
  std::string inspector;
  if (ev.hovered) {
    ev.cursor_image = screen_to_image(io.MousePos);
    const int col = int(std::lround(ev.cursor_image.x)), row = int(std::lround(ev.cursor_image.y));
    if (!s.image.empty() && col >= 0 && row >= 0 && col < s.image.cols && row < s.image.rows) {
      ev.cursor_in_image = true;
      ev.hovered_pixel = {col, row};
      char buf[64];
      std::snprintf(buf, sizeof buf, "x %4d  y %4d   ", col, row);
      inspector = buf + format_value(s.image, row, col);
    }
  }
  if (s.options.show_inspector) {
    ImGui::SetCursorScreenPos(ImVec2(canvas_min.x, canvas_max.y + style.ItemSpacing.y * 0.5f));
    if (!inspector.empty())
      ImGui::TextUnformatted(inspector.c_str());
    else if (!s.image.empty())
      ImGui::TextDisabled("%d x %d  %s", s.image.cols, s.image.rows, type_name(s.image.type()));
    else
      ImGui::TextDisabled("no image");
  }
  if (s.options.tooltip_inspector && !inspector.empty()) ImGui::SetTooltip("%s", inspector.c_str());
  ImGui::SetCursorScreenPos(start);
  ImGui::Dummy(total);
  ImGui::PopID();
  return ev;
}

}  // namespace furrow::widgets
