// Calibration panel (mono); see calibration_panel.h.
#include "app/panels/calibration_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "core/dataset/formats.h"
#include "core/util/error.h"
#include "widgets/image_view.h"
#include "widgets/viewport3d.h"

namespace furrow::app {

namespace {

constexpr ImU32 kCornerColour = IM_COL32(90, 220, 120, 255);
constexpr ImU32 kOriginColour = IM_COL32(255, 90, 200, 255);
constexpr ImU32 kProjectedColour = IM_COL32(255, 200, 60, 255);
constexpr ImU32 kResidualColour = IM_COL32(255, 80, 70, 255);

// Everything the list row and overlay need to say about one image.
struct RowLook {
  StatusLook look;
  std::string reason;  // tooltip
};

}  // namespace

CalibrationPanel::CalibrationPanel()
    : CalibrationPanelBase({"Calibration", ICON_CAMERA, io::DatasetKind::ImageSet, "cal", 250, 0.27f, 330, 430,
                            "No chessboard image set in this workspace.",
                            "Add captures with File > Add files (Ctrl+I); a dataset whose meta names a board "
                            "(e.g. \"board\": \"9x6\") or whose files are named left*/calib* opens here.",
                            "Find the chessboard in every image (time-bounded, with a reason per image), then calibrate. Runs as a job.",
                            "Stop the running detection or solve; the previous result stays."}),
      image_view_(std::make_unique<widgets::ImageView>()) {}
CalibrationPanel::~CalibrationPanel() = default;

void CalibrationPanel::reset_results() {
  detections_.reset();
  result_.reset();
  view_of_image_.clear();
  image_of_view_.clear();
  included_.clear();
  result_stale_ = false;
  image_view_->clear_image();
  image_view_->clear_layers();
  image_info_.clear();
  chart_drawn_ = false;
}

int CalibrationPanel::selected_view() const {
  if (selected_ < 0 || static_cast<size_t>(selected_) >= view_of_image_.size()) return -1;
  return view_of_image_[static_cast<size_t>(selected_)];
}

void CalibrationPanel::set_view_included(size_t view, bool included) {
  if (view >= included_.size() || included_[view] == included) return;
  included_[view] = included;
  solve_pending_ = true;
}

void CalibrationPanel::on_selected(AppContext& context) {
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  loader_.request(context.workspace.resolve(d.files[static_cast<size_t>(selected_)]));  // display only
  rebuild_overlay();
}

void CalibrationPanel::on_settings_changed(AppContext& context, const SettingsChange& change) {
  if (change.board || (change.solver && (detections_ || job_id_ != 0))) result_stale_ = true;
  CalibrationPanelBase::on_settings_changed(context, change);
}

void CalibrationPanel::poll(AppContext& context) {
  if (auto loaded = loader_.poll()) {
    if (loaded->image.empty()) {
      image_view_->clear_image();
      context.log.error(loaded->error);
    } else {
      image_view_->set_image(loaded->image);
    }
  }
}

void CalibrationPanel::start_detection(AppContext& context, const board::Chessboard& board) {
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  std::vector<std::string> paths;
  for (const std::filesystem::path& p : capture_spec(context).images) paths.push_back(p.string());
  const calib::MonoOptions options = mono_options_of(settings_);
  const int preview_index = selected_;
  AppContext* ctx = &context;
  submit(context, "Detect + calibrate '" + d.name + "'",
         [this, ctx, paths, board, options, preview_index](const Progress& progress) -> JobRunner::UiContinuation {
           // Worker thread: only values captured above; `this` is used in the continuation alone.
           auto detections = std::make_shared<board::DetectionSet>(
               board::detect_chessboard_files(paths, board, board::DetectOptions{}, progress.sub(0.0, 0.7)));
           progress.check();
           std::shared_ptr<calib::MonoResult> result;
           std::string error;
           const std::vector<calib::View> views = calib::views_from_detections(*detections);
           try {
             result = std::make_shared<calib::MonoResult>(
                 calib::calibrate_mono(board, detections->image_size, views, options, progress.sub(0.7, 1.0)));
           } catch (const Cancelled&) {
             throw;
           } catch (const Error& e) {
             error = e.what();  // keep the detections: the list says which images failed and why
           }
           cv::Mat preview;
           if (preview_index >= 0 && static_cast<size_t>(preview_index) < paths.size()) {
             try {
               preview = dataset::read_image_bgr(paths[static_cast<size_t>(preview_index)]);
             } catch (const Error&) {
               // the detection list already says the image is unreadable
             }
           }
           return [this, ctx, board, detections, result, error, preview, preview_index] {
             board_ = board;
             detections_ = detections;
             result_ = result;
             view_of_image_.assign(detections->images.size(), -1);
             image_of_view_.clear();
             for (size_t i = 0; i < detections->images.size(); ++i)
               if (detections->images[i].found()) {
                 view_of_image_[i] = static_cast<int>(image_of_view_.size());
                 image_of_view_.push_back(static_cast<int>(i));
               }
             included_.assign(image_of_view_.size(), true);
             result_stale_ = false;
             if (!error.empty()) {
               last_error_ = error;
               ctx->log.error("calibration failed: " + error);
             } else if (result) {
               char line[200];
               std::snprintf(line, sizeof line, "calibrated: %d of %zu views, RMS %.3f px, fx %.2f px", result->views_used,
                             image_of_view_.size(), result->pixel_rms, result->intrinsics.fx);
               ctx->log.info(line);
             }
             if (!preview.empty() && preview_index == selected_) image_view_->set_image(preview);
             rebuild_overlay();
             scene_dirty_ = scene_reset_ = true;
           };
         });
}

void CalibrationPanel::start_solve(AppContext& context) {
  calib::MonoOptions options = mono_options_of(settings_);
  options.view_mask = included_;
  const int used = static_cast<int>(std::count(included_.begin(), included_.end(), true));
  if (used < 3) {
    fail(context, "only " + std::to_string(used) + " views are switched on: calibration needs at least 3");
    return;
  }
  const std::shared_ptr<const board::DetectionSet> detections = detections_;
  board_.square_size_m = settings_.square_size_m;  // the square scales poses only: no new detection
  const board::Chessboard board = board_;
  AppContext* ctx = &context;
  submit(context, "Re-solve calibration (" + std::to_string(used) + " views)",
         [this, ctx, detections, board, options](const Progress& progress) -> JobRunner::UiContinuation {
           auto result = std::make_shared<calib::MonoResult>(calib::calibrate_mono(
               board, detections->image_size, calib::views_from_detections(*detections), options, progress));
           return [this, ctx, result] {
             result_ = result;
             result_stale_ = false;
             char line[160];
             std::snprintf(line, sizeof line, "re-solved: %d views, RMS %.3f px, fx %.2f px", result->views_used,
                           result->pixel_rms, result->intrinsics.fx);
             ctx->log.info(line);
             rebuild_overlay();
             scene_dirty_ = true;
           };
         });
}

void CalibrationPanel::rebuild_overlay() {
  image_view_->clear_layers();
  if (!detections_ || selected_ < 0 || static_cast<size_t>(selected_) >= detections_->images.size()) return;
  const board::ImageDetection& det = detections_->images[static_cast<size_t>(selected_)];
  widgets::OverlayLayer& board_layer = image_view_->layer("board");
  widgets::OverlayLayer& corners = image_view_->layer("corners");
  widgets::OverlayLayer& projected = image_view_->layer("reprojected");
  widgets::OverlayLayer& residuals = image_view_->layer("residuals");
  projected.visible = false;
  if (!det.found()) {
    board_layer.add_label({8, 8}, to_string(det.status) + (det.reason.empty() ? "" : ": " + det.reason),
                          IM_COL32(255, 140, 120, 255));
    return;
  }
  const int cols = board_.cols, rows = board_.rows;
  const auto& c = det.corners;
  if (static_cast<int>(c.size()) == cols * rows) {
    const auto at = [&](int r, int col) { return c[static_cast<size_t>(r * cols + col)]; };
    board_layer.add_polygon({at(0, 0), at(0, cols - 1), at(rows - 1, cols - 1), at(rows - 1, 0)}, IM_COL32(90, 220, 120, 28),
                            IM_COL32(90, 220, 120, 160));
    for (int r = 0; r < rows; ++r) {
      std::vector<cv::Point2f> line;
      for (int col = 0; col < cols; ++col) line.push_back(at(r, col));
      board_layer.add_polyline(line, IM_COL32(90, 220, 120, 90), 1.0f);
    }
    board_layer.add_label(at(0, 0) + cv::Point2f(6, -22), "origin", kOriginColour);
  }
  for (size_t k = 0; k < c.size(); ++k) corners.add_point(c[k], k == 0 ? 5.0f : 3.0f, k == 0 ? kOriginColour : kCornerColour);
  const int view = selected_view();
  if (result_ && view >= 0 && static_cast<size_t>(view) < result_->views.size()) {
    const calib::ViewResult& v = result_->views[static_cast<size_t>(view)];
    for (const cv::Point2f& p : v.projected) {
      widgets::OverlayPoint pt;
      pt.position = p;
      pt.radius_px = 4.0f;
      pt.colour = kProjectedColour;
      pt.filled = false;
      projected.points.push_back(pt);
    }
    for (size_t k = 0; k < v.projected.size() && k < v.residuals.size(); ++k)
      residuals.add_arrow(v.projected[k], v.projected[k] + v.residuals[k], kResidualColour, residual_scale_, 1.6f);
  }
}

void CalibrationPanel::rebuild_scene(bool reset_camera) {
  if (!viewport_) return;
  PoseScene scene;
  if (result_) {
    for (size_t i = 0; i < result_->views.size(); ++i) {
      const calib::ViewResult& v = result_->views[i];
      scene.camera_from_board.push_back(pose_matrix(v.rvec_camera_from_board, v.t_camera_from_board_m));
      scene.used.push_back(v.used);
    }
    scene.selected = selected_view();
    const camera::Intrinsics& in = result_->intrinsics;
    if (in.fx > 0 && in.height > 0) {
      scene.hfov_deg = 2.0 * std::atan(in.width / (2.0 * in.fx)) * 180.0 / CV_PI;
      scene.aspect = static_cast<double>(in.width) / in.height;
    }
  }
  scene.board_width_m = (board_.cols - 1) * board_.square_size_m;
  scene.board_height_m = (board_.rows - 1) * board_.square_size_m;
  fill_pose_viewport(*viewport_, scene, reset_camera);
}

std::string CalibrationPanel::toolbar_info(const io::Dataset& d) const {
  char text[200];
  if (detections_)
    std::snprintf(text, sizeof text, "%zu images, %dx%d px, board %s x %.1f mm", d.files.size(), detections_->image_size.width,
                  detections_->image_size.height, board_.size_text().c_str(), board_.square_size_m * 1000);
  else
    std::snprintf(text, sizeof text, "%zu images", d.files.size());
  return text;
}

std::string CalibrationPanel::success_text() const {
  char text[100];
  std::snprintf(text, sizeof text, "RMS %.3f px over %d views", result_->pixel_rms, result_->views_used);
  return text;
}

void CalibrationPanel::draw_extra_buttons(AppContext& context) {
  ImGui::SameLine();
  ImGui::BeginDisabled(!detections_);
  const bool highlight = result_stale_ || solve_pending_;
  if (highlight) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  if (ImGui::Button(CAL_ICON_REFRESH "  Re-solve")) request_solve(context);
  if (highlight) ImGui::PopStyleColor();
  ImGui::EndDisabled();
  item_tooltip("Calibrate again from the detected corners with the views switched on in the list and the current "
               "model and loss. Runs as a job.");
}

void CalibrationPanel::draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) {
  const float charts_h = std::round(std::clamp(size.y * 0.30f, 170 * ui_scale(), 260 * ui_scale()));
  draw_image(context, d, ImVec2(size.x, size.y - charts_h - ImGui::GetStyle().ItemSpacing.y));
  draw_charts(context, ImVec2(size.x, charts_h));
}

