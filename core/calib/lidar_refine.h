// Targetless camera-LiDAR refinement and drift check on ordinary scenes, after Levinson & Thrun,
// "Automatic online calibration of cameras and lasers" (RSS 2013): LiDAR points where the range
// jumps against their neighbours on the same scan line (the nearer side of a depth
// discontinuity) should project onto image edges. The image edge map is Canny edges turned into
// a smooth attraction by a distance transform, exp(-d / scale); the score of an extrinsic is the
// edge-weighted sum of that map at the projected edge points over all frames, divided by the
// edge weight in view at the given extrinsic (1 = every edge point on an image edge).
// Drift check: the given extrinsic is still right when it is a local maximum, i.e. nearly all
// of its 3^6 - 1 perturbed neighbours score lower (the paper's F_c). Refinement: coarse-to-fine
// pattern search over 6 DoF on ever sharper edge maps, then a Nelder-Mead polish, within a few
// degrees and centimetres of the given extrinsic.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/cloud/point_cloud.h"
#include "core/util/progress.h"

namespace furrow::calib {

struct LidarRefineFrame {
  std::string name;           // for reports and errors ("image_000.png + cloud_000.pcd")
  cv::Mat image;              // the camera image (8- or 16-bit, grey or BGR), the intrinsics' size
  cloud::PointCloud cloud;    // the scan taken with it, LiDAR frame
};

struct LidarRefineOptions {
  double search_rotation_deg = 5.0;     // the refined extrinsic stays within this rotation of the given one
  double search_translation_m = 0.15;   // ... and this LiDAR-origin shift
  double min_range_jump_m = 0.3;        // a LiDAR edge point's range is at least this nearer than a scan-line neighbour's
  double max_range_jump_m = 5.0;        // edge weight sqrt(jump) capped here; a missing neighbour counts as this
  bool missing_return_is_edge = true;   // a gap in the scan line (sky, no return) beside a point is a jump
  double image_blur_sigma_px = 1.2;     // Gaussian blur before Canny (sensor noise, soil grain)
  double canny_low = 30;                // Canny hysteresis thresholds, grey levels
  double canny_high = 90;
  std::vector<double> edge_scales_px = {30, 10, 3.5};  // coarse-to-fine attraction exp(-d / scale), the last one scores
  double first_rotation_step_deg = 1.0;  // pattern-search steps at the coarsest scale, scaled down with it
  double first_translation_step_m = 0.04;
  double drift_step_deg = 0.5;          // neighbours of the drift check: every combination of 0, +-step per axis
  double drift_step_m = 0.02;
  double still_right_fraction = 0.95;   // still right: at least this fraction of the neighbours scores lower
  double still_right_rotation_deg = 0.5;   // ... and the refinement moves it by no more than this
  double still_right_translation_m = 0.03;
  int min_edge_points = 150;            // fewer LiDAR edge points in view (all frames): not enough structure
  double min_peak_contrast = 0.1;       // the refined score must exceed its neighbours' mean by this fraction (simulated scenes: 0.24-0.29)
  int max_evaluations = 20000;          // bound on score evaluations (the whole run)

  void validate() const;                // throws furrow::Error
};

enum class RefineVerdict { StillRight, Drifted, Insufficient };
std::string to_string(RefineVerdict verdict);  // still_right, drifted, insufficient

struct LidarRefineFrameReport {
  std::string name;
  int lidar_edge_points = 0;            // range-discontinuity points in the cloud
  int edge_points_in_view = 0;          // of those, projecting into the image at the given extrinsic
  double image_edge_fraction = 0;       // Canny edge pixels / all pixels
  double score_given = 0;               // this frame's score, as the total's
  double score_refined = 0;
};

struct LidarRefineResult {
  camera::Pose given_camera_from_lidar;
  camera::Pose refined_camera_from_lidar;   // equals the given one when the verdict is Insufficient
  double score_given = 0;                   // 0..1, the finest edge map
  double score_refined = 0;
  double rotation_change_deg = 0;           // refined against given
  double translation_change_m = 0;          // LiDAR origin shift in the camera frame
  double fraction_lower_given = 0;          // drift check at the given extrinsic (1 = strict local maximum)
  double fraction_lower_refined = 0;        // the same at the refined one
  double peak_contrast = 0;                 // 1 - mean neighbour score / score_refined
  bool reached_search_limit = false;        // the search hit search_rotation_deg or search_translation_m
  RefineVerdict verdict = RefineVerdict::Insufficient;
  std::string reason;                       // one sentence a technician can act on
  int evaluations = 0;
  std::vector<LidarRefineFrameReport> frames;
};

// Throws furrow::Error for an empty frame list, an image whose size differs from the intrinsics,
// NaN or infinite points, or a frame whose cloud has no point in the image at the given extrinsic
// (no overlap: wrong extrinsic or unpaired files), naming the frame. Cancellable via `progress`.
LidarRefineResult refine_camera_lidar(const camera::Intrinsics& intrinsics, const camera::Pose& given_camera_from_lidar,
                                      const std::vector<LidarRefineFrame>& frames, const LidarRefineOptions& options = {},
                                      const Progress& progress = {});

// The pieces, for tests and the panel overlay.
struct LidarEdgePoint {
  float x = 0, y = 0, z = 0;  // LiDAR frame
  float weight = 0;           // sqrt(range jump in m), capped
};
// Scan lines from the ring field, or from clustered elevation angles when the cloud has none.
std::vector<LidarEdgePoint> lidar_edge_points(const cloud::PointCloud& cloud, const LidarRefineOptions& options = {});
// Canny edges of the image (CV_8U, 255 on an edge).
cv::Mat image_edges(const cv::Mat& image, const LidarRefineOptions& options = {});

}  // namespace furrow::calib
