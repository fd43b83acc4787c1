// Point-cloud filters for the LiDAR side of a field rig (maize paper §4.2): the camera's sector
// (eq. 10), a box ROI, voxel downsampling, a RANSAC ground plane with the adaptive iteration
// count (eq. 15–19), the height filter (drop what stands higher than 10 cm over the ground),
// and Euclidean clustering into obstacles. Every function takes an options struct with
// defaults and returns a result that says what it did and how long it took.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/cloud/point_cloud.h"
#include "core/util/progress.h"

namespace furrow::cloud {

// An axis-aligned box in the sensor frame, metres; min <= max on every axis.
struct Box {
  Eigen::Vector3f min{-1e9f, -1e9f, -1e9f};
  Eigen::Vector3f max{1e9f, 1e9f, 1e9f};
  bool contains(const LidarPoint& p) const {
    return p.x >= min.x() && p.x <= max.x() && p.y >= min.y() && p.y <= max.y() && p.z >= min.z() && p.z <= max.z();
  }
};
// Parses "x0,x1,y0,y1,z0,z1" (the CLI's --roi); throws furrow::Error on a malformed or empty box.
Box parse_box(const std::string& text);

PointCloud crop_box(const PointCloud& cloud, const Box& box);

// The camera's sector of a spinning LiDAR: azimuth within half_angle of the camera's forward
// direction, horizontal range within [min_range_m, max_range_m].
struct SectorOptions {
  double center_azimuth_deg = 0;  // the camera's forward direction in the LiDAR frame (x forward = 0)
  double half_angle_deg = 45;     // half the camera's horizontal field of view
  double min_range_m = 0.3;       // VLP-16 returns closer than ~0.3 m are unreliable
  double max_range_m = 10;
};
PointCloud crop_sector(const PointCloud& cloud, const SectorOptions& options);
// Radius of the sector that covers a lane of `width_m` seen with a camera of horizontal field of
// view `camera_fov_deg`: the distance at which the view's edge reaches the lane's edge,
// (width/2) / sin(fov/2). Eq. 10 of the maize paper as printed gives a negative radius for a
// 360° LiDAR; this is its evident intent (docs/point_clouds.md).
double sector_radius_m(double width_m, double camera_fov_deg);

// One point per occupied cube of side leaf_m: the centroid of its points (attributes of the first).
PointCloud voxel_downsample(const PointCloud& cloud, double leaf_m);

struct PlaneFitOptions {
  double distance_threshold_m = 0.05;  // inlier if |n·x + d| below this
  double confidence = 0.99;            // p in k = log(1 - p) / log(1 - w^3)
  int max_iterations = 2000;           // upper bound whatever the formula says
  int min_inliers = 30;
  // Ground only: candidate planes whose normal is more than this from `expected_normal` are
  // skipped, so a wall or the side of a box is not taken for the ground. <= 0: any plane.
  double max_tilt_deg = 25;
  Eigen::Vector3d expected_normal{0, 0, 1};
  uint64_t seed = 1;  // fixed by default: the same cloud gives the same plane
};

struct PlaneFit {
  bool found = false;
  Eigen::Vector3d normal{0, 0, 1};  // unit; oriented towards expected_normal
  double d = 0;                     // n·x + d = 0
  std::vector<uint8_t> inlier;      // one flag per input point
  size_t inliers = 0;
  int iterations = 0;            // hypotheses drawn
  int predicted_iterations = 0;  // what the formula asks for at the final inlier ratio
  double rms_m = 0;              // of the inliers' distances, after the least-squares refit
  std::string message;           // why nothing was found
  double signed_distance(const LidarPoint& p) const { return normal.x() * p.x + normal.y() * p.y + normal.z() * p.z + d; }
};
// RANSAC on three-point samples with the adaptive count, then a least-squares refit on the inliers.
PlaneFit fit_plane_ransac(const PointCloud& cloud, const PlaneFitOptions& options = {});
// The same on a subset of `cloud` given by index (e.g. one cluster).
PlaneFit fit_plane_ransac(const PointCloud& cloud, const std::vector<uint32_t>& subset, const PlaneFitOptions& options);

struct ClusterOptions {
  double tolerance_m = 0.2;  // neighbours closer than this join a cluster
  size_t min_points = 5;
  size_t max_points = 200000;
};

struct Cluster {
  std::vector<uint32_t> indices;  // into the clustered cloud
  Eigen::Vector3d centroid{0, 0, 0};
  Eigen::Vector3d min{0, 0, 0}, max{0, 0, 0};  // bounding box, metres
  Eigen::Vector3d size() const { return max - min; }
};
// Euclidean clustering with a k-d tree (nanoflann); largest cluster first.
std::vector<Cluster> euclidean_clusters(const PointCloud& cloud, const ClusterOptions& options = {},
                                        const Progress& progress = {});

struct StageTime {
  std::string stage;
  double ms = 0;
};

struct ObstacleOptions {
  Box roi;                           // applied first
  bool use_sector = false;
  SectorOptions sector;
  double voxel_m = 0;                // 0: no downsampling
  PlaneFitOptions ground;
  double max_height_m = 0.10;        // the paper's height filter: keep points at most this over the ground
  double min_height_m = 0.02;        // and at least this, so ground noise is not an obstacle
  ClusterOptions clusters;
};

// Ground removal, height filter and clustering in one call: the LiDAR's auxiliary navigation
// information. Point classes, per input point: 0 dropped by ROI/sector, 1 ground, 2 obstacle,
// 3 above the height band (e.g. leaves), 4 noise (in the band but in no cluster).
struct ObstacleResult {
  PlaneFit ground;                 // on the filtered cloud
  PointCloud filtered;             // after ROI, sector and voxel
  std::vector<uint8_t> point_class;  // per filtered point
  std::vector<Cluster> obstacles;  // indices into `filtered`
  std::vector<StageTime> timings;
};
enum PointClass : uint8_t { kDropped = 0, kGround = 1, kObstacle = 2, kAbove = 3, kNoise = 4 };
ObstacleResult detect_obstacles(const PointCloud& cloud, const ObstacleOptions& options = {},
                                const Progress& progress = {});

}  // namespace furrow::cloud
