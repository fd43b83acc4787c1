// The Camera-LiDAR panel's "Check / refine extrinsic" section: runs the targetless drift check
// and refinement (core/calib/lidar_refine.h) on the dataset's image + cloud pairs as a job with
// progress, shows the verdict, the scores and the change, and switches the overlay between the
// extrinsic checked ("before") and the refined one ("after"); "Use refined" hands the refined
// extrinsic to the panel. Self-contained so the panel only calls draw() and overlay_pose().
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/shell/app_context.h"
#include "core/calib/lidar_refine.h"

namespace furrow::app {

struct CameraLidarRefineRequest {
  camera::Intrinsics intrinsics;
  camera::Pose camera_from_lidar;                  // the extrinsic to check (the panel's, nudge included)
  std::vector<std::filesystem::path> images, clouds;  // clouds[i] was taken with images[i]
  int max_frames = 8;                              // evenly spread over the pairs: bounds the job's time
};
// The job's work: reads the pairs (skipping NaN points, as the overlay does) and refines.
// Throws furrow::Error naming the file or frame at fault.
calib::LidarRefineResult run_camera_lidar_refine(const CameraLidarRefineRequest& request, const Progress& progress);

class CameraLidarRefineSection {
 public:
  enum class Action { None, OverlayChanged, UseRefined };
  // Draws the section. `request` builds what to check when the button is pressed.
  Action draw(AppContext& context, bool enabled, const std::function<CameraLidarRefineRequest()>& request);
  void start(AppContext& context, CameraLidarRefineRequest request);
  void reset();  // another dataset or rig: forget the result, ignore a running job's
  bool busy() const { return job_id_ != 0; }
  const calib::LidarRefineResult* result() const { return result_.get(); }
  // What the overlay shows: the refined extrinsic while "after" is chosen, else `current`.
  camera::Pose overlay_pose(const camera::Pose& current) const;
  bool showing_refined() const { return result_ && show_refined_; }
  void set_show_refined(bool on) { show_refined_ = on; }

 private:
  int job_id_ = 0;
  int serial_ = 0;
  std::shared_ptr<const calib::LidarRefineResult> result_;
  bool show_refined_ = true;
  bool fresh_ = false;  // a result arrived since the last draw
  std::string error_;
};

}  // namespace furrow::app
