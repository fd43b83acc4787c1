// Camera-LiDAR calibration on simulated scenes with exact truth: accuracy with 10 poses and
// 2 cm range noise for both targets, 1-sigma coverage over 30 seeds (sigma neither hidden nor
// inflated), and each failure case with its own message. The image side uses the exact corner
// projections plus Gaussian pixel noise (no rendering) so the 30-seed runs stay fast.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/calib/lidar_board_cloud.h"
#include "core/calib/lidar_image.h"
#include "core/calib/lidar_solver.h"
#include "core/synth/lidar_board_scene.h"
#include "core/util/error.h"
#include "tests/sanitizer.h"

namespace furrow::calib {
namespace {

// Under AddressSanitizer (CI's debug preset, -O0) a solve is ~30x slower, so that run exercises
// the coverage loop on 3 seeds and the release run checks the statistics (as uncertainty_test).
constexpr bool kSanitizer = furrow::test::kUnderSanitizer;
constexpr std::uint64_t kCoverageSeeds = kSanitizer ? 3 : 30;

LidarTarget target_of(const synth::LidarCalBoard& b) {
  return b.plain ? make_rectangle_target(b.plain_width_m, b.plain_height_m)
                 : make_chessboard_target(b.chessboard.cols, b.chessboard.rows, b.chessboard.square_size_m, b.chessboard.margin_m);
}

// Chessboard corners with 0.3 px noise; a plain board's corners with 0.2 px noise (clicked on a
// zoomed image, or refined), in a
// different order per pose (any start corner, either direction).
std::vector<LidarCalPoseInput> inputs(const synth::LidarCalScenes& s, const LidarTarget& target, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 31 + 7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<LidarCalPoseInput> out;
  for (const synth::LidarCalPose& p : s.poses) {
    LidarCalPoseInput in;
    in.name = "pose " + std::to_string(p.index);
    if (target.kind == LidarTargetKind::Chessboard) {
      std::vector<Eigen::Vector2d> px;
      for (const Eigen::Vector2d& c : p.corner_pixels) px.push_back(c + 0.3 * Eigen::Vector2d(g(rng), g(rng)));
      in.image = board_pose_from_points(s.options.camera, target.chessboard_corners(), px);
    } else {
      std::array<Eigen::Vector2d, 4> clicks;
      const int start = static_cast<int>(rng() % 4), step = rng() % 2 ? 1 : 3;
      for (int k = 0; k < 4; ++k)
        clicks[static_cast<size_t>(k)] = p.outline_pixels[static_cast<size_t>((start + k * step) % 4)] + 0.2 * Eigen::Vector2d(g(rng), g(rng));
      in.image = board_pose_from_clicks(s.options.camera, target, clicks);
    }
    in.lidar = detect_lidar_board(p.scan.cloud, target);
    out.push_back(std::move(in));
  }
  return out;
}

camera::Intrinsics no_sigma() {
  camera::Intrinsics s;
  s.fx = s.fy = s.cx = s.cy = NAN;
  s.dist.fill(NAN);
  return s;
}

// Error of the estimate as [rotation vector of est * truth^-1 (rad); translation (m)].
Eigen::Matrix<double, 6, 1> error_of(const LidarCalResult& r, const camera::Pose& truth) {
  Eigen::Matrix<double, 6, 1> e;
  const Eigen::AngleAxisd aa(r.camera_from_lidar.rotation * truth.rotation.transpose());
  e.head<3>() = aa.axis() * aa.angle();
  e.tail<3>() = r.camera_from_lidar.translation - truth.translation;
  return e;
}

void expect_accurate(bool plain, std::uint64_t seed) {
  synth::LidarCalSceneOptions o;
  o.board.plain = plain;
  o.seed = seed;
  o.poses = 10;
  o.lidar.range_noise_sigma_m = 0.02;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  const LidarTarget t = target_of(o.board);
  const LidarCalResult r = calibrate_camera_lidar(o.camera, no_sigma(), t, inputs(s, t, seed), LidarCalOptions{});
  EXPECT_EQ(r.poses_used, 10);
  EXPECT_LT(r.camera_from_lidar.rotation_angle_deg_to(s.camera_from_lidar), 0.2);
  EXPECT_LT((r.camera_from_lidar.translation - s.camera_from_lidar.translation).norm(), 0.01);
  for (const std::string& w : r.warnings) EXPECT_NE(w.find("fewer than 7 rings"), std::string::npos) << w;
  for (const LidarPoseReport& p : r.poses) {
    EXPECT_LT(p.normal_angle_deg, 1.5) << p.name;
    EXPECT_LT(p.centroid_distance_m, 0.01) << p.name;
    EXPECT_LT(p.loo_rotation_deg, 0.2) << p.name;
  }
}

TEST(LidarSolver, ChessboardTenPosesTwoCentimetreNoise) { expect_accurate(false, 11); }
TEST(LidarSolver, PlainBoardTenPosesTwoCentimetreNoise) { expect_accurate(true, 12); }

synth::LidarCalScenes scenes(bool plain, std::uint64_t seed, synth::LidarCalFailure failure = synth::LidarCalFailure::None) {
  synth::LidarCalSceneOptions o;
  o.board.plain = plain;
  o.seed = seed;
  o.failure = failure;
  return synth::simulate_lidar_cal(o);
}

LidarCalResult solve(const synth::LidarCalScenes& s, std::uint64_t seed, LidarCalOptions opt = {}) {
  const LidarTarget t = target_of(s.options.board);
  return calibrate_camera_lidar(s.options.camera, no_sigma(), t, inputs(s, t, seed), opt);
}

// Over 30 seeds each of the six parameters' errors falls within its 1-sigma in 15..26 runs
// (68 % of 30 = 20.5) and within 3-sigma in 27 or more.
void expect_coverage(bool plain) {
  std::array<int, 6> in1{}, in3{};
  LidarCalOptions opt;
  opt.leave_one_out = false;
  for (std::uint64_t seed = 100; seed < 100 + kCoverageSeeds; ++seed) {
    const synth::LidarCalScenes s = scenes(plain, seed);
    const LidarCalResult r = solve(s, seed, opt);
    const Eigen::Matrix<double, 6, 1> e = error_of(r, s.camera_from_lidar);
    for (int k = 0; k < 6; ++k) {
      in1[static_cast<size_t>(k)] += std::abs(e(k)) <= r.sigma(k);
      in3[static_cast<size_t>(k)] += std::abs(e(k)) <= 3 * r.sigma(k);
    }
  }
  if (kSanitizer) {
    for (size_t k = 0; k < 6; ++k) EXPECT_GE(in3[k], 2) << "parameter " << k;
    return;
  }
  for (size_t k = 0; k < 6; ++k) {
    EXPECT_GE(in1[k], 15) << "parameter " << k;
    EXPECT_LE(in1[k], 26) << "parameter " << k;
    EXPECT_GE(in3[k], 27) << "parameter " << k;
  }
  std::string counts;
  for (size_t k = 0; k < 6; ++k) counts += std::to_string(in1[k]) + "/" + std::to_string(in3[k]) + " ";
  ::testing::Test::RecordProperty("coverage_1sigma_3sigma", counts);
  std::printf("coverage %s (1-sigma/3-sigma of 30, rx ry rz tx ty tz): %s\n", plain ? "rect" : "chessboard", counts.c_str());
}

// A measuring run, not a check (disabled; run it by name): per-seed rotation and translation
// error and the solve's own 1-sigma for both targets from seed 100 on, how many are within 0.2
// degree and 1 cm, and per axis the mean signed error (a bias) and the 1-sigma coverage.
//   build/release/tests/furrow_core_tests --gtest_also_run_disabled_tests
//     --gtest_filter='LidarSolver.DISABLED_AccuracyOverSeeds'  (one command line)
// FURROW_LIDAR_SEEDS=N runs N seeds (default 30, the coverage seeds 100-129).
TEST(LidarSolver, DISABLED_AccuracyOverSeeds) {
  LidarCalOptions opt;
  opt.leave_one_out = false;
  const char* env = std::getenv("FURROW_LIDAR_SEEDS");
  const int seeds = env ? std::clamp(std::atoi(env), 1, 1000) : 30;
  for (const bool plain : {false, true}) {
    int rot_ok = 0, trans_ok = 0;
    Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
    std::array<int, 6> in1{};
    double rot_max = 0, trans_max = 0;
    for (std::uint64_t seed = 100; seed < 100 + static_cast<std::uint64_t>(seeds); ++seed) {
      const synth::LidarCalScenes s = scenes(plain, seed);
      const LidarCalResult r = solve(s, seed, opt);
      const double rot = r.camera_from_lidar.rotation_angle_deg_to(s.camera_from_lidar);
      const double dt = (r.camera_from_lidar.translation - s.camera_from_lidar.translation).norm();
      rot_ok += rot <= 0.2, trans_ok += dt <= 0.01;
      rot_max = std::max(rot_max, rot), trans_max = std::max(trans_max, dt);
      const Eigen::Matrix<double, 6, 1> e = error_of(r, s.camera_from_lidar);
      sum += e;
      std::printf("%s seed %3d: rotation %.3f deg (sigma %.3f)  translation %.2f cm (sigma %.2f)  per axis e/sigma rx ry rz tx ty tz:",
                  plain ? "rect " : "chess", static_cast<int>(seed), rot, r.sigma.head<3>().norm() * 180 / M_PI, dt * 100,
                  r.sigma.tail<3>().norm() * 100);
      for (int k = 0; k < 6; ++k) {
        std::printf(" %.3f/%.3f", e(k) * (k < 3 ? 180 / M_PI : 100), r.sigma(k) * (k < 3 ? 180 / M_PI : 100));
        in1[static_cast<size_t>(k)] += std::abs(e(k)) <= r.sigma(k);
      }
      std::printf("\n");
    }
    std::printf("%s: within 0.2 deg %d/%d, within 1 cm %d/%d (worst %.3f deg, %.2f cm)\n", plain ? "rect" : "chessboard", rot_ok, seeds,
                trans_ok, seeds, rot_max, trans_max * 100);
    std::printf("  mean error (deg, cm) and 1-sigma coverage per axis rx ry rz tx ty tz:");
    for (int k = 0; k < 6; ++k)
      std::printf(" %.3f %d/%d", sum(k) / seeds * (k < 3 ? 180 / M_PI : 100), in1[static_cast<size_t>(k)], seeds);
    std::printf("\n");
  }
}

TEST(LidarSolver, ChessboardSigmaCoversTheTruth) { expect_coverage(false); }
TEST(LidarSolver, PlainBoardSigmaCoversTheTruth) { expect_coverage(true); }

TEST(LidarSolver, WarnsWhenAllBoardsAreParallel) {
  const synth::LidarCalScenes s = scenes(false, 21, synth::LidarCalFailure::ParallelBoards);
  const LidarCalResult r = solve(s, 21);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("the boards are nearly parallel") != std::string::npos;
  EXPECT_TRUE(warned);
  // Parallel, level boards leave the translation within their plane to the edges, and the
  // height to the ring gaps alone (seed 21: ty 1-sigma 11 cm); the turned, tilted and rolled
  // boards of seed 11 pin it (0.3 cm).
  const LidarCalResult good = solve(scenes(false, 11), 11);
  EXPECT_GT(r.translation_sigma_m, 5 * good.translation_sigma_m);
  EXPECT_GT(r.sigma(4), 10 * good.sigma(4));
}

TEST(LidarSolver, LidarUpsideDownIsSolvedAndSaid) {
  const synth::LidarCalScenes s = scenes(false, 22, synth::LidarCalFailure::UpsideDown);
  const LidarCalResult r = solve(s, 22);
  // Solved, not flipped or mirrored (that would be degrees off); how close one draw comes is
  // what the 30-seed tests above measure.
  EXPECT_LT(r.camera_from_lidar.rotation_angle_deg_to(s.camera_from_lidar), 0.3);
  EXPECT_LT((r.camera_from_lidar.translation - s.camera_from_lidar.translation).norm(), 0.015);
  const Eigen::Matrix<double, 6, 1> e = error_of(r, s.camera_from_lidar);
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(e(k)), 3 * r.sigma(k)) << k;
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("mounted upside down") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(LidarSolver, ClutterAndWallBehindTheBoard) {
  const synth::LidarCalScenes s = scenes(false, 23, synth::LidarCalFailure::ClutterAndWall);
  const LidarCalResult r = solve(s, 23);
  EXPECT_EQ(r.poses_used, 10);
  EXPECT_LT(r.camera_from_lidar.rotation_angle_deg_to(s.camera_from_lidar), 0.2);
  EXPECT_LT((r.camera_from_lidar.translation - s.camera_from_lidar.translation).norm(), 0.01);
}

TEST(LidarSolver, FewRingsWarnsAndGivesALargerSigma) {
  const synth::LidarCalScenes s = scenes(false, 24, synth::LidarCalFailure::FewRings);
  const LidarCalResult r = solve(s, 24);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("fewer than 7 rings on the board") != std::string::npos;
  EXPECT_TRUE(warned);
  const Eigen::Matrix<double, 6, 1> e = error_of(r, s.camera_from_lidar);
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(e(k)), 4 * r.sigma(k)) << k;
}

TEST(LidarSolver, WrongBoardSizeRefusesEveryPose) {
  const synth::LidarCalScenes s = scenes(false, 25);
  // 80 mm squares entered for the 100 mm board, margin left out: 0.72 x 0.48 m for 1.0 x 0.7 m.
  const LidarTarget wrong = make_chessboard_target(8, 5, 0.08, 0.0);
  try {
    calibrate_camera_lidar(s.options.camera, no_sigma(), wrong, inputs(s, wrong, 25), LidarCalOptions{});
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("usable in only 0 of 10 poses"), std::string::npos) << m;
    EXPECT_NE(m.find("but the target is 0.72 x 0.48 m"), std::string::npos) << m;
  }
}

