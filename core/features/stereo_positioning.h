// Stereo positioning (issue 11, the binocular-navigation chain): rectify a calibrated pair,
// detect and match features, keep the matches the rectified-row RANSAC model accepts,
// triangulate them (Z = f b / d), and give the position of a crop row or obstacle relative to
// the rig as the median 3-D point of the matches inside a box or mask. Errors against ground
// truth are summarised as an empirical CDF (sorted errors and quantiles) for tests and the panel.
//
// Frames: points are in the rectified left camera frame (x right, y down, z forward), metres.
#pragma once
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/calib/stereo.h"
#include "core/features/detector.h"
#include "core/features/matcher.h"
#include "core/features/ransac.h"

namespace furrow::io {
struct CalibrationRecord;
}

namespace furrow::features {

// What triangulation needs of a rectified pair. Disparity d = (x_l - x_r) - (cx_left - cx_right).
struct RectifiedGeometry {
  double focal_px = 0;
  double baseline_m = 0;
  double cx_left_px = 0, cy_px = 0;
  double cx_right_px = 0;
};
// From cv::stereoRectify's projections (f = P1(0,0), b = -P2(0,3) / P2(0,0)). Throws on a
// non-positive focal length or baseline.
RectifiedGeometry rectified_geometry(const calib::Rectification& rectification);

// A calibrated stereo rig: intrinsics, right_from_left and its rectification.
struct StereoRig {
  camera::Intrinsics left, right;
  cv::Matx33d R = cv::Matx33d::eye();  // X_right = R X_left + T
  cv::Vec3d T;                         // metres
  calib::Rectification rectification;
};
// From a stereo calibration file record (io::read_calibration). The rectification is recomputed
// with rectify_stereo(alpha) so files lacking one work too. Throws furrow::Error for a mono record.
StereoRig stereo_rig_from_record(const io::CalibrationRecord& record, double alpha = 0);
StereoRig stereo_rig_from_result(const calib::StereoResult& result);

struct RectifiedPair {
  cv::Mat left, right;  // rectified images, the rectification's size
};
// Remaps both images into the rectified frame. Throws when an image's size differs from its
// camera's calibrated size.
RectifiedPair rectify_pair(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right);

struct StereoMatchOptions {
  DetectorOptions detector;      // same detector on both images
  MatchOptions match;
  RansacOptions ransac;          // model is forced to Rectified; row_tolerance_px as given
  double min_depth_m = 0.3;      // Z_min: sets max_disparity_px = f b / Z_min when ransac's is 0
  cv::Mat left_mask;             // optional CV_8U detection mask of the left image (crop rows, road)
};

struct StereoMatch {
  cv::Point2d left, right;       // rectified pixels
  float distance = 0;            // descriptor distance
  int left_keypoint = -1, right_keypoint = -1;
  bool inlier = false;           // accepted by the rectified-row model
  double disparity_px = 0;
  double depth_m = 0;            // +inf when disparity <= 0
  cv::Vec3d point_m;             // rectified left camera frame; NaN when depth is not finite
};

struct StereoMatchResult {
  FeatureSet left_features, right_features;
  std::vector<StereoMatch> matches;  // every descriptor match, inlier flag from RANSAC
  RansacReport ransac;
  RectifiedGeometry geometry;
  int inlier_count = 0;
  double detect_ms = 0, match_ms = 0, ransac_ms = 0, triangulate_ms = 0;
};

// Detect, match, RANSAC (rectified-row model) and triangulate on an already rectified pair.
// Throws furrow::Error on empty images or a bad geometry; fewer than 2 matches gives a result
// with ransac.success = false and no inliers (the report says why it is empty).
StereoMatchResult match_rectified(const cv::Mat& left_rectified, const cv::Mat& right_rectified,
                                  const RectifiedGeometry& geometry, const StereoMatchOptions& options);

// The position of what the box (or mask) covers: the per-axis median of the inlier matches'
// 3-D points whose left pixel lies inside. nullopt when no inlier with finite depth is inside.
struct RegionPosition {
  cv::Vec3d position_m;  // rectified left camera frame
  int matches = 0;
};
std::optional<RegionPosition> position_in_box(const std::vector<StereoMatch>& matches, const cv::Rect2d& box_px);
std::optional<RegionPosition> position_in_mask(const std::vector<StereoMatch>& matches, const cv::Mat& mask);

// Empirical CDF of absolute errors. Non-finite errors are refused (furrow::Error): a match
// without finite depth is a failure the caller must count, not a value to sort.
struct ErrorCdf {
  std::vector<double> sorted;  // ascending
  double median = NAN, p90 = NAN, p95 = NAN, max = NAN;
  double quantile(double q) const;          // nearest-rank, q in [0, 1]; NaN when empty
  double fraction_within(double bound) const;  // share of errors <= bound; 0 when empty
};
ErrorCdf error_cdf(std::vector<double> errors);

}  // namespace furrow::features
