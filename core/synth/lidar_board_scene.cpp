// Calibration scenes for camera-LiDAR: per pose a small scene (ground, the board on two legs,
// clutter for the failure case), one VLP-16 revolution over the camera's sector and the exact
// projection of the board's corners; optionally the rendered image.
#include "core/synth/lidar_board_scene.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/cloud/pcd_io.h"
#include "core/io/atomic_file.h"
#include "core/io/calibration_file.h"
#include "core/synth/capture_set.h"
#include "core/synth/ray_map.h"
#include "core/synth/seeding.h"
#include "core/synth/scene_image.h"
#include "core/util/error.h"

namespace furrow::synth {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Camera axes (x right, y down, z forward) in LiDAR axes (x forward, y left, z up).
Eigen::Matrix3d camera_from_lidar_axes() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return r;
}

// Stones, maize rows and a wall around the board (LidarCalSceneOptions::field).
void add_field(Scene& scene, const LidarCalSceneOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < o.field_stones; ++i) {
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
  for (int i = 0; i < o.field_stems; ++i) {
    // Two maize rows 0.65 m apart on each side, plants every ~0.25 m, clear of the board's corridor.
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
  Rectangle wall;
  wall.world_from_local = camera::Pose(Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix(), {12.0, 0.0, 1.0});
  wall.half_x = 1.0;  // local x is world -z after the rotation: 2 m high
  wall.half_y = 6.0;
  scene.add(wall, Surface{"wall", 0.2, {0.22f, 0.22f, 0.24f}, 0.15});
}

camera::Pose upside_down() { return {Eigen::AngleAxisd(180 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d::Zero()}; }

// The board (centred frame) and two legs from its lower edge to the ground, 2 cm behind it.
int add_board(Scene& scene, const LidarCalBoard& b, const camera::Pose& world_from_board) {
  int index = -1;
  if (b.plain) {
    Rectangle r;
    r.world_from_local = world_from_board;
    r.half_x = b.plain_width_m / 2;
    r.half_y = b.plain_height_m / 2;
    index = scene.add(r, Surface{"board", 0.7, {0.75f, 0.75f, 0.75f}, 0});
  } else {
    const camera::Pose world_from_pattern = world_from_board * camera::Pose(Eigen::Matrix3d::Identity(), -b.chessboard.centre());
    index = scene.add(BoardPrimitive{b.chessboard, world_from_pattern}, Surface{"board", b.chessboard.white_reflectance, {0.8f, 0.8f, 0.8f}, 0});
  }
  const double w = b.width_m() / 2, h = b.height_m() / 2;
  for (double u : {-0.7 * w, 0.7 * w}) {
    const Eigen::Vector3d top = world_from_board * Eigen::Vector3d(u, h, 0.02);
    if (top.z() <= 0.01) continue;
    Cylinder leg;
    leg.base = {top.x(), top.y(), 0.0};
    leg.radius = 0.015;
    leg.length = top.z();
    scene.add(leg, Surface{"stand", 0.15, {0.08f, 0.08f, 0.09f}, 0});
  }
  return index;
}

void add_clutter(Scene& scene, const camera::Pose& world_from_board, const LidarCalBoard& b, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // A wall 0.5 m behind the board, parallel to it, much larger (a shed, a cage side).
  Rectangle wall;
  const Eigen::Matrix3d r = world_from_board.rotation;
  const Eigen::Vector3d behind = world_from_board * Eigen::Vector3d(0, 0, 0.5);
  wall.world_from_local = camera::Pose(r, {behind.x(), behind.y(), 1.5});
  wall.half_x = 3.0;
  wall.half_y = 1.5;
  scene.add(wall, Surface{"wall", 0.25, {0.22f, 0.22f, 0.24f}, 0.1});
  // Poles beside the board and boxes on the ground in front of the wall.
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector3d p = world_from_board * Eigen::Vector3d(side * (b.width_m() / 2 + 0.35 + 0.2 * unit(rng)), 0, -0.4);
    Cylinder pole;
    pole.base = {p.x(), p.y(), 0};
    pole.radius = 0.04;
    pole.length = 1.8;
    scene.add(pole, Surface{"pole", 0.3, {0.2f, 0.3f, 0.35f}, 0});
  }
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = world_from_board * Eigen::Vector3d((unit(rng) - 0.5) * 3.0, 0, -0.3 - 0.8 * unit(rng));
    Box box;
    box.half_extents = {0.1 + 0.1 * unit(rng), 0.1 + 0.1 * unit(rng), 0.1 + 0.1 * unit(rng)};
    box.world_from_local = camera::Pose(Eigen::AngleAxisd(unit(rng) * 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                        {p.x(), p.y(), box.half_extents.z()});
    scene.add(box, Surface{"box", 0.4, {0.3f, 0.3f, 0.3f}, 0});
  }
}

}  // namespace

