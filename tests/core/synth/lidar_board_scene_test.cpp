// Camera-LiDAR calibration scenes: the same seed gives the same clouds, board returns lie on the
// true board, corner pixels are the projection of the truth, and each failure case changes what
// it says (rings, normals, LiDAR orientation, range offset).
#include <gtest/gtest.h>

#include <cmath>

#include "core/synth/lidar_board_scene.h"

namespace furrow::synth {
namespace {

LidarCalSceneOptions opts(LidarCalFailure f, std::uint64_t seed) {
  LidarCalSceneOptions o;
  o.failure = f;
  o.seed = seed;
  o.poses = 4;
  return o;
}

TEST(LidarBoardScene, SameSeedSameCloudsOtherSeedOtherPoses) {
  const LidarCalScenes a = simulate_lidar_cal(opts(LidarCalFailure::None, 5)), b = simulate_lidar_cal(opts(LidarCalFailure::None, 5));
  const LidarCalScenes c = simulate_lidar_cal(opts(LidarCalFailure::None, 6));
  ASSERT_EQ(a.poses.size(), 4u);
  for (size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_EQ(a.poses[i].scan.cloud.size(), b.poses[i].scan.cloud.size());
    for (size_t k = 0; k < a.poses[i].scan.cloud.size(); ++k) ASSERT_EQ(a.poses[i].scan.cloud.points[k].x, b.poses[i].scan.cloud.points[k].x);
  }
  EXPECT_GT((a.poses[0].lidar_from_board.translation - c.poses[0].lidar_from_board.translation).norm(), 1e-3);
}

TEST(LidarBoardScene, BoardReturnsLieOnTheTrueBoardWithinTheNoise) {
  LidarCalSceneOptions o = opts(LidarCalFailure::None, 7);
  o.lidar.range_noise_sigma_m = 0;
  for (bool plain : {false, true}) {
    o.board.plain = plain;
    const LidarCalScenes s = simulate_lidar_cal(o);
    for (const LidarCalPose& p : s.poses) {
      EXPECT_GE(p.board_rings, 5);
      const camera::Pose board_from_lidar = p.lidar_from_board.inverse();
      for (size_t k = 0; k < p.scan.cloud.size(); ++k) {
        if (p.scan.primitive[k] != p.board_primitive) continue;
        const auto& q = p.scan.cloud.points[k];
        const Eigen::Vector3d b = board_from_lidar * Eigen::Vector3d(q.x, q.y, q.z);
        ASSERT_LT(std::abs(b.z()), 1e-4);  // float storage
        ASSERT_LE(std::abs(b.x()), o.board.width_m() / 2 + 1e-4);
        ASSERT_LE(std::abs(b.y()), o.board.height_m() / 2 + 1e-4);
      }
      // The camera truth is the LiDAR truth through camera_from_lidar, and the pixels its projection.
      const camera::Pose cb = s.camera_from_lidar * p.lidar_from_board;
      EXPECT_LT((cb.translation - p.camera_from_board.translation).norm(), 1e-12);
      const Eigen::Vector2d px = camera::project(o.camera, cb * o.board.outline()[2]);
      EXPECT_LT((px - p.outline_pixels[2]).norm(), 1e-9);
      EXPECT_EQ(p.corner_pixels.size(), plain ? 0u : 40u);
    }
  }
}

TEST(LidarBoardScene, FailureCases) {
  const LidarCalScenes few = simulate_lidar_cal(opts(LidarCalFailure::FewRings, 8));
  for (const LidarCalPose& p : few.poses) {
    EXPECT_GE(p.board_rings, 2);
    EXPECT_LE(p.board_rings, 4);
  }
  const LidarCalScenes par = simulate_lidar_cal(opts(LidarCalFailure::ParallelBoards, 8));
  for (const LidarCalPose& p : par.poses)
    EXPECT_NEAR(p.lidar_from_board.rotation.col(2).dot(par.poses[0].lidar_from_board.rotation.col(2)), 1.0, 1e-12);
  const LidarCalScenes up = simulate_lidar_cal(opts(LidarCalFailure::UpsideDown, 8));
  // The LiDAR's z axis points down in the camera (camera y is down).
  EXPECT_GT((up.camera_from_lidar.rotation * Eigen::Vector3d::UnitZ()).y(), 0.99);
  LidarCalSceneOptions off = opts(LidarCalFailure::None, 8);
  off.lidar.range_noise_sigma_m = 0;
  off.lidar.range_offset_m = 0.05;
  const LidarCalScenes o = simulate_lidar_cal(off);
  const auto& q = o.poses[0].scan.cloud.points[0];
  EXPECT_NEAR(std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z) - o.poses[0].scan.true_range[0], 0.05, 1e-5);
  const LidarCalScenes clutter = simulate_lidar_cal(opts(LidarCalFailure::ClutterAndWall, 8));
  int wall = 0;
  for (const Primitive& pr : clutter.poses[0].scene.primitives) wall += pr.surface.label == "wall";
  EXPECT_EQ(wall, 1);
}

}  // namespace
}  // namespace furrow::synth
