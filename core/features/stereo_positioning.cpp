// Stereo positioning: rectify, match, rectified-row RANSAC, triangulate, region position, error CDF.
#include "core/features/stereo_positioning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/io/calibration_file.h"
#include "core/util/error.h"

namespace furrow::features {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median_of(std::vector<double> v) {
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + long(n / 2), v.end());
  const double hi = v[n / 2];
  if (n % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + long(n / 2)));
}

std::optional<RegionPosition> median_position(const std::vector<const StereoMatch*>& inside) {
  if (inside.empty()) return std::nullopt;
  RegionPosition r;
  r.matches = int(inside.size());
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> v;
    v.reserve(inside.size());
    for (const StereoMatch* m : inside) v.push_back(m->point_m[axis]);
    r.position_m[axis] = median_of(std::move(v));
  }
  return r;
}

}  // namespace

RectifiedGeometry rectified_geometry(const calib::Rectification& r) {
  RectifiedGeometry g;
  g.focal_px = r.P1(0, 0);
  g.cx_left_px = r.P1(0, 2);
  g.cy_px = r.P1(1, 2);
  g.cx_right_px = r.P2(0, 2);
  g.baseline_m = r.P2(0, 0) != 0 ? -r.P2(0, 3) / r.P2(0, 0) : 0;
  if (!(g.focal_px > 0) || !(std::abs(g.baseline_m) > 0) || !std::isfinite(g.baseline_m))
    throw Error("stereo positioning: the rectification has no positive focal length or baseline "
                "(is this a horizontal stereo calibration?)");
  g.baseline_m = std::abs(g.baseline_m);
  return g;
}

StereoRig stereo_rig_from_record(const io::CalibrationRecord& record, double alpha) {
  if (!record.stereo) throw Error("stereo positioning: the calibration is a mono calibration; a stereo one is needed");
  StereoRig rig;
  rig.left = record.cam0.intrinsics;
  rig.right = record.cam1.intrinsics;
  rig.R = record.R;
  rig.T = record.T;
  rig.rectification = calib::rectify_stereo(rig.left, rig.right, rig.R, rig.T, alpha);
  return rig;
}

StereoRig stereo_rig_from_result(const calib::StereoResult& result) {
  if (!result.success) throw Error("stereo positioning: the stereo calibration did not succeed");
  StereoRig rig;
  rig.left = result.left_intrinsics;
  rig.right = result.right_intrinsics;
  rig.R = result.R;
  rig.T = result.T;
  rig.rectification = result.rectification;
  return rig;
}