void CalibrationPanel::draw_capture_list(AppContext& context, const io::Dataset& d, float height) {
  const int found = detections_ ? detections_->found_count : 0;
  const int used = result_ ? result_->views_used : 0;
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  if (detections_)
    ImGui::Text("%s  Views: %d found, %d used", ICON_LIST, found, used);
  else
    ImGui::Text("%s  Views", ICON_LIST);
  const float rms_x = ImGui::GetWindowContentRegionMax().x - ImGui::CalcTextSize("RMS px").x;
  ImGui::SameLine();
  if (ImGui::GetCursorPosX() < rms_x) {
    ImGui::SameLine(rms_x);
    ImGui::TextUnformatted("RMS px");
  } else {
    ImGui::NewLine();
  }
  ImGui::PopStyleColor();
  ImGui::Separator();
  ImGui::BeginChild("##views", ImVec2(0, height), false);
  const float rms_w = 44 * ui_scale();
  for (size_t i = 0; i < d.files.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    RowLook row{{ICON_QUESTION, IM_COL32(140, 140, 140, 255)}, "not detected yet"};
    const int view = i < view_of_image_.size() ? view_of_image_[i] : -1;
    const calib::ViewResult* vr =
        result_ && view >= 0 && static_cast<size_t>(view) < result_->views.size() ? &result_->views[static_cast<size_t>(view)] : nullptr;
    if (detections_ && i < detections_->images.size()) {
      const board::ImageDetection& det = detections_->images[i];
      row.look = status_look(det.status);
      row.reason = det.found() ? "board found: " + std::to_string(det.corners.size()) + " corners, edge width " +
                                     std::to_string(det.edge_width_px).substr(0, 4) + " px"
                               : to_string(det.status) + (det.reason.empty() ? "" : ": " + det.reason);
      if (vr && !vr->used) {
        row.look = vr->exclusion.rfind("rejected", 0) == 0 ? rejected_look() : excluded_look();
        row.reason = vr->exclusion;
      } else if (vr && vr->flagged) {
        row.look = flagged_look();
        row.reason = "RMS far above the other views: check its corners and focus";
      }
    }
    // Hand toggle (found views only).
    if (view >= 0 && static_cast<size_t>(view) < included_.size()) {
      bool on = included_[static_cast<size_t>(view)];
      ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(2, 1));
      if (ImGui::Checkbox("##in", &on)) set_view_included(static_cast<size_t>(view), on);
      ImGui::PopStyleVar();
      item_tooltip(on ? "In the solve. Untick to leave this view out and re-solve."
                      : "Left out by hand. Tick to put it back and re-solve.");
    } else {
      ImGui::Dummy(ImVec2(ImGui::GetFontSize() + 4, ImGui::GetFontSize()));
    }
    ImGui::SameLine();
    ImGui::TextColored(to_vec4(row.look.colour), "%s", row.look.icon);
    item_tooltip(row.reason.c_str());
    ImGui::SameLine();
    const std::string label = file_label(d.files[i]);
    const float sel_w = std::max(40.0f, ImGui::GetContentRegionAvail().x - rms_w);
    if (ImGui::Selectable(label.c_str(), static_cast<int>(i) == selected_, 0, ImVec2(sel_w, 0))) select_image(context, static_cast<int>(i));
    item_tooltip((context.workspace.resolve(d.files[i]).string() + "\n" + row.reason).c_str());
    if (static_cast<int>(i) == selected_ && scroll_to_selected_) {
      ImGui::SetScrollHereY();
      scroll_to_selected_ = false;
    }
    if (vr) {
      ImGui::SameLine();
      const bool bad = result_ && vr->pixel_rms > result_->rejection_threshold_px;
      if (bad) ImGui::PushStyleColor(ImGuiCol_Text, to_vec4(IM_COL32(240, 120, 100, 255)));
      mono_text("%4.2f", vr->pixel_rms);
      if (bad) ImGui::PopStyleColor();
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
}

void CalibrationPanel::draw_image(AppContext&, const io::Dataset& d, ImVec2 size) {
  // Header line: which image, its status, and the residual scale.
  const size_t n = d.files.size();
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%s  %s", ICON_PICTURE, static_cast<size_t>(selected_) < n ? file_label(d.files[static_cast<size_t>(selected_)]).c_str() : "");
  ImGui::SameLine();
  ImGui::TextDisabled("%d / %zu", selected_ + 1, n);
  const int view = selected_view();
  const float slider_w = 110 * ui_scale();
  const float slider_x = size.x - slider_w - ImGui::CalcTextSize("residuals").x - 8 * ui_scale();
  if (result_ && view >= 0 && static_cast<size_t>(view) < result_->views.size()) {
    const calib::ViewResult& v = result_->views[static_cast<size_t>(view)];
    char full[200], brief[80];
    std::snprintf(full, sizeof full, "|  RMS %.3f px  max %.2f px  tilt %.0f\xc2\xb0  at %.0f mm%s", v.pixel_rms, v.max_error_px,
                  v.tilt_deg, cv::norm(v.t_camera_from_board_m) * 1000, v.used ? "" : "  (not in the solve)");
    std::snprintf(brief, sizeof brief, "|  RMS %.3f px%s", v.pixel_rms, v.used ? "" : " (not used)");
    ImGui::SameLine();
    const bool fits = ImGui::GetCursorPosX() + ImGui::CalcTextSize(full).x + 12 < slider_x;
    ImGui::TextDisabled("%s", fits ? full : brief);
    item_tooltip(full + 3);
  } else if (detections_ && static_cast<size_t>(selected_) < detections_->images.size()) {
    const board::ImageDetection& det = detections_->images[static_cast<size_t>(selected_)];
    ImGui::SameLine();
    ImGui::TextColored(to_vec4(status_look(det.status).colour), "|  %s", (to_string(det.status) + (det.reason.empty() ? "" : ": " + det.reason)).c_str());
  }
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 8, slider_x));
  ImGui::TextDisabled("residuals");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(slider_w);
  if (ImGui::SliderFloat("##scale", &residual_scale_, 1.0f, 200.0f, "x %.0f", ImGuiSliderFlags_Logarithmic)) rebuild_overlay();
  item_tooltip("Residual vectors (observed minus reprojected corner) are drawn this many times longer than they are, "
               "so sub-pixel errors become visible. Toggle the layers in the image toolbar.");
  image_view_->draw("##calimage", ImVec2(size.x, std::max(100.0f, size.y - ImGui::GetFrameHeightWithSpacing())));
}

