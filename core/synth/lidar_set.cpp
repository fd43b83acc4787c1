// Camera + LiDAR sets: per view a fresh field scene around a board placed where both sensors
// see it, one LiDAR revolution and one camera image.
#include "core/synth/lidar_set.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <set>

#include <Eigen/Geometry>

#include "core/cloud/pcd_io.h"
#include "core/io/atomic_file.h"
#include "core/synth/board_renderer.h"
#include "core/synth/ray_map.h"
#include "core/synth/scene_image.h"
#include "core/util/timing.h"

namespace furrow::synth {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string numbered(const char* prefix, int index, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s%03d%s", prefix, index, ext);
  return buf;
}

// Camera axes (x right, y down, z forward) in LiDAR axes (x forward, y left, z up).
Eigen::Matrix3d camera_from_lidar_axes() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return r;
}
}  // namespace

camera::Pose default_camera_from_lidar() {
  const Eigen::Matrix3d tweak =
      Eigen::AngleAxisd(Eigen::Vector3d(0.012, -0.018, 0.006).norm(), Eigen::Vector3d(0.012, -0.018, 0.006).normalized())
          .toRotationMatrix();
  const Eigen::Matrix3d r = tweak * camera_from_lidar_axes();
  const Eigen::Vector3d camera_in_lidar(0.05, 0.03, -0.12);
  return {r, -(r * camera_in_lidar)};
}

Chessboard default_lidar_board() {
  Chessboard b;
  b.cols = 8;
  b.rows = 5;
  b.square_size_m = 0.1;
  b.margin_m = 0.05;
  return b;
}

void LidarSetOptions::validate() const {
  board.validate();
  lidar.validate();
  imaging.validate();
  require(views >= 1 && views <= 1000, "LiDAR sets hold 1..1000 views");
  require(lidar_height_m > 0.1 && lidar_height_m < 5, "LiDAR height must lie in (0.1, 5) m");
  require(min_board_distance_m > lidar.min_range_m && min_board_distance_m <= max_board_distance_m,
          "board distance range must be ordered and beyond the LiDAR's minimum range");
  require(stones >= 0 && stems >= 0, "stone and stem counts must not be negative");
}

