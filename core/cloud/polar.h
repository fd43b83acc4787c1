// Spinning-LiDAR polar returns to the sensor frame: maize paper eq. 12, written in REP 103 axes
// (x forward, y left, z up; the paper puts Y up and Z lateral). Azimuth runs from +x towards +y,
// elevation up from the horizontal plane. The one implementation the simulator and readers use.
#pragma once
#include <cmath>

#include <Eigen/Core>

namespace furrow::cloud {

inline Eigen::Vector3d polar_to_sensor(double range_m, double elevation_deg, double azimuth_deg) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double el = elevation_deg * kDeg, az = azimuth_deg * kDeg;
  return {range_m * std::cos(el) * std::cos(az), range_m * std::cos(el) * std::sin(az), range_m * std::sin(el)};
}

// The VLP-16's beam elevation for `ring` (0 the lowest): -15° to +15° in 2° steps.
inline double vlp16_elevation_deg(int ring) { return -15.0 + 2.0 * ring; }

}  // namespace furrow::cloud
