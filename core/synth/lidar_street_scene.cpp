// Targetless camera-LiDAR scenes: per frame a fresh layout of posts, braces, boxes, trunks and a
// wall in the camera's view, scanned and rendered with the shared ray caster.
#include "core/synth/lidar_street_scene.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <Eigen/Geometry>

#include "core/cloud/pcd_io.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_board_scene.h"
#include "core/synth/ray_map.h"
#include "core/synth/seeding.h"
#include "core/synth/scene_image.h"
#include "core/util/error.h"

namespace furrow::synth {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A random ground position in the camera's view (the camera looks along the LiDAR's +x).
Eigen::Vector2d spot(const LidarStreetOptions& o, double half_fov, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double d = o.min_distance_m + (o.max_distance_m - o.min_distance_m) * unit(rng);
  const double az = (2 * unit(rng) - 1) * 0.9 * half_fov;
  return {d * std::cos(az), d * std::sin(az)};
}

Scene layout(const LidarStreetOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene scene;
  scene.add(Plane{}, Surface{"ground", 0.25, {0.16f, 0.22f, 0.30f}, 0.35});  // brown soil (BGR)
  if (o.featureless) return scene;
  const double half_fov = std::atan2(o.camera.width / 2.0, o.camera.fx);
  auto grey = [&](double lo, double hi) {
    const float g = static_cast<float>(lo + (hi - lo) * unit(rng));
    return cv::Vec3f(g, g, g);
  };
  for (int i = 0; i < o.poles; ++i) {
    const Eigen::Vector2d p = spot(o, half_fov, rng);
    Cylinder c;
    c.base = {p.x(), p.y(), 0.0};
    const double lean = 25 * kDeg * unit(rng), dir = 2 * 3.14159265358979323846 * unit(rng);
    c.axis = Eigen::Vector3d(std::sin(lean) * std::cos(dir), std::sin(lean) * std::sin(dir), std::cos(lean));
    c.radius = 0.025 + 0.015 * unit(rng);
    c.length = 1.5 + 1.5 * unit(rng);
    scene.add(c, Surface{"pole", 0.35, i % 2 ? grey(0.6, 0.8) : grey(0.05, 0.12), 0});
  }
  for (int i = 0; i < o.braces; ++i) {
    const Eigen::Vector2d p = spot(o, half_fov, rng);
    Cylinder c;
    c.base = {p.x(), p.y(), 0.0};
    const double rise = (30 + 30 * unit(rng)) * kDeg, dir = (unit(rng) < 0.5 ? 90 : -90) * kDeg + 0.5 * (unit(rng) - 0.5);
    c.axis = Eigen::Vector3d(std::cos(rise) * std::cos(dir), std::cos(rise) * std::sin(dir), std::sin(rise));
    c.radius = 0.04;
    c.length = 2.0 + 1.0 * unit(rng);
    scene.add(c, Surface{"brace", 0.4, {0.12f, 0.25f, 0.42f}, 0.05});  // weathered wood
  }
  for (int i = 0; i < o.boxes; ++i) {
    const Eigen::Vector2d p = spot(o, half_fov, rng);
    Box b;
    b.half_extents = {0.15 + 0.3 * unit(rng), 0.15 + 0.3 * unit(rng), 0.15 + 0.3 * unit(rng)};
    b.world_from_local = camera::Pose(Eigen::AngleAxisd(unit(rng) * 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                      {p.x(), p.y(), b.half_extents.z()});
    scene.add(b, Surface{"box", 0.5, {0.45f, 0.62f, 0.70f}, 0.1});  // straw bale
  }
  for (int i = 0; i < o.trees; ++i) {
    const Eigen::Vector2d p = spot(o, half_fov, rng);
    Cylinder c;
    c.base = {p.x(), p.y(), 0.0};
    c.axis = Eigen::Vector3d(0.08 * (unit(rng) - 0.5), 0.08 * (unit(rng) - 0.5), 1.0).normalized();
    c.radius = 0.06 + 0.04 * unit(rng);
    c.length = 3.0 + unit(rng);
    scene.add(c, Surface{"trunk", 0.3, {0.08f, 0.12f, 0.18f}, 0.2});
  }
  if (o.wall) {
    const double x = 12 + 4 * unit(rng), y = 3 * (unit(rng) - 0.5);
    Rectangle wall;
    Eigen::Matrix3d r;  // local x along world y, local y up, normal towards the rig
    r.col(0) = Eigen::Vector3d::UnitY();
    r.col(1) = Eigen::Vector3d::UnitZ();
    r.col(2) = Eigen::Vector3d::UnitX();
    const double yaw = 30 * kDeg * (unit(rng) - 0.5);
    wall.world_from_local = camera::Pose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r, {x, y, 1.25});
    wall.half_x = 2.0 + 1.5 * unit(rng);
    wall.half_y = 1.25;
    scene.add(wall, Surface{"wall", 0.25, {0.55f, 0.55f, 0.58f}, 0.1});
  }
  return scene;
}

}  // namespace

