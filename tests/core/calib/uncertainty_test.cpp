// The reported 1-sigma tells the truth: coverage over simulated seeds with known truth (mono,
// joint stereo, robust loss with outliers), unobservable parameters in rank-deficient sets, and
// rectification of pairs with different resolutions and fisheye balance.
#include "core/calib/uncertainty.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "core/calib/stereo.h"
#include "tests/core/calib/synthetic_views.h"
#include "tests/sanitizer.h"

namespace furrow {
namespace {

const board::Chessboard kBoard{9, 6, 0.04};

// Under AddressSanitizer (CI's debug preset builds at -O0) a calibration runs ~30x slower than in
// release (measured: the 50-seed stereo loop 488 s vs 3.8 s on the shared box), so the sanitizer
// run exercises the same code on a few seeds and the release run checks the statistics.
constexpr bool kSanitizer = furrow::test::kUnderSanitizer;
constexpr unsigned kSeeds = kSanitizer ? 2 : 50;

// How often |estimate - truth| <= k sigma, per parameter. A non-finite sigma counts as a miss.
struct Coverage {
  std::vector<std::string> order;
  std::map<std::string, std::array<int, 3>> counts;  // runs, within 1 sigma, within 3 sigma

  void add(const std::string& name, double estimate, double truth, double sigma) {
    if (!counts.count(name)) order.push_back(name), counts[name] = {0, 0, 0};
    std::array<int, 3>& c = counts[name];
    const double err = std::abs(estimate - truth);
    ++c[0];
    if (std::isfinite(sigma) && err <= sigma) ++c[1];
    if (std::isfinite(sigma) && err <= 3 * sigma) ++c[2];
  }
  void add_intrinsics(const std::string& camera, const camera::Intrinsics& est, const camera::Intrinsics& sigma,
                      const camera::Intrinsics& truth, bool with_k3) {
    add(camera + " fx", est.fx, truth.fx, sigma.fx);
    add(camera + " fy", est.fy, truth.fy, sigma.fy);
    add(camera + " cx", est.cx, truth.cx, sigma.cx);
    add(camera + " cy", est.cy, truth.cy, sigma.cy);
    const char* names[] = {"k1", "k2", "p1", "p2", "k3"};
    for (size_t i = 0; i < (with_k3 ? 5u : 4u); ++i) add(camera + " " + names[i], est.dist[i], truth.dist[i], sigma.dist[i]);
  }
  double percent(const std::string& name, int which) const {
    const std::array<int, 3>& c = counts.at(name);
    return 100.0 * c[static_cast<size_t>(which)] / c[0];
  }
  // The bounds: 1 sigma holds the truth in 55-80 % of the runs, 3 sigma in >= 97 %.
  void expect_honest(const std::string& label) const {
    for (const std::string& n : order) {
      std::cout << label << " " << n << ": 1 sigma " << percent(n, 1) << " %, 3 sigma " << percent(n, 2) << " % of "
                << counts.at(n)[0] << "\n";
      if (counts.at(n)[0] < 50) continue;  // too few seeds for a percentage (sanitizer run)
      EXPECT_GE(percent(n, 1), 55.0) << label << " " << n;
      EXPECT_LE(percent(n, 1), 80.0) << label << " " << n;
      EXPECT_GE(percent(n, 2), 97.0) << label << " " << n;
    }
  }
};

double elapsed_s(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

TEST(Uncertainty, StereoAndMonoSigmasCoverTheTruthOverFiftySeeds) {
  const auto start = std::chrono::steady_clock::now();
  const camera::Intrinsics L = test::truth_pinhole(), R = test::truth_right_pinhole();
  Coverage mono, joint;
  calib::StereoOptions o;
  o.mono.reject_outlier_views = false;
  for (unsigned seed = 1000; seed < 1000 + kSeeds; ++seed) {
    const test::SyntheticStereo s = test::synthetic_stereo(L, R, kBoard, seed, 8, 0.2);
    const calib::StereoResult r = calib::calibrate_stereo(kBoard, {L.width, L.height}, {R.width, R.height}, s.pairs, o);
    ASSERT_EQ(r.pairs_used, 8);
    EXPECT_TRUE(r.unobservable.empty() && r.left.unobservable.empty() && r.right.unobservable.empty()) << seed;
    mono.add_intrinsics("left", r.left.intrinsics, r.left.intrinsics_sigma, L, true);
    mono.add_intrinsics("right", r.right.intrinsics, r.right.intrinsics_sigma, R, true);
    joint.add_intrinsics("left", r.left_intrinsics, r.left_sigma, L, true);
    joint.add_intrinsics("right", r.right_intrinsics, r.right_sigma, R, true);
    joint.add("baseline", r.baseline_m, cv::norm(s.T), r.baseline_sigma_m);
    cv::Vec3d d;  // error rotation: R_estimated = exp([d]x) R_true
    cv::Rodrigues(r.R * s.R.t(), d);
    for (int i = 0; i < 3; ++i) {
      joint.add("rotation " + std::string(1, "xyz"[i]), d[i], 0.0, r.rotation_sigma_rad[i]);
      joint.add("T " + std::string(1, "xyz"[i]), r.T[i], s.T[i], r.T_sigma_m[i]);
    }
  }
  mono.expect_honest("mono");
  joint.expect_honest("stereo");
  std::cout << kSeeds << " stereo calibrations in " << elapsed_s(start) << " s\n";
}


// y = c x + o_g + noise with one offset o_g per group, eliminated like a board pose: the
// variance of c has the closed form s^2 / sum (x - mean_g x)^2 (within-group regression).
struct LineResidual {
  LineResidual(double x, double y) : x(x), y(y) {}
  template <typename T>
  bool operator()(const T* c, const T* offset, T* r) const {
    r[0] = c[0] * T(x) + offset[0] - T(y);
    return true;
  }
  double x, y;
};

// y = (a + b) x + c + noise: a and b are inseparable, c is not.
struct SumResidual {
  SumResidual(double x, double y) : x(x), y(y) {}
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    r[0] = (a[0] + b[0]) * T(x) + c[0] - T(y);
    return true;
  }
  double x, y;
};

TEST(Uncertainty, LinearModelWithEliminatedOffsetsMatchesTheClosedForm) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.5);
  double c = 0;
  std::vector<double> offsets(4, 0.0);
  ceres::Problem problem;
  std::vector<std::vector<double>> xs(4), ys(4);
  for (size_t g = 0; g < 4; ++g)
    for (int i = 0; i < 10; ++i) {
      const double x = 0.3 * i + static_cast<double>(g), y = 2.0 * x + 5.0 * static_cast<double>(g) + noise(rng);
      xs[g].push_back(x), ys[g].push_back(y);
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LineResidual, 1, 1, 1>(new LineResidual(x, y)), nullptr, &c,
                               &offsets[g]);
    }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  // Closed form, computed here from the data (not by the code under test).
  double sxx = 0, ssr = 0;
  for (size_t g = 0; g < 4; ++g) {
    double mx = 0;
    for (size_t i = 0; i < xs[g].size(); ++i) mx += xs[g][i] / 10;
    for (size_t i = 0; i < xs[g].size(); ++i) sxx += (xs[g][i] - mx) * (xs[g][i] - mx);
  }
  for (size_t g = 0; g < 4; ++g)
    for (size_t i = 0; i < xs[g].size(); ++i) {
      const double r = c * xs[g][i] + offsets[g] - ys[g][i];
      ssr += r * r;
    }
  const double s2 = ssr / (40 - 1 - 4);
  const calib::Uncertainty u = calib::estimate_uncertainty(problem, {{&c, {"c"}}}, {&offsets[0], &offsets[1], &offsets[2], &offsets[3]});
  ASSERT_TRUE(u.computed);
  EXPECT_EQ(u.residual_count, 40);
  EXPECT_EQ(u.free_parameter_count, 5);
  EXPECT_NEAR(u.residual_variance_px2, s2, 1e-9 * s2);
  EXPECT_NEAR(u.sigma_of("c"), std::sqrt(s2 / sxx), 1e-9);
  EXPECT_TRUE(u.unobservable.empty());
}