namespace {

Scene field(const LidarSetOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scene scene;
  scene.add(Plane{}, Surface{"ground", 0.25, {0.16f, 0.22f, 0.30f}, 0.35});  // brown soil (BGR)
  for (int i = 0; i < o.stones; ++i) {
    // Stones and clods, 5-10 cm high, scattered in front of the rig.
    const double x = 1.0 + 11.0 * unit(rng), y = -4.0 + 8.0 * unit(rng);
    const double hz = 0.025 + 0.025 * unit(rng);
    Box b;
    b.half_extents = {0.03 + 0.05 * unit(rng), 0.03 + 0.05 * unit(rng), hz};
    b.world_from_local = camera::Pose(Eigen::AngleAxisd(unit(rng) * 3.14159, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                      {x, y, hz * 0.8});  // partly buried
    const float g = static_cast<float>(0.3 + 0.2 * unit(rng));
    scene.add(b, Surface{"stone", 0.3 + 0.2 * unit(rng), {g * 0.9f, g, g * 1.05f}, 0.2});
  }
  for (int i = 0; i < o.stems; ++i) {
    // Two maize rows 0.65 m apart on each side, plants every ~0.25 m, well clear of the board.
    const int row = i % 4;
    const double y = (row < 2 ? 1.6 + 0.65 * row : -1.6 - 0.65 * (row - 2)) + 0.03 * (unit(rng) - 0.5);
    const double x = 1.0 + 0.25 * (i / 4) + 0.05 * (unit(rng) - 0.5);
    Cylinder c;
    c.base = {x, y, 0.0};
    c.axis = Eigen::Vector3d(0.05 * (unit(rng) - 0.5), 0.05 * (unit(rng) - 0.5), 1.0).normalized();
    c.radius = 0.01 + 0.006 * unit(rng);
    c.length = 1.5 + 0.6 * unit(rng);
    scene.add(c, Surface{"stem", 0.45, {0.10f, 0.45f, 0.18f}, 0.1});
  }
  if (o.wall) {
    Rectangle wall;
    wall.world_from_local = camera::Pose(Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                                         {12.0, 0.0, 1.0});
    wall.half_x = 1.0;  // local x is world -z after the rotation: 2 m high
    wall.half_y = 6.0;
    scene.add(wall, Surface{"wall", 0.2, {0.22f, 0.22f, 0.24f}, 0.15});
  }
  return scene;
}

}  // namespace

void generate_lidar_views(const LidarSetOptions& o, const Progress& progress,
                          const std::function<void(LidarView&&)>& sink) {
  o.validate();
  const RayMap rays(o.camera);
  const camera::Pose world_from_lidar(Eigen::Matrix3d::Identity(), {0, 0, o.lidar_height_m});
  const camera::Pose world_from_camera = world_from_lidar * o.camera_from_lidar.inverse();
  std::mt19937_64 rng(mix(o.seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Board facing the rig: board x to the rig's right (-y), board y down (-z), normal away (+x).
  Eigen::Matrix3d facing;
  facing.col(0) = -Eigen::Vector3d::UnitY();
  facing.col(1) = -Eigen::Vector3d::UnitZ();
  facing.col(2) = Eigen::Vector3d::UnitX();
  const double half_hfov = std::atan2(o.camera.width / 2.0, o.camera.fx);
  const std::vector<Eigen::Vector3d> outline = o.board.paper_corners();
  const std::vector<Eigen::Vector3d> corners = o.board.corners();
  for (int i = 0; i < o.views; ++i) {
    progress.check();
    progress.report(static_cast<double>(i) / o.views, "simulating view " + std::to_string(i));
    LidarView view;
    view.index = i;
    view.world_from_lidar = world_from_lidar;
    camera::Pose world_from_board;
    bool placed = false;
    for (int attempt = 0; attempt < 500 && !placed; ++attempt) {
      const double d = o.min_board_distance_m + (o.max_board_distance_m - o.min_board_distance_m) * unit(rng);
      const double az = (2 * unit(rng) - 1) * 0.7 * half_hfov;
      const double zc = 0.8 + 0.5 * unit(rng);
      const double yaw = (2 * unit(rng) - 1) * o.max_board_yaw_deg;
      const double pitch = (2 * unit(rng) - 1) * o.max_board_pitch_deg;
      const double roll = (2 * unit(rng) - 1) * 5;
      const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() * facing *
                                Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                                Eigen::AngleAxisd(roll * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d centre(d * std::cos(az), d * std::sin(az), zc);
      if (std::abs(centre.y()) > 1.1) continue;  // stay in the corridor between the maize rows
      world_from_board = camera::Pose(r, centre - r * o.board.centre());
      // Whole paper inside the image with margin, above the ground, facing the camera.
      const camera::Pose cam_from_board = world_from_camera.inverse() * world_from_board;
      bool ok = cam_from_board.inverse().translation.z() < 0;
      for (const Eigen::Vector3d& c : outline) {
        const Eigen::Vector3d pw = world_from_board * c;
        const Eigen::Vector3d pc = cam_from_board * c;
        if (pw.z() < 0.1 || pc.z() <= 0.1) {
          ok = false;
          break;
        }
        const Eigen::Vector2d px = camera::project(o.camera, pc);
        ok = ok && px.x() > 20 && px.y() > 20 && px.x() < o.camera.width - 21 && px.y() < o.camera.height - 21;
      }
      if (!ok) continue;
      view.scene = field(o, rng);
      view.board_primitive = add_board_on_stand(view.scene, o.board, world_from_board, o.board_stand);
      // A calibration capture needs every corner in plain view of the camera: no stem or stone
      // in front of it.
      for (const Eigen::Vector3d& c : corners) {
        const Eigen::Vector3d target = world_from_board * c;
        const Eigen::Vector3d ray = target - world_from_camera.translation;
        const auto hit = view.scene.cast(world_from_camera.translation, ray.normalized(), 1e-6, ray.norm() + 0.01);
        if (!hit || hit->primitive != view.board_primitive) {
          ok = false;
          break;
        }
      }
      placed = ok;
    }
    require(placed, "cannot place the board in plain view of the camera: widen the distance range or use a smaller board");
    view.lidar_from_board = world_from_lidar.inverse() * world_from_board;
    view.scan = scan_scene(o.lidar, view.scene, world_from_lidar, mix(o.seed * 7919 + static_cast<std::uint64_t>(i)));
    ImagingOptions im = o.imaging;
    im.exposure *= 0.85 + 0.3 * unit(rng);
    view.shot.image = render_scene_image(view.scene, rays, world_from_camera, im, mix(o.seed * 104729 + static_cast<std::uint64_t>(i)));
    view.shot.camera_from_board = o.camera_from_lidar * view.lidar_from_board;
    view.shot.corners = project_corners(o.camera, o.board, *view.shot.camera_from_board);
    view.shot.corners_inside = static_cast<int>(view.shot.corners.size());
    view.shot.file = numbered("image_", i, ".png");
    view.cloud_file = numbered("cloud_", i, ".pcd");
    sink(std::move(view));
  }
  progress.report(1, "done");
}

SetReport write_lidar_set(const LidarSetOptions& o, const std::filesystem::path& out, const Progress& progress) {
  Stopwatch total;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  require(!ec && std::filesystem::is_directory(out), "cannot create output folder " + out.string());
  SetReport report;
  report.folder = out;
  report.truth_file = out / "truth.yaml";
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "generator" << "furrow synth lidar";
  fs << "seed" << std::to_string(o.seed);
  fs << "camera_model" << camera::to_string(o.camera.model);
  fs << "image_width" << o.camera.width;
  fs << "image_height" << o.camera.height;
  write_intrinsics(fs, o.camera, "camera_matrix", "distortion_coefficients");
  fs << "camera_from_lidar" << cv::Mat(o.camera_from_lidar.cv_matrix());
  fs << "lidar_rings" << o.lidar.rings();
  fs << "lidar_elevations_deg" << cv::Mat(o.lidar.elevations_deg, true).reshape(1, 1);
  fs << "lidar_azimuth_step_deg" << o.lidar.azimuth_step_deg;
  fs << "lidar_range_noise_sigma_m" << o.lidar.range_noise_sigma_m;
  fs << "lidar_min_range_m" << o.lidar.min_range_m;
  fs << "lidar_max_range_m" << o.lidar.max_range_m;
  fs << "lidar_height_m" << o.lidar_height_m;
  write_board(fs, o.board);
  fs << "views" << "[";
  double write_ms = 0;
  Stopwatch render;
  generate_lidar_views(o, progress, [&](LidarView&& v) {
    Stopwatch w;
    write_png(out / v.shot.file, v.shot.image);
    cloud::write_pcd(out / v.cloud_file, v.scan.cloud);
    report.images += 1;
    ++report.views;
    std::set<int> rings;
    int board_points = 0;
    for (size_t k = 0; k < v.scan.primitive.size(); ++k)
      if (v.scan.primitive[k] == v.board_primitive) {
        ++board_points;
        rings.insert(v.scan.cloud.points[k].ring);
      }
    cv::Mat corners_lidar(o.board.cols * o.board.rows, 3, CV_64F);
    const auto corners = o.board.corners();
    for (size_t k = 0; k < corners.size(); ++k) {
      const Eigen::Vector3d p = v.lidar_from_board * corners[k];
      for (int a = 0; a < 3; ++a) corners_lidar.at<double>(static_cast<int>(k), a) = p(a);
    }
    cv::Mat outline_lidar(4, 3, CV_64F);
    const auto paper = o.board.paper_corners();
    for (size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = v.lidar_from_board * paper[k];
      for (int a = 0; a < 3; ++a) outline_lidar.at<double>(static_cast<int>(k), a) = p(a);
    }
    fs << "{";
    fs << "index" << v.index;
    fs << "image_file" << v.shot.file;
    fs << "cloud_file" << v.cloud_file;
    fs << "points" << static_cast<int>(v.scan.cloud.size());
    fs << "board_points" << board_points;
    fs << "board_rings" << static_cast<int>(rings.size());
    fs << "lidar_from_board" << cv::Mat(v.lidar_from_board.cv_matrix());
    fs << "camera_from_board" << cv::Mat(v.shot.camera_from_board->cv_matrix());
    fs << "corners" << corners_mat(v.shot.corners);
    fs << "corners_lidar" << corners_lidar;
    fs << "board_outline_lidar" << outline_lidar;
    fs << "}";
    write_ms += w.elapsed_ms();
  });
  fs << "]";
  io::write_file_atomic(report.truth_file, fs.releaseAndGetString());
  report.total_ms = total.elapsed_ms();
  report.write_ms = write_ms;
  report.render_ms = render.elapsed_ms() - write_ms;
  return report;
}

}  // namespace furrow::synth
