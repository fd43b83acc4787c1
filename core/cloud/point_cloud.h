// Point types for spinning-LiDAR scans: Cartesian position in the sensor frame plus the
// per-return attributes a VLP-16 driver gives (intensity, ring, azimuth). Sensor frame:
// x forward, y left, z up (ROS REP 103); see docs/synth.md for the polar convention.
#pragma once
#include <cstdint>
#include <vector>

namespace furrow::cloud {

struct LidarPoint {
  float x = 0, y = 0, z = 0;  // metres, sensor frame
  float intensity = 0;        // calibrated reflectivity 0..255 (VLP-16 style)
  std::uint16_t ring = 0;     // laser index sorted by elevation: 0 = lowest beam
  float azimuth_deg = 0;      // horizontal angle from +x towards +y, [0, 360)
};

struct PointCloud {
  std::vector<LidarPoint> points;
  // Which attributes the source carried (a PCD with only x y z leaves them false and zero).
  bool has_intensity = true;
  bool has_ring = true;
  bool has_azimuth = true;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

}  // namespace furrow::cloud
