// Cloud filters against clouds built by hand with known truth: a tilted, noisy ground with
// stones on it and leaves above the height band, blobs at known places, boxes and sectors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/cloud/filters.h"
#include "core/cloud/polar.h"
#include "core/util/error.h"

namespace furrow::cloud {
namespace {

constexpr double kPi = 3.14159265358979323846;

void add(PointCloud& c, double x, double y, double z) {
  LidarPoint p;
  p.x = float(x), p.y = float(y), p.z = float(z);
  c.points.push_back(p);
}

// Ground z = 0.05 x - 1.2 (tilted ~2.9°), σ 1 cm, 6 x 4 m; two 8 cm stones; leaves at 0.4-0.6 m.
PointCloud field(std::mt19937& rng) {
  std::normal_distribution<double> noise(0, 0.01);
  std::uniform_real_distribution<double> u(0, 1);
  PointCloud c;
  for (int i = 0; i < 6000; ++i) {
    const double x = 6 * u(rng), y = -2 + 4 * u(rng);
    add(c, x, y, 0.05 * x - 1.2 + noise(rng));
  }
  const double stones[2][2] = {{2.0, 0.5}, {4.0, -1.0}};
  for (const auto& s : stones)
    for (int i = 0; i < 80; ++i) {
      const double x = s[0] - 0.05 + 0.1 * u(rng), y = s[1] - 0.05 + 0.1 * u(rng);
      add(c, x, y, 0.05 * x - 1.2 + 0.06 + 0.03 * u(rng));
    }
  for (int i = 0; i < 200; ++i) add(c, 3 + u(rng), 1.5 * u(rng), 0.05 * 3 - 1.2 + 0.4 + 0.2 * u(rng));
  return c;
}

TEST(CloudFilters, GroundPlaneFollowsTheAdaptiveCount) {
  std::mt19937 rng(5);
  const PointCloud c = field(rng);
  const PlaneFit fit = fit_plane_ransac(c);
  ASSERT_TRUE(fit.found) << fit.message;
  const Eigen::Vector3d truth = Eigen::Vector3d(-0.05, 0, 1).normalized();
  EXPECT_LT(std::acos(std::min(1.0, fit.normal.dot(truth))) * 180 / kPi, 0.3);
  // The plane's height under the origin: -1.2 m, i.e. d = 1.2 * n_z.
  EXPECT_NEAR(-fit.d / fit.normal.z(), -1.2, 0.005);
  EXPECT_NEAR(fit.rms_m, 0.01, 0.003);
  EXPECT_GT(fit.inliers, 5900u);
  // With ~96 % inliers the formula asks for very few samples; RANSAC must stop near it, not at the cap.
  const double w = double(fit.inliers) / double(c.size());
  const int k = int(std::ceil(std::log(0.01) / std::log(1 - w * w * w)));
  EXPECT_EQ(fit.predicted_iterations, k);
  EXPECT_LT(fit.iterations, 50);
  EXPECT_GE(fit.iterations, 1);
}

TEST(CloudFilters, AWallIsNotTakenForTheGround) {
  PointCloud c;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) add(c, 3.0, -2 + 0.1 * i, -0.5 + 0.1 * j);  // vertical wall, 1600 points, clear of the ground
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) add(c, 0.1 * i, -1 + 0.1 * j, -1.0);  // a smaller ground, 400 points
  const PlaneFit fit = fit_plane_ransac(c);
  ASSERT_TRUE(fit.found);
  EXPECT_GT(fit.normal.z(), 0.99);
  EXPECT_EQ(fit.inliers, 400u);
  PlaneFitOptions any;
  any.max_tilt_deg = 0;
  EXPECT_GT(std::abs(fit_plane_ransac(c, any).normal.x()), 0.99);  // without the prior the wall wins
}

