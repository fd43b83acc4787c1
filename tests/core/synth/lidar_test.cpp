// Simulated VLP-16: polar convention, 16 rings at the right elevations, points on their
// primitives within the configured noise, and the number of rings a board holds at a given
// distance, computed independently from the beam geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/synth/lidar.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_board_scene.h"

namespace furrow::synth {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(Lidar, PolarToCartesianConvention) {
  // x forward, y left, z up; azimuth from +x towards +y.
  const Eigen::Vector3d left = lidar_point(2.0, 0.0, 90.0);
  EXPECT_NEAR(left.x(), 0.0, 1e-12);
  EXPECT_NEAR(left.y(), 2.0, 1e-12);
  const Eigen::Vector3d up = lidar_point(2.0, 30.0, 0.0);
  EXPECT_NEAR(up.x(), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(up.z(), 1.0, 1e-12);
}

// A room of four walls: every beam hits something.
Scene room() {
  Scene s;
  for (int k = 0; k < 4; ++k) {
    Plane p;
    const double a = k * 90 * kDeg;
    p.normal = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    p.point = 10.0 * p.normal;
    s.add(p, Surface{"wall", 0.5});
  }
  return s;
}

TEST(Lidar, SixteenRingsAtVlp16Elevations) {
  SpinningLidar lidar;
  lidar.range_noise_sigma_m = 0;
  const LidarScan scan = scan_scene(lidar, room(), camera::Pose(), 1);
  ASSERT_EQ(scan.cloud.size(), 16u * 1800u);
  std::map<int, int> per_ring;
  for (const cloud::LidarPoint& p : scan.cloud.points) {
    ++per_ring[p.ring];
    const double el = std::atan2(p.z, std::hypot(p.x, p.y)) / kDeg;
    EXPECT_NEAR(el, -15.0 + 2.0 * p.ring, 1e-4);
    double az = std::atan2(p.y, p.x) / kDeg;
    if (az < 0) az += 360;
    EXPECT_NEAR(std::fmod(az - p.azimuth_deg + 540.0, 360.0) - 180.0, 0.0, 1e-3);
  }
  EXPECT_EQ(per_ring.size(), 16u);
  for (const auto& [ring, n] : per_ring) EXPECT_EQ(n, 1800) << "ring " << ring;
}

Scene mixed_scene(const Chessboard& board) {
  Scene s;
  s.add(Plane{}, Surface{"ground", 0.25});
  Box stone;
  stone.half_extents = {0.2, 0.3, 0.1};
  stone.world_from_local = camera::Pose(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {3, 1, 0.1});
  s.add(stone, Surface{"stone", 0.4});
  Cylinder stem;
  stem.base = {2.5, -1.0, 0};
  stem.radius = 0.05;
  stem.length = 2.0;
  s.add(stem, Surface{"stem", 0.45});
  Eigen::Matrix3d facing;
  facing.col(0) = -Eigen::Vector3d::UnitY();
  facing.col(1) = -Eigen::Vector3d::UnitZ();
  facing.col(2) = Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * facing;
  add_board_on_stand(s, board, camera::Pose(r, Eigen::Vector3d(4, 0, 1.3) - r * board.centre()));
  Rectangle wall;
  wall.world_from_local = camera::Pose(Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(), {8, 0, 1});
  wall.half_x = 1;
  wall.half_y = 5;
  s.add(wall, Surface{"wall", 0.2});
  return s;
}

TEST(Lidar, PointsLieOnTheirPrimitiveWithinNoise) {
  const Scene scene = mixed_scene(default_lidar_board());
  const camera::Pose world_from_lidar(Eigen::Matrix3d::Identity(), {0, 0, 1.0});
  for (double sigma : {0.0, 0.02}) {
    SpinningLidar lidar;
    lidar.range_noise_sigma_m = sigma;
    const LidarScan scan = scan_scene(lidar, scene, world_from_lidar, 5);
    ASSERT_GT(scan.cloud.size(), 5000u);
    std::set<std::string> labels;
    double worst = 0, sum_sq = 0;
    for (size_t i = 0; i < scan.cloud.size(); ++i) {
      const cloud::LidarPoint& q = scan.cloud.points[i];
      const Eigen::Vector3d p_l(q.x, q.y, q.z);
      const double d = scene.distance_to(scan.primitive[i], world_from_lidar * p_l);
      worst = std::max(worst, d);
      const double range_error = p_l.norm() - scan.true_range[i];
      sum_sq += range_error * range_error;
      labels.insert(scene.primitives[static_cast<size_t>(scan.primitive[i])].surface.label);
    }
    const double rms = std::sqrt(sum_sq / static_cast<double>(scan.cloud.size()));
    if (sigma == 0) {
      EXPECT_LT(worst, 1e-4);  // float coordinates, ranges under 15 m
    } else {
      EXPECT_LT(worst, 5 * sigma);
      EXPECT_NEAR(rms, sigma, 0.05 * sigma);
    }
    // Every primitive kind was seen.
    for (const char* l : {"ground", "stone", "stem", "board", "stand", "wall"}) EXPECT_TRUE(labels.count(l)) << l;
  }
}

TEST(Lidar, BoardHoldsTheRingsItsDistanceImplies) {
  const Chessboard board = default_lidar_board();  // paper 1.0 m x 0.7 m
  const double paper_w = board.paper_max().x() - board.paper_min().x();
  const double paper_h = board.paper_max().y() - board.paper_min().y();
  const double lidar_h = 1.0;
  Eigen::Matrix3d facing;
  facing.col(0) = -Eigen::Vector3d::UnitY();
  facing.col(1) = -Eigen::Vector3d::UnitZ();
  facing.col(2) = Eigen::Vector3d::UnitX();
  for (double d : {2.2, 4.0, 6.5}) {  // 9, 5 and 3 rings; distances where no beam grazes an edge
    // Paper centred straight ahead, its middle 5 cm above the LiDAR, perpendicular to x.
    const double z_bottom = 0.05 - paper_h / 2, z_top = 0.05 + paper_h / 2;  // relative to the LiDAR
    const Eigen::Vector2d paper_centre_board = (board.paper_min() + board.paper_max()) / 2;
    Scene scene;
    const Eigen::Vector3d paper_centre_world(d, 0, lidar_h + 0.05);
    const int idx = scene.add(BoardPrimitive{board, camera::Pose(facing, paper_centre_world - facing * Eigen::Vector3d(
        paper_centre_board.x(), paper_centre_board.y(), 0))}, Surface{"board", 0.8});
    SpinningLidar lidar;
    lidar.range_noise_sigma_m = 0;
    const LidarScan scan = scan_scene(lidar, scene, camera::Pose(Eigen::Matrix3d::Identity(), {0, 0, lidar_h}), 3);
    // Independent expectation: beam el crosses the board's centre column at height d tan(el).
    std::set<int> expected;
    for (int ring = 0; ring < 16; ++ring) {
      const double z = d * std::tan((-15.0 + 2.0 * ring) * kDeg);
      ASSERT_GT(std::min(std::abs(z - z_bottom), std::abs(z - z_top)), 0.01) << "marginal ring: move the board";
      if (z > z_bottom && z < z_top) expected.insert(ring);
    }
    // Columns whose azimuth falls on the paper (half width w/2 at distance d).
    const double half_az = std::atan2(paper_w / 2, d) / kDeg;
    int expected_columns = 0;
    for (int c = 0; c < 1800; ++c) {
      const double az = c * 0.2 > 180 ? c * 0.2 - 360 : c * 0.2;
      if (std::abs(az) < half_az) ++expected_columns;
    }
    std::map<int, int> per_ring;
    for (size_t i = 0; i < scan.cloud.size(); ++i)
      if (scan.primitive[i] == idx) ++per_ring[scan.cloud.points[i].ring];
    std::set<int> got;
    for (const auto& [ring, n] : per_ring) {
      got.insert(ring);
      EXPECT_NEAR(n, expected_columns, 2) << "ring " << ring << " at " << d << " m";
    }
    EXPECT_EQ(got, expected) << "at " << d << " m";
    EXPECT_GE(expected.size(), 2u);
  }
}

TEST(LidarField, BoardPointsProjectOntoTheBoardInTheImage) {
  LidarCalSceneOptions o;
  o.camera = resized(default_camera(), 640, 360);  // smaller camera, same field of view, to keep the test fast
  o.poses = 2;
  o.seed = 9;
  o.field = true;
  o.field_stones = 8;  // a lighter scene: this test is about the shared geometry, not the clutter
  o.field_stems = 12;
  o.render_images = true;
  const LidarCalScenes s = simulate_lidar_cal(o);
  ASSERT_EQ(s.poses.size(), 2u);
  for (const LidarCalPose& v : s.poses) {
    ASSERT_FALSE(v.image.empty());
    EXPECT_EQ(v.image.type(), CV_8UC3);
    // The board outline in pixels, from the truth pose.
    std::vector<cv::Point2f> outline;
    for (const Eigen::Vector2d& px : v.outline_pixels) outline.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
    int board_points = 0, inside = 0;
    for (size_t i = 0; i < v.scan.cloud.size(); ++i) {
      if (v.scan.primitive[i] != v.board_primitive) continue;
      ++board_points;
      const cloud::LidarPoint& q = v.scan.cloud.points[i];
      const Eigen::Vector2d px = camera::project(o.camera, s.camera_from_lidar * Eigen::Vector3d(q.x, q.y, q.z));
      if (cv::pointPolygonTest(outline, cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())), true) > -2)
        ++inside;
    }
    EXPECT_GT(board_points, 50);
    EXPECT_EQ(inside, board_points);
    // The field is there: stems and stones were hit too.
    std::set<int> others;
    for (int prim : v.scan.primitive)
      if (prim != v.board_primitive) others.insert(prim);
    EXPECT_GT(others.size(), 10u);
  }
}

}  // namespace
}  // namespace furrow::synth
