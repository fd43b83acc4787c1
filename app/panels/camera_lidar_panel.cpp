// Camera-LiDAR panel; see camera_lidar_panel.h.
#include "app/panels/camera_lidar_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/shell/icons.h"
#include "core/cloud/fusion.h"
#include "core/util/error.h"
#include "widgets/image_view.h"
#include "widgets/param_edit.h"
#include "widgets/plots.h"
#include "widgets/viewport3d.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// A file named in the dataset's meta (relative to the workspace), else empty.
fs::path meta_file(const io::Workspace& w, const io::Dataset& d, const char* key) {
  if (!d.meta.is_object() || !d.meta.contains(key) || !d.meta[key].is_string()) return {};
  return w.resolve(d.meta[key].get<std::string>());
}

// Euler angles (deg) of R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d roll_pitch_yaw_deg(const Eigen::Matrix3d& r) {
  const double sy = std::hypot(r(0, 0), r(1, 0));
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::atan2(-r(2, 0), sy), std::atan2(r(1, 0), r(0, 0))) * kRadToDeg;
}

std::string slug(const std::string& text) {
  std::string s;
  for (const char c : text) s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  return s.empty() ? "dataset" : s;
}

const char* extension_of(io::ExtrinsicFormat f) {
  switch (f) {
    case io::ExtrinsicFormat::Yaml: return ".yaml";
    case io::ExtrinsicFormat::Json: return ".json";
    case io::ExtrinsicFormat::Tf: return "_tf.txt";
    case io::ExtrinsicFormat::Urdf: return ".urdf";
  }
  return ".yaml";
}

cv::Vec3b bgr_of(ImU32 c) {
  return {static_cast<uchar>((c >> IM_COL32_B_SHIFT) & 0xff), static_cast<uchar>((c >> IM_COL32_G_SHIFT) & 0xff),
          static_cast<uchar>((c >> IM_COL32_R_SHIFT) & 0xff)};
}

}  // namespace

CameraLidarPanel::CameraLidarPanel()
    : CalibrationPanelBase({"Camera-LiDAR", ICON_BULLSEYE, io::DatasetKind::ImageSet, "cl", 230, 0.30f, 360, 470,
                            "No camera + LiDAR captures in this workspace.",
                            "An image set whose meta names a \"clouds\" folder (one scan per image, matched by file stem) opens here.",
                            "Read the camera (meta \"intrinsics\") and camera_from_lidar (meta \"extrinsic\"), or the simulator's "
                            "truth.yaml, and overlay the clouds. Runs as a job.",
                            "Stop reading the rig; the previous extrinsic stays."}) {
  widgets::ImageViewOptions o;
  o.show_inspector = false;
  view_ = std::make_unique<widgets::ImageView>(o);
}

CameraLidarPanel::~CameraLidarPanel() = default;

bool CameraLidarPanel::can_open(const io::Workspace& workspace, const io::Dataset& d) const {
  return d.kind == io::DatasetKind::ImageSet && !d.files.empty() &&
         dataset::capture_spec(workspace, d).kind == dataset::CaptureSpec::Kind::ImageCloudPairs;
}

camera::Pose CameraLidarPanel::camera_from_lidar() const {
  return rig_ ? apply_nudge(rig_->extrinsic.camera_from_lidar, nudge_) : camera::Pose();
}

void CameraLidarPanel::reset_results() {
  rig_.reset();
  solved_.reset();
  frame_.reset();
  ++frame_serial_;
  projection_ = {};
  fused_.clear();
  nudge_ = {};
  refine_.reset();
  pair_labels_.clear();
  clicks_.clear();
  overlay_dirty_ = true;
  view_->clear_image();
  view_->clear_layers();
}

void CameraLidarPanel::on_selected(AppContext& context) { request_frame(context); }

void CameraLidarPanel::start_solve(AppContext& context) {
  try {
    start_detection(context, board_of(settings_));
  } catch (const Error& e) {
    fail(context, e.what());
  }
}

calib::LidarTarget CameraLidarPanel::target_of(const io::Dataset& d, const board::Chessboard& board) const {
  // Meta "target" (`rect:WxH` for a plain board, as `calibrate lidar --target`), else the
  // chessboard of the settings with the backing board's margin (meta "board_margin_m").
  if (d.meta.is_object() && d.meta.contains("target") && d.meta["target"].is_string())
    return calib::parse_lidar_target(d.meta["target"].get<std::string>());
  return calib::make_chessboard_target(board.cols, board.rows, board.square_size_m, settings_.board_margin_m);
}

