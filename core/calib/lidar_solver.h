// Camera-LiDAR extrinsic calibration from board poses: a closed-form start (Kabsch on the board
// normals and centre offsets, then the translation from the plane equations), then one Ceres
// problem over all poses: every chessboard corner (or clicked corner) reprojected through the
// board's pose in the camera, every on-board LiDAR return's range against where its beam meets
// that board's plane through camera_from_lidar, and every ring end point against the board
// edge it leaves through; Huber loss on the whitened corner and edge
// residuals. The 1-sigma of camera_from_lidar comes
// from the problem's information matrix with the board poses marginalised, and with the
// intrinsics' own 1-sigma carried in when known. Per-pose errors and a leave-one-out check.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/lidar_board_cloud.h"
#include "core/calib/lidar_image.h"
#include "core/calib/lidar_target.h"
#include "core/camera/camera_model.h"
#include "core/camera/pose.h"

namespace furrow::calib {

struct LidarCalPoseInput {
  std::string name;                 // e.g. "image_000.png + cloud_000.pcd"
  BoardInImage image;               // camera side (object points in the target's board frame)
  std::string image_reason;         // why there is no board pose in the image (empty when there is)
  LidarBoardDetection lidar;        // cloud side; a pose is used only when lidar.found
};

struct LidarCalOptions {
  bool estimate_range_offset = false;  // one constant range bias of the LiDAR (measured - true), metres
  bool leave_one_out = true;           // re-solve without each pose in turn
  double huber_k = 3.0;                // on residuals whitened by their estimated sigma
  int min_poses = 3;
  // Below this spread of the board normals (degrees from their mean, weakest direction) a
  // direction is reported as poorly constrained.
  double min_normal_spread_deg = 5.0;
};

struct LidarPoseReport {
  std::string name;
  bool used = false;
  std::string exclusion;               // why not used
  std::vector<std::string> warnings;   // e.g. few rings
  int rings = 0;
  int lidar_points = 0;
  double plane_rms_mm = 0;
  double width_error_mm = 0, height_error_mm = 0;
  double image_rms_px = 0;             // board corners, final solution
  double normal_angle_deg = 0;         // LiDAR plane normal vs camera board normal
  double centroid_distance_m = 0;      // LiDAR board centroid to the camera's board plane
  double corner_reprojection_px = 0;   // LiDAR-fitted outline corners vs the camera's, RMS (limited by ring spacing)
  double loo_rotation_deg = 0;         // leave-one-out: change of camera_from_lidar without this pose
  double loo_translation_m = 0;
};

struct LidarCalResult {
  camera::Pose camera_from_lidar;      // p_camera = camera_from_lidar * p_lidar (camera: x right, y down, z forward)
  camera::Pose initial_camera_from_lidar;  // closed-form start
  // 1-sigma of [rotation vector (rad, small rotation applied on the left, camera frame); translation (m)].
  // Infinite for a direction the poses leave unconstrained.
  Eigen::Matrix<double, 6, 1> sigma = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double rotation_sigma_deg = 0;       // sqrt of the trace of the rotation block, degrees
  double translation_sigma_m = 0;      // sqrt of the trace of the translation block
  double range_offset_m = 0, range_offset_sigma_m = 0;
  bool range_offset_estimated = false;
  bool intrinsics_uncertainty_used = false;
  double pixel_sigma_px = 0;           // estimated image noise
  double plane_sigma_m = 0;            // estimated LiDAR range noise, along the beams, from the on-board points (mean over poses)
  std::vector<LidarPoseReport> poses;  // every input pose, input order
  int poses_used = 0;
  std::vector<std::string> warnings;
  double solve_ms = 0;
};

// `intrinsics_sigma`: 1-sigma per field (NaN or 0 where unknown; calibration files carry it).
// Throws furrow::Error when fewer than options.min_poses poses are usable, listing why.
LidarCalResult calibrate_camera_lidar(const camera::Intrinsics& intrinsics, const camera::Intrinsics& intrinsics_sigma,
                                      const LidarTarget& target, const std::vector<LidarCalPoseInput>& poses,
                                      const LidarCalOptions& options = {});

}  // namespace furrow::calib
