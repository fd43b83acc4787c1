// Camera-LiDAR panel: checks and corrects camera_from_lidar by eye. The image of each pose with
// the LiDAR points projected onto it (coloured by depth, intensity, ring or class), a 6-DoF
// nudge that re-projects live, the YOLO detections beside the LiDAR obstacles (distance and
// bearing), the cloud and the camera frustum in 3-D, and "Save extrinsic" in the robot's formats.
// The Detect + calibrate job finds the board in every image and cloud and solves camera_from_lidar
// (core/calib/lidar_solver.h); until it has, or when it cannot, the overlay uses a file named in
// the dataset's meta ("extrinsic") or the simulator's truth. After a solve: the per-pose table,
// the 1-sigma bars, and the board outline from both sensors in the image and in 3-D. Each pose is read and
// its obstacles found in a job of its own.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/panels/calibration_base.h"
#include "app/panels/camera_lidar_jobs.h"
#include "app/panels/camera_lidar_overlay.h"
#include "app/panels/camera_lidar_refine.h"
#include "core/calib/lidar_solver.h"
#include "core/cloud/filters.h"
#include "core/io/extrinsic_file.h"

namespace furrow::widgets {
class ImageView;
}

namespace furrow::app {

class CameraLidarPanel : public CalibrationPanelBase {
 public:
  CameraLidarPanel();
  ~CameraLidarPanel() override;
  // Image + cloud pairs only (an image set whose meta names a "clouds" folder).
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;

  using Rig = CameraLidarRig;
  using Solved = CameraLidarSolve;
  using LoadedFrame = CameraLidarPose;

  // ---- state, for tests (UI thread) ----
  const Rig* rig() const { return rig_.get(); }
  const Solved* solved() const { return solved_.get(); }
  const LoadedFrame* frame() const { return frame_.get(); }
  camera::Pose camera_from_lidar() const;  // the rig's with the nudge applied
  const cloud::ProjectionResult& projection() const { return projection_; }
  const std::vector<cloud::FusedObstacle>& fused() const { return fused_; }
  const widgets::ImageView& image_view() const { return *view_; }
  ExtrinsicNudge& nudge() { return nudge_; }
  PointStyle& point_style() { return style_; }
  void refresh_overlay() { overlay_dirty_ = true; }
  // A plain board (dataset meta "target": "rect:WxH"): its four image corners, clicked in order
  // around the board (a fifth click starts over). What the image's "click corners" mode does.
  void add_corner_click(int image, cv::Point2f pixel);
  const std::map<int, std::vector<cv::Point2f>>& corner_clicks() const { return clicks_; }
  void set_click_corners(bool on) { clicking_ = on; }
  // The "Check / refine extrinsic" section (targetless drift check on the dataset's pairs).
  CameraLidarRefineSection& refine() { return refine_; }
  // Makes the refined extrinsic the panel's (nudge cleared, 1-sigma dropped): "Use refined".
  void use_refined_extrinsic();
  // Writes the nudged extrinsic into the workspace folder as a job (the Save buttons).
  void save_extrinsic(AppContext& context, io::ExtrinsicFormat format);

 private:
  void reset_results() override;
  void on_selected(AppContext& context) override;
  bool has_detections() const override { return rig_ != nullptr; }
  bool has_result() const override { return rig_ != nullptr; }
  void start_detection(AppContext& context, const board::Chessboard& board) override;
  SettingsChange draw_settings(CalibrationSettings& settings) override;
  calib::LidarTarget target_of(const io::Dataset& d, const board::Chessboard& board) const;  // throws furrow::Error
  void start_solve(AppContext& context) override;
  std::string toolbar_info(const io::Dataset& d) const override;
  std::string success_text() const override;
  void draw_capture_list(AppContext& context, const io::Dataset& d, float height) override;
  void draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void rebuild_scene(bool reset_camera) override;
  void request_frame(AppContext& context);
  void rebuild_overlay();
  bool draw_nudge_editor();
  void draw_pose_table(AppContext& context);
  void draw_sigma_bars();

  std::shared_ptr<const Rig> rig_;
  std::shared_ptr<const Solved> solved_;
  std::shared_ptr<const LoadedFrame> frame_;
  int frame_serial_ = 0;  // bumps on every pose request: older reads are dropped
  ExtrinsicNudge nudge_;
  PointStyle style_;
  cloud::ProjectionResult projection_;
  std::vector<cloud::FusedObstacle> fused_;
  bool overlay_dirty_ = true;
  std::vector<std::string> pair_labels_;
  std::map<int, std::vector<cv::Point2f>> clicks_;  // image index -> clicked board corners (plain board)
  bool clicking_ = false;  // "image_000 | cloud_000", one per pose
  std::unique_ptr<widgets::ImageView> view_;
  CameraLidarRefineSection refine_;
};

}  // namespace furrow::app
