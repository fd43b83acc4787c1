// `furrow synth mono|stereo|lidar --out DIR [--seed N] [--views N] ...`: the rig simulator's
// command line. Builds the same option structs the panels use and calls core/synth.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "app/cli/command.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_board_scene.h"
#include "core/util/timing.h"
#include "core/util/error.h"

namespace furrow::app {

namespace {

// Options every camera-side set shares on the command line.
struct CameraFlags {
  std::string out;
  std::uint64_t seed = 1;
  int views = 20;
  std::string board = "9x6";
  double square_m = 0.025;
  int width = 1280;
  int height = 720;
  bool fisheye = false;
  double noise = -1;  // < 0: the ImagingOptions default
  double blur = -1;
  int motion_blur_views = 0;
  int partly_outside_views = 0;
  int no_board_views = 0;
};

void add_camera_flags(CLI::App* cmd, CameraFlags& f) {
  cmd->add_option("--out", f.out, "Output folder (created if missing)")->required();
  cmd->add_option("--seed", f.seed, "Random seed: the same seed gives the same bytes")->capture_default_str();
  cmd->add_option("--views", f.views, "Number of good captures")->capture_default_str()->check(CLI::Range(0, 10000));
  cmd->add_option("--board", f.board, "Inner corners COLSxROWS (OpenCV patternSize)")->capture_default_str();
  cmd->add_option("--square", f.square_m, "Square size in metres")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--width", f.width, "Image width in pixels (intrinsics scale with it)")->capture_default_str();
  cmd->add_option("--height", f.height, "Image height in pixels")->capture_default_str();
  cmd->add_flag("--fisheye", f.fisheye, "Simulate an equidistant fisheye lens (k1..k4) instead of pinhole radtan");
  cmd->add_option("--noise", f.noise, "Sensor noise sigma in grey levels (default 1.5)");
  cmd->add_option("--blur", f.blur, "Gaussian optical blur sigma in pixels (default 0.7)");
  cmd->add_option("--motion-blur-views", f.motion_blur_views, "Extra captures with motion blur");
  cmd->add_option("--partly-outside-views", f.partly_outside_views, "Extra captures with the board partly outside");
  cmd->add_option("--no-board-views", f.no_board_views, "Extra captures that missed the board");
}

synth::Chessboard parse_board(const std::string& text, double square_m) {
  int cols = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X'))
    throw Error("--board '" + text + "' is not COLSxROWS inner corners, e.g. 9x6");
  synth::Chessboard board;
  board.cols = cols;
  board.rows = rows;
  board.square_size_m = square_m;
  board.validate();
  return board;
}

camera::Intrinsics camera_for(const camera::Intrinsics& base, int width, int height, bool fisheye) {
  camera::Intrinsics in = width == base.width && height == base.height ? base : synth::resized(base, width, height);
  return fisheye ? synth::as_fisheye(in) : in;
}

void apply_common(const CameraFlags& f, synth::Chessboard& board, synth::ImagingOptions& imaging,
                  synth::ViewPlanOptions& plan) {
  board = parse_board(f.board, f.square_m);
  if (f.noise >= 0) imaging.noise_sigma = f.noise;
  if (f.blur >= 0) imaging.blur_sigma_px = f.blur;
  plan.views = f.views;
  plan.motion_blur_views = f.motion_blur_views;
  plan.partly_outside_views = f.partly_outside_views;
  plan.no_board_views = f.no_board_views;
}

void add_mono(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand("mono", "Simulated mono calibration captures: view_NNN.png + truth.yaml");
  auto f = std::make_shared<CameraFlags>();
  add_camera_flags(cmd, *f);
  cmd->callback([f, &context] {
    synth::MonoSetOptions o;
    apply_common(*f, o.board, o.imaging, o.plan);
    o.camera = camera_for(o.camera, f->width, f->height, f->fisheye);
    o.seed = f->seed;
    const synth::SetReport r = synth::write_mono_set(o, f->out, Progress());
    std::cout << "synth mono: " << r.summary() << "\n";
    context.exit_code = 0;
  });
}

void add_stereo(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand("stereo", "Simulated stereo captures: left_NNN.png, right_NNN.png + truth.yaml");
  auto f = std::make_shared<CameraFlags>();
  auto right_width = std::make_shared<int>(0);
  auto right_height = std::make_shared<int>(0);
  auto baseline = std::make_shared<double>(0.12);
  add_camera_flags(cmd, *f);
  cmd->add_option("--right-width", *right_width, "Right image width (default: as the left)");
  cmd->add_option("--right-height", *right_height, "Right image height (default: as the left)");
  cmd->add_option("--baseline", *baseline, "Stereo baseline in metres")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->callback([f, right_width, right_height, baseline, &context] {
    synth::StereoSetOptions o;
    apply_common(*f, o.board, o.imaging, o.plan);
    o.left = camera_for(o.left, f->width, f->height, f->fisheye);
    o.right = camera_for(o.right, *right_width > 0 ? *right_width : f->width,
                         *right_height > 0 ? *right_height : f->height, f->fisheye);
    o.right_from_left.translation *= *baseline / o.right_from_left.translation.norm();
    o.seed = f->seed;
    const synth::SetReport r = synth::write_stereo_set(o, f->out, Progress());
    std::cout << "synth stereo: " << r.summary() << "\n";
    context.exit_code = 0;
  });
}

void add_lidar(CLI::App& group, CommandContext& context) {
  auto* cmd = group.add_subcommand(
      "lidar", "Simulated camera + VLP-16 captures of a chessboard on a stand in a maize field: cloud_NNN.pcd, image_NNN.png + truth.yaml");
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(1);
  auto views = std::make_shared<int>(10);
  auto noise = std::make_shared<double>(0.02);
  auto board = std::make_shared<std::string>("8x5");
  const synth::Chessboard lidar_board = synth::default_lidar_board();
  auto square = std::make_shared<double>(lidar_board.square_size_m);
  auto margin = std::make_shared<double>(lidar_board.margin_m);
  cmd->add_option("--out", *out, "Output folder (created if missing)")->required();
  cmd->add_option("--seed", *seed, "Random seed: the same seed gives the same bytes")->capture_default_str();
  cmd->add_option("--views", *views, "Number of board placements")->capture_default_str()->check(CLI::Range(1, 200));
  cmd->add_option("--range-noise", *noise, "LiDAR range noise sigma in metres")->capture_default_str();
  cmd->add_option("--board", *board, "Inner corners COLSxROWS")->capture_default_str();
  cmd->add_option("--square", *square, "Square size in metres")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--margin", *margin, "Backing board beyond the outer squares, metres (truth.yaml board_margin)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->callback([=, &context] {
    // The same simulator as `synth lidarcal`, with the field around the board.
    synth::LidarCalSceneOptions o;
    o.poses = *views;
    o.seed = *seed;
    o.lidar.range_noise_sigma_m = *noise;
    o.board.chessboard = parse_board(*board, *square);
    o.board.chessboard.margin_m = *margin;  // not Chessboard's paper default: the LiDAR sees the backing board
    o.field = true;
    Stopwatch total;
    const synth::LidarCalScenes sc = synth::write_lidar_cal_set(o, *out);
    int rings = 100;
    for (const auto& p : sc.poses) rings = std::min(rings, p.board_rings);
    char line[256];
    std::snprintf(line, sizeof line, "synth lidar: wrote %zu views (%zu images, %zu clouds, fewest rings on the board %d) and truth.yaml to %s in %.2f s",
                  sc.poses.size(), sc.poses.size(), sc.poses.size(), rings, out->c_str(), total.elapsed_ms() / 1000);
    std::cout << line << "\n";
    context.exit_code = 0;
  });
}

}  // namespace

void add_synth_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "synth", "Rig simulator: synthetic captures with exact ground truth");
  add_mono(group, context);
  add_stereo(group, context);
  add_lidar(group, context);
}

}  // namespace furrow::app
