// Stereo positioning on scenes with known depth: the exact-disparity field scene (ground with
// crop rows plus an obstacle board) and the Middlebury Aloe pair with its ground-truth disparity.
#include "core/features/stereo_positioning.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/calibration_file.h"
#include "core/synth/stereo_field.h"
#include "core/util/error.h"

namespace furrow::features {
namespace {

RectifiedGeometry field_geometry(const synth::StereoField& f) {
  RectifiedGeometry g;
  g.focal_px = f.focal_px;
  g.baseline_m = f.baseline_m;
  g.cx_left_px = g.cx_right_px = f.principal_px.x;
  g.cy_px = f.principal_px.y;
  return g;
}

// Truth at a sub-pixel left position: bilinear in the disparity map, which on the ground varies
// by 0.12 px a row, so rounding to the nearest pixel would itself cost up to 0.06 px.
double truth_at(const cv::Mat& map, cv::Point2d p) {
  cv::Mat patch;
  cv::getRectSubPix(map, cv::Size(1, 1), cv::Point2f(p), patch, CV_32F);
  return patch.at<float>(0, 0);
}

TEST(StereoPositioning, FieldSceneDepthWithinBound) {
  const synth::StereoField field = synth::make_stereo_field({});
  StereoMatchOptions o;
  o.ransac.row_tolerance_px = 1.5;
  const StereoMatchResult r = match_rectified(field.left, field.right, field_geometry(field), o);
  ASSERT_TRUE(r.ransac.success);
  ASSERT_GE(r.inlier_count, 100);
  std::vector<double> disparity_errors, relative_depth_errors, signed_errors;
  for (const StereoMatch& m : r.matches) {
    if (!m.inlier) continue;
    const int x = std::clamp(int(std::lround(m.left.x)), 0, field.left.cols - 1), y = std::clamp(int(std::lround(m.left.y)), 0, field.left.rows - 1);
    // Only where the truth is smooth: not across the obstacle's outline or the horizon.
    if (field.disparity_px.at<float>(y, x) < 0.5 || field.obstacle_mask.at<uint8_t>(y, x) !=
        field.obstacle_mask.at<uint8_t>(std::min(y + 1, field.left.rows - 1), x))
      continue;
    const double d_true = truth_at(field.disparity_px, m.left);
    const double z_true = field.focal_px * field.baseline_m / d_true;
    signed_errors.push_back(m.disparity_px - d_true);
    disparity_errors.push_back(m.disparity_px - d_true);
    relative_depth_errors.push_back((m.depth_m - z_true) / z_true);
  }
  ASSERT_GE(disparity_errors.size(), 80u);
  const ErrorCdf disp = error_cdf(disparity_errors);
  const ErrorCdf depth = error_cdf(relative_depth_errors);
  // Measured (seed 1, SURF defaults): median |error| 0.23 px, 90.4 % within 1 px, relative depth
  // median 2.0 % (threshold 100 without the side-3 layer: 0.24 px, 91.6 %, 1.5 %). Bounds: median < 0.35 px, >= 88 % within 1 px, depth < 3 %;
  // a half-pixel bias in the disparity convention or a wrong principal point fails all three.
  EXPECT_LT(disp.median, 0.35);
  EXPECT_GE(disp.fraction_within(1.0), 0.88);
  std::sort(signed_errors.begin(), signed_errors.end());
  EXPECT_LT(std::abs(signed_errors[signed_errors.size() / 2]), 0.1);
  EXPECT_LT(depth.median, 0.03);
  RecordProperty("disparity_median_px", std::to_string(disp.median));
  RecordProperty("depth_rel_median", std::to_string(depth.median));
  std::printf("field: inliers=%d compared=%zu disp_median=%.3f px p90=%.3f within1px=%.3f depth_rel_median=%.4f\n",
              r.inlier_count, disparity_errors.size(), disp.median, disp.p90, disp.fraction_within(1.0), depth.median);
}

// The rectified model's near bound, 0 < d <= f b / Z_min, taken from min_depth_m: with the board
// at 2.5 m (d = 24 px) and Z_min = 3 m (bound 20 px) neither the board nor the ground below row
// 306 (d > 20 px) may be an inlier, whereas at the default Z_min = 0.3 m many are. The bound is on
// the disparity corrected for the principal points: a right image shifted 16 px left with
// cx_right 16 px smaller gives the same disparities and the same verdicts (16 px: a whole
// sample of every octave's grid, so SURF finds the same keypoints, moved).
TEST(StereoPositioning, MinimumDepthBoundsTheDisparityOfInliers) {
  synth::StereoFieldOptions fo;
  fo.obstacle_depth_m = 2.5;
  const synth::StereoField field = synth::make_stereo_field(fo);
  const RectifiedGeometry g = field_geometry(field);
  StereoMatchOptions o;
  o.ransac.row_tolerance_px = 1.5;
  const StereoMatchResult near = match_rectified(field.left, field.right, g, o);
  int beyond = 0;
  for (const StereoMatch& m : near.matches) beyond += m.inlier && m.disparity_px > 20.5;
  ASSERT_GT(beyond, 50) << "the scene must have inliers nearer than 3 m for the bound to matter";
  o.min_depth_m = 3.0;
  const double bound_px = field.focal_px * field.baseline_m / o.min_depth_m;  // 20 px
  const StereoMatchResult far = match_rectified(field.left, field.right, g, o);
  ASSERT_GE(far.inlier_count, 100);
  for (const StereoMatch& m : far.matches)
    if (m.inlier) {
      EXPECT_GT(m.disparity_px, 0);
      EXPECT_LE(m.disparity_px, bound_px + 1e-9);
      EXPECT_GE(m.depth_m, o.min_depth_m - 1e-9);
    }
  cv::Mat shifted;
  const cv::Matx23d left_by_16(1, 0, -16, 0, 1, 0);
  cv::warpAffine(field.right, shifted, cv::Mat(left_by_16), field.right.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  RectifiedGeometry gs = g;
  gs.cx_right_px -= 16;
  const StereoMatchResult offset = match_rectified(field.left, shifted, gs, o);
  int agree = 0, inliers = 0;
  for (const StereoMatch& m : offset.matches)
    if (m.inlier) {
      ++inliers;
      EXPECT_LE(m.disparity_px, bound_px + 1e-9);
      for (const StereoMatch& n : far.matches)
        if (n.inlier && n.left == m.left) {
          agree += std::abs(n.disparity_px - m.disparity_px) < 1e-3;
          break;
        }
    }
  ASSERT_GE(inliers, 100);
  // Every right keypoint moves by exactly 16 px, except near the borders.
  EXPECT_GE(agree, int(0.9 * inliers));
  // A bound on the uncorrected x_l - x_r would keep only d <= 4 px here: far fewer inliers.
  EXPECT_NEAR(inliers, far.inlier_count, 0.1 * far.inlier_count);
}

TEST(StereoPositioning, ObstaclePositionFromBox) {
  synth::StereoFieldOptions fo;
  fo.obstacle_depth_m = 3.5;
  const synth::StereoField field = synth::make_stereo_field(fo);
  const StereoMatchResult r = match_rectified(field.left, field.right, field_geometry(field), {});
  const auto pos = position_in_box(r.matches, cv::Rect2d(fo.obstacle_box));
  ASSERT_TRUE(pos.has_value());
  EXPECT_GE(pos->matches, 10);
  // Depth within 2 %; laterally and vertically the median of the matched texture points lies on
  // the board face (they are spread over it, so its centre is not the expected value).
  EXPECT_NEAR(pos->position_m[2], field.obstacle_centre_m[2], 0.02 * field.obstacle_centre_m[2]);
  const double z = fo.obstacle_depth_m, cx = field.principal_px.x, cy = field.principal_px.y;
  const cv::Rect& b = fo.obstacle_box;
  EXPECT_GT(pos->position_m[0], (b.x - cx) * z / field.focal_px);
  EXPECT_LT(pos->position_m[0], (b.x + b.width - cx) * z / field.focal_px);
  EXPECT_GT(pos->position_m[1], (b.y - cy) * z / field.focal_px);
  EXPECT_LT(pos->position_m[1], (b.y + b.height - cy) * z / field.focal_px);
  const auto by_mask = position_in_mask(r.matches, field.obstacle_mask);
  ASSERT_TRUE(by_mask.has_value());
  EXPECT_NEAR(by_mask->position_m[2], field.obstacle_centre_m[2], 0.02 * field.obstacle_centre_m[2]);
  std::printf("obstacle: matches=%d z=%.3f (true %.3f) x=%.3f (board centre %.3f)\n", pos->matches, pos->position_m[2],
              field.obstacle_centre_m[2], pos->position_m[0], field.obstacle_centre_m[0]);
}

TEST(StereoPositioning, EmptyBoxGivesNoPosition) {
  std::vector<StereoMatch> matches(1);
  matches[0].inlier = true;
  matches[0].left = {10, 10};
  matches[0].depth_m = 2;
  matches[0].point_m = {0, 0, 2};
  EXPECT_FALSE(position_in_box(matches, cv::Rect2d(100, 100, 5, 5)).has_value());
  EXPECT_TRUE(position_in_box(matches, cv::Rect2d(5, 5, 10, 10)).has_value());
}

TEST(StereoPositioning, ErrorCdfQuantilesAndRefusal) {
  const ErrorCdf c = error_cdf({-4, 1, 3, 2});
  EXPECT_EQ(c.sorted, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(c.median, 2);  // nearest rank: ceil(0.5 * 4) = 2nd
  EXPECT_DOUBLE_EQ(c.p90, 4);
  EXPECT_DOUBLE_EQ(c.max, 4);
  EXPECT_DOUBLE_EQ(c.fraction_within(2.5), 0.5);
  EXPECT_THROW(error_cdf({1, NAN}), Error);
  EXPECT_TRUE(std::isnan(error_cdf({}).median));
}

TEST(StereoPositioning, RigFromMonoRecordRefused) {
  io::CalibrationRecord record;
  record.stereo = false;
  EXPECT_THROW(stereo_rig_from_record(record), Error);
}

// Middlebury Aloe (Debian opencv-doc): aloeGT.png holds the left image's disparity in whole
// pixels at the full 1282x1110 size (0 = unknown), as OpenCV's disparity_filtering sample reads it.
TEST(StereoPositioning, AloeMatchesAgreeWithGroundTruthDisparity) {
  const std::filesystem::path dir = "/usr/share/doc/opencv-doc/examples/data";
  if (!std::filesystem::exists(dir / "aloeGT.png")) GTEST_SKIP() << "opencv-doc examples not installed";
  const cv::Mat left = cv::imread((dir / "aloeL.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread((dir / "aloeR.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat gt = cv::imread((dir / "aloeGT.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty() || right.empty() || gt.empty());
  ASSERT_EQ(gt.size(), left.size());
  RectifiedGeometry g;  // Aloe is rectified; f and b only scale depth, the test compares disparity
  g.focal_px = 1000;
  g.baseline_m = 0.16;
  g.cx_left_px = g.cx_right_px = left.cols / 2.0;
  g.cy_px = left.rows / 2.0;
  StereoMatchOptions o;
  o.detector.max_features = 3000;
  o.min_depth_m = 0;  // no upper disparity bound
  o.ransac.row_tolerance_px = 2.0;
  const StereoMatchResult r = match_rectified(left, right, g, o);
  ASSERT_TRUE(r.ransac.success);
  std::vector<double> errors;
  for (const StereoMatch& m : r.matches) {
    if (!m.inlier) continue;
    const int x = std::clamp(int(std::lround(m.left.x)), 0, gt.cols - 1), y = std::clamp(int(std::lround(m.left.y)), 0, gt.rows - 1);
    const double d_true = gt.at<uint8_t>(y, x);
    if (d_true == 0) continue;  // unknown in the truth
    errors.push_back(m.disparity_px - d_true);
  }
  ASSERT_GE(errors.size(), 200u);
  const ErrorCdf c = error_cdf(errors);
  const double within = c.fraction_within(1.0);
  std::printf("aloe: matches=%zu inliers=%d compared=%zu within1px=%.3f median=%.3f p90=%.3f\n", r.matches.size(),
              r.inlier_count, errors.size(), within, c.median, c.p90);
  // Whole-pixel truth: an exact match is up to 0.5 px off from quantisation alone.
  EXPECT_GE(within, 0.85);
  EXPECT_LT(c.median, 0.6);
}

}  // namespace
}  // namespace furrow::features

namespace furrow::features {
namespace {

// The optional per-iteration trace the Features panel plots: one entry per sample, best inlier
// count never decreasing, and the loop stops exactly when the iteration count reaches the
// prediction of the last entry (adaptive mode).
TEST(RansacTrace, OneEntryPerSampleAndStopsAtThePrediction) {
  std::vector<cv::Point2d> l, r;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 600);
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng), y = u(rng);
    l.emplace_back(x, y);
    if (i % 2) r.emplace_back(u(rng), u(rng));   // 50 % outliers
    else r.emplace_back(x - 20 - 0.05 * x, y);   // inliers: same row, positive disparity
  }
  RansacOptions o;
  o.model = RansacModel::Rectified;
  o.trace = true;
  const RansacReport rep = ransac(l, r, o);
  ASSERT_TRUE(rep.success);
  ASSERT_EQ(static_cast<int>(rep.trace.size()), rep.iterations);
  for (size_t k = 1; k < rep.trace.size(); ++k) EXPECT_GE(rep.trace[k].best_inliers, rep.trace[k - 1].best_inliers);
  EXPECT_GE(rep.iterations, rep.trace.back().needed_iterations);
  if (rep.trace.size() >= 2) {
    EXPECT_GT(rep.trace[rep.trace.size() - 2].needed_iterations, rep.iterations - 1);
  }
  RansacOptions off = o;
  off.trace = false;
  EXPECT_TRUE(ransac(l, r, off).trace.empty());
}

}  // namespace
}  // namespace furrow::features

namespace furrow::features {
namespace {

// A rig that is already rectified (identity rotation, no distortion): rectify_stereo keeps the
// focal length and baseline, and rectify_pair refuses images of another size than calibrated.
TEST(StereoPositioning, RectifyPairOfAnIdealRigKeepsGeometryAndRefusesWrongSizes) {
  io::CalibrationRecord rec;
  rec.stereo = true;
  const cv::Matx33d K(500, 0, 319.5, 0, 500, 239.5, 0, 0, 1);
  for (io::CameraRecord* c : {&rec.cam0, &rec.cam1})
    c->intrinsics = camera::Intrinsics::from_opencv(camera::Model::Pinhole, 640, 480, K, cv::Mat::zeros(1, 5, CV_64F));
  rec.T = cv::Vec3d(-0.12, 0, 0);
  const StereoRig rig = stereo_rig_from_record(rec);
  const RectifiedGeometry g = rectified_geometry(rig.rectification);
  EXPECT_NEAR(g.baseline_m, 0.12, 1e-9);
  EXPECT_NEAR(g.focal_px, 500, 500 * 0.05);  // alpha 0 may zoom slightly; an ideal rig needs none
  const cv::Mat img = cv::Mat(480, 640, CV_8U, cv::Scalar(128));
  const RectifiedPair p = rectify_pair(rig, img, img);
  EXPECT_EQ(p.left.size(), cv::Size(640, 480));
  EXPECT_THROW(rectify_pair(rig, cv::Mat(400, 640, CV_8U, cv::Scalar(0)), img), Error);
}

}  // namespace
}  // namespace furrow::features
