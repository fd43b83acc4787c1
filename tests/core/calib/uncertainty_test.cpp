// The reported 1-sigma tells the truth: coverage over simulated seeds with known truth (mono,
// joint stereo, robust loss with outliers), unobservable parameters in rank-deficient sets, and
// rectification of pairs with different resolutions and fisheye balance.
#include "core/calib/uncertainty.h"

#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "core/calib/stereo.h"
#include "tests/core/calib/synthetic_views.h"

namespace furrow {
namespace {

const board::Chessboard kBoard{9, 6, 0.04};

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
  for (unsigned seed = 1000; seed < 1050; ++seed) {
    const test::SyntheticStereo s = test::synthetic_stereo(L, R, kBoard, seed, 10, 0.2);
    const calib::StereoResult r = calib::calibrate_stereo(kBoard, {L.width, L.height}, {R.width, R.height}, s.pairs, o);
    ASSERT_EQ(r.pairs_used, 10);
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
  std::cout << "50 stereo calibrations in " << elapsed_s(start) << " s\n";
}

}  // namespace
}  // namespace furrow
