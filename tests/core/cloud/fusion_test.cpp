// Obstacles paired with detection boxes: the right pair, no pair for an obstacle out of view,
// and positions in the robot frame.
#include <gtest/gtest.h>

#include "core/cloud/fusion.h"

namespace furrow::cloud {
namespace {

TEST(CloudFusion, PairsEachObstacleWithTheBoxItFills) {
  camera::Intrinsics k;
  k.width = 640, k.height = 480, k.fx = k.fy = 500, k.cx = 320, k.cy = 240;
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // LiDAR x forward, z up -> camera z forward, y down
  const camera::Pose camera_from_lidar(r, Eigen::Vector3d::Zero());
  PointCloud c;
  auto blob = [&](double x, double y) {
    Cluster cl;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        LidarPoint p;
        p.x = float(x), p.y = float(y - 0.1 + 0.05 * i), p.z = float(-0.1 + 0.05 * j);
        cl.indices.push_back(static_cast<uint32_t>(c.points.size()));
        c.points.push_back(p);
      }
    cl.centroid = {x, y, 0};
    return cl;
  };
  // 4 m ahead slightly left, 4 m ahead slightly right, and one behind the camera.
  const std::vector<Cluster> clusters = {blob(4, 0.5), blob(4, -0.5), blob(-3, 0)};
  // The first blob spans u = 320 - 500 * (0.6 .. 0.4) / 4 = 245..270, v = 227.5..252.5.
  std::vector<io::Detection> dets(2);
  dets[0].cx_px = 258, dets[0].cy_px = 240, dets[0].width_px = 30, dets[0].height_px = 30;  // on blob 0
  dets[1].cx_px = 600, dets[1].cy_px = 50, dets[1].width_px = 20, dets[1].height_px = 20;   // on nothing
  FusionOptions o;
  o.robot_from_lidar = camera::Pose(Eigen::Matrix3d::Identity(), {0.5, 0, 0});  // LiDAR 0.5 m ahead of the axle
  const std::vector<FusedObstacle> f = fuse_obstacles(c, clusters, k, camera_from_lidar, dets, o);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].detection, 0);
  EXPECT_GT(f[0].iou, 0.5);
  EXPECT_NEAR(f[0].left, 245, 0.5);
  EXPECT_NEAR(f[0].right, 270, 0.5);
  EXPECT_EQ(f[1].detection, -1);
  EXPECT_TRUE(f[1].in_image);
  EXPECT_FALSE(f[2].in_image);
  EXPECT_NEAR(f[0].distance_m, std::hypot(4.5, 0.5), 1e-9);
  EXPECT_NEAR(f[0].bearing_deg, std::atan2(0.5, 4.5) * 180 / 3.14159265358979323846, 1e-9);
}

}  // namespace
}  // namespace furrow::cloud
