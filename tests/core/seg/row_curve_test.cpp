// The common curve of parallel rows, on plant cells drawn along known parabolas: the bend, the
// tangent at the camera and every row's offset must come back from a seed that is off in all three.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/row_curve.h"

namespace furrow::seg {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Rows s = a_k + c t^2 in the frame turned psi from the robot frame (the tangent at t = 0 is the
// frame's t axis), their plants a 1 cm grid of cells weighted by a Gaussian 5 cm across the row;
// only cells where seen(X, Y), as the image shows the floor.
struct Field {
  double psi = 4 * kDeg, c = 0.015;
  std::vector<double> a{-1.2, -0.55, 0.1, 0.75, 1.4};
  double near_m = 0.9, far_m = 12.9;
};

template <typename Seen>
std::vector<FloorPlant> plants_of(const Field& f, const Seen& seen) {
  std::vector<FloorPlant> out;
  const double cp = std::cos(f.psi), sp = std::sin(f.psi);
  for (double X = -4; X <= 4; X += 0.01)
    for (double Y = f.near_m; Y <= f.far_m; Y += 0.01) {
      if (!seen(X, Y)) continue;
      const double s = X * cp + Y * sp, t = -X * sp + Y * cp;
      for (const double a : f.a) {
        const double d = s - (a + f.c * t * t);
        if (std::abs(d) < 0.15) out.push_back({static_cast<float>(X), static_cast<float>(Y),
                                               static_cast<float>(std::exp(-0.5 * d * d / (0.05 * 0.05)))});
      }
    }
  return out;
}

// The true rows as a near-floor fit would leave them: in a frame turned 1.5 degrees off, the bend
// 15 % short (as measured on the near floor), every offset 1.5 cm off.
std::vector<CropRow> seed_rows(const Field& f, double& seed_psi) {
  seed_psi = f.psi + 1.5 * kDeg;
  const double d = seed_psi - f.psi, cd = std::cos(d), sd = std::sin(d);  // turned by d: (s, t) -> (s cos + t sin, -s sin + t cos)
  std::vector<CropRow> rows;
  for (const double a : f.a) {
    // Sample the true row, turn it into the seed frame, fit s = a + b t + c t^2 there.
    cv::Mat A(0, 3, CV_64F), rhs(0, 1, CV_64F);
    for (double t = 1; t <= 6; t += 0.25) {
      const double s = a + f.c * t * t;
      const double s1 = s * cd + t * sd, t1 = -s * sd + t * cd;
      A.push_back(cv::Mat(cv::Matx13d(1, t1, t1 * t1)));
      rhs.push_back(s1);
    }
    cv::Mat x;
    cv::solve(A, rhs, x, cv::DECOMP_SVD);
    CropRow r;
    r.a = x.at<double>(0) + 0.015;
    r.b = x.at<double>(1);
    r.c = 0.85 * x.at<double>(2);
    rows.push_back(r);
  }
  return rows;
}

void expect_recovered(const Field& f, const CommonCurveResult& r, double tol_a_m) {
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.rows.size(), f.a.size());
  // The frame is the rows' tangent at t = 0: the truth's, so the common slope there is ~0.
  EXPECT_NEAR(r.psi_rad / kDeg, f.psi / kDeg, 0.03);
  for (size_t k = 0; k < f.a.size(); ++k) {
    EXPECT_NEAR(r.rows[k].c, f.c, 0.01 * f.c) << "row " << k;
    EXPECT_NEAR(r.rows[k].a, f.a[k], tol_a_m) << "row " << k;
    EXPECT_NEAR(std::atan(r.rows[k].b) / kDeg, 0.0, 0.03) << "row " << k;
  }
}

CommonCurveOptions options_for(const Field& f) {
  CommonCurveOptions o;
  o.spacing_m = 0.65;
  o.near_m = f.near_m;
  o.far_m = f.far_m;
  return o;
}

}  // namespace

TEST(RowCurve, RecoversTheBendAndTheTangentAtTheCameraFromAShortSeed) {
  const Field f;
  const auto seen = [&](double X, double Y) { return Y >= f.near_m && Y <= f.far_m && std::abs(X) <= 3.5; };
  double seed_psi = 0;
  const std::vector<CropRow> seed = seed_rows(f, seed_psi);
  const CommonCurveResult r = fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, options_for(f));
  expect_recovered(f, r, 0.002);
  EXPECT_GE(r.passes, 2);  // the frame was turned at least once
}

// The view's edge runs down the middle of the outer right row near the camera, as an image's
// side can: there only the row's inner half is seen. Its cells count only where its whole window
// is seen, so the row is not pulled inside the view, nor the other rows with it (with the cut
// cells counted, measured by dropping the window check: that row 1.8 cm off, every other row
// 0.8 cm and the heading 0.12 degrees).
TEST(RowCurve, ARowTheViewCutsIsNotPulledInsideIt) {
  const Field f;
  const double cp = std::cos(f.psi), sp = std::sin(f.psi);
  const auto seen = [&](double X, double Y) {
    const double s = X * cp + Y * sp, t = -X * sp + Y * cp;
    const bool cut = t < 5 && s > f.a.back() + f.c * t * t;
    return Y >= f.near_m && Y <= f.far_m && std::abs(X) <= 3.5 && !cut;
  };
  double seed_psi = 0;
  const std::vector<CropRow> seed = seed_rows(f, seed_psi);
  const CommonCurveResult r = fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, options_for(f));
  expect_recovered(f, r, 0.002);
}