camera::Pose default_camera_from_lidar() {
  const Eigen::Vector3d tweak_axis(0.012, -0.018, 0.006);
  const Eigen::Matrix3d tweak = Eigen::AngleAxisd(tweak_axis.norm(), tweak_axis.normalized()).toRotationMatrix();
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

std::string to_string(LidarCalFailure f) {
  switch (f) {
    case LidarCalFailure::None: return "none";
    case LidarCalFailure::FewRings: return "few-rings";
    case LidarCalFailure::ParallelBoards: return "parallel";
    case LidarCalFailure::ClutterAndWall: return "clutter";
    case LidarCalFailure::UpsideDown: return "upside-down";
  }
  return "none";
}

LidarCalFailure lidar_failure_from_string(const std::string& name) {
  for (LidarCalFailure f : {LidarCalFailure::None, LidarCalFailure::FewRings, LidarCalFailure::ParallelBoards,
                            LidarCalFailure::ClutterAndWall, LidarCalFailure::UpsideDown})
    if (to_string(f) == name) return f;
  throw Error("unknown failure case '" + name + "': use none, few-rings, parallel, clutter or upside-down");
}

Chessboard LidarCalBoard::lidar_cal_chessboard() { return default_lidar_board(); }
double LidarCalBoard::width_m() const { return plain ? plain_width_m : chessboard.paper_max().x() - chessboard.paper_min().x(); }
double LidarCalBoard::height_m() const { return plain ? plain_height_m : chessboard.paper_max().y() - chessboard.paper_min().y(); }

std::vector<Eigen::Vector3d> LidarCalBoard::outline() const {
  const double w = width_m() / 2, h = height_m() / 2;
  return {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}};
}

std::vector<Eigen::Vector3d> LidarCalBoard::corners() const {
  std::vector<Eigen::Vector3d> out;
  if (plain) return out;
  for (const Eigen::Vector3d& c : chessboard.corners()) out.push_back(c - chessboard.centre());
  return out;
}

LidarCalSceneOptions::LidarCalSceneOptions() : camera(default_camera()), camera_from_lidar(default_camera_from_lidar()) {
  lidar.sector_width_deg = 120;  // the camera sees +-35 degrees; margin for the board's edges
}

void LidarCalSceneOptions::validate() const {
  lidar.validate();
  require(poses >= 1 && poses <= 200, "a calibration scene holds 1..200 poses");
  require(board.plain ? board.plain_width_m > 0.1 && board.plain_height_m > 0.1 : true, "plain board must be larger than 0.1 m");
  if (!board.plain) board.chessboard.validate();
  require(min_board_distance_m > lidar.min_range_m && min_board_distance_m <= max_board_distance_m,
          "board distance range must be ordered and beyond the LiDAR's minimum range");
  require(lidar_height_m > 0.2 && lidar_height_m < 5, "LiDAR height must lie in (0.2, 5) m");
  require(field_stones >= 0 && field_stems >= 0 && field_stones <= 10000 && field_stems <= 10000,
          "field stone and stem counts must lie in 0..10000");
}

