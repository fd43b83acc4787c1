// Stereo panel; see stereo_panel.h.
#include "app/panels/stereo_panel.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/dataset/image_sets.h"
#include "core/util/error.h"
#include "widgets/image_view.h"
#include "widgets/viewport3d.h"

namespace furrow::app {

namespace {

constexpr ImU32 kEpipolarColour = IM_COL32(80, 200, 255, 70);
constexpr ImU32 kCornerColour = IM_COL32(90, 220, 120, 255);
constexpr ImU32 kCursorColour = IM_COL32(255, 200, 60, 255);

// Rectified corner positions of one camera (pinhole or fisheye, as the solve used).
std::vector<cv::Point2f> rectify_points(const std::vector<cv::Point2f>& pts, const camera::Intrinsics& in,
                                        const cv::Matx33d& R, const cv::Matx34d& P) {
  std::vector<cv::Point2f> out;
  if (pts.empty()) return out;
  const cv::Matx33d K = calib::camera_matrix_of(in);
  if (in.model == camera::Model::Fisheye)
    cv::fisheye::undistortPoints(pts, out, K, calib::distortion_of(in), R, P);
  else
    cv::undistortPoints(pts, out, K, calib::distortion_of(in), R, P);
  return out;
}

double vertical_ss(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) s += (a[i].y - b[i].y) * (a[i].y - b[i].y);
  return s;
}

// Euler angles (deg) of R = Rz * Ry * Rx: rotations about x, y, z.
cv::Vec3d euler_xyz_deg(const cv::Matx33d& R) {
  const double sy = std::sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  double x, y, z;
  if (sy > 1e-6) {
    x = std::atan2(R(2, 1), R(2, 2));
    y = std::atan2(-R(2, 0), sy);
    z = std::atan2(R(1, 0), R(0, 0));
  } else {
    x = std::atan2(-R(1, 2), R(1, 1));
    y = std::atan2(-R(2, 0), sy);
    z = 0;
  }
  return cv::Vec3d(x, y, z) * (180.0 / CV_PI);
}

}  // namespace

StereoPanel::StereoPanel()
    : CalibrationPanelBase({"Stereo", CAL_ICON_COLUMNS, io::DatasetKind::StereoPairs, "st", 215, 0.25f, 320, 420,
                            "No stereo chessboard pairs in this workspace.",
                            "Add captures named left*/right* with File > Add files (Ctrl+I): they become a stereo-pair dataset.",
                            "Detect the board in both images of every pair, calibrate each camera, refine right_from_left jointly "
                            "and rectify. Runs as a job.",
                            "Stop the running stereo calibration; the previous result stays."}) {
  // One set of layer toggles above both images (the panel's header) instead of a toolbar each.
  widgets::ImageViewOptions o;
  o.show_toolbar = false;
  o.show_inspector = false;
  left_view_ = std::make_unique<widgets::ImageView>(o);
  right_view_ = std::make_unique<widgets::ImageView>(o);
}

StereoPanel::~StereoPanel() {
  // std::future from std::async blocks in its destructor; the reads are short.
  if (pending_.valid()) pending_.wait();
}

void StereoPanel::reset_results() {
  left_det_.reset();
  right_det_.reset();
  solved_.reset();
  result_ptr_.reset();
  pair_of_image_.clear();
  cursor_ = {};
  shown_image_ = -1;
  left_view_->clear_image();
  right_view_->clear_image();
  left_view_->clear_layers();
  right_view_->clear_layers();
}

void StereoPanel::on_selected(AppContext& context) {
  cursor_ = {};
  request_images(context);
  rebuild_overlays();
}

void StereoPanel::request_images(AppContext& context) {
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  const size_t i = static_cast<size_t>(selected_);
  if (i >= d.files.size() || i >= d.right_files.size()) return;
  if (pending_.valid()) abandoned_.push_back(std::move(pending_));
  const std::filesystem::path lp = context.workspace.resolve(d.files[i]), rp = context.workspace.resolve(d.right_files[i]);
  std::shared_ptr<const Solved> solved = solved_;
  const int image = selected_;
  // Reading and remapping a pair takes a few ms: off the UI thread like every image decode.
  pending_ = std::async(std::launch::async, [lp, rp, solved, image] {
    Rectified r;
    r.image = image;
    cv::Mat l, rr;
    try {
      dataset::Frame f = dataset::StereoPairs({lp}, {rp}, lp.parent_path().string()).read(0);
      l = std::move(f.image);
      rr = std::move(f.right);
    } catch (const Error& e) {
      r.error = e.what();
      return r;
    }
    if (solved && !solved->maps.left_x.empty()) {
      cv::remap(l, r.left, solved->maps.left_x, solved->maps.left_y, cv::INTER_LINEAR);
      cv::remap(rr, r.right, solved->maps.right_x, solved->maps.right_y, cv::INTER_LINEAR);
    } else {
      r.left = l;
      r.right = rr;
    }
    return r;
  });
}

