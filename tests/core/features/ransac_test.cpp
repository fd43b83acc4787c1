// Adaptive RANSAC on simulated match sets with a known inlier set: a homography cell per outlier
// ratio (30, 50, 70 %), a fundamental-matrix scene and a rectified pair; fixed seeds throughout.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>

#include "core/features/ransac.h"
#include "core/util/error.h"

namespace furrow::features {
namespace {

struct MatchSet {
  std::vector<cv::Point2d> left, right;
  std::vector<uint8_t> truth;  // 1 = inlier
};

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& p) {
  const cv::Vec3d q = H * cv::Vec3d(p.x, p.y, 1);
  return {q[0] / q[2], q[1] / q[2]};
}

const cv::Matx33d kTrueH(1.1 * std::cos(0.2), -1.1 * std::sin(0.2), 40, 1.1 * std::sin(0.2), 1.1 * std::cos(0.2), -25,
                         1e-4, -5e-5, 1);

// Outliers: right points uniform over the image, kept only when they miss the truth by more than
// 10 px, so the truth labels are unambiguous.
MatchSet homography_set(int n, double outlier_ratio, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0, 640), uy(0, 480);
  std::normal_distribution<double> noise(0, 0.5);
  MatchSet s;
  const int outliers = static_cast<int>(std::lround(n * outlier_ratio));
  for (int i = 0; i < n; ++i) {
    const cv::Point2d l(ux(rng), uy(rng));
    const cv::Point2d t = apply(kTrueH, l);
    cv::Point2d r;
    if (i < outliers) {
      do r = {ux(rng), uy(rng)};
      while (cv::norm(r - t) < 10);
    } else {
      r = t + cv::Point2d(noise(rng), noise(rng));
    }
    s.left.push_back(l);
    s.right.push_back(r);
    s.truth.push_back(i >= outliers);
  }
  return s;
}

double f1(const std::vector<uint8_t>& truth, const std::vector<uint8_t>& found) {
  int tp = 0, fp = 0, fn = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    tp += truth[i] && found[i];
    fp += !truth[i] && found[i];
    fn += truth[i] && !found[i];
  }
  return tp == 0 ? 0.0 : 2.0 * tp / (2.0 * tp + fp + fn);
}

void check_adaptive_cell(double outlier_ratio, uint64_t seed) {
  const MatchSet s = homography_set(300, outlier_ratio, seed);
  RansacOptions o;
  o.seed = seed;
  const RansacReport r = ransac(s.left, s.right, o);
  ASSERT_TRUE(r.success);
  const double score = f1(s.truth, r.inliers);
  // The loop stops at the first iteration where eq. 22 at the best sampled inlier ratio is met.
  const long long formula = ransac_iterations_needed(r.sampled_inlier_ratio, 4, o.confidence, o.max_iterations);
  const long long at_truth = ransac_iterations_needed(1 - outlier_ratio, 4, o.confidence, o.max_iterations);
  std::printf("outliers %.0f%%: F1 %.4f iterations %d formula(w_sampled=%.3f) %lld formula(w_true) %lld predicted(final w=%.3f) %lld\n",
              100 * outlier_ratio, score, r.iterations, r.sampled_inlier_ratio, formula, at_truth, r.inlier_ratio,
              r.predicted_iterations);
  EXPECT_GE(score, 0.95);
  EXPECT_EQ(r.iterations, std::max<long long>(formula, r.best_found_at));
  EXPECT_EQ(r.sample_size, 4);
  // With the local re-fit the ratio that stops the loop is close to the true one (measured: equal
  // at 30 and 50 %, 0.29 for 0.30 at 70 %), so the count is that of eq. 22 at the true ratio.
  EXPECT_GE(r.iterations, 0.9 * at_truth);
  EXPECT_LE(r.iterations, 1.25 * at_truth);
  EXPECT_NEAR(static_cast<double>(r.predicted_iterations), static_cast<double>(at_truth), 0.1 * at_truth);
  EXPECT_LT(cv::norm(apply(r.model, {320, 240}) - apply(kTrueH, {320, 240})), 0.5);
}

TEST(Ransac, IterationFormulaMatchesEquation22) {
  // k = log(1 - p) / log(1 - w^n): p 0.99, w 0.5, n 4 -> 71.4, rounded up.
  EXPECT_EQ(ransac_iterations_needed(0.5, 4, 0.99, 1000000), 72);
  EXPECT_EQ(ransac_iterations_needed(0.3, 4, 0.99, 1000000), 567);
  EXPECT_EQ(ransac_iterations_needed(1.0, 4, 0.99, 1000000), 1);
  EXPECT_EQ(ransac_iterations_needed(0.0, 4, 0.99, 5000), 5000);
}

