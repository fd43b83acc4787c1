// Mono camera calibration: OpenCV initialisation, then a joint Ceres refinement of the
// intrinsics and every board pose, 1-sigma uncertainties from the covariance, per-view and
// per-corner residuals, automatic outlier-view rejection, warnings and coverage.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/board/chessboard.h"
#include "core/board/detect.h"
#include "core/calib/coverage.h"
#include "core/camera/camera_model.h"
#include "core/util/progress.h"

namespace furrow::calib {

// One capture's detected corners, in board order (see board::Chessboard::object_points()).
struct View {
  std::string name;                       // file name or label, shown in tables
  std::vector<cv::Point2f> image_points;  // pixels
};

struct MonoOptions {
  camera::Model model = camera::Model::Pinhole;
  // Pinhole only: estimate k3 as well as k1 k2 p1 p2 (OpenCV's default, and its sample's result).
  bool estimate_k3 = true;
  // Huber loss scale in pixels for the Ceres refinement; 0 = plain least squares.
  double robust_loss_px = 0;
  // Views with false here are left out by hand (empty = all in). Size must match the views.
  std::vector<bool> view_mask;
  // Automatic outlier-view rejection: a view is rejected when its RMS exceeds
  // max(median + k * 1.4826 * MAD, min_rejection_px) of the per-view RMS; it is "flagged"
  // (warning only) when above the MAD threshold but below the floor.
  bool reject_outlier_views = true;
  double outlier_mad_k = 5.0;
  double min_rejection_px = 1.5;  // never reject a view below this RMS (sub-pixel views are usable)
  int max_rejection_rounds = 3;   // re-solve at most this often after rejecting
  int max_iterations = 100;       // Ceres iterations per solve
  CoverageOptions coverage;
};

// One intrinsic with its 1-sigma (see core/calib/uncertainty.h and docs/calibration.md).
struct Parameter {
  std::string name;  // fx fy cx cy k1 k2 p1 p2 k3 (pinhole) / k1 k2 k3 k4 (fisheye)
  double value = 0;
  double sigma = 0;        // NaN when the covariance could not be computed or the value is unobservable
  bool observable = true;  // false: the views cannot separate it from the other parameters
  // sqrt of the variance inflation factor: how many times larger sigma is than if the other
  // parameters were known (1 = uncorrelated; +inf in an exact null direction).
  double sigma_inflation = 1;
};

struct ViewResult {
  std::string name;
  bool used = false;             // took part in the final solve
  std::string exclusion;         // why not: "excluded by hand" | "rejected: 3.1 px > threshold 1.5 px"
  bool flagged = false;          // RMS far above the others (see MonoOptions), even if kept
  double pixel_rms = 0;          // RMS of the corner residual lengths under the final model
  double max_error_px = 0;
  cv::Vec3d rvec_camera_from_board;  // angle-axis; meaningful for excluded views too (own PnP)
  cv::Vec3d t_camera_from_board_m;
  double tilt_deg = 0;           // angle between the board normal and the optical axis
  std::vector<cv::Point2f> projected;  // model projection of each corner, pixels
  std::vector<cv::Point2f> residuals;  // observed - projected, pixels (draw scaled as vectors)
};

struct MonoResult {
  bool success = false;
  camera::Intrinsics intrinsics;
  camera::Intrinsics intrinsics_sigma;  // same layout, each field holds the 1-sigma of that value
  std::vector<Parameter> parameters;    // the estimated intrinsics with sigmas, in display order
  // Parameters the views do not determine (rank-deficient or hopelessly correlated, e.g. fx fy
  // with every board fronto-parallel); a warning says what to capture. Their sigma is NaN when
  // they lie in an exact null direction, else the (huge) value the data give.
  std::vector<std::string> unobservable;
  std::string uncertainty_method;       // how the covariance was formed (plain or robust loss)
  double pixel_rms = 0;                 // over all corners of the used views (OpenCV's definition)
  int views_used = 0;
  int corners_used = 0;
  std::vector<ViewResult> views;        // one per input view, in input order
  int worst_view = -1;                  // index of the used view with the highest RMS
  double rejection_threshold_px = 0;    // the threshold actually applied (shown beside the list)
  std::vector<int> rejected_views;      // indices rejected automatically
  std::vector<std::string> warnings;    // poorly observed parameters, flagged views, thin coverage
  Coverage coverage;
  int iterations = 0;                   // Ceres iterations of the final solve
  double init_ms = 0, solve_ms = 0, total_ms = 0;
  std::string solver_summary;           // Ceres' one-line report
};

// Calibrates from views of `board`. Throws furrow::Error when fewer than 3 views are usable.
MonoResult calibrate_mono(const board::Chessboard& board, cv::Size image_size, const std::vector<View>& views,
                          const MonoOptions& options = {}, const Progress& progress = {});

// The found images of a detection set as views (name = source).
std::vector<View> views_from_detections(const board::DetectionSet& detections);

// OpenCV matrices of an Intrinsics (the shared model's .cpp is not needed for these).
cv::Matx33d camera_matrix_of(const camera::Intrinsics& intrinsics);
cv::Mat distortion_of(const camera::Intrinsics& intrinsics);  // 1x5 pinhole, 1x4 fisheye

// Projects board points with a pose and the intrinsics (the shared templated model).
std::vector<cv::Point2f> project_board(const camera::Intrinsics& intrinsics, const std::vector<cv::Point3f>& object_points,
                                       const cv::Vec3d& rvec, const cv::Vec3d& tvec);

}  // namespace furrow::calib