SettingsChange CameraLidarPanel::draw_settings(CalibrationSettings& s) {
  // Only what the camera-LiDAR solve takes: the chessboard and its backing board. The camera model,
  // k3, loss and view rejection belong to the intrinsics, which come from a file here.
  SettingsChange change;
  const float label_w = 92 * ui_scale();
  row_label("Board", label_w);
  ImGui::InputText("##board", &s.board_text);
  if (ImGui::IsItemDeactivatedAfterEdit()) change.board = true;
  item_tooltip("Inner corners of the chessboard as COLSxROWS (a board of 9x6 squares has 8x5 inner corners), as in "
               "`calibrate lidar --target chessboard:COLSxROWS:SQUARE_M:MARGIN_M`. A plain board comes from the "
               "dataset's meta \"target\": \"rect:WxH\".");
  row_label("Square", label_w);
  double square_mm = s.square_size_m * 1000.0;
  if (ImGui::InputDouble("##square", &square_mm, 0.0, 0.0, "%.1f mm")) s.square_size_m = std::clamp(square_mm, 1.0, 1000.0) / 1000.0;
  if (ImGui::IsItemDeactivatedAfterEdit()) change.board = true;
  item_tooltip("Edge length of one printed square. With the margin it gives the board's outer size, which the "
               "board search in each cloud checks against.");
  row_label("Margin", label_w);
  double margin_mm = s.board_margin_m * 1000.0;
  if (ImGui::InputDouble("##margin", &margin_mm, 0.0, 0.0, "%.1f mm")) s.board_margin_m = std::clamp(margin_mm, 0.0, 999.0) / 1000.0;
  if (ImGui::IsItemDeactivatedAfterEdit()) change.board = true;
  item_tooltip("Backing board beyond the outer squares on each side (the simulator's board_margin). Outer size = "
               "(cols + 1) x square + 2 x margin; a wrong margin shows as a size error in the pose table.");
  if (rig_ && !rig_->source.empty()) {
    row_label("Camera", label_w);
    ImGui::TextDisabled("from %s", rig_->source.c_str());
  }
  return change;
}

void CameraLidarPanel::start_detection(AppContext& context, const board::Chessboard& board) {
  if (!dataset_ || job_id_ != 0) return;
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  redetect_pending_ = solve_pending_ = false;
  const dataset::CaptureSpec spec = capture_spec(context);
  fs::path intrinsics = meta_file(context.workspace, d, "intrinsics"), extrinsic = meta_file(context.workspace, d, "extrinsic");
  if (intrinsics.empty()) intrinsics = spec.truth;
  if (extrinsic.empty()) extrinsic = spec.truth;
  calib::LidarTarget target;
  try {
    target = target_of(d, board);
  } catch (const Error& e) {
    fail(context, e.what());
    return;
  }
  std::map<int, std::array<Eigen::Vector2d, 4>> clicks;
  for (const auto& [image, pts] : clicks_)
    if (pts.size() == 4) clicks[image] = {Eigen::Vector2d(pts[0].x, pts[0].y), Eigen::Vector2d(pts[1].x, pts[1].y),
                                          Eigen::Vector2d(pts[2].x, pts[2].y), Eigen::Vector2d(pts[3].x, pts[3].y)};
  std::vector<std::string> images, clouds;
  for (const fs::path& p : spec.images) images.push_back(p.string());
  for (const fs::path& p : spec.clouds) clouds.push_back(p.string());
  const std::string name = d.name;
  const RigRequest request{intrinsics, extrinsic, name, target, clicks, images, clouds};
  AppContext* ctx = &context;
  submit(context, "Camera-LiDAR calibrate '" + name + "'",
         [this, ctx, request](const Progress& progress) -> JobRunner::UiContinuation {
           RigOutcome out = calibrate_rig(request, progress);
           return [this, ctx, rig = out.rig, solved = out.solved, solve_error = out.solve_error] {
             rig_ = rig;
             solved_ = solved;
             nudge_ = {};
             if (!solve_error.empty()) {
               last_error_ = "not solved: " + solve_error + " (showing " + rig->source + ")";
               ctx->log.warn("camera-LiDAR calibration: " + solve_error);
             } else if (solved) {
               ctx->log.info("camera-LiDAR calibrated: " + std::to_string(solved->result.poses_used) + " poses, rotation 1 sigma " +
                             std::to_string(solved->result.rotation_sigma_deg).substr(0, 6) + " deg, translation 1 sigma " +
                             std::to_string(solved->result.translation_sigma_m * 1000).substr(0, 5) + " mm");
             }
             overlay_dirty_ = true;
             scene_dirty_ = scene_reset_ = true;
           };
         });
}

