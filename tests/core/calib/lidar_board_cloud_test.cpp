// Board detection in simulated VLP-16 clouds: the board found with no hand cropping (legs,
// ground, a wall behind it and poles beside it present), its points on the true board, ring
// counts as the simulator's truth, and each refusal with its own reason.
#include <gtest/gtest.h>

#include <cmath>

#include "core/calib/lidar_board_cloud.h"
#include "core/synth/lidar_board_scene.h"
#include "core/util/error.h"

namespace furrow::calib {
namespace {

LidarTarget chessboard_target() { return make_chessboard_target(8, 5, 0.1, 0.05); }

double distance_to_board(const camera::Pose& lidar_from_board, const Eigen::Vector3d& p) {
  return std::abs((lidar_from_board.inverse() * p).z());
}

void expect_found_on_truth(const synth::LidarCalScenes& s, const LidarTarget& target) {
  for (const synth::LidarCalPose& p : s.poses) {
    const LidarBoardDetection d = detect_lidar_board(p.scan.cloud, target);
    ASSERT_TRUE(d.found) << "pose " << p.index << ": " << d.reason;
    // A ring grazing the board's top or bottom edge (or, rolled, its top and bottom corners)
    // with fewer than 5 returns or under 10 cm is not counted.
    EXPECT_LE(d.rings, p.board_rings) << "pose " << p.index;
    EXPECT_GE(d.rings, p.board_rings - 2) << "pose " << p.index;
    // Every point taken as board lies on the true board (range noise 2 cm: 5 sigma).
    for (const Eigen::Vector3d& q : d.points) ASSERT_LT(distance_to_board(p.lidar_from_board, q), 0.1) << "pose " << p.index;
    // point_indices name the input points (the panel colours them as "board"), and they are the board's returns.
    ASSERT_EQ(d.point_indices.size(), d.points.size());
    size_t on_board = 0;
    for (size_t k = 0; k < d.points.size(); ++k) {
      const cloud::LidarPoint& q = p.scan.cloud.points[d.point_indices[k]];
      ASSERT_EQ(Eigen::Vector3d(q.x, q.y, q.z), d.points[k]) << "pose " << p.index;
      on_board += p.scan.primitive[d.point_indices[k]] == p.board_primitive;
    }
    EXPECT_GE(on_board * 100, d.points.size() * 98) << "pose " << p.index;
    EXPECT_GE(static_cast<int>(d.points.size()), p.board_points * 90 / 100) << "pose " << p.index;
    const Eigen::Vector3d n_true = p.lidar_from_board.rotation.col(2);
    EXPECT_GT(std::abs(d.normal.dot(n_true)), std::cos(2.0 * 3.14159265 / 180)) << "pose " << p.index;
    EXPECT_LT(d.plane_rms_m, 0.03);
    EXPECT_LT(std::abs(d.width_error_mm), 60) << "pose " << p.index;
    EXPECT_LT((d.centre - p.lidar_from_board.translation).norm(), 0.12) << "pose " << p.index;
  }
}

TEST(LidarBoardCloud, FindsTheChessboardInEveryPose) {
  synth::LidarCalSceneOptions o;
  o.seed = 3;
  expect_found_on_truth(synth::simulate_lidar_cal(o), chessboard_target());
}

// Boards rolled in their own plane towards a diamond: every side is crossed by rings, so both
// the width and the height come from ring end points, to about a column spacing (0.5-1 cm at
// 1.5-3 m; seeds 30-33 read within 13 mm, centres within 4 mm) rather than a ring gap. (Before,
// a size from chord extents refused boards rolled beyond about 10 degrees.)
TEST(LidarBoardCloud, MeasuresABoardRolledTowardsADiamond) {
  int rolled = 0;
  for (std::uint64_t seed = 30; seed < 34; ++seed) {
    synth::LidarCalSceneOptions o;
    o.seed = seed;
    o.max_board_roll_deg = 45;
    const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
    for (const synth::LidarCalPose& p : s.poses) {
      // The roll: how far the board's x axis (its width) leaves the LiDAR's horizontal plane.
      const double roll_deg = std::asin(std::abs(p.lidar_from_board.rotation.col(0).z())) * 180 / 3.14159265358979;
      const LidarBoardDetection d = detect_lidar_board(p.scan.cloud, chessboard_target());
      ASSERT_TRUE(d.found) << "seed " << seed << " pose " << p.index << " (roll " << roll_deg << " deg): " << d.reason;
      if (roll_deg < 25 || roll_deg > 65) continue;
      ++rolled;
      EXPECT_LT(std::abs(d.width_error_mm), 20) << "seed " << seed << " pose " << p.index;
      EXPECT_LT(std::abs(d.height_error_mm), 20) << "seed " << seed << " pose " << p.index;
      EXPECT_LT((d.centre - p.lidar_from_board.translation).norm(), 0.01) << "seed " << seed << " pose " << p.index;
    }
  }
  EXPECT_GE(rolled, 8);
}

TEST(LidarBoardCloud, FindsAPlainBoard) {
  synth::LidarCalSceneOptions o;
  o.board.plain = true;
  o.board.plain_width_m = 1.2;
  o.board.plain_height_m = 0.8;
  o.seed = 4;
  expect_found_on_truth(synth::simulate_lidar_cal(o), make_rectangle_target(1.2, 0.8));
}

TEST(LidarBoardCloud, FindsTheBoardInFrontOfAWallWithPolesBeside) {
  synth::LidarCalSceneOptions o;
  o.failure = synth::LidarCalFailure::ClutterAndWall;
  o.seed = 5;
  expect_found_on_truth(synth::simulate_lidar_cal(o), chessboard_target());
}

// `synth lidar`'s field: maize rows beside the board. Seen along a row, the stems' returns on a
// high ring (sky between them) once lined up as a 0.9 x 0.6 m "board" facing sideways (seed 5,
// pose 1) and won over the real one; runs with gaps of several columns are now not surfaces.
TEST(LidarBoardCloud, FindsTheBoardBetweenMaizeRows) {
  synth::LidarCalSceneOptions o;
  o.field = true;
  o.seed = 5;
  expect_found_on_truth(synth::simulate_lidar_cal(o), chessboard_target());
}

TEST(LidarBoardCloud, FindsTheBoardWithTheLidarUpsideDown) {
  synth::LidarCalSceneOptions o;
  o.failure = synth::LidarCalFailure::UpsideDown;
  o.seed = 6;
  expect_found_on_truth(synth::simulate_lidar_cal(o), chessboard_target());
}

TEST(LidarBoardCloud, WarnsForFewRingsAndRefusesUnderThree) {
  synth::LidarCalSceneOptions o;
  o.failure = synth::LidarCalFailure::FewRings;
  o.seed = 7;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  int warned = 0;
  for (const synth::LidarCalPose& p : s.poses) {
    const LidarBoardDetection d = detect_lidar_board(p.scan.cloud, chessboard_target());
    if (p.board_rings >= 4) {
      ASSERT_TRUE(d.found) << d.reason;
      ASSERT_EQ(d.warnings.size(), 1u);
      EXPECT_NE(d.warnings[0].find("only " + std::to_string(d.rings) + " rings on the board"), std::string::npos) << d.warnings[0];
      EXPECT_GE(d.rings, p.board_rings - 1);
      ++warned;
    } else if (p.board_rings < 3) {
      EXPECT_FALSE(d.found);
    }
  }
  EXPECT_GT(warned, 0);
  // Two rings only: refused with the count.
  LidarBoardOptions strict;
  strict.min_rings = 5;
  const LidarBoardDetection d = detect_lidar_board(s.poses[0].scan.cloud, chessboard_target(), strict);
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.reason.find(" rings cross the board (need 5)"), std::string::npos) << d.reason;
}

TEST(LidarBoardCloud, RefusesAWrongBoardSize) {
  synth::LidarCalSceneOptions o;
  o.seed = 8;
  o.poses = 3;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  // The real board is 1.0 x 0.7 m; the technician entered 30 mm squares with no margin.
  const LidarTarget wrong = make_chessboard_target(8, 5, 0.07, 0.0);
  for (const synth::LidarCalPose& p : s.poses) {
    const LidarBoardDetection d = detect_lidar_board(p.scan.cloud, wrong);
    EXPECT_FALSE(d.found);
    EXPECT_NE(d.reason.find("but the target is 0.63 x 0.42 m"), std::string::npos) << d.reason;
    EXPECT_NE(d.reason.find("check --target"), std::string::npos) << d.reason;
  }
}

TEST(LidarBoardCloud, RefusesAForgottenMargin) {
  synth::LidarCalSceneOptions o;
  o.seed = 10;
  o.poses = 5;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  // 8x5 of 0.1 m with the 5 cm backing-board margin left out: 0.9 x 0.6 m for 1.0 x 0.7 m.
  const LidarTarget wrong = make_chessboard_target(8, 5, 0.1, 0.0);
  for (const synth::LidarCalPose& p : s.poses) {
    const LidarBoardDetection d = detect_lidar_board(p.scan.cloud, wrong);
    EXPECT_FALSE(d.found) << "pose " << p.index;
    EXPECT_NE(d.reason.find("but the target is 0.90 x 0.60 m"), std::string::npos) << d.reason;
  }
}

TEST(LidarBoardCloud, RoiHintExcludesTheBoard) {
  synth::LidarCalSceneOptions o;
  o.seed = 9;
  o.poses = 1;
  const synth::LidarCalScenes s = synth::simulate_lidar_cal(o);
  LidarBoardOptions opt;
  opt.roi = cloud::parse_box("-10,0,-5,5,-2,2");  // behind the LiDAR
  const LidarBoardDetection d = detect_lidar_board(s.poses[0].scan.cloud, chessboard_target(), opt);
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.reason.find("inside the --roi box"), std::string::npos) << d.reason;
}

}  // namespace
}  // namespace furrow::calib