TEST(Uncertainty, InseparableParametersAreUnobservableWithoutASigma) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0, 0.1);
  double a = 0.5, b = 0.5, c = 0;
  ceres::Problem problem;
  for (int i = 0; i < 30; ++i) {
    const double x = 0.1 * i, y = 3.0 * x - 1.0 + noise(rng);
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SumResidual, 1, 1, 1, 1>(new SumResidual(x, y)), nullptr, &a, &b, &c);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const calib::Uncertainty u = calib::estimate_uncertainty(problem, {{&a, {"a"}}, {&b, {"b"}}, {&c, {"c"}}}, {});
  ASSERT_TRUE(u.computed);
  EXPECT_TRUE(u.is_unobservable("a"));
  EXPECT_TRUE(u.is_unobservable("b"));
  EXPECT_FALSE(u.is_unobservable("c"));
  EXPECT_TRUE(std::isnan(u.sigma_of("a")));  // not a pseudo-inverse value
  EXPECT_TRUE(std::isnan(u.sigma_of("b")));
  // c is estimable: its sigma is that of the intercept of a straight-line fit (2 parameters).
  double mx = 0, sxx = 0, ssr = 0, sx2 = 0;
  for (int i = 0; i < 30; ++i) mx += 0.1 * i / 30;
  for (int i = 0; i < 30; ++i) sxx += (0.1 * i - mx) * (0.1 * i - mx), sx2 += 0.01 * i * i;
  std::mt19937_64 again(4);
  std::normal_distribution<double> same(0, 0.1);
  for (int i = 0; i < 30; ++i) {
    const double x = 0.1 * i, y = 3.0 * x - 1.0 + same(again);
    const double r = (a + b) * x + c - y;
    ssr += r * r;
  }
  const double s2 = ssr / (30 - 2);
  EXPECT_NEAR(u.sigma_of("c"), std::sqrt(s2 * sx2 / (30 * sxx)), 1e-6 * std::sqrt(s2));
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