TEST(Ransac, AdaptiveHomography30PercentOutliers) { check_adaptive_cell(0.3, 301); }
TEST(Ransac, AdaptiveHomography50PercentOutliers) { check_adaptive_cell(0.5, 502); }
TEST(Ransac, AdaptiveHomography70PercentOutliers) { check_adaptive_cell(0.7, 703); }

TEST(Ransac, FixedRunsExactlyNAndMagsacAgrees) {
  const MatchSet s = homography_set(200, 0.5, 9);
  RansacOptions o;
  o.mode = RansacMode::Fixed;
  o.fixed_iterations = 250;
  const RansacReport r = ransac(s.left, s.right, o);
  EXPECT_EQ(r.iterations, 250);
  EXPECT_GE(f1(s.truth, r.inliers), 0.95);
  o.mode = RansacMode::Magsac;
  const RansacReport m = ransac(s.left, s.right, o);
  ASSERT_TRUE(m.success);
  EXPECT_EQ(m.iterations, -1);  // OpenCV does not report USAC's count
  EXPECT_GE(f1(s.truth, m.inliers), 0.9);
}

TEST(Ransac, FundamentalOnATwoViewScene) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-2, 2), z(4, 10);
  const cv::Matx33d K(600, 0, 320, 0, 600, 240, 0, 0, 1);
  const cv::Vec3d rvec(0.02, -0.15, 0.01), t(-0.5, 0.05, 0.1);
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  MatchSet s;
  std::normal_distribution<double> noise(0, 0.4);
  std::uniform_real_distribution<double> ux(0, 640), uy(0, 480);
  for (int i = 0; i < 200; ++i) {
    const cv::Vec3d X(u(rng), u(rng), z(rng));
    const cv::Vec3d a = K * X, b = K * (R * X + t);
    s.left.push_back({a[0] / a[2], a[1] / a[2]});
    const bool outlier = i < 60;  // 30 %
    s.right.push_back(outlier ? cv::Point2d(ux(rng), uy(rng))
                              : cv::Point2d(b[0] / b[2] + noise(rng), b[1] / b[2] + noise(rng)));
    s.truth.push_back(!outlier);
  }
  RansacOptions o;
  o.model = RansacModel::Fundamental;
  o.threshold_px = 1.5;
  const RansacReport r = ransac(s.left, s.right, o);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.sample_size, 8);
  // A random right point lies within 1.5 px of its epipolar line with probability ~3 / 640, so
  // about one outlier in 200 slips in; F1 stays well above 0.95.
  EXPECT_GE(f1(s.truth, r.inliers), 0.95);
  EXPECT_EQ(r.iterations, std::max<long long>(ransac_iterations_needed(r.sampled_inlier_ratio, 8, o.confidence,
                                                                       o.max_iterations), r.best_found_at));
}

TEST(Ransac, RectifiedRowConstraint) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(100, 640), uy(0, 480), disp(5, 60);
  std::normal_distribution<double> noise(0, 0.3);
  MatchSet s;
  for (int i = 0; i < 300; ++i) {
    const cv::Point2d l(ux(rng), uy(rng));
    const int kind = i % 10;  // 0-2: row outliers, 3: negative disparity, 4: too near (> max disparity)
    cv::Point2d r(l.x - disp(rng), l.y + 0.8 + noise(rng));  // residual row offset 0.8 px
    if (kind <= 2) r.y = l.y + 0.8 + (uy(rng) > 240 ? 1 : -1) * (5 + uy(rng) / 10);
    if (kind == 3) r.x = l.x + 10;
    if (kind == 4) r.x = l.x - 90;
    s.left.push_back(l);
    s.right.push_back(r);
    s.truth.push_back(kind > 4);
  }
  RansacOptions o;
  o.model = RansacModel::Rectified;
  o.row_tolerance_px = 1.5;
  o.max_disparity_px = 70;  // f * b / Z_min
  const RansacReport r = ransac(s.left, s.right, o);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.sample_size, 1);
  EXPECT_NEAR(r.row_offset_px, 0.8, 0.1);
  EXPECT_EQ(f1(s.truth, r.inliers), 1.0);
  o.mode = RansacMode::Magsac;
  EXPECT_THROW(ransac(s.left, s.right, o), Error);
}

TEST(Ransac, RefusesBadInput) {
  RansacOptions o;
  EXPECT_THROW(ransac({{0, 0}}, {}, o), Error);
  EXPECT_THROW(ransac({{NAN, 0}}, {{0, 0}}, o), Error);
  const RansacReport few = ransac({{0, 0}, {1, 1}}, {{0, 0}, {1, 1}}, o);
  EXPECT_FALSE(few.success);
}

}  // namespace
}  // namespace furrow::features