void CameraLidarPanel::request_frame(AppContext& context) {
  const dataset::CaptureSpec spec = capture_spec(context);
  const size_t i = static_cast<size_t>(selected_);
  if (i >= spec.images.size() || i >= spec.clouds.size()) return;
  const fs::path image = spec.images[i], cloud_file = spec.clouds[i];
  const std::string where = spec.where;
  const int index = selected_, serial = ++frame_serial_;
  // The target, to mark the board's points (class colouring); none when the settings are invalid.
  std::optional<calib::LidarTarget> target;
  if (dataset_ && *dataset_ < context.workspace.datasets.size()) {
    try {
      target = target_of(context.workspace.datasets[*dataset_], board_of(settings_));
    } catch (const Error&) {
      // the Detect + calibrate job reports the bad setting; the overlay still shows the cloud
    }
  }
  AppContext* ctx = &context;
  // Decoding a 720p PNG and a 30k-point scan and finding the ground take tens of ms: a job, so
  // the UI never waits and a screenshot or test can wait for it like any other work.
  context.jobs.submit("Camera-LiDAR pose " + image.filename().string(),
                      [this, ctx, image, cloud_file, where, index, serial, target](const Progress& progress) -> JobRunner::UiContinuation {
    auto f = std::make_shared<LoadedFrame>(read_pose(image, cloud_file, where, index, progress, target ? &*target : nullptr));
    return [this, ctx, f, serial] {
      if (serial != frame_serial_) return;  // another pose (or dataset) was asked for since
      if (!f->error.empty()) ctx->log.error(f->error);
      if (!f->image.empty()) view_->set_image(f->image);
      frame_ = f;
      overlay_dirty_ = true;
      scene_dirty_ = true;
    };
  });
}

