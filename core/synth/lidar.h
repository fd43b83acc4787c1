// A 16-beam spinning LiDAR like the Velodyne VLP-16: beams at -15..+15 degrees elevation in
// 2-degree steps, 0.2-degree azimuth steps (10 Hz), range limits and Gaussian range noise.
// Frame and polar convention (see docs/synth.md): x forward, y left, z up;
//   x = r cos(el) cos(az), y = r cos(el) sin(az), z = r sin(el),
// azimuth from +x towards +y in [0, 360) degrees, ring 0 = lowest beam.
#pragma once
#include <cstdint>
#include <vector>

#include "core/camera/pose.h"
#include "core/cloud/point_cloud.h"
#include "core/synth/scene.h"

namespace furrow::synth {

struct SpinningLidar {
  std::vector<double> elevations_deg = vlp16_elevations();  // one per ring, ascending
  double azimuth_step_deg = 0.2;      // horizontal resolution (VLP-16 at 600 rpm)
  double min_range_m = 0.5;           // returns nearer than this are dropped (housing, blind zone)
  double max_range_m = 100.0;         // no return beyond this
  double range_noise_sigma_m = 0.02;  // Gaussian noise on each range (VLP-16: +-3 cm typical)
  double range_offset_m = 0.0;        // constant bias added to every range (a miscalibrated unit)
  // Only columns within sector_width_deg / 2 of sector_centre_deg are cast (360: the whole
  // revolution). Calibration scenes cast the camera's sector only, which is 3x faster.
  double sector_centre_deg = 0.0;
  double sector_width_deg = 360.0;

  static std::vector<double> vlp16_elevations();  // -15, -13, ..., +15
  int rings() const { return static_cast<int>(elevations_deg.size()); }
  int columns() const;  // azimuth steps per revolution
  void validate() const;
};

struct LidarScan {
  cloud::PointCloud cloud;        // sensor frame
  std::vector<int> primitive;     // per point: index of the scene primitive it hit (ground truth)
  std::vector<double> true_range; // per point: noiseless range, metres
};

// One full revolution from `world_from_lidar`. Noise from std::mt19937_64(seed), drawn in ray
// order, so the same inputs give the same points.
LidarScan scan_scene(const SpinningLidar& lidar, const Scene& scene, const camera::Pose& world_from_lidar,
                     std::uint64_t seed);

// Polar to Cartesian in the sensor frame (the convention above).
Eigen::Vector3d lidar_point(double range_m, double elevation_deg, double azimuth_deg);

}  // namespace furrow::synth