LidarStreetOptions::LidarStreetOptions() : camera(default_camera()), camera_from_lidar(default_camera_from_lidar()) {
  lidar.sector_width_deg = 120;  // the camera sees +-35 degrees
  imaging.supersampling = 2;
}

void LidarStreetOptions::validate() const {
  lidar.validate();
  imaging.validate();
  require(frames >= 1 && frames <= 100, "a targetless scene set holds 1..100 frames");
  require(poles >= 0 && braces >= 0 && boxes >= 0 && trees >= 0 && poles + braces + boxes + trees <= 500,
          "object counts must lie in 0..500");
  require(min_distance_m > lidar.min_range_m && min_distance_m < max_distance_m && max_distance_m < lidar.max_range_m,
          "object distance range must be ordered and within the LiDAR's range");
  require(lidar_height_m > 0.2 && lidar_height_m < 5, "LiDAR height must lie in (0.2, 5) m");
}

LidarStreetScenes simulate_lidar_street(const LidarStreetOptions& options) {
  options.validate();
  LidarStreetScenes out;
  out.options = options;
  out.camera_from_lidar = options.camera_from_lidar;
  const camera::Pose world_from_lidar(Eigen::Matrix3d::Identity(), {0, 0, options.lidar_height_m});
  const camera::Pose world_from_camera = world_from_lidar * options.camera_from_lidar.inverse();
  std::mt19937_64 rng(mix_seed(options.seed ^ 0x57EE7ULL));
  std::unique_ptr<RayMap> rays;
  if (options.render_images) rays = std::make_unique<RayMap>(options.camera);
  for (int i = 0; i < options.frames; ++i) {
    LidarStreetFrame f;
    f.scene = layout(options, rng);
    f.scan = scan_scene(options.lidar, f.scene, world_from_lidar, mix_seed(options.seed * 7919 + static_cast<std::uint64_t>(i)));
    if (rays)
      f.image = render_scene_image(f.scene, *rays, world_from_camera, options.imaging, mix_seed(options.seed * 104729 + static_cast<std::uint64_t>(i)));
    out.frames.push_back(std::move(f));
  }
  return out;
}

camera::Pose perturb_extrinsic(const camera::Pose& camera_from_lidar, double deg, double m) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d(1, -2, 1.5).normalized()).toRotationMatrix();
  return {r * camera_from_lidar.rotation, camera_from_lidar.translation + m * Eigen::Vector3d(2, 1, -1).normalized()};
}

LidarStreetScenes write_lidar_street_set(LidarStreetOptions options, const std::filesystem::path& out, double perturb_deg,
                                         double perturb_m) {
  require(std::isfinite(perturb_deg) && std::isfinite(perturb_m) && std::abs(perturb_deg) <= 45 && std::abs(perturb_m) <= 1,
          "perturbation must lie within 45 degrees and 1 m");
  options.render_images = true;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  require(!ec && std::filesystem::is_directory(out), "cannot create output folder " + out.string());
  LidarStreetScenes scenes = simulate_lidar_street(options);
  io::CalibrationRecord intr;
  intr.cam0.intrinsics = scenes.options.camera;
  intr.frames = 0;
  io::write_calibration(intr, io::Format::OpenCv, out / "intrinsics.yaml");
  io::ExtrinsicRecord truth;
  truth.camera_from_lidar = scenes.camera_from_lidar;
  io::write_extrinsic(truth, io::ExtrinsicFormat::Yaml, out / "extrinsic_truth.yaml");
  if (perturb_deg != 0 || perturb_m != 0) {
    io::ExtrinsicRecord start;
    start.camera_from_lidar = perturb_extrinsic(scenes.camera_from_lidar, perturb_deg, perturb_m);
    io::write_extrinsic(start, io::ExtrinsicFormat::Yaml, out / "extrinsic_start.yaml");
  }
  for (size_t i = 0; i < scenes.frames.size(); ++i) {
    write_png(out / numbered_file("image_", static_cast<int>(i), ".png"), scenes.frames[i].image);
    cloud::write_pcd(out / numbered_file("cloud_", static_cast<int>(i), ".pcd"), scenes.frames[i].scan.cloud);
  }
  return scenes;
}

}  // namespace furrow::synth