void CameraLidarPanel::rebuild_overlay() {
  overlay_dirty_ = false;
  widgets::OverlayLayer& points = view_->layer("LiDAR points");
  widgets::OverlayLayer& obstacles = view_->layer("obstacles");
  widgets::OverlayLayer& detections = view_->layer("detections");
  points.clear();
  obstacles.clear();
  detections.clear();
  projection_ = {};
  fused_.clear();
  if (!frame_) return;
  add_detections(detections, frame_->detections);
  if (!rig_) return;
  const camera::Pose pose = refine_.overlay_pose(camera_from_lidar());
  projection_ = cloud::project_cloud(frame_->cloud, rig_->intrinsics, pose);
  add_projected_points(points, projection_, frame_->cloud, frame_->point_class, style_);
  if (!frame_->obstacles.empty()) {
    fused_ = cloud::fuse_obstacles(frame_->cloud, frame_->obstacles, rig_->intrinsics, pose, frame_->detections);
    add_obstacles(obstacles, fused_);
  }
  widgets::OverlayLayer& clicked = view_->layer("clicked corners");
  clicked.clear();
  if (const auto it = clicks_.find(selected_); it != clicks_.end() && !it->second.empty()) {
    for (size_t k = 0; k < it->second.size(); ++k) {
      clicked.add_point(it->second[k], 4.0f, IM_COL32(255, 120, 220, 255));
      clicked.add_label(it->second[k] + cv::Point2f(5, 5), std::to_string(k + 1), IM_COL32(255, 120, 220, 255));
    }
    clicked.add_polyline(it->second, IM_COL32(255, 120, 220, 255), 1.5f, it->second.size() == 4);
  }
  widgets::OverlayLayer& outline = view_->layer("board outline");
  outline.clear();
  if (!solved_ || static_cast<size_t>(selected_) >= solved_->inputs.size()) return;
  const calib::LidarCalPoseInput& in = solved_->inputs[static_cast<size_t>(selected_)];
  // The board's outline as the camera sees it (its pose from the corners) and as the LiDAR does
  // (the rectangle fitted to the cloud, through camera_from_lidar): they coincide when all is right.
  auto draw = [&](const std::vector<Eigen::Vector3d>& pts, const camera::Pose& camera_from_pts, ImU32 colour, const char* text) {
    std::vector<float> xyz, uv(2 * pts.size());
    std::vector<uint8_t> valid(pts.size());
    for (const Eigen::Vector3d& q : pts) xyz.insert(xyz.end(), {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
    cloud::project_points(xyz.data(), pts.size(), rig_->intrinsics, camera_from_pts, uv.data(), valid.data());
    std::vector<cv::Point2f> poly;
    for (size_t k = 0; k < pts.size(); ++k)
      if (valid[k]) poly.emplace_back(uv[2 * k], uv[2 * k + 1]);
    if (poly.size() != pts.size()) return;
    outline.add_polyline(poly, colour, 2.0f, true);
    outline.add_label(poly.front(), text, colour);
  };
  if (in.image_reason.empty() && !in.image.object_points.empty())
    draw(solved_->target.outline(), in.image.camera_from_board, IM_COL32(90, 230, 120, 255), "camera");
  if (in.lidar.found)
    draw(std::vector<Eigen::Vector3d>(in.lidar.outline.begin(), in.lidar.outline.end()), pose, IM_COL32(60, 170, 255, 255), "LiDAR");
}

std::string CameraLidarPanel::toolbar_info(const io::Dataset& d) const {
  char text[200];
  if (rig_)
    std::snprintf(text, sizeof text, "%zu image + cloud pairs, camera %dx%d px", d.files.size(), rig_->intrinsics.width,
                  rig_->intrinsics.height);
  else
    std::snprintf(text, sizeof text, "%zu image + cloud pairs", d.files.size());
  return text;
}

std::string CameraLidarPanel::success_text() const {
  return "camera_from_lidar from " + rig_->source + (nudge_.is_zero() ? "" : ", nudged by hand");
}

void CameraLidarPanel::draw_capture_list(AppContext& context, const io::Dataset& d, float height) {
  ImGui::TextDisabled("%s  Poses (image + cloud)", ICON_LIST);
  ImGui::Separator();
  ImGui::BeginChild("##clposes", ImVec2(0, height), false);
  if (pair_labels_.size() != d.files.size()) {
    // Pairing scans the clouds folder: once per dataset, not every frame.
    const dataset::CaptureSpec spec = dataset::capture_spec(context.workspace, d);
    pair_labels_.clear();
    for (size_t i = 0; i < d.files.size(); ++i)
      pair_labels_.push_back(fs::path(d.files[i]).stem().string() + (i < spec.clouds.size() ? " | " + spec.clouds[i].stem().string() : ""));
  }
  for (size_t i = 0; i < d.files.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::Selectable(pair_labels_[i].c_str(), static_cast<int>(i) == selected_)) select_image(context, static_cast<int>(i));
    if (static_cast<int>(i) == selected_ && scroll_to_selected_) {
      ImGui::SetScrollHereY();
      scroll_to_selected_ = false;
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
}

void CameraLidarPanel::draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) {
  const float s = ui_scale();
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%s  %s", ICON_PICTURE, static_cast<size_t>(selected_) < d.files.size() ? file_label(d.files[static_cast<size_t>(selected_)]).c_str() : "");
  ImGui::SameLine();
  ImGui::TextDisabled("%d / %zu", selected_ + 1, d.files.size());
  ImGui::SameLine();
  if (ImGui::SmallButton(ICON_STEP_BACKWARD)) step(context, -1);
  item_tooltip("Previous pose (PageUp)");
  ImGui::SameLine();
  if (ImGui::SmallButton(ICON_STEP_FORWARD)) step(context, +1);
  item_tooltip("Next pose (PageDown)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(100 * s);
  int colouring = static_cast<int>(style_.colouring);
  if (ImGui::Combo("##colour", &colouring, kPointColourings, IM_ARRAYSIZE(kPointColourings))) {
    style_.colouring = static_cast<PointColouring>(colouring);
    overlay_dirty_ = true;
  }
  item_tooltip("What the colour of a projected point shows: depth in the camera (viridis: near violet, far yellow), intensity, "
               "ring, or class (ground brown, obstacle red, above the height band green, noise grey, board blue).");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(92 * s);
  if (ImGui::SliderFloat("##alpha", &style_.alpha, 0.05f, 1.0f, "alpha %.2f")) overlay_dirty_ = true;
  item_tooltip("Opacity of the projected points");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(92 * s);
  if (ImGui::SliderFloat("##size", &style_.size_px, 0.5f, 6.0f, "size %.1f px")) overlay_dirty_ = true;
  item_tooltip("Radius of a projected point, screen pixels");
  if (style_.colouring == PointColouring::Depth) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(92 * s);
    float far = static_cast<float>(style_.far_m);
    if (ImGui::SliderFloat("##far", &far, 2.0f, 60.0f, "far %.0f m")) style_.far_m = far, overlay_dirty_ = true;
    item_tooltip("Depth at the far end of the colour scale");
  }
  if (overlay_dirty_) rebuild_overlay();

  const ImGuiStyle& st = ImGui::GetStyle();
  const float aspect = view_->image().empty() ? 9.0f / 16.0f : static_cast<float>(view_->image().rows) / static_cast<float>(view_->image().cols);
  const float below_min = 200 * s;
  const float avail_h = size.y - ImGui::GetCursorPosY() - st.ItemSpacing.y;
  const float toolbar_h = ImGui::GetFrameHeightWithSpacing();
  const float img_h = std::max(120.0f, std::min(avail_h - below_min, size.x * aspect + toolbar_h));
  const widgets::ImageViewEvents events = view_->draw("##climage", ImVec2(size.x, img_h));
  if (clicking_ && events.clicked && frame_)
    add_corner_click(selected_, cv::Point2f(static_cast<float>(events.click_image.x), static_cast<float>(events.click_image.y)));
  if (frame_ && !frame_->error.empty()) ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.40f, 1), "%s  %s", ICON_WARNING, without_folders(frame_->error).c_str());
  else if (!frame_) ImGui::TextDisabled("reading the pose...");

  ImGui::TextDisabled("%s  Cloud in the LiDAR frame (x forward, z up) with the camera (orange)", ICON_CUBE);
  draw_pose_view("##cl3d", ImGui::GetContentRegionAvail().y);
}

