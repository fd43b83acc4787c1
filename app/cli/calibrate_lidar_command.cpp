// `furrow calibrate lidar --target ... --intrinsics CAM.yaml --images I... --clouds C... [--image-corners F]
// [--roi x0,x1,y0,y1,z0,z1] --out FILE` and `furrow synth lidarcal --out DIR ...`: camera-LiDAR
// extrinsic calibration from board poses (core/calib/lidar_*), and the simulated scenes to try it on.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/command.h"
#include "core/calib/lidar_image.h"
#include "core/calib/lidar_poses.h"
#include "core/calib/lidar_report.h"
#include "core/calib/lidar_solver.h"
#include "core/calib/lidar_target.h"
#include "core/cloud/filters.h"
#include "core/io/calibration_file.h"
#include "core/synth/lidar_board_scene.h"
#include "core/util/error.h"

namespace furrow::app {
namespace {

struct LidarArgs {
  std::string target, intrinsics, image_corners, roi, out;
  std::vector<std::string> images, clouds;
  bool range_offset = false;
};

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void run_lidar(const LidarArgs& a) {
  const calib::LidarTarget target = calib::parse_lidar_target(a.target);
  require(!a.images.empty() && a.images.size() == a.clouds.size(),
          "--images has " + std::to_string(a.images.size()) + " files but --clouds has " + std::to_string(a.clouds.size()) +
              ": give one cloud per image, in the same order");
  const io::CalibrationRecord cam = io::read_calibration(a.intrinsics);
  calib::LidarPoseAssemblyOptions assembly;
  if (!a.roi.empty()) assembly.board.roi = cloud::parse_box(a.roi);
  calib::ImageCorners corners;
  if (target.kind == calib::LidarTargetKind::Chessboard) {
    require(a.image_corners.empty(), "--image-corners is for a plain board (rect:WxH); a chessboard's corners are detected");
  } else {
    require(!a.image_corners.empty(), "a plain board needs its four corners per image: --image-corners FILE (JSON {\"image.png\": [[u,v],...]})");
    corners = calib::corners_by_index(a.images, calib::read_image_corners(a.image_corners));
    assembly.missing_corners_hint = " in " + a.image_corners;
  }
  const std::vector<calib::LidarCalPoseInput> poses =
      calib::assemble_lidar_poses(cam.cam0.intrinsics, target, a.images, a.clouds, corners, assembly);
  calib::LidarCalOptions options;
  options.estimate_range_offset = a.range_offset;
  const calib::LidarCalResult r = calib::calibrate_camera_lidar(cam.cam0.intrinsics, cam.cam0.sigma, target, poses, options);

  std::cout << std::left << std::setw(34) << "pose" << std::right << std::setw(6) << "rings" << std::setw(9) << "rms mm" << std::setw(9)
            << "size mm" << std::setw(9) << "img px" << std::setw(9) << "n deg" << std::setw(9) << "dist mm" << std::setw(9) << "LOO deg"
            << "  note\n";
  for (const calib::LidarPoseReport& p : r.poses) {
    std::cout << std::left << std::setw(34) << p.name << std::right << std::setw(6) << p.rings << std::setw(9) << fixed(p.plane_rms_mm, 1)
              << std::setw(9) << fixed(p.width_error_mm, 0);
    if (p.used)
      std::cout << std::setw(9) << fixed(p.image_rms_px, 2) << std::setw(9) << fixed(p.normal_angle_deg, 2) << std::setw(9)
                << fixed(p.centroid_distance_m * 1000, 1) << std::setw(9) << fixed(p.loo_rotation_deg, 3) << "  ";
    else
      std::cout << std::setw(38) << "-" << "  refused: " << p.exclusion;
    for (const std::string& w : p.warnings) std::cout << " warning: " << w;
    std::cout << "\n";
  }
  const Eigen::Matrix4d m = r.camera_from_lidar.matrix();
  std::cout << "camera_from_lidar (LiDAR points into the camera frame: x right, y down, z forward):\n";
  for (int i = 0; i < 4; ++i)
    std::cout << "  " << fixed(m(i, 0), 6) << " " << fixed(m(i, 1), 6) << " " << fixed(m(i, 2), 6) << " " << fixed(m(i, 3), 4) << "\n";
  std::cout << "1-sigma: rotation [" << fixed(r.sigma(0) * 180 / M_PI, 3) << " " << fixed(r.sigma(1) * 180 / M_PI, 3) << " "
            << fixed(r.sigma(2) * 180 / M_PI, 3) << "] deg, translation [" << fixed(r.sigma(3) * 1000, 1) << " " << fixed(r.sigma(4) * 1000, 1)
            << " " << fixed(r.sigma(5) * 1000, 1) << "] mm" << (r.intrinsics_uncertainty_used ? " (intrinsics' uncertainty included)" : "") << "\n";
  if (r.range_offset_estimated)
    std::cout << "range offset " << fixed(r.range_offset_m * 1000, 1) << " +- " << fixed(r.range_offset_sigma_m * 1000, 1) << " mm\n";
  for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
  calib::write_lidar_calibration(a.out, r, target);
  std::cout << "wrote " << a.out << "\n";
  std::cout << calib::lidar_summary_line(r) << "\n";
}

}  // namespace

void add_calibrate_lidar_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "calibrate", "Calibrate a camera, a stereo pair or a camera-LiDAR pair");
  auto a = std::make_shared<LidarArgs>();
  CLI::App* cmd = group.add_subcommand("lidar", "Calibrate camera_from_lidar from a board seen by the camera and a spinning LiDAR");
  cmd->add_option("--target", a->target, "chessboard:COLSxROWS:SQUARE_M[:MARGIN_M] or rect:W_MxH_M")->required();
  cmd->add_option("--intrinsics", a->intrinsics, "Camera calibration file (any format Furrow reads)")->required();
  cmd->add_option("--images", a->images, "Images, one per pose")->required();
  cmd->add_option("--clouds", a->clouds, "Clouds (.pcd .ply .bin), one per image, same order")->required();
  cmd->add_option("--image-corners", a->image_corners, "Plain board: JSON {\"image.png\": [[u,v]x4]} corners in order around the board");
  cmd->add_option("--roi", a->roi, "Optional hint: x0,x1,y0,y1,z0,z1 box in the LiDAR frame (m) holding the board");
  cmd->add_flag("--range-offset", a->range_offset, "Also estimate a constant LiDAR range offset");
  cmd->add_option("--out", a->out, "Result YAML: camera_from_lidar, its 1-sigma, per-pose errors")->required();
  cmd->callback([&context, a] {
    run_lidar(*a);
    context.exit_code = 0;
  });

  CLI::App& synth = subcommand_group(root, "synth", "Rig simulator: synthetic captures with exact ground truth");
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(1);
  auto n = std::make_shared<int>(10);
  auto kind = std::make_shared<std::string>("chessboard");
  auto noise = std::make_shared<double>(0.02);
  auto offset = std::make_shared<double>(0.0);
  auto failure = std::make_shared<std::string>("none");
  CLI::App* s = synth.add_subcommand("lidarcal", "Camera + VLP-16 board scenes for `calibrate lidar`: images, clouds, intrinsics, truth");
  s->add_option("--out", *out, "Output folder (created if missing)")->required();
  s->add_option("--seed", *seed, "Random seed: the same seed gives the same files")->capture_default_str();
  s->add_option("--poses", *n, "Board poses")->capture_default_str()->check(CLI::Range(1, 200));
  s->add_option("--target", *kind, "chessboard (8x5, 0.1 m squares, 0.05 m margin) or rect (1.0 x 0.7 m)")
      ->capture_default_str()->check(CLI::IsMember({"chessboard", "rect"}));
  s->add_option("--range-noise-m", *noise, "LiDAR range noise sigma, metres")->capture_default_str();
  s->add_option("--range-offset-m", *offset, "Constant LiDAR range offset, metres")->capture_default_str();
  s->add_option("--failure", *failure, "none, few-rings, parallel, clutter or upside-down")->capture_default_str();
  s->callback([=, &context] {
    synth::LidarCalSceneOptions o;
    o.seed = *seed;
    o.poses = *n;
    o.board.plain = *kind == "rect";
    o.lidar.range_noise_sigma_m = *noise;
    o.lidar.range_offset_m = *offset;
    o.failure = synth::lidar_failure_from_string(*failure);
    const synth::LidarCalScenes sc = synth::write_lidar_cal_set(o, *out);
    int rings = 100;
    for (const auto& p : sc.poses) rings = std::min(rings, p.board_rings);
    std::cout << "synth lidarcal: " << sc.poses.size() << " poses (" << *kind << ", failure " << *failure << ", fewest rings on the board "
              << rings << ") in " << *out << "\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
