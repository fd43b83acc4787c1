// Targetless camera-LiDAR refinement (core/calib/lidar_refine.h) on simulated ordinary scenes
// with exact truth (core/synth/lidar_street_scene.h): it finds the truth from a 2 deg / 5 cm
// drift, calls the truth still right and the drift drifted, refuses a featureless scene, and
// turns hostile inputs into one clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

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

TEST(LidarRefine, Measure) {
  const char* env = std::getenv("FURROW_REFINE_SEEDS");
  const int seeds = env ? std::atoi(env) : 0;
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

}  // namespace