void StereoPanel::start_detection(AppContext& context, const board::Chessboard& board) { start(context, board, false); }

void StereoPanel::start_solve(AppContext& context) {
  try {
    start(context, board_of(settings_), true);
  } catch (const Error& e) {
    fail(context, e.what());
  }
}

void StereoPanel::start(AppContext& context, const board::Chessboard& board, bool reuse_detections) {
  if (!dataset_ || job_id_ != 0) return;
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  redetect_pending_ = solve_pending_ = false;
  std::vector<std::string> lefts, rights;
  try {
    const dataset::CaptureSpec spec = capture_spec(context);
    const dataset::StereoPairs pairs(spec.images, spec.right, "dataset '" + d.name + "'");  // counts must match
    for (const std::filesystem::path& p : pairs.left_files()) lefts.push_back(p.string());
    for (const std::filesystem::path& p : pairs.right_files()) rights.push_back(p.string());
  } catch (const Error& e) {
    fail(context, e.what());
    return;
  }
  calib::StereoOptions options;
  options.mono = mono_options_of(settings_);
  // A new solve of the same board reuses the corners found before (the square size only scales T).
  std::shared_ptr<const board::DetectionSet> old_left, old_right;
  if (reuse_detections && left_det_ && right_det_ && board_.cols == board.cols && board_.rows == board.rows)
    old_left = left_det_, old_right = right_det_;
  AppContext* ctx = &context;
  submit(context,
      std::string(old_left ? "Stereo re-solve '" : "Stereo calibrate '") + d.name + "'",
      [this, ctx, lefts, rights, board, options, old_left, old_right](const Progress& progress) -> JobRunner::UiContinuation {
        std::shared_ptr<const board::DetectionSet> L = old_left, R = old_right;
        if (!L || !R) {
          L = std::make_shared<board::DetectionSet>(
              board::detect_chessboard_files(lefts, board, board::DetectOptions{}, progress.sub(0.0, 0.3)));
          R = std::make_shared<board::DetectionSet>(
              board::detect_chessboard_files(rights, board, board::DetectOptions{}, progress.sub(0.3, 0.6)));
        }
        std::vector<calib::StereoView> pairs;
        std::vector<int> image_of_pair;
        for (size_t i = 0; i < L->images.size() && i < R->images.size(); ++i)
          if (L->images[i].found() && R->images[i].found()) {
            pairs.push_back({L->images[i].source, R->images[i].source, L->images[i].corners, R->images[i].corners});
            image_of_pair.push_back(static_cast<int>(i));
          }
        std::shared_ptr<Solved> solved;
        std::string error;
        try {
          auto s = std::make_shared<Solved>();
          s->result = calib::calibrate_stereo(board, L->image_size, R->image_size, pairs, options, progress.sub(0.6, 0.95));
          progress.report(0.95, "rectification maps");
          s->maps = calib::rectification_maps(s->result);
          const calib::Rectification& rect = s->result.rectification;
          for (size_t k = 0; k < pairs.size(); ++k) {
            std::vector<cv::Point2f> a = rectify_points(pairs[k].left_points, s->result.left_intrinsics, rect.R1, rect.P1);
            std::vector<cv::Point2f> b = rectify_points(pairs[k].right_points, s->result.right_intrinsics, rect.R2, rect.P2);
            // OpenCV may number the right board from the other end: pair the corners in the order that
            // lines them up (the solver repairs the same internally).
            std::vector<cv::Point2f> reversed(b.rbegin(), b.rend());
            if (vertical_ss(a, reversed) < vertical_ss(a, b)) b = reversed;
            s->left_rectified.push_back(std::move(a));
            s->right_rectified.push_back(std::move(b));
          }
          solved = s;
        } catch (const Cancelled&) {
          throw;
        } catch (const Error& e) {
          error = e.what();
        }
        progress.report(1.0, "done");
        return [this, ctx, board, L, R, solved, image_of_pair, error] {
          board_ = board;
          left_det_ = L;
          right_det_ = R;
          solved_ = solved;
          result_ptr_ = solved ? std::shared_ptr<const calib::StereoResult>(solved, &solved->result) : nullptr;
          pair_of_image_.assign(L->images.size(), -1);
          for (size_t k = 0; k < image_of_pair.size(); ++k) pair_of_image_[static_cast<size_t>(image_of_pair[k])] = static_cast<int>(k);
          if (!error.empty()) {
            last_error_ = error;
            ctx->log.error("stereo calibration failed: " + error);
          } else if (solved) {
            char line[200];
            std::snprintf(line, sizeof line, "stereo calibrated: %d pairs, RMS %.3f px, baseline %.2f mm, rotation %.2f deg",
                          solved->result.pairs_used, solved->result.pixel_rms, solved->result.baseline_m * 1000,
                          solved->result.rotation_deg);
            ctx->log.info(line);
          }
          shown_image_ = -1;
          request_images(*ctx);
          rebuild_overlays();
          scene_dirty_ = scene_reset_ = true;
        };
      });
}

