// Stereo calibration: per-camera intrinsics (mono solver), then right_from_left refined jointly
// with both cameras' intrinsics and every board pose in one Ceres problem; E, F, rectification
// (cv::stereoRectify) and depth from disparity. Cameras may have different resolutions.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/calib/mono.h"

namespace furrow::calib {

// One synchronised capture: the same board seen by both cameras, corners in board order.
struct StereoView {
  std::string left_name, right_name;
  std::vector<cv::Point2f> left_points, right_points;  // pixels of each camera
};

struct StereoOptions {
  MonoOptions mono;  // per-camera solve (model, k3, rejection; view_mask applies to pairs)
  // Refine both cameras' intrinsics together with right_from_left (false: keep the mono intrinsics).
  bool refine_jointly = true;
  // cv::stereoRectify alpha: 0 keeps only valid pixels, 1 keeps all source pixels, -1 OpenCV's default.
  // Fisheye: the balance of cv::fisheye::stereoRectify (0 = only valid pixels, 1 = all; -1 = 0).
  double rectify_alpha = 0;
  // A pair whose own right_from_left differs more than this from the consensus is re-checked
  // with the right corners in reverse order (OpenCV may number a board from either end), then dropped.
  double max_pair_disagreement_deg = 5.0;
};

// Pinhole: OpenCV's stereoRectify outputs; rectified images have `size` (the left camera's size).
struct Rectification {
  cv::Matx33d R1, R2;  // rectified_from_left, rectified_from_right
  cv::Matx34d P1, P2;  // projections in the rectified frame (P2(0,3) = -f * baseline)
  cv::Matx44d Q;       // disparity-to-depth
  cv::Rect valid_left, valid_right;
  cv::Size size;
  double vertical_error_px = 0;  // RMS of the y difference of rectified corner pairs (should be ~0)
};

struct StereoPairResult {
  std::string left_name, right_name;
  bool used = false;
  std::string exclusion;       // why not used
  double pixel_rms = 0;        // both cameras together
  double left_rms = 0, right_rms = 0;
  std::vector<cv::Point2f> left_residuals, right_residuals;  // observed - projected, pixels
};

struct StereoResult {
  bool success = false;
  MonoResult left, right;  // per-camera results before the joint refinement (views, coverage, warnings)
  camera::Intrinsics left_intrinsics, right_intrinsics;  // after the joint refinement
  camera::Intrinsics left_sigma, right_sigma;            // 1-sigma, same layout
  cv::Matx33d R = cv::Matx33d::eye();  // right_from_left: X_right = R X_left + T (OpenCV's convention)
  cv::Vec3d T;                         // metres
  // 1-sigma per axis of the error rotation d, R_estimated = exp([d]x) R_true (d in the right
  // camera frame; for the small errors of a calibration d is the error's angle-axis).
  cv::Vec3d rotation_sigma_rad;
  cv::Vec3d T_sigma_m;                 // 1-sigma of T
  double baseline_m = 0, baseline_sigma_m = 0;
  double rotation_deg = 0;             // angle of R
  // Joint-solve parameters the pairs do not determine ("left fx", "right k3", "rotation x",
  // "T z", ...), with a warning; same policy as MonoResult::unobservable.
  std::vector<std::string> unobservable;
  std::string uncertainty_method;
  cv::Matx33d E, F;                    // essential and fundamental matrices (x_right^T F x_left = 0)
  double pixel_rms = 0;                // over all corners of both cameras of the used pairs
  std::vector<StereoPairResult> pairs; // one per input pair
  int pairs_used = 0;
  Rectification rectification;
  std::vector<std::string> warnings;
  double total_ms = 0;
};

// Throws furrow::Error when fewer than 3 pairs are usable.
StereoResult calibrate_stereo(const board::Chessboard& board, cv::Size left_size, cv::Size right_size,
                              const std::vector<StereoView>& pairs, const StereoOptions& options = {},
                              const Progress& progress = {});

// Rectification of a calibrated pair (X_right = R X_left + T) into the left image size; each
// camera's outline is taken at its own size (Intrinsics::width/height), so the resolutions may
// differ. `alpha` as StereoOptions::rectify_alpha. Throws furrow::Error without image sizes.
Rectification rectify_stereo(const camera::Intrinsics& left, const camera::Intrinsics& right, const cv::Matx33d& R,
                             const cv::Vec3d& T, double alpha);

// Pixel maps for cv::remap of each camera into the rectified frame (CV_32FC1 each).
struct RectificationMaps {
  cv::Mat left_x, left_y, right_x, right_y;
};
RectificationMaps rectification_maps(const StereoResult& stereo);

// Z = f * b / d in metres for a rectified pair; +infinity for d <= 0 (no finite depth).
double depth_from_disparity(double disparity_px, double focal_px, double baseline_m);
// Same with f and b taken from the rectified projections (f = P1(0,0), b = -P2(0,3) / P2(0,0)).
double depth_from_disparity(const Rectification& rectification, double disparity_px);

}  // namespace furrow::calib