RectifiedPair rectify_pair(const StereoRig& rig, const cv::Mat& left, const cv::Mat& right) {
  if (left.empty() || right.empty()) throw Error("stereo positioning: empty left or right image");
  if (left.cols != rig.left.width || left.rows != rig.left.height || right.cols != rig.right.width ||
      right.rows != rig.right.height)
    throw Error("stereo positioning: image sizes " + std::to_string(left.cols) + "x" + std::to_string(left.rows) + " / " +
                std::to_string(right.cols) + "x" + std::to_string(right.rows) + " differ from the calibrated " +
                std::to_string(rig.left.width) + "x" + std::to_string(rig.left.height) + " / " +
                std::to_string(rig.right.width) + "x" + std::to_string(rig.right.height));
  calib::StereoResult s;  // rectification_maps reads only intrinsics and the rectification
  s.left_intrinsics = rig.left;
  s.right_intrinsics = rig.right;
  s.rectification = rig.rectification;
  const calib::RectificationMaps maps = calib::rectification_maps(s);
  RectifiedPair out;
  cv::remap(left, out.left, maps.left_x, maps.left_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, out.right, maps.right_x, maps.right_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  return out;
}

StereoMatchResult match_rectified(const cv::Mat& left_rectified, const cv::Mat& right_rectified,
                                  const RectifiedGeometry& g, const StereoMatchOptions& options) {
  if (left_rectified.empty() || right_rectified.empty()) throw Error("stereo positioning: empty rectified image");
  if (!(g.focal_px > 0) || !(g.baseline_m > 0)) throw Error("stereo positioning: focal length and baseline must be positive");
  StereoMatchResult r;
  r.geometry = g;
  auto t0 = std::chrono::steady_clock::now();
  DetectorOptions left_detector = options.detector;
  if (!options.left_mask.empty()) left_detector.mask = options.left_mask;
  r.left_features = detect_features(left_rectified, left_detector);
  DetectorOptions right_detector = options.detector;
  right_detector.mask = cv::Mat();
  r.right_features = detect_features(right_rectified, right_detector);
  r.detect_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  const MatchResult mr = match_features(r.left_features, r.right_features, options.match);
  r.match_ms = ms_since(t0);

  // RANSAC works on disparity-corrected coordinates so the principal-point offset of the
  // rectification does not count as disparity.
  const double dcx = g.cx_left_px - g.cx_right_px;
  std::vector<cv::Point2d> lp, rp;
  lp.reserve(mr.matches.size());
  rp.reserve(mr.matches.size());
  for (const Match& m : mr.matches) {
    const Keypoint& kl = r.left_features.keypoints[size_t(m.left)];
    const Keypoint& kr = r.right_features.keypoints[size_t(m.right)];
    lp.emplace_back(kl.x, kl.y);
    rp.emplace_back(kr.x + dcx, kr.y);
    StereoMatch s;
    s.left = {kl.x, kl.y};
    s.right = {kr.x, kr.y};
    s.distance = m.distance;
    s.left_keypoint = m.left;
    s.right_keypoint = m.right;
    r.matches.push_back(s);
  }

  t0 = std::chrono::steady_clock::now();
  RansacOptions ro = options.ransac;
  ro.model = RansacModel::Rectified;
  if (ro.max_disparity_px <= 0 && options.min_depth_m > 0) ro.max_disparity_px = g.focal_px * g.baseline_m / options.min_depth_m;
  if (lp.size() >= 2) r.ransac = ransac(lp, rp, ro);
  r.ransac_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < r.matches.size(); ++i) {
    StereoMatch& s = r.matches[i];
    s.inlier = r.ransac.success && i < r.ransac.inliers.size() && r.ransac.inliers[i];
    s.disparity_px = (s.left.x - s.right.x) - dcx;
    if (s.disparity_px > 0) {
      s.depth_m = g.focal_px * g.baseline_m / s.disparity_px;
      s.point_m = {(s.left.x - g.cx_left_px) * s.depth_m / g.focal_px, (s.left.y - g.cy_px) * s.depth_m / g.focal_px, s.depth_m};
    } else {
      s.depth_m = std::numeric_limits<double>::infinity();
      s.point_m = {nan, nan, nan};
    }
    if (s.inlier) ++r.inlier_count;
  }
  r.triangulate_ms = ms_since(t0);
  return r;
}

std::optional<RegionPosition> position_in_box(const std::vector<StereoMatch>& matches, const cv::Rect2d& box) {
  std::vector<const StereoMatch*> inside;
  for (const StereoMatch& m : matches)
    if (m.inlier && std::isfinite(m.depth_m) && m.left.x >= box.x && m.left.x <= box.x + box.width && m.left.y >= box.y &&
        m.left.y <= box.y + box.height)
      inside.push_back(&m);
  return median_position(inside);
}

std::optional<RegionPosition> position_in_mask(const std::vector<StereoMatch>& matches, const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8UC1) throw Error("stereo positioning: the region mask must be a non-empty 8-bit single-channel image");
  std::vector<const StereoMatch*> inside;
  for (const StereoMatch& m : matches) {
    if (!m.inlier || !std::isfinite(m.depth_m)) continue;
    const int x = int(std::lround(m.left.x)), y = int(std::lround(m.left.y));
    if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uint8_t>(y, x)) inside.push_back(&m);
  }
  return median_position(inside);
}

double ErrorCdf::quantile(double q) const {
  if (sorted.empty()) return NAN;
  q = std::clamp(q, 0.0, 1.0);
  const size_t rank = size_t(std::ceil(q * double(sorted.size())));
  return sorted[rank == 0 ? 0 : rank - 1];
}

double ErrorCdf::fraction_within(double bound) const {
  if (sorted.empty()) return 0;
  return double(std::upper_bound(sorted.begin(), sorted.end(), bound) - sorted.begin()) / double(sorted.size());
}

ErrorCdf error_cdf(std::vector<double> errors) {
  ErrorCdf c;
  for (double& e : errors) {
    if (!std::isfinite(e)) throw Error("error CDF: a non-finite error value (count such matches as failures before the CDF)");
    e = std::abs(e);
  }
  std::sort(errors.begin(), errors.end());
  c.sorted = std::move(errors);
  c.median = c.quantile(0.5);
  c.p90 = c.quantile(0.9);
  c.p95 = c.quantile(0.95);
  c.max = c.sorted.empty() ? NAN : c.sorted.back();
  return c;
}

}  // namespace furrow::features