TEST(CloudFilters, ObstaclesAreTheStonesAndLeavesAreAboveTheBand) {
  std::mt19937 rng(9);
  const PointCloud c = field(rng);
  ObstacleOptions o;
  o.ground.distance_threshold_m = 0.03;
  o.clusters.tolerance_m = 0.1;
  o.clusters.min_points = 10;
  const ObstacleResult r = detect_obstacles(c, o);
  ASSERT_EQ(r.obstacles.size(), 2u);
  for (const Cluster& ob : r.obstacles) {
    const bool first = std::abs(ob.centroid.x() - 2.0) < 0.05 && std::abs(ob.centroid.y() - 0.5) < 0.05;
    const bool second = std::abs(ob.centroid.x() - 4.0) < 0.05 && std::abs(ob.centroid.y() + 1.0) < 0.05;
    EXPECT_TRUE(first || second) << ob.centroid.transpose();
    EXPECT_LT(ob.size().x(), 0.12);
  }
  size_t above = 0;
  for (size_t i = 6160; i < c.size(); ++i) above += r.point_class[i] == kAbove;
  EXPECT_EQ(above, 200u);
  EXPECT_GE(r.timings.size(), 4u);
}

TEST(CloudFilters, ClustersSeparateBlobsAndDropSmallOnes) {
  PointCloud c;
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 0.05);
  for (int i = 0; i < 300; ++i) add(c, 1 + n(rng), n(rng), n(rng));
  for (int i = 0; i < 150; ++i) add(c, 5 + n(rng), 2 + n(rng), n(rng));
  for (int i = 0; i < 3; ++i) add(c, -4, -4 + 0.01 * i, 0);  // three stray points
  ClusterOptions o;
  o.tolerance_m = 0.3;
  o.min_points = 5;
  const std::vector<Cluster> cl = euclidean_clusters(c, o);
  ASSERT_EQ(cl.size(), 2u);
  EXPECT_EQ(cl[0].indices.size(), 300u);
  EXPECT_EQ(cl[1].indices.size(), 150u);
  EXPECT_NEAR(cl[1].centroid.x(), 5, 0.02);
  EXPECT_NEAR(cl[1].centroid.y(), 2, 0.02);
  o.min_points = 2;
  EXPECT_EQ(euclidean_clusters(c, o).size(), 3u);
}

TEST(CloudFilters, VoxelBoxAndSector) {
  PointCloud c;
  for (int i = 0; i < 10; ++i) add(c, 0.01 * i, 0, 0);   // one 0.1 m cell
  for (int i = 0; i < 10; ++i) add(c, 0.25, 0.01 * i, 0);  // a second cell
  const PointCloud v = voxel_downsample(c, 0.1);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_NEAR(v.points[0].x, 0.045, 1e-6);
  EXPECT_NEAR(v.points[1].y, 0.045, 1e-6);
  EXPECT_THROW(voxel_downsample(c, 0), Error);
  EXPECT_THROW(voxel_downsample(c, 1e-9), Error);  // keys would not fit

  EXPECT_EQ(crop_box(c, parse_box("0.2,0.3,-1,1,-1,1")).size(), 10u);
  EXPECT_THROW(parse_box("0,1,2"), Error);
  EXPECT_THROW(parse_box("1,0,0,1,0,1"), Error);
  EXPECT_THROW(parse_box("0,1,0,1,0,nan"), Error);

  // A camera looking backwards (azimuth 180°): the sector wraps around ±180°.
  PointCloud ring;
  for (int a = 0; a < 360; a += 10) {
    const Eigen::Vector3d p = polar_to_sensor(5, 0, a);
    add(ring, p.x(), p.y(), p.z());
  }
  SectorOptions s;
  s.center_azimuth_deg = 180;
  s.half_angle_deg = 25;
  EXPECT_EQ(crop_sector(ring, s).size(), 5u);  // 160 170 180 190 200
  s.max_range_m = 4;
  EXPECT_EQ(crop_sector(ring, s).size(), 0u);
  EXPECT_NEAR(sector_radius_m(1.0, 60), 1.0, 1e-12);  // half-width 0.5 m at 30°
}

TEST(CloudFilters, PolarConventionMatchesTheSensorFrame) {
  const Eigen::Vector3d left = polar_to_sensor(2, 0, 90);
  EXPECT_NEAR(left.y(), 2, 1e-12);
  EXPECT_NEAR(left.x(), 0, 1e-12);
  const Eigen::Vector3d up = polar_to_sensor(2, vlp16_elevation_deg(15), 0);
  EXPECT_NEAR(up.z(), 2 * std::sin(15 * kPi / 180), 1e-12);
  EXPECT_DOUBLE_EQ(vlp16_elevation_deg(0), -15);
}

}  // namespace
}  // namespace furrow::cloud