bool CameraLidarPanel::draw_nudge_editor() {
  bool changed = false;
  changed |= widgets::slider("roll (deg)", nudge_.roll_deg, -5.0, 5.0, "Turn the LiDAR about its x axis (forward)", "%+.2f");
  changed |= widgets::slider("pitch (deg)", nudge_.pitch_deg, -5.0, 5.0, "Turn the LiDAR about its y axis (left)", "%+.2f");
  changed |= widgets::slider("yaw (deg)", nudge_.yaw_deg, -5.0, 5.0, "Turn the LiDAR about its z axis (up)", "%+.2f");
  changed |= widgets::slider("x (cm)", nudge_.x_cm, -20.0, 20.0, "Move the LiDAR forward", "%+.1f");
  changed |= widgets::slider("y (cm)", nudge_.y_cm, -20.0, 20.0, "Move the LiDAR to the left", "%+.1f");
  changed |= widgets::slider("z (cm)", nudge_.z_cm, -20.0, 20.0, "Move the LiDAR up", "%+.1f");
  if (ImGui::Button("Reset nudge")) nudge_ = {}, changed = true;
  item_tooltip("Back to the extrinsic as read (or solved)");
  return changed;
}

void CameraLidarPanel::draw_results(AppContext& context, const io::Dataset&, ImVec2 size) {
  ImGui::BeginChild("##cl_right", size, false);
  section_title(ICON_TABLE, "camera_from_lidar");
  if (rig_) {
    const camera::Pose p = camera_from_lidar();
    const Eigen::Vector3d lidar_in_camera = p.translation * 1000;
    // Euler angles of R itself sit near gimbal lock (the axes swap); the LiDAR's own roll, pitch
    // and yaw away from "x along the optical axis" are what a technician can check on the mount.
    Eigen::Matrix3d camera_from_nominal;
    camera_from_nominal << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    const Eigen::Vector3d rpy = roll_pitch_yaw_deg(camera_from_nominal.transpose() * p.rotation);
    ImGui::TextDisabled("from %s%s", rig_->source.c_str(), nudge_.is_zero() ? "" : " + nudge");
    mono_text("t  %+8.1f %+8.1f %+8.1f mm", lidar_in_camera.x(), lidar_in_camera.y(), lidar_in_camera.z());
    item_tooltip("The LiDAR's origin in the camera frame (x right, y down, z forward)");
    mono_text("rpy %+7.2f %+7.2f %+7.2f deg", rpy.x(), rpy.y(), rpy.z());
    item_tooltip("The LiDAR's roll, pitch and yaw (about its x forward, y left, z up; R = Rz Ry Rx) away from a LiDAR "
                 "whose x axis is the camera's optical axis and whose z axis is the camera's up");
    if (rig_->extrinsic.sigma && nudge_.is_zero()) {
      const auto& sg = *rig_->extrinsic.sigma;
      mono_text("1 sigma %.3f %.3f %.3f deg", sg[0] * kRadToDeg, sg[1] * kRadToDeg, sg[2] * kRadToDeg);
      mono_text("1 sigma %.1f %.1f %.1f mm", sg[3] * 1000, sg[4] * 1000, sg[5] * 1000);
    }
    if (rig_->intrinsics.width != view_->image().cols || rig_->intrinsics.height != view_->image().rows)
      if (!view_->image().empty())
        ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.3f, 1), "%s  image %dx%d, camera %dx%d px", ICON_WARNING, view_->image().cols,
                           view_->image().rows, rig_->intrinsics.width, rig_->intrinsics.height);
  } else {
    ImGui::TextDisabled(job_id_ != 0 ? "reading the rig..." : "no extrinsic: press Detect + calibrate");
  }

  if (solved_) {
    draw_sigma_bars();
    draw_pose_table(context);
  }
  section_title(ICON_CROSSHAIRS, "Nudge (LiDAR frame)");
  ImGui::BeginDisabled(!rig_);
  if (draw_nudge_editor()) overlay_dirty_ = true, scene_dirty_ = true, refine_.set_show_refined(false);
  ImGui::EndDisabled();
  const auto refine_action = refine_.draw(context, rig_ != nullptr, [this, &context] {
    const dataset::CaptureSpec spec = capture_spec(context);
    return CameraLidarRefineRequest{rig_->intrinsics, camera_from_lidar(), spec.images, spec.clouds};
  });
  if (refine_action == CameraLidarRefineSection::Action::OverlayChanged) overlay_dirty_ = true;
  if (refine_action == CameraLidarRefineSection::Action::UseRefined) use_refined_extrinsic();

  section_title(ICON_BAR_CHART, "This pose");
  ImGui::Checkbox("click corners", &clicking_);
  item_tooltip("Plain board (dataset meta \"target\": \"rect:WxH\"): click its four corners in the image in order around "
               "the board, either direction, from any corner; a fifth click starts over. Then Detect + calibrate.");
  if (const auto it = clicks_.find(selected_); it != clicks_.end()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%zu of 4 clicked", it->second.size());
  }
  if (frame_) {
    ImGui::Text("%zu of %zu points on the image", projection_.points.size(), frame_->cloud.size());
    item_tooltip("Projected inside the image; the others are behind the camera or outside its view");
    ImGui::TextDisabled("%zu behind, %zu outside the image", projection_.behind, projection_.outside);
    if (frame_->detections_file.empty())
      ImGui::TextWrapped("no detections: YOLO boxes are read from <stem>.txt beside the image or in a labels folder beside the image folder");
    else
      ImGui::Text("%zu detections in %s", frame_->detections.size(), fs::path(frame_->detections_file).filename().string().c_str());
    if (!frame_->obstacle_note.empty()) {
      ImGui::TextDisabled("no obstacles: %s", frame_->obstacle_note.c_str());
      item_tooltip(frame_->obstacle_note.c_str());
    }
    if (!fused_.empty() && ImGui::BeginTable("##obst", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY,
                                             ImVec2(0, std::min(180 * ui_scale(), (fused_.size() + 1.5f) * ImGui::GetTextLineHeightWithSpacing())))) {
      ImGui::TableSetupColumn("obstacle");
      ImGui::TableSetupColumn("distance");
      ImGui::TableSetupColumn("bearing");
      ImGui::TableSetupColumn("detection");
      ImGui::TableHeadersRow();
      for (const cloud::FusedObstacle& o : fused_) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%zu%s", o.cluster + 1, o.in_image ? "" : " (off image)");
        ImGui::TableNextColumn();
        mono_text("%5.2f m", o.distance_m);
        ImGui::TableNextColumn();
        mono_text("%+5.1f°", o.bearing_deg);
        ImGui::TableNextColumn();
        if (o.detection >= 0)
          mono_text("%d (IoU %.2f)", o.detection + 1, o.iou);
        else
          ImGui::TextDisabled("-");
      }
      ImGui::EndTable();
    }
  }

  section_title(CAL_ICON_DOWNLOAD, "Save extrinsic to the workspace folder");
  ImGui::BeginDisabled(!rig_ || job_id_ != 0);
  const std::pair<const char*, io::ExtrinsicFormat> buttons[] = {
      {"YAML", io::ExtrinsicFormat::Yaml}, {"tf", io::ExtrinsicFormat::Tf}, {"URDF", io::ExtrinsicFormat::Urdf}, {"JSON", io::ExtrinsicFormat::Json}};
  for (size_t i = 0; i < std::size(buttons); ++i) {
    if (i > 0) ImGui::SameLine();
    if (ImGui::Button(buttons[i].first)) save_extrinsic(context, buttons[i].second);
  }
  ImGui::EndDisabled();
  ImGui::TextDisabled("camera_from_lidar as shown (with the nudge)");
  ImGui::EndChild();
}