void StereoPanel::rebuild_overlays() {
  for (widgets::ImageView* v : {left_view_.get(), right_view_.get()}) {
    v->layer("epipolar lines").clear();
    v->layer("corners").clear();
    v->layer("cursor").clear();
  }
  const int pair = selected_ >= 0 && static_cast<size_t>(selected_) < pair_of_image_.size() ? pair_of_image_[static_cast<size_t>(selected_)] : -1;
  if (solved_) {
    const cv::Size size = solved_->result.rectification.size;
    const float step = std::max(4.0f, epipolar_step_px_);
    for (widgets::ImageView* v : {left_view_.get(), right_view_.get()}) {
      widgets::OverlayLayer& lines = v->layer("epipolar lines");
      for (float y = step * 0.5f; y < static_cast<float>(size.height); y += step)
        lines.add_segment({-0.5f, y}, {static_cast<float>(size.width) - 0.5f, y}, kEpipolarColour, 1.0f);
    }
    if (pair >= 0 && static_cast<size_t>(pair) < solved_->left_rectified.size()) {
      for (const cv::Point2f& p : solved_->left_rectified[static_cast<size_t>(pair)]) left_view_->layer("corners").add_point(p, 2.5f, kCornerColour);
      for (const cv::Point2f& p : solved_->right_rectified[static_cast<size_t>(pair)]) right_view_->layer("corners").add_point(p, 2.5f, kCornerColour);
    }
  } else if (left_det_ && right_det_ && static_cast<size_t>(selected_) < left_det_->images.size()) {
    // No solve: raw corners on the raw images.
    for (const cv::Point2f& p : left_det_->images[static_cast<size_t>(selected_)].corners) left_view_->layer("corners").add_point(p, 2.5f, kCornerColour);
    for (const cv::Point2f& p : right_det_->images[static_cast<size_t>(selected_)].corners) right_view_->layer("corners").add_point(p, 2.5f, kCornerColour);
  }
  if (cursor_.valid) {
    const float w = static_cast<float>(solved_ ? solved_->result.rectification.size.width : 640);
    const float y = cursor_.left.y;
    left_view_->layer("cursor").add_segment({-0.5f, y}, {w - 0.5f, y}, kCursorColour, 1.5f);
    right_view_->layer("cursor").add_segment({-0.5f, y}, {w - 0.5f, y}, kCursorColour, 1.5f);
    widgets::OverlayPoint ring;
    ring.radius_px = 7;
    ring.filled = false;
    ring.colour = kCursorColour;
    ring.position = cursor_.left;
    left_view_->layer("cursor").points.push_back(ring);
    ring.position = cursor_.right;
    right_view_->layer("cursor").points.push_back(ring);
    char text[80];
    std::snprintf(text, sizeof text, "dy %+.2f px", cursor_.vertical_px);
    right_view_->layer("cursor").add_label(cursor_.right + cv::Point2f(10, -24), text, kCursorColour);
  }
}