std::string warning_with(const std::vector<std::string>& warnings, const std::string& word) {
  for (const std::string& w : warnings)
    if (w.find(word) != std::string::npos) return w;
  return {};
}

TEST(Uncertainty, FrontoParallelBoardsReportTheFocalLengthUnobservable) {
  const camera::Intrinsics truth = test::truth_pinhole();
  const auto views = test::synthetic_views(truth, kBoard, 12, 0.2, 41, /*max_tilt_deg=*/0);  // no tilt at all
  calib::MonoOptions o;
  o.reject_outlier_views = false;
  o.max_iterations = 30;  // the cost is flat along the focal length / distance ridge: no need to crawl along it
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views, o);
  EXPECT_TRUE(contains(r.unobservable, "fx"));
  EXPECT_TRUE(contains(r.unobservable, "fy"));
  std::cout << "fronto-parallel: fx +- " << r.parameters[0].sigma << ", sigma inflation " << r.parameters[0].sigma_inflation << "\n";
  EXPECT_FALSE(contains(r.unobservable, "cx"));
  EXPECT_FALSE(contains(r.unobservable, "cy"));
  for (const calib::Parameter& p : r.parameters) {
    EXPECT_EQ(p.observable, !contains(r.unobservable, p.name)) << p.name;
    EXPECT_FALSE(p.sigma == 0) << p.name << ": a zero sigma would claim perfect knowledge";
    if (p.name == "fx") {
      EXPECT_TRUE(std::isnan(p.sigma) || p.sigma > 0.01 * p.value) << p.sigma;
    }
  }
  const std::string w = warning_with(r.warnings, "not observable");
  EXPECT_NE(w.find("fx, fy"), std::string::npos) << w;
  EXPECT_NE(w.find("tilt the board"), std::string::npos) << w;
}

TEST(Uncertainty, BoardsOnlyInTheImageCentreReportK3Unobservable) {
  const camera::Intrinsics truth = test::truth_pinhole();
  const board::Chessboard small{9, 6, 0.012};  // about 190 x 120 px at 0.3 m
  const auto views = test::synthetic_views(truth, small, 20, 0.2, 41, 45, nullptr, /*spread=*/0.3);
  const calib::MonoResult r = calib::calibrate_mono(small, {640, 480}, views);
  EXPECT_LT(r.coverage.covered_fraction, 0.5);
  const std::vector<double> effect = calib::corner_effect(r.intrinsics, true);
  for (size_t i = 0; i < r.parameters.size(); ++i)
    std::cout << r.parameters[i].name << " +- " << r.parameters[i].sigma << ": moves the image corner by "
              << 100 * r.parameters[i].sigma * effect[i] << " % of the diagonal, sigma inflation " << r.parameters[i].sigma_inflation << "\n";
  EXPECT_TRUE(contains(r.unobservable, "k3"));
  EXPECT_FALSE(contains(r.unobservable, "fx"));
  EXPECT_FALSE(contains(r.unobservable, "cx"));
  const std::string w = warning_with(r.warnings, "not observable");
  EXPECT_NE(w.find("k3"), std::string::npos) << w;
  EXPECT_NE(w.find("image corners"), std::string::npos) << w;
  // The same camera with the board over the whole image: everything observable.
  const calib::MonoResult good = calib::calibrate_mono(kBoard, {640, 480}, test::synthetic_views(truth, kBoard, 20, 0.2, 41));
  EXPECT_TRUE(good.unobservable.empty()) << good.unobservable.front();
  const std::vector<double> good_effect = calib::corner_effect(good.intrinsics, true);
  double worst = 0, worst_inflation = 0;
  for (size_t i = 0; i < good.parameters.size(); ++i)
    worst = std::max(worst, good.parameters[i].sigma * good_effect[i]),
    worst_inflation = std::max(worst_inflation, good.parameters[i].sigma_inflation);
  std::cout << "whole image: largest corner effect " << 100 * worst << " % of the diagonal, largest sigma inflation "
            << worst_inflation << "\n";
  EXPECT_TRUE(warning_with(good.warnings, "not observable").empty());
}