void CameraLidarPanel::use_refined_extrinsic() {
  if (!rig_ || !refine_.result() || refine_.result()->verdict == calib::RefineVerdict::Insufficient) return;
  auto rig = std::make_shared<Rig>(*rig_);
  rig->extrinsic.camera_from_lidar = refine_.result()->refined_camera_from_lidar;
  rig->extrinsic.sigma.reset();  // the board solver's sigma does not describe the refined extrinsic
  rig->source = "targetless refinement of " + rig_->source;
  rig_ = rig;
  nudge_ = {};
  refine_.set_show_refined(false);
  overlay_dirty_ = true, scene_dirty_ = true;
}

void CameraLidarPanel::add_corner_click(int image, cv::Point2f pixel) {
  std::vector<cv::Point2f>& pts = clicks_[image];
  if (pts.size() >= 4) pts.clear();
  pts.push_back(pixel);
  overlay_dirty_ = true;
}

void CameraLidarPanel::draw_sigma_bars() {
  const calib::LidarCalResult& r = solved_->result;
  const float w = std::floor((ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f);
  const float h = 95 * ui_scale();
  static const std::string kRot[] = {"rx", "ry", "rz"}, kTrans[] = {"tx", "ty", "tz"};
  std::vector<double> rot, trans;
  for (int k = 0; k < 3; ++k) {
    rot.push_back(std::isfinite(r.sigma(k)) ? r.sigma(k) * kRadToDeg : 0.0);
    trans.push_back(std::isfinite(r.sigma(k + 3)) ? r.sigma(k + 3) * 1000 : 0.0);
  }
  widgets::BarChartOptions o;
  o.title = "1 sigma, deg";
  o.bar_labels = kRot;
  o.value_format = "%.4f deg";
  widgets::bar_chart("##sigrot", rot, ImVec2(w, h), o);
  ImGui::SameLine();
  o.title = "1 sigma, mm";
  o.bar_labels = kTrans;
  o.value_format = "%.2f mm";
  widgets::bar_chart("##sigtr", trans, ImVec2(w, h), o);
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(r.sigma(k))) ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.3f, 1), "%s  %s unconstrained by these poses", ICON_WARNING, k < 3 ? kRot[k].c_str() : kTrans[k - 3].c_str());
  if (!r.warnings.empty()) draw_bullets(r.warnings, ICON_WARNING, IM_COL32(240, 200, 60, 255));
}