void StereoPanel::update_cursor(const cv::Point2d& pt, bool on_left) {
  if (!solved_) return;
  const int pair = static_cast<size_t>(selected_) < pair_of_image_.size() ? pair_of_image_[static_cast<size_t>(selected_)] : -1;
  if (pair < 0 || static_cast<size_t>(pair) >= solved_->left_rectified.size()) return;
  const auto& L = solved_->left_rectified[static_cast<size_t>(pair)];
  const auto& R = solved_->right_rectified[static_cast<size_t>(pair)];
  const auto& pts = on_left ? L : R;
  int best = -1;
  double best_d2 = 1e300;
  for (size_t k = 0; k < pts.size(); ++k) {
    const double dx = pts[k].x - pt.x, dy = pts[k].y - pt.y, d2 = dx * dx + dy * dy;
    if (d2 < best_d2) best_d2 = d2, best = static_cast<int>(k);
  }
  if (best < 0 || static_cast<size_t>(best) >= R.size() || static_cast<size_t>(best) >= L.size()) return;
  if (cursor_.valid && cursor_.corner == best) return;
  cursor_.valid = true;
  cursor_.corner = best;
  cursor_.left = L[static_cast<size_t>(best)];
  cursor_.right = R[static_cast<size_t>(best)];
  cursor_.vertical_px = cursor_.left.y - cursor_.right.y;
  cursor_.disparity_px = cursor_.left.x - cursor_.right.x;
  cursor_.depth_m = calib::depth_from_disparity(solved_->result.rectification, cursor_.disparity_px);
  rebuild_overlays();
}

void StereoPanel::rebuild_scene(bool reset_camera) {
  if (!viewport_) return;
  PoseScene scene;
  scene.board_width_m = (board_.cols - 1) * board_.square_size_m;
  scene.board_height_m = (board_.rows - 1) * board_.square_size_m;
  if (solved_) {
    const calib::StereoResult& r = solved_->result;
    const int pair = static_cast<size_t>(selected_) < pair_of_image_.size() ? pair_of_image_[static_cast<size_t>(selected_)] : -1;
    for (size_t i = 0; i < r.left.views.size(); ++i) {
      const calib::ViewResult& v = r.left.views[i];
      scene.camera_from_board.push_back(pose_matrix(v.rvec_camera_from_board, v.t_camera_from_board_m));
      scene.used.push_back(i < r.pairs.size() ? r.pairs[i].used : v.used);
    }
    scene.selected = pair;
    // left_from_right = inverse(right_from_left).
    cv::Matx44d left_from_right = cv::Matx44d::eye();
    const cv::Matx33d Rt = r.R.t();
    const cv::Vec3d t = -(Rt * r.T);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) left_from_right(a, b) = Rt(a, b);
      left_from_right(a, 3) = t[a];
    }
    scene.world_from_cameras = {cv::Matx44d::eye(), left_from_right};
    const camera::Intrinsics& in = r.left_intrinsics;
    if (in.fx > 0 && in.height > 0) {
      scene.hfov_deg = 2.0 * std::atan(in.width / (2.0 * in.fx)) * 180.0 / CV_PI;
      scene.aspect = static_cast<double>(in.width) / in.height;
    }
  }
  fill_pose_viewport(*viewport_, scene, reset_camera);
}

void StereoPanel::poll(AppContext& context) {
  for (auto it = abandoned_.begin(); it != abandoned_.end();)
    it = it->wait_for(std::chrono::seconds(0)) == std::future_status::ready ? abandoned_.erase(it) : it + 1;
  if (pending_.valid() && pending_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    Rectified r = pending_.get();
    if (!r.error.empty()) {
      context.log.error(r.error);
    } else if (r.image == selected_) {
      left_view_->set_image(r.left);
      right_view_->set_image(r.right);
      shown_image_ = r.image;
    }
  }
}

std::string StereoPanel::toolbar_info(const io::Dataset& d) const {
  char text[240];
  if (left_det_ && right_det_)
    std::snprintf(text, sizeof text, "%zu pairs, left %dx%d, right %dx%d px, board %s x %.1f mm", d.files.size(),
                  left_det_->image_size.width, left_det_->image_size.height, right_det_->image_size.width,
                  right_det_->image_size.height, board_.size_text().c_str(), board_.square_size_m * 1000);
  else
    std::snprintf(text, sizeof text, "%zu pairs", d.files.size());
  return text;
}

std::string StereoPanel::success_text() const {
  char text[100];
  std::snprintf(text, sizeof text, "RMS %.3f px, baseline %.2f mm", solved_->result.pixel_rms, solved_->result.baseline_m * 1000);
  return text;
}