LidarCalScenes simulate_lidar_cal(const LidarCalSceneOptions& options) {
  LidarCalScenes out;
  LidarCalSceneOptions& o = out.options;
  o = options;
  if (o.failure == LidarCalFailure::FewRings) {  // a level board far away
    o.min_board_distance_m = 6.3;
    o.max_board_distance_m = 7.0;
    o.max_board_roll_deg = std::min(o.max_board_roll_deg, 10.0);
  }
  if (o.failure == LidarCalFailure::UpsideDown) o.camera_from_lidar = o.camera_from_lidar * upside_down();
  o.validate();
  out.camera_from_lidar = o.camera_from_lidar;
  const Eigen::Vector3d lidar_origin(0, 0, o.lidar_height_m);
  // The camera sits on the rig as in the normal mounting; only the LiDAR's own frame rolls.
  const camera::Pose world_from_mount(Eigen::Matrix3d::Identity(), lidar_origin);
  const camera::Pose world_from_lidar =
      o.failure == LidarCalFailure::UpsideDown ? world_from_mount * upside_down() : world_from_mount;
  const camera::Pose world_from_camera = world_from_lidar * o.camera_from_lidar.inverse();
  std::mt19937_64 rng(mix_seed(o.seed));
  std::mt19937_64 field_rng(mix_seed(o.seed ^ 0xF1E1DULL));  // its own stream: see LidarCalSceneOptions::field
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Matrix3d facing;  // board x to the rig's right, y down, z away from the rig
  facing.col(0) = -Eigen::Vector3d::UnitY();
  facing.col(1) = -Eigen::Vector3d::UnitZ();
  facing.col(2) = Eigen::Vector3d::UnitX();
  const double half_hfov = std::atan2(o.camera.width / 2.0, o.camera.fx);
  const std::vector<Eigen::Vector3d> outline = o.board.outline(), corners = o.board.corners();
  const bool parallel = o.failure == LidarCalFailure::ParallelBoards;
  std::unique_ptr<RayMap> rays;
  if (o.render_images) rays = std::make_unique<RayMap>(o.camera);
  for (int i = 0; i < o.poses; ++i) {
    LidarCalPose pose;
    pose.index = i;
    camera::Pose world_from_board;
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      const double d = o.min_board_distance_m + (o.max_board_distance_m - o.min_board_distance_m) * unit(rng);
      const double az = (2 * unit(rng) - 1) * 0.6 * half_hfov;
      const double zc = 0.7 + 0.6 * unit(rng);
      const double yaw = parallel ? 0 : (2 * unit(rng) - 1) * o.max_board_yaw_deg;
      const double pitch = parallel ? 0 : (2 * unit(rng) - 1) * o.max_board_pitch_deg;
      const double roll = parallel ? 0 : (2 * unit(rng) - 1) * o.max_board_roll_deg;
      const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() * facing *
                                Eigen::AngleAxisd(pitch * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                                Eigen::AngleAxisd(roll * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      world_from_board = camera::Pose(r, Eigen::Vector3d(d * std::cos(az), d * std::sin(az), zc));
      const camera::Pose cam_from_board = world_from_camera.inverse() * world_from_board;
      bool ok = cam_from_board.inverse().translation.z() < 0;  // printed face towards the camera
      for (const Eigen::Vector3d& c : outline) {
        const Eigen::Vector3d pw = world_from_board * c, pc = cam_from_board * c;
        // Within the LiDAR's beams, with a ring passing beyond each corner as in a good capture
        // (the detector copes with a board reaching past them, but cannot check its size then).
        const Eigen::Vector3d pl = world_from_lidar.inverse() * pw;
        const double el_deg = std::atan2(pl.z(), std::hypot(pl.x(), pl.y())) / kDeg;
        ok = ok && el_deg > o.lidar.elevations_deg.front() + 0.5 && el_deg < o.lidar.elevations_deg.back() - 0.5;
        if (pw.z() < 0.15 || pc.z() <= 0.3 || (o.field && std::abs(pw.y()) > 1.45)) {  // field: between the rows
          ok = false;
          break;
        }
        const Eigen::Vector2d px = camera::project(o.camera, pc);
        ok = ok && px.x() > 20 && px.y() > 20 && px.x() < o.camera.width - 21 && px.y() < o.camera.height - 21;
      }
      if (ok && o.field) {
        // A calibration capture needs the whole board in plain view: no stem or stone in front of
        // its outline or corners.
        Scene scene;
        const int board = add_board(scene, o.board, world_from_board);
        scene.add(Plane{}, Surface{"ground", 0.25, {0.16f, 0.22f, 0.30f}, 0.35});
        add_field(scene, o, field_rng);
        std::vector<Eigen::Vector3d> check = corners;
        for (const Eigen::Vector3d& c : outline) check.push_back(0.97 * c);  // just inside the edge
        for (const Eigen::Vector3d& c : check) {
          const Eigen::Vector3d ray = world_from_board * c - world_from_camera.translation;
          const auto hit = scene.cast(world_from_camera.translation, ray.normalized(), 1e-6, ray.norm() + 0.01);
          if (!hit || hit->primitive != board) {
            ok = false;
            break;
          }
        }
        if (ok) {
          pose.scene = std::move(scene);
          pose.board_primitive = board;
        }
      }
      placed = ok;
    }
    require(placed, "cannot place the board in view of the camera: widen the distance range or use a smaller board");
    if (!o.field) {
      pose.board_primitive = add_board(pose.scene, o.board, world_from_board);
      pose.scene.add(Plane{}, Surface{"ground", 0.25, {0.16f, 0.22f, 0.30f}, 0.35});
    }
    if (o.failure == LidarCalFailure::ClutterAndWall) add_clutter(pose.scene, world_from_board, o.board, rng);
    pose.lidar_from_board = world_from_lidar.inverse() * world_from_board;
    pose.camera_from_board = o.camera_from_lidar * pose.lidar_from_board;
    pose.scan = scan_scene(o.lidar, pose.scene, world_from_lidar, mix_seed(o.seed * 7919 + static_cast<std::uint64_t>(i)));
    std::set<int> rings;
    for (size_t k = 0; k < pose.scan.primitive.size(); ++k)
      if (pose.scan.primitive[k] == pose.board_primitive) {
        ++pose.board_points;
        rings.insert(pose.scan.cloud.points[k].ring);
      }
    pose.board_rings = static_cast<int>(rings.size());
    for (const Eigen::Vector3d& c : corners) pose.corner_pixels.push_back(camera::project(o.camera, pose.camera_from_board * c));
    for (const Eigen::Vector3d& c : outline) pose.outline_pixels.push_back(camera::project(o.camera, pose.camera_from_board * c));
    if (rays) {
      ImagingOptions im;
      pose.image = render_scene_image(pose.scene, *rays, world_from_camera, im, mix_seed(o.seed * 104729 + static_cast<std::uint64_t>(i)));
    }
    out.poses.push_back(std::move(pose));
  }
  return out;
}

LidarCalScenes write_lidar_cal_set(LidarCalSceneOptions options, const std::filesystem::path& out) {
  options.render_images = true;
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  require(!ec && std::filesystem::is_directory(out), "cannot create output folder " + out.string());
  LidarCalScenes scenes = simulate_lidar_cal(options);
  const LidarCalSceneOptions& o = scenes.options;

  io::CalibrationRecord intr;
  intr.cam0.intrinsics = o.camera;
  intr.board.cols = o.board.chessboard.cols;
  intr.board.rows = o.board.chessboard.rows;
  intr.board.square_size_m = o.board.chessboard.square_size_m;
  intr.frames = 0;
  io::write_calibration(intr, io::Format::OpenCv, out / "intrinsics.yaml");

  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "generator" << "furrow synth lidarcal";
  // The camera under the mono keys, so truth.yaml itself is a valid --intrinsics file.
  fs << "camera_model" << camera::to_string(o.camera.model);
  fs << "image_width" << o.camera.width;
  fs << "image_height" << o.camera.height;
  write_intrinsics(fs, o.camera, "camera_matrix", "distortion_coefficients");
  // The chessboard as --target takes it (inner corners, square, backing-board margin): the
  // simulated board's outer size is exactly make_chessboard_target's (cols + 1) s + 2 margin.
  if (!o.board.plain) write_board(fs, o.board.chessboard);
  fs << "seed" << std::to_string(o.seed);
  fs << "failure" << to_string(o.failure);
  fs << "target" << (o.board.plain ? "rect" : "chessboard");
  char target[128];
  if (o.board.plain)
    std::snprintf(target, sizeof target, "rect:%gx%g", o.board.plain_width_m, o.board.plain_height_m);
  else
    std::snprintf(target, sizeof target, "chessboard:%dx%d:%g:%g", o.board.chessboard.cols, o.board.chessboard.rows,
                  o.board.chessboard.square_size_m, o.board.chessboard.margin_m);
  fs << "target_argument" << target;
  fs << "board_width_m" << o.board.width_m();
  fs << "board_height_m" << o.board.height_m();
  fs << "camera_from_lidar" << cv::Mat(scenes.camera_from_lidar.cv_matrix());
  fs << "lidar_range_noise_sigma_m" << o.lidar.range_noise_sigma_m;
  fs << "lidar_range_offset_m" << o.lidar.range_offset_m;
  fs << "poses" << "[";
  nlohmann::json clicks = nlohmann::json::object();
  std::mt19937_64 rng(mix_seed(o.seed ^ 0xC11C5ULL));
  std::normal_distribution<double> click_noise(0.0, 0.5);
  for (const LidarCalPose& p : scenes.poses) {
    const std::string image = numbered_file("image_", p.index, ".png"), cloud = numbered_file("cloud_", p.index, ".pcd");
    write_png(out / image, p.image);
    cloud::write_pcd(out / cloud, p.scan.cloud);
    fs << "{" << "image_file" << image << "cloud_file" << cloud;
    fs << "board_points" << p.board_points << "board_rings" << p.board_rings;
    fs << "lidar_from_board" << cv::Mat(p.lidar_from_board.cv_matrix());
    fs << "camera_from_board" << cv::Mat(p.camera_from_board.cv_matrix()) << "}";
    // A technician clicks the four corners going round the board from any corner, either way.
    const int start = static_cast<int>(rng() % 4);
    const int step = rng() % 2 ? 1 : 3;
    nlohmann::json corners = nlohmann::json::array();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& c = p.outline_pixels[static_cast<size_t>((start + k * step) % 4)];
      corners.push_back({std::round((c.x() + click_noise(rng)) * 100) / 100, std::round((c.y() + click_noise(rng)) * 100) / 100});
    }
    clicks[image] = corners;
  }
  fs << "]";
  io::write_file_atomic(out / "truth.yaml", fs.releaseAndGetString());
  if (o.board.plain) io::write_file_atomic(out / "image_corners.json", clicks.dump(1) + "\n");
  return scenes;
}

}  // namespace furrow::synth