TEST(RowCurve, WithoutTheBendStraightRowsComeBackStraight) {
  Field f;
  f.c = 0;
  const auto seen = [&](double X, double Y) { return Y >= f.near_m && Y <= f.far_m && std::abs(X) <= 3.5; };
  double seed_psi = 0;
  std::vector<CropRow> seed = seed_rows(f, seed_psi);
  for (CropRow& row : seed) row.c = 0.002;  // a bend fitted to noise
  CommonCurveOptions o = options_for(f);
  o.bend = false;
  const CommonCurveResult r = fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, o);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.psi_rad / kDeg, f.psi / kDeg, 0.03);
  for (size_t k = 0; k < f.a.size(); ++k) {
    EXPECT_EQ(r.rows[k].c, 0.0);
    EXPECT_NEAR(r.rows[k].a, f.a[k], 0.002) << "row " << k;
  }
}

TEST(RowCurve, SameResultOnOneThreadAsOnMany) {
  const Field f;
  const auto seen = [&](double X, double Y) { return Y >= f.near_m && Y <= f.far_m && std::abs(X) <= 3.5; };
  double seed_psi = 0;
  const std::vector<CropRow> seed = seed_rows(f, seed_psi);
  const std::vector<FloorPlant> plants = plants_of(f, seen);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(4);  // more than one, whatever the machine
  const CommonCurveResult many = fit_common_curve(plants, seed, seed_psi, seen, options_for(f));
  cv::setNumThreads(1);
  const CommonCurveResult one = fit_common_curve(plants, seed, seed_psi, seen, options_for(f));
  cv::setNumThreads(threads);
  ASSERT_TRUE(many.ok && one.ok);
  EXPECT_EQ(many.psi_rad, one.psi_rad);
  for (size_t k = 0; k < seed.size(); ++k) {
    EXPECT_EQ(many.rows[k].a, one.rows[k].a);
    EXPECT_EQ(many.rows[k].b, one.rows[k].b);
    EXPECT_EQ(many.rows[k].c, one.rows[k].c);
  }
}

TEST(RowCurve, FewerThanTwoRowsWithCellsLeaveTheSeedAsItWas) {
  const Field f;
  const auto seen = [&](double X, double Y) { return Y >= f.near_m && Y <= f.far_m && std::abs(X) <= 3.5; };
  double seed_psi = 0;
  const std::vector<CropRow> seed = seed_rows(f, seed_psi);
  // One row only, or no cells at all.
  const CommonCurveResult lone = fit_common_curve(plants_of(f, seen), {seed[0]}, seed_psi, seen, options_for(f));
  EXPECT_FALSE(lone.ok);
  EXPECT_EQ(lone.psi_rad, seed_psi);
  const CommonCurveResult empty = fit_common_curve({}, seed, seed_psi, seen, options_for(f));
  EXPECT_FALSE(empty.ok);
  ASSERT_EQ(empty.rows.size(), seed.size());
  EXPECT_EQ(empty.rows[2].a, seed[2].a);
  // Cells for one row only, and a second row where there are none: no common curve.
  Field one = f;
  one.a = {0.1};
  CropRow nowhere = seed[2];
  nowhere.a += 3.0;
  const CommonCurveResult single =
      fit_common_curve(plants_of(one, seen), {seed[2], nowhere}, seed_psi, seen, options_for(f));
  EXPECT_FALSE(single.ok);
  // Options that are no floor, or a window check that would be a huge allocation.
  for (const auto& broken : {std::pair<double, double>{f.near_m, f.near_m}, {std::nan(""), f.far_m}, {f.near_m, 1e12}}) {
    CommonCurveOptions o = options_for(f);
    o.near_m = broken.first;
    o.far_m = broken.second;
    EXPECT_FALSE(fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, o).ok) << broken.first << " " << broken.second;
  }
  CommonCurveOptions tiny = options_for(f);
  tiny.check_step_m = 1e-12;
  EXPECT_FALSE(fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, tiny).ok);
  CommonCurveOptions no_kernel = options_for(f);
  no_kernel.kernel = 0;
  EXPECT_FALSE(fit_common_curve(plants_of(f, seen), seed, seed_psi, seen, no_kernel).ok);
  // Cells that are no numbers, or far beyond the floor ahead, are left out rather than poisoning
  // the fit; one far across would make the window check too long: refused, not allocated.
  std::vector<FloorPlant> poisoned = plants_of(f, seen);
  poisoned.push_back({std::nanf(""), 3.0f, 1.0f});
  poisoned.push_back({0.1f, 4.0f, std::nanf("")});
  poisoned.push_back({0.1f, 4.0e30f, 1.0f});
  expect_recovered(f, fit_common_curve(poisoned, seed, seed_psi, seen, options_for(f)), 0.002);
  poisoned.push_back({4.0e30f, 4.0f, 1.0f});
  EXPECT_FALSE(fit_common_curve(poisoned, seed, seed_psi, seen, options_for(f)).ok);
}

}  // namespace furrow::seg