void StereoPanel::draw_capture_list(AppContext& context, const io::Dataset& d, float height) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  if (solved_)
    ImGui::Text("%s  Pairs: %zu in both, %d used", ICON_LIST, solved_->result.pairs.size(), solved_->result.pairs_used);
  else
    ImGui::Text("%s  Pairs", ICON_LIST);
  ImGui::PopStyleColor();
  ImGui::Separator();
  ImGui::BeginChild("##pairs", ImVec2(0, height), false);
  const float rms_w = 44 * ui_scale();
  for (size_t i = 0; i < d.files.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    for (int side = 0; side < 2; ++side) {
      const board::DetectionSet* det = side == 0 ? left_det_.get() : right_det_.get();
      StatusLook look{ICON_QUESTION, IM_COL32(140, 140, 140, 255)};
      std::string reason = "not detected yet";
      if (det && i < det->images.size()) {
        look = status_look(det->images[i].status);
        reason = det->images[i].found() ? "found" : to_string(det->images[i].status) + ": " + det->images[i].reason;
      }
      if (side == 1) ImGui::SameLine(0, 2);
      ImGui::TextColored(to_vec4(look.colour), "%s", look.icon);
      item_tooltip(((side == 0 ? "left: " : "right: ") + reason).c_str());
    }
    const int pair = i < pair_of_image_.size() ? pair_of_image_[i] : -1;
    const calib::StereoPairResult* pr =
        solved_ && pair >= 0 && static_cast<size_t>(pair) < solved_->result.pairs.size() ? &solved_->result.pairs[static_cast<size_t>(pair)] : nullptr;
    if (pr && !pr->used) {
      ImGui::SameLine(0, 2);
      ImGui::TextColored(to_vec4(rejected_look().colour), "%s", rejected_look().icon);
      item_tooltip(pr->exclusion.c_str());
    }
    ImGui::SameLine();
    std::string label = std::filesystem::path(d.files[i]).stem().string();
    if (i < d.right_files.size()) label += " | " + std::filesystem::path(d.right_files[i]).stem().string();
    const float sel_w = std::max(40.0f, ImGui::GetContentRegionAvail().x - rms_w);
    if (ImGui::Selectable(label.c_str(), static_cast<int>(i) == selected_, 0, ImVec2(sel_w, 0))) select_image(context, static_cast<int>(i));
    if (static_cast<int>(i) == selected_ && scroll_to_selected_) {
      ImGui::SetScrollHereY();
      scroll_to_selected_ = false;
    }
    if (pr && pr->used) {
      ImGui::SameLine();
      mono_text("%4.2f", pr->pixel_rms);
      item_tooltip(("left " + std::to_string(pr->left_rms).substr(0, 5) + " px, right " + std::to_string(pr->right_rms).substr(0, 5) + " px RMS").c_str());
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
}

void StereoPanel::draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) {
  const float s = ui_scale();
  const ImGuiStyle& style = ImGui::GetStyle();
  // Header: the pair, the layer toggles for both images and the epipolar line spacing.
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%s  %s", ICON_PICTURE, static_cast<size_t>(selected_) < d.files.size() ? file_label(d.files[static_cast<size_t>(selected_)]).c_str() : "");
  ImGui::SameLine();
  ImGui::TextDisabled("%d / %zu  %s", selected_ + 1, d.files.size(), solved_ ? "rectified" : "raw (not calibrated yet)");
  for (const char* name : {"epipolar lines", "corners", "cursor"}) {
    ImGui::SameLine();
    widgets::OverlayLayer* l = left_view_->find_layer(name);
    widgets::OverlayLayer* r = right_view_->find_layer(name);
    bool visible = l ? l->visible : true;
    if (ImGui::Checkbox(name, &visible)) {
      if (l) l->visible = visible;
      if (r) r->visible = visible;
    }
  }
  const float slider_w = 90 * s;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 8, size.x - slider_w));
  ImGui::SetNextItemWidth(slider_w);
  if (ImGui::SliderFloat("##step", &epipolar_step_px_, 8.0f, 120.0f, "every %.0f px")) rebuild_overlays();
  item_tooltip("Spacing of the horizontal epipolar lines in the rectified images. After a good rectification every "
               "corner lies on the same row in both images.");

  const float readout_h = 2 * ImGui::GetTextLineHeightWithSpacing();
  const float w = std::floor((size.x - style.ItemSpacing.x) * 0.5f);
  const float aspect = left_view_->image().empty() ? 0.75f : static_cast<float>(left_view_->image().rows) / static_cast<float>(left_view_->image().cols);
  const float bottom_min = 180 * s;
  const float img_h = std::max(120.0f, std::min(size.y - ImGui::GetCursorPosY() - readout_h - bottom_min - 2 * style.ItemSpacing.y, w * aspect));
  const widgets::ImageViewEvents le = left_view_->draw("##left", ImVec2(w, img_h));
  ImGui::SameLine();
  const widgets::ImageViewEvents re = right_view_->draw("##right", ImVec2(w, img_h));
  if (le.hovered) update_cursor(le.cursor_image, true);
  if (re.hovered) update_cursor(re.cursor_image, false);

  // Read-out of the corner nearest the cursor.
  if (cursor_.valid) {
    const double dy = cursor_.vertical_px;
    const ImU32 col = std::abs(dy) < 0.5 ? IM_COL32(110, 200, 90, 255) : std::abs(dy) < 1.0 ? IM_COL32(240, 200, 60, 255) : IM_COL32(240, 110, 90, 255);
    ImGui::TextColored(to_vec4(col), "%s  corner %d: vertical disparity %+.2f px", ICON_CROSSHAIRS, cursor_.corner, dy);
    ImGui::SameLine();
    ImGui::TextDisabled("|  disparity %.1f px  depth %.0f mm  |  left (%.1f, %.1f)  right (%.1f, %.1f)", cursor_.disparity_px,
                        cursor_.depth_m * 1000, cursor_.left.x, cursor_.left.y, cursor_.right.x, cursor_.right.y);
  } else {
    ImGui::TextDisabled("%s  Move the cursor over a corner: its vertical disparity (0 px after a good rectification) shows here.", ICON_CROSSHAIRS);
  }
  if (solved_)
    ImGui::TextDisabled("Rectification: RMS vertical disparity over all corners of the used pairs %.3f px",
                        solved_->result.rectification.vertical_error_px);
  else
    ImGui::NewLine();

  // Bottom row: per-pair errors | cameras and boards in 3-D.
  const float bottom_h = ImGui::GetContentRegionAvail().y;
  const float chart_w = std::floor((size.x - style.ItemSpacing.x) * 0.55f);
  ImGui::BeginChild("##pairchart", ImVec2(chart_w, bottom_h), true, ImGuiWindowFlags_NoScrollbar);
  if (solved_) {
    std::vector<double> values;
    std::vector<std::string> labels;
    std::vector<int> image_of_pair(solved_->result.pairs.size(), -1);
    for (size_t i = 0; i < pair_of_image_.size(); ++i)
      if (pair_of_image_[i] >= 0 && static_cast<size_t>(pair_of_image_[i]) < image_of_pair.size())
        image_of_pair[static_cast<size_t>(pair_of_image_[i])] = static_cast<int>(i);
    for (size_t k = 0; k < solved_->result.pairs.size(); ++k) {
      values.push_back(solved_->result.pairs[k].pixel_rms);
      labels.push_back(std::to_string(image_of_pair[k] + 1));
    }
    widgets::BarChartOptions o;
    o.title = "Per-pair RMS, both cameras (click: open)";
    o.y_label = "px";
    o.bar_labels = labels;
    o.selected = static_cast<size_t>(selected_) < pair_of_image_.size() ? pair_of_image_[static_cast<size_t>(selected_)] : -1;
    o.value_format = "%.3f px";
    const int clicked = widgets::bar_chart("##pairbars", values, ImGui::GetContentRegionAvail(), o);
    if (clicked >= 0 && image_of_pair[static_cast<size_t>(clicked)] >= 0) select_image(context, image_of_pair[static_cast<size_t>(clicked)]);
  } else {
    ImGui::TextDisabled("Per-pair RMS error: %s", job_id_ != 0 ? "calibrating..." : "no result yet");
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginGroup();
  ImGui::TextDisabled("%s  Cameras (orange left, violet right)", ICON_CUBE);
  const float view_h = bottom_h - ImGui::GetTextLineHeightWithSpacing();
  draw_pose_view("##stposes", view_h);
  ImGui::EndGroup();
}

