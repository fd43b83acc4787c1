// Spinning-LiDAR simulation: one ray per (ring, azimuth), nearest hit, noisy range. All beams
// of a column share one azimuth (the VLP-16's 2.3 us firing stagger, < 0.01 deg, is ignored).
#include "core/synth/lidar.h"

#include "core/cloud/polar.h"

#include <cmath>
#include <random>

#include "core/util/error.h"

namespace furrow::synth {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}

std::vector<double> SpinningLidar::vlp16_elevations() {
  std::vector<double> e;
  for (int i = 0; i < 16; ++i) e.push_back(cloud::vlp16_elevation_deg(i));
  return e;
}

int SpinningLidar::columns() const { return static_cast<int>(std::lround(360.0 / azimuth_step_deg)); }

void SpinningLidar::validate() const {
  require(!elevations_deg.empty() && elevations_deg.size() <= 128, "LiDAR needs 1..128 beams");
  for (double e : elevations_deg) require(e > -90 && e < 90, "beam elevations must lie in (-90, 90) degrees");
  require(azimuth_step_deg >= 0.01 && azimuth_step_deg <= 10, "azimuth step must lie in [0.01, 10] degrees");
  require(min_range_m >= 0 && min_range_m < max_range_m, "LiDAR range limits must satisfy 0 <= min < max");
  require(range_noise_sigma_m >= 0 && range_noise_sigma_m < 1, "range noise sigma must lie in [0, 1) m");
  require(std::abs(range_offset_m) < 1, "range offset must lie in (-1, 1) m");
  require(sector_width_deg > 0 && sector_width_deg <= 360, "LiDAR sector width must lie in (0, 360] degrees");
}

Eigen::Vector3d lidar_point(double r, double el_deg, double az_deg) { return cloud::polar_to_sensor(r, el_deg, az_deg); }

LidarScan scan_scene(const SpinningLidar& lidar, const Scene& scene, const camera::Pose& world_from_lidar,
                     std::uint64_t seed) {
  lidar.validate();
  LidarScan out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int cols = lidar.columns();
  const Eigen::Vector3d origin = world_from_lidar.translation;
  for (int c = 0; c < cols; ++c) {
    const double az = c * lidar.azimuth_step_deg;
    const double off = std::remainder(az - lidar.sector_centre_deg, 360.0);
    if (lidar.sector_width_deg < 360 && std::abs(off) > lidar.sector_width_deg / 2) continue;
    for (int ring = 0; ring < lidar.rings(); ++ring) {
      const double el = lidar.elevations_deg[static_cast<size_t>(ring)];
      const Eigen::Vector3d dir_l = lidar_point(1.0, el, az);
      const Eigen::Vector3d dir_w = world_from_lidar.rotation * dir_l;
      const double n = noise(rng);  // drawn for every ray so the noise does not depend on the scene
      const auto hit = scene.cast(origin, dir_w, 1e-6, lidar.max_range_m);
      if (!hit || hit->t < lidar.min_range_m) continue;
      const double r = std::max(0.0, hit->t + lidar.range_offset_m + lidar.range_noise_sigma_m * n);
      const Eigen::Vector3d p = dir_l * r;
      cloud::LidarPoint q;
      q.x = static_cast<float>(p.x());
      q.y = static_cast<float>(p.y());
      q.z = static_cast<float>(p.z());
      // VLP-16 calibrated reflectivity: 0..100 for diffuse targets; Lambertian fall-off with
      // the incidence angle.
      const double cos_inc = std::abs(hit->normal.dot(dir_w));
      q.intensity = static_cast<float>(std::round(100.0 * hit->reflectivity * (0.3 + 0.7 * cos_inc)));
      q.ring = static_cast<std::uint16_t>(ring);
      q.azimuth_deg = static_cast<float>(az);
      out.cloud.points.push_back(q);
      out.primitive.push_back(hit->primitive);
      out.true_range.push_back(hit->t);
    }
  }
  return out;
}

}  // namespace furrow::synth