void CameraLidarPanel::draw_pose_table(AppContext& context) {
  const calib::LidarCalResult& r = solved_->result;
  section_title(ICON_LIST, "Poses (click: open)");
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY;
  const float h = std::min(200 * ui_scale(), (static_cast<float>(r.poses.size()) + 1.6f) * ImGui::GetTextLineHeightWithSpacing());
  if (!ImGui::BeginTable("##clposetable", 7, flags, ImVec2(0, h))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* c : {"pose", "rings", "plane mm", "size mm", "normal", "dist mm", "px"}) ImGui::TableSetupColumn(c);
  ImGui::TableHeadersRow();
  for (size_t i = 0; i < r.poses.size(); ++i) {
    const calib::LidarPoseReport& p = r.poses[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    const StatusLook look = p.used ? (p.warnings.empty() ? StatusLook{ICON_CHECK, IM_COL32(110, 200, 90, 255)} : flagged_look()) : rejected_look();
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(look.colour));
    const std::string label = std::string(look.icon) + " " + std::to_string(i + 1) + "##pose" + std::to_string(i);
    if (ImGui::Selectable(label.c_str(), static_cast<int>(i) == selected_, ImGuiSelectableFlags_SpanAllColumns)) select_image(context, static_cast<int>(i));
    ImGui::PopStyleColor();
    std::string tip = p.name + (p.used ? ": used" : ": refused: " + p.exclusion);
    for (const std::string& w : p.warnings) tip += "\nwarning: " + w;
    item_tooltip(without_folders(tip).c_str());
    ImGui::TableNextColumn();
    mono_text("%2d", p.rings);
    ImGui::TableNextColumn();
    mono_text("%4.1f", p.plane_rms_mm);
    ImGui::TableNextColumn();
    mono_text("%+4.0f", std::abs(p.width_error_mm) > std::abs(p.height_error_mm) ? p.width_error_mm : p.height_error_mm);
    ImGui::TableNextColumn();
    if (p.used) mono_text("%4.2f°", p.normal_angle_deg); else ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    if (p.used) mono_text("%4.1f", p.centroid_distance_m * 1000); else ImGui::TextDisabled("-");
    ImGui::TableNextColumn();
    if (p.used) mono_text("%4.1f", p.corner_reprojection_px); else ImGui::TextDisabled("-");
  }
  ImGui::EndTable();
}