void StereoPanel::draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) {
  ImGui::BeginChild("##st_right", size, false, ImGuiWindowFlags_NoScrollbar);
  const float s = ui_scale();
  section_title(ICON_TABLE, "right_from_left (X_right = R X_left + T)");
  if (solved_) {
    const calib::StereoResult& r = solved_->result;
    mono_text("RMS %.3f px   %d/%zu pairs", r.pixel_rms, r.pairs_used, r.pairs.size());
    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingFixedFit;
    if (ImGui::BeginTable("##extr", 3, flags)) {
      ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 86 * s);
      ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableSetupColumn("1 sigma", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableHeadersRow();
      cv::Vec3d rv;
      cv::Rodrigues(r.R, rv);
      const cv::Vec3d euler = euler_xyz_deg(r.R);
      const char* axes[] = {"x", "y", "z"};
      auto row = [&](const std::string& name, const char* value_fmt, double value, double sigma, const char* unit, const char* tip) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(name.c_str());
        if (tip) item_tooltip(tip);
        ImGui::TableNextColumn();
        mono_text(value_fmt, value);
        ImGui::TableNextColumn();
        if (std::isfinite(sigma))
          mono_text("± %.3f %s", sigma, unit);
        else
          mono_text("± n/a");
      };
      for (int i = 0; i < 3; ++i)
        row(std::string("R ") + axes[i] + " (deg)", "%+9.3f", rv[i] * 180.0 / CV_PI, r.rotation_sigma_rad[i] * 180.0 / CV_PI, "deg",
            "Component of R's axis-angle vector, in degrees (the sigma is for this component).");
      row("R angle", "%9.3f", r.rotation_deg, NAN, "deg", "Total rotation between the cameras.");
      for (int i = 0; i < 3; ++i)
        row(std::string("T ") + axes[i] + " (mm)", "%+9.2f", r.T[i] * 1000, r.T_sigma_m[i] * 1000, "mm",
            "Translation of right_from_left: the left camera's centre seen from the right camera, millimetres.");
      row("baseline", "%9.2f", r.baseline_m * 1000, r.baseline_sigma_m * 1000, "mm", "|T|: distance between the optical centres.");
      ImGui::EndTable();
      ImGui::TextDisabled("Euler x/y/z: %+.3f / %+.3f / %+.3f deg", euler[0], euler[1], euler[2]);
      item_tooltip("R = Rz * Ry * Rx with these angles about the left camera's x (right), y (down), z (forward) axes.");
    }
    ImGui::Spacing();
    if (ImGui::BeginTabBar("##cams")) {
      const bool k3 = settings_.estimate_k3;
      if (ImGui::BeginTabItem("Left camera")) {
        draw_parameter_table("##lp", parameters_of(r.left_intrinsics, r.left_sigma, k3),
                             cv::Size(r.left_intrinsics.width, r.left_intrinsics.height));
        ImGui::TextDisabled("mono RMS %.3f px over %d views", r.left.pixel_rms, r.left.views_used);
        ImGui::EndTabItem();
      }
      if (ImGui::BeginTabItem("Right camera")) {
        draw_parameter_table("##rp", parameters_of(r.right_intrinsics, r.right_sigma, k3),
                             cv::Size(r.right_intrinsics.width, r.right_intrinsics.height));
        ImGui::TextDisabled("mono RMS %.3f px over %d views", r.right.pixel_rms, r.right.views_used);
        ImGui::EndTabItem();
      }
      ImGui::EndTabBar();
    }
    const float export_h = ImGui::GetTextLineHeightWithSpacing() + ImGui::GetFrameHeightWithSpacing() + 2 * ImGui::GetStyle().ItemSpacing.y;
    ImGui::BeginChild("##notes", ImVec2(0, std::max(60 * s, ImGui::GetContentRegionAvail().y - export_h)), false);
    if (!r.warnings.empty()) draw_bullets(r.warnings, ICON_WARNING, IM_COL32(240, 200, 60, 255));
    ImGui::EndChild();
  } else {
    ImGui::TextDisabled(job_id_ != 0 ? "Detecting and calibrating..." : "No result yet: press Detect + calibrate.");
  }
  draw_export_section([&](ExportFormat f) { submit_stereo_export(context, result_ptr_, board_, d.name, f); },
                      result_ptr_ != nullptr);
  ImGui::EndChild();
}

}  // namespace furrow::app