// Huber loss: sandwich covariance. On clean data every weight is 1 and the sandwich must agree
// with the plain least-squares sigma (it estimates the same thing from the residuals directly).
TEST(Uncertainty, RobustSigmaAgreesWithPlainSigmaOnCleanData) {
  const camera::Intrinsics truth = test::truth_pinhole();
  double ratio_sum = 0;
  int ratios = 0;
  for (unsigned seed : {61u, 62u, 63u}) {
    if (kSanitizer && seed > 61) break;
    const auto views = test::synthetic_views(truth, kBoard, 15, 0.2, seed);
    calib::MonoOptions plain, robust;
    robust.robust_loss_px = 1.0;  // 5 noise sigmas: clean corners stay in the quadratic zone
    const calib::MonoResult a = calib::calibrate_mono(kBoard, {640, 480}, views, plain);
    const calib::MonoResult b = calib::calibrate_mono(kBoard, {640, 480}, views, robust);
    EXPECT_NE(a.uncertainty_method, b.uncertainty_method);
    ASSERT_EQ(a.parameters.size(), b.parameters.size());
    for (size_t i = 0; i < a.parameters.size(); ++i) {
      const double ratio = b.parameters[i].sigma / a.parameters[i].sigma;
      std::cout << "seed " << seed << " " << a.parameters[i].name << " plain " << a.parameters[i].sigma << " robust "
                << b.parameters[i].sigma << " ratio " << ratio << "\n";
      // The sandwich estimates the variance from the ~1600 residuals themselves: a sampling
      // spread of several % per parameter, so 15 % each, and 5 % on the mean over all.
      EXPECT_NEAR(ratio, 1.0, 0.15) << a.parameters[i].name;
      ratio_sum += ratio, ++ratios;
    }
  }
  std::cout << "robust / plain sigma on clean data: mean " << ratio_sum / ratios << " over " << ratios << "\n";
  EXPECT_NEAR(ratio_sum / ratios, 1.0, 0.05);
}

// A few gross outliers (wrong corners, 10-40 px off) under the Huber loss: the estimate stays
// near the truth and the sandwich sigma still covers it.
TEST(Uncertainty, RobustSigmaCoversTheTruthWithGrossOutliers) {
  const auto start = std::chrono::steady_clock::now();
  const camera::Intrinsics truth = test::truth_pinhole();
  Coverage robust;
  calib::MonoOptions o;
  o.robust_loss_px = 1.0;
  o.reject_outlier_views = false;
  for (unsigned seed = 2000; seed < 2000 + kSeeds; ++seed) {
    auto views = test::synthetic_views(truth, kBoard, 8, 0.2, seed);
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<size_t> pick_view(0, views.size() - 1), pick_corner(0, 53);
    std::uniform_real_distribution<double> size(10, 40), angle(0, 2 * M_PI);
    for (int k = 0; k < 6; ++k) {
      const double s = size(rng), a = angle(rng);
      views[pick_view(rng)].image_points[pick_corner(rng)] += cv::Point2f(static_cast<float>(s * std::cos(a)), static_cast<float>(s * std::sin(a)));
    }
    const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views, o);
    robust.add_intrinsics("huber", r.intrinsics, r.intrinsics_sigma, truth, true);
  }
  robust.expect_honest("robust, 6 outliers");
  std::cout << kSeeds << " robust mono calibrations in " << elapsed_s(start) << " s\n";
}

}  // namespace
}  // namespace furrow