TEST(LidarSolver, EstimatesARangeOffset) {
  synth::LidarCalSceneOptions o;
  o.seed = 26;
  o.lidar.range_offset_m = 0.05;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  LidarCalOptions opt;
  opt.estimate_range_offset = true;
  opt.leave_one_out = false;
  const LidarCalResult r = solve(s, 26, opt);
  EXPECT_LT(std::abs(r.range_offset_m - 0.05), 0.015) << r.range_offset_m << " +- " << r.range_offset_sigma_m;
  EXPECT_LT(r.range_offset_sigma_m, 0.02);
  EXPECT_LT((r.camera_from_lidar.translation - s.camera_from_lidar.translation).norm(), 0.02);
}

TEST(LidarSolver, IntrinsicsUncertaintyWidensSigma) {
  const synth::LidarCalScenes s = scenes(false, 27);
  const LidarTarget t = target_of(s.options.board);
  const auto in = inputs(s, t, 27);
  LidarCalOptions opt;
  opt.leave_one_out = false;
  const LidarCalResult exact = calibrate_camera_lidar(s.options.camera, no_sigma(), t, in, opt);
  camera::Intrinsics sig = no_sigma();
  sig.fx = sig.fy = 5.0;  // a 0.5 % focal length uncertainty: the board depth, hence tz, follows it
  sig.cx = sig.cy = 3.0;
  const LidarCalResult carried = calibrate_camera_lidar(s.options.camera, sig, t, in, opt);
  EXPECT_TRUE(carried.intrinsics_uncertainty_used);
  EXPECT_FALSE(exact.intrinsics_uncertainty_used);
  EXPECT_GT(carried.translation_sigma_m, 1.2 * exact.translation_sigma_m);
}

}  // namespace
}  // namespace furrow::calib
