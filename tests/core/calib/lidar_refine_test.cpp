// Targetless camera-LiDAR refinement (core/calib/lidar_refine.h) on simulated ordinary scenes
// with exact truth (core/synth/lidar_street_scene.h): it finds the truth from a 2 deg / 5 cm
// drift, calls the truth still right and the drift drifted, refuses a featureless scene, and
// turns hostile inputs into one clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <atomic>
#include <cstdlib>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/calib/lidar_refine.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_street_scene.h"
#include "core/util/error.h"

namespace {

using furrow::calib::LidarRefineFrame;
using furrow::calib::LidarRefineResult;
using furrow::calib::RefineVerdict;
namespace synth = furrow::synth;

struct Simulated {
  furrow::camera::Intrinsics camera;
  furrow::camera::Pose truth;
  std::vector<LidarRefineFrame> frames;
};

// 640 x 360 keeps rendering and the ASan build fast; the camera's field of view is unchanged.
Simulated simulate(std::uint64_t seed, bool featureless = false, int frames = 2) {
  synth::LidarStreetOptions o;
  const char* w = std::getenv("FURROW_REFINE_W");
  const int width = w ? std::atoi(w) : 640;
  if (const char* f = std::getenv("FURROW_REFINE_FRAMES")) frames = std::atoi(f);
  o.camera = synth::resized(synth::default_camera(), width, width * 9 / 16);
  o.seed = seed;
  o.frames = frames;
  o.featureless = featureless;
  const synth::LidarStreetScenes s = synth::simulate_lidar_street(o);
  Simulated out{o.camera, s.camera_from_lidar, {}};
  for (size_t i = 0; i < s.frames.size(); ++i) out.frames.push_back({"frame " + std::to_string(i), s.frames[i].image, s.frames[i].scan.cloud});
  return out;
}

double translation_error_m(const furrow::camera::Pose& a, const furrow::camera::Pose& b) { return (a.translation - b.translation).norm(); }

// The measurement behind the bounds below (not run by default):
//   FURROW_REFINE_SEEDS=10 FURROW_REFINE_FRAMES=4 furrow_core_tests --gtest_also_run_disabled_tests
//     --gtest_filter='LidarRefine.DISABLED_MeasureOverSeeds'
// Over seeds 1-10 (4 frames, 640 x 360) from the truth and from 2 deg / 5 cm off, the refined
// extrinsic was within 0.27 deg and 1.99 cm of the truth (worst: seed 2), the drift check's
// fraction was 1.000 at the truth and 0.49-0.53 at 2 deg / 5 cm off, the peak contrast 0.24-0.29.
TEST(LidarRefine, DISABLED_MeasureOverSeeds) {
  const char* env = std::getenv("FURROW_REFINE_SEEDS");
  const int seeds = env ? std::atoi(env) : 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    const Simulated s = simulate(static_cast<std::uint64_t>(seed));
    for (double scale : {0.0, 1.0}) {
      const auto start = synth::perturb_extrinsic(s.truth, 2.0 * scale, 0.05 * scale);
      const LidarRefineResult r = furrow::calib::refine_camera_lidar(s.camera, start, s.frames);
      std::printf("seed %d start %.0f: verdict %s rot_err %.3f deg trans_err %.4f m fraction_given %.3f fraction_refined %.3f contrast %.3f score %.3f -> %.3f evals %d edges %d/%d\n",
                  seed, scale, to_string(r.verdict).c_str(), r.refined_camera_from_lidar.rotation_angle_deg_to(s.truth),
                  translation_error_m(r.refined_camera_from_lidar, s.truth), r.fraction_lower_given, r.fraction_lower_refined,
                  r.peak_contrast, r.score_given, r.score_refined, r.evaluations, r.frames[0].edge_points_in_view, r.frames[0].lidar_edge_points);
      const Eigen::Vector3d dr = (r.refined_camera_from_lidar * s.truth.inverse()).rotation_vector() * 57.2958;
      const Eigen::Vector3d dt = r.refined_camera_from_lidar.translation - s.truth.translation;
      std::printf("   drot cam [%.3f %.3f %.3f] deg dt [%.4f %.4f %.4f] m  score at truth %.4f\n", dr.x(), dr.y(), dr.z(), dt.x(), dt.y(), dt.z(),
                  furrow::calib::refine_camera_lidar(s.camera, s.truth, s.frames).score_given);
    }
  }
}

// Seed 2 is the worst of the ten measured: its bounds are the measured worst plus a margin for
// other compilers' floating point (0.27 -> 0.4 deg, 1.99 -> 2.5 cm).
TEST(LidarRefine, FindsTheTruthFromTwoDegreesFiveCmAndJudgesDrift) {
  const Simulated s = simulate(2, false, 4);
  const furrow::camera::Pose start = synth::perturb_extrinsic(s.truth, 2.0, 0.05);
  ASSERT_NEAR(start.rotation_angle_deg_to(s.truth), 2.0, 1e-9);
  ASSERT_NEAR(translation_error_m(start, s.truth), 0.05, 1e-12);
  const LidarRefineResult r = furrow::calib::refine_camera_lidar(s.camera, start, s.frames);
  EXPECT_EQ(r.verdict, RefineVerdict::Drifted) << r.reason;
  EXPECT_LT(r.fraction_lower_given, 0.8);
  EXPECT_LT(r.refined_camera_from_lidar.rotation_angle_deg_to(s.truth), 0.4);
  EXPECT_LT(translation_error_m(r.refined_camera_from_lidar, s.truth), 0.025);
  EXPECT_GT(r.score_refined, r.score_given + 0.2);
  EXPECT_NEAR(r.rotation_change_deg, start.rotation_angle_deg_to(r.refined_camera_from_lidar), 1e-6);
  ASSERT_EQ(r.frames.size(), 4u);
  for (const auto& f : r.frames) EXPECT_GT(f.edge_points_in_view, 100) << f.name;

  const LidarRefineResult t = furrow::calib::refine_camera_lidar(s.camera, s.truth, s.frames);
  EXPECT_EQ(t.verdict, RefineVerdict::StillRight) << t.reason;
  EXPECT_GE(t.fraction_lower_given, 0.95);
  EXPECT_LT(t.rotation_change_deg, 0.4);
  EXPECT_LT(t.translation_change_m, 0.025);
}