void CameraLidarPanel::save_extrinsic(AppContext& context, io::ExtrinsicFormat format) {
  if (!rig_ || !dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  io::ExtrinsicRecord record = rig_->extrinsic;
  record.camera_from_lidar = camera_from_lidar();
  if (!nudge_.is_zero()) record.sigma.reset();  // a hand correction has no uncertainty to report
  const std::string dataset = context.workspace.datasets[*dataset_].name;
  const fs::path out = context.workspace.root() / (slug(dataset) + "_camera_from_lidar" + extension_of(format));
  const int generation = context.workspace_generation;
  const Eigen::Vector3d t = record.camera_from_lidar.translation;
  const bool nudged = !nudge_.is_zero();
  AppContext* ctx = &context;  // the Shell owns both the context and every job
  context.jobs.submit("Save extrinsic " + out.filename().string(),
                      [record, format, out, generation, ctx, dataset, t, nudged](const Progress& progress) -> JobRunner::UiContinuation {
                        progress.report(0.1, "writing " + out.filename().string());
                        io::write_extrinsic(record, format, out);
                        return [out, generation, ctx, dataset, t, nudged] {
                          if (ctx->workspace_generation != generation) return;
                          io::ResultItem item;
                          item.name = dataset + " camera_from_lidar (" + out.extension().string().substr(1) + ")";
                          item.kind = io::ResultKind::LidarCalibration;
                          item.file = ctx->workspace.relative(out);
                          item.summary = {{"tx_m", t.x()}, {"ty_m", t.y()}, {"tz_m", t.z()}, {"nudged", nudged}};
                          ctx->workspace.add_result(item);
                          ctx->workspace.mark_dirty();
                          ctx->log.info("saved " + out.string());
                        };
                      });
}

void CameraLidarPanel::rebuild_scene(bool reset_camera) {
  if (!viewport_) return;
  viewport_->clear();
  viewport_->add_ground_grid(20.0, 1.0);
  viewport_->add_axes(cv::Matx44d::eye(), 0.5);
  if (frame_) {
    std::vector<cv::Point3f> xyz;
    std::vector<cv::Vec3b> colours;
    xyz.reserve(frame_->cloud.size());
    colours.reserve(frame_->cloud.size());
    for (size_t i = 0; i < frame_->cloud.size(); ++i) {
      const cloud::LidarPoint& p = frame_->cloud.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      xyz.emplace_back(p.x, p.y, p.z);
      colours.push_back(bgr_of(i < frame_->point_class.size() ? class_colour(frame_->point_class[i], 1.0f) : IM_COL32(200, 200, 200, 255)));
    }
    viewport_->add_points(xyz, colours, 2.0f);
  }
  if (rig_) {
    const camera::Intrinsics& in = rig_->intrinsics;
    const double hfov = in.fx > 0 ? 2.0 * std::atan(in.width / (2.0 * in.fx)) * kRadToDeg : 60.0;
    const double aspect = in.height > 0 ? static_cast<double>(in.width) / in.height : 4.0 / 3.0;
    viewport_->add_frustum(camera_from_lidar().inverse().cv_matrix(), hfov, aspect, 1.0);
  }
  if (rig_ && solved_) {
    // Every pose's board: the LiDAR's fitted rectangle (blue) and the camera's board pose carried
    // into the LiDAR frame (green); the open pose drawn thicker.
    const camera::Pose lidar_from_camera = camera_from_lidar().inverse();
    const std::vector<Eigen::Vector3d> outline = solved_->target.outline();
    for (size_t i = 0; i < solved_->inputs.size(); ++i) {
      const calib::LidarCalPoseInput& in = solved_->inputs[i];
      const float width = static_cast<int>(i) == selected_ ? 3.5f : 1.5f;
      if (in.lidar.found) {
        std::vector<cv::Point3f> poly;
        for (const Eigen::Vector3d& q : in.lidar.outline) poly.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
        viewport_->add_polyline(poly, {0.25f, 0.65f, 1.0f}, width, true);
      }
      if (in.image_reason.empty() && !in.image.object_points.empty()) {
        std::vector<cv::Point3f> poly;
        for (const Eigen::Vector3d& c : outline) {
          const Eigen::Vector3d q = lidar_from_camera * (in.image.camera_from_board * c);
          poly.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
        }
        viewport_->add_polyline(poly, {0.35f, 0.9f, 0.45f}, width, true);
      }
    }
  }
  if (reset_camera) {
    // Behind and above the LiDAR, looking forward: as the Point clouds panel frames a scan.
    widgets::ViewportCamera cam;
    cam.position = {-6.0, -3.0, 4.5};
    cam.focal_point = {4.0, 0.0, 0.0};
    cam.view_up = {0.0, 0.0, 1.0};
    cam.vertical_fov_deg = 45.0;
    viewport_->set_camera(cam);
  }
}

}  // namespace furrow::app