void CalibrationPanel::draw_charts(AppContext& context, ImVec2 size) {
  chart_drawn_ = false;
  const float s = ui_scale();
  const float heat_w = std::round(std::min(size.x * 0.42f, size.y * 1.25f + 60 * s));
  const float bar_w = size.x - heat_w - ImGui::GetStyle().ItemSpacing.x;
  ImGui::BeginChild("##perview", ImVec2(bar_w, size.y), true, ImGuiWindowFlags_NoScrollbar);
  if (result_) {
    std::vector<double> values;
    std::vector<std::string> labels;
    for (size_t v = 0; v < result_->views.size(); ++v) {
      values.push_back(result_->views[v].pixel_rms);
      labels.push_back(std::to_string((v < image_of_view_.size() ? image_of_view_[v] : static_cast<int>(v)) + 1));
    }
    char threshold_label[64];
    std::snprintf(threshold_label, sizeof threshold_label, "reject above %.2f px", result_->rejection_threshold_px);
    widgets::BarChartOptions o;
    o.title = "Per-view RMS error (click a bar to open the view)";
    o.y_label = "px";
    o.bar_labels = labels;
    o.selected = selected_view();
    o.threshold = result_->rejection_threshold_px;
    o.threshold_label = threshold_label;
    o.value_format = "%.3f px";
    o.frame_out = &chart_frame_;
    const int clicked = widgets::bar_chart("##bars", values, ImGui::GetContentRegionAvail(), o);
    chart_drawn_ = true;
    if (clicked >= 0 && static_cast<size_t>(clicked) < image_of_view_.size())
      select_image(context, image_of_view_[static_cast<size_t>(clicked)]);
  } else {
    ImGui::TextDisabled("Per-view RMS error: %s", job_id_ != 0 ? "calibrating..." : "no result yet");
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("##coverage", ImVec2(heat_w, size.y), true, ImGuiWindowFlags_NoScrollbar);
  if (result_ && !result_->coverage.counts.empty()) {
    widgets::HeatMapOptions o;
    o.title = "Corner coverage (corners per cell)";
    o.show_values = true;
    o.min_value = 0;
    const cv::Point cell = widgets::heat_map("##heat", result_->coverage.counts, ImGui::GetContentRegionAvail(), o);
    if (cell.x >= 0)
      ImGui::SetTooltip("cell %d,%d: %d corners", cell.x, cell.y, result_->coverage.counts.at<int>(cell.y, cell.x));
  } else {
    ImGui::TextDisabled("Corner coverage: no result yet");
  }
  ImGui::EndChild();
}

void CalibrationPanel::draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) {
  ImGui::BeginChild("##cal_right", size, false, ImGuiWindowFlags_NoScrollbar);
  const float s = ui_scale();
  const float viewport_h = std::round(std::max(150 * s, size.y * 0.28f));
  const float export_h = ImGui::GetTextLineHeightWithSpacing() + ImGui::GetFrameHeightWithSpacing() + 2 * ImGui::GetStyle().ItemSpacing.y;
  section_title(ICON_TABLE, "Intrinsics (1-sigma)");
  if (result_) {
    const calib::MonoResult& r = *result_;
    mono_text("RMS %.3f px  %d/%zu views  %d corners", r.pixel_rms, r.views_used, r.views.size(), r.corners_used);
    ImGui::TextDisabled("%s, %dx%d px, solved in %.0f ms%s", camera::to_string(r.intrinsics.model).c_str(), r.intrinsics.width,
                        r.intrinsics.height, r.total_ms, result_stale_ ? "  (settings changed)" : "");
    draw_parameter_table("##params", r.parameters, cv::Size(r.intrinsics.width, r.intrinsics.height));
    // Warnings and advice scroll in what is left above the export row and the 3-D view.
    const float notes_h = ImGui::GetContentRegionAvail().y - viewport_h - export_h - 2 * ImGui::GetTextLineHeightWithSpacing();
    ImGui::BeginChild("##notes", ImVec2(0, std::max(60 * s, notes_h)), false);
    // What to capture next comes first: it is what the technician acts on at the rig.
    if (!r.coverage.suggestions.empty()) {
      ImGui::TextDisabled("%s  What to capture next", ICON_BULLSEYE);
      draw_bullets(r.coverage.suggestions, ICON_CAMERA, IM_COL32(120, 180, 240, 255));
    } else {
      ImGui::TextColored(to_vec4(IM_COL32(110, 200, 90, 255)), "%s  Coverage and tilts are sufficient.", ICON_CHECK);
    }
    if (!r.warnings.empty()) {
      ImGui::Spacing();
      draw_bullets(r.warnings, ICON_WARNING, IM_COL32(240, 200, 60, 255));
    }
    ImGui::EndChild();
  } else {
    ImGui::TextDisabled(job_id_ != 0 ? "Detecting and calibrating..." : "No result yet: press Detect + calibrate.");
    ImGui::Dummy(ImVec2(0, std::max(0.0f, ImGui::GetContentRegionAvail().y - viewport_h - export_h - 2 * ImGui::GetTextLineHeightWithSpacing())));
  }
  draw_export_section([&](ExportFormat f) { submit_mono_export(context, result_, board_, d.name, f); }, result_ != nullptr);
  section_title(ICON_CUBE, "Board poses around the camera");
  const float view_h = ImGui::GetContentRegionAvail().y - ImGui::GetTextLineHeightWithSpacing();
  if (draw_pose_view("##poses", view_h)) ImGui::TextDisabled("drag: orbit  wheel: zoom  yellow: selected view, grey: not used");
  ImGui::EndChild();
}

}  // namespace furrow::app