TEST(LidarRefine, FlatGroundIsNotEnoughStructure) {
  const Simulated s = simulate(3, true, 2);
  const furrow::camera::Pose start = synth::perturb_extrinsic(s.truth, 2.0, 0.05);
  const LidarRefineResult r = furrow::calib::refine_camera_lidar(s.camera, start, s.frames);
  EXPECT_EQ(r.verdict, RefineVerdict::Insufficient);
  EXPECT_NE(r.reason.find("lacks structure"), std::string::npos) << r.reason;
  EXPECT_EQ(r.refined_camera_from_lidar.matrix(), start.matrix());  // no answer rather than a wrong one
  EXPECT_EQ(r.rotation_change_deg, 0);
}

TEST(LidarRefine, ScanLinesWithoutTheRingFieldFindTheSameEdges) {
  const Simulated s = simulate(5, false, 1);
  furrow::cloud::PointCloud no_ring = s.frames[0].cloud, no_azimuth = s.frames[0].cloud;
  no_ring.has_ring = false;
  no_azimuth.has_azimuth = false;
  for (auto& p : no_ring.points) p.ring = 0;
  const auto with = furrow::calib::lidar_edge_points(s.frames[0].cloud);
  ASSERT_GT(with.size(), 100u);
  EXPECT_EQ(furrow::calib::lidar_edge_points(no_ring).size(), with.size());
  EXPECT_EQ(furrow::calib::lidar_edge_points(no_azimuth).size(), with.size());
}

// A cloud cropped to the camera's view must not turn the crop's borders into edges (they would
// pull the projection towards the image borders): every edge of the cropped cloud is one of the
// full cloud's.
TEST(LidarRefine, ACroppedCloudGetsNoEdgesAtTheCrop) {
  const Simulated s = simulate(5, false, 1);
  furrow::cloud::PointCloud cropped;
  for (const auto& p : s.frames[0].cloud.points)
    if (std::abs(std::remainder(p.azimuth_deg, 360.0f)) <= 30) cropped.points.push_back(p);
  ASSERT_GT(cropped.size(), 1000u);
  const auto full = furrow::calib::lidar_edge_points(s.frames[0].cloud);
  const auto part = furrow::calib::lidar_edge_points(cropped);
  ASSERT_GT(part.size(), 50u);
  size_t foreign = 0;
  for (const auto& e : part) {
    bool found = false;
    for (const auto& f : full) found = found || (f.x == e.x && f.y == e.y && f.z == e.z);
    foreign += !found;
  }
  EXPECT_EQ(foreign, 0u);
}

std::string error_of(const furrow::camera::Intrinsics& k, const furrow::camera::Pose& pose, const std::vector<LidarRefineFrame>& frames) {
  try {
    furrow::calib::refine_camera_lidar(k, pose, frames);
  } catch (const furrow::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(LidarRefine, HostileInputsGiveOneClearError) {
  const Simulated s = simulate(6, false, 1);
  // No overlap: the LiDAR turned round (its points all behind the camera).
  const furrow::camera::Pose turned(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitY()).toRotationMatrix() * s.truth.rotation,
                                    s.truth.translation);
  EXPECT_NE(error_of(s.camera, turned, s.frames).find("frame 0: none of the cloud's"), std::string::npos) << error_of(s.camera, turned, s.frames);
  std::vector<LidarRefineFrame> nan = s.frames;
  nan[0].cloud.points[10].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(error_of(s.camera, s.truth, nan).find("frame 0: the cloud has 1 points with NaN"), std::string::npos) << error_of(s.camera, s.truth, nan);
  std::vector<LidarRefineFrame> small = s.frames;
  cv::resize(s.frames[0].image, small[0].image, cv::Size(320, 180));
  EXPECT_NE(error_of(s.camera, s.truth, small).find("frame 0: the image is 320x180 but the intrinsics are for 640x360"), std::string::npos)
      << error_of(s.camera, s.truth, small);
  EXPECT_NE(error_of(s.camera, s.truth, {}).find("at least one image and cloud"), std::string::npos);
  furrow::calib::LidarRefineOptions bad;
  bad.edge_scales_px = {3, 10};
  EXPECT_THROW(furrow::calib::refine_camera_lidar(s.camera, s.truth, s.frames, bad), furrow::Error);
}

TEST(LidarRefine, CancelStopsTheSearch) {
  const Simulated s = simulate(7, false, 1);
  std::atomic<bool> cancel{false};
  double last = -1;
  const furrow::Progress progress([&](double f, const std::string&) {
    last = f;
    if (f >= 0.1) cancel = true;
  }, &cancel);
  EXPECT_THROW(furrow::calib::refine_camera_lidar(s.camera, s.truth, s.frames, {}, progress), furrow::Cancelled);
  EXPECT_GE(last, 0.1);
  EXPECT_LT(last, 0.8);
}

}  // namespace
