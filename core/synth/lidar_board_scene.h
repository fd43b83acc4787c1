// Camera + VLP-16 calibration scenes with exact truth for both camera-LiDAR targets (a
// chessboard on a backing board, or a plain W x H rectangle), and the failure cases technicians
// meet: boards so far that only 3-4 rings cross them, all boards parallel, clutter and a wall
// just behind the board, a LiDAR mounted upside down, a range offset. Fast by design: only the
// camera's sector is ray cast and images are rendered only when asked for (the corner pixels
// come from projecting the truth). Same options and seed, same output. This is the one
// camera-LiDAR simulator: `furrow synth lidar`, `synth lidarcal` and the demo all write through it
// (`field` adds the maize field around the board that the overlay's obstacles come from).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/synth/chessboard.h"
#include "core/synth/imaging.h"
#include "core/synth/lidar.h"
#include "core/synth/scene.h"

namespace furrow::synth {

// Camera 12 cm below and 5 cm ahead of the LiDAR, looking along its x axis, with a small
// mounting misalignment (about 1.3 degrees).
camera::Pose default_camera_from_lidar();
// An 8x5 board of 10 cm squares on a backing board with a 5 cm margin: 1.0 m x 0.7 m, large enough
// for several rings, and one even count so the detector's corner order is unambiguous.
Chessboard default_lidar_board();

enum class LidarCalFailure {
  None,
  FewRings,        // boards 6-7 m away: 3-4 rings on a 0.7 m board
  ParallelBoards,  // every board faces the rig square on: normals all equal
  ClutterAndWall,  // a wall 0.5 m behind each board, poles and boxes beside it
  UpsideDown,      // the LiDAR mounted rolled 180 degrees about its x axis
};
std::string to_string(LidarCalFailure failure);
LidarCalFailure lidar_failure_from_string(const std::string& name);  // throws furrow::Error

// The target in the scene. Board frame: origin at the board centre, x along the width, y along
// the height, z away from the printed face (the frame calib::LidarTarget uses).
struct LidarCalBoard {
  bool plain = false;                      // true: a plain rectangle of plain_width_m x plain_height_m
  Chessboard chessboard = lidar_cal_chessboard();  // pattern; its paper (with margin) is the backing board
  double plain_width_m = 1.0;
  double plain_height_m = 0.7;

  static Chessboard lidar_cal_chessboard();  // 8x5 inner corners, 0.1 m squares, 0.05 m margin: 1.0 x 0.7 m
  double width_m() const;
  double height_m() const;
  std::vector<Eigen::Vector3d> outline() const;  // 4 corners, order as calib::LidarTarget::outline()
  std::vector<Eigen::Vector3d> corners() const;  // chessboard inner corners (OpenCV order); empty when plain
};

struct LidarCalSceneOptions {
  camera::Intrinsics camera;               // default: synth::default_camera()
  SpinningLidar lidar;                     // VLP-16; range noise and offset here
  camera::Pose camera_from_lidar;          // default: default_camera_from_lidar() (upside down: rolled)
  LidarCalBoard board;
  LidarCalFailure failure = LidarCalFailure::None;
  int poses = 10;
  double lidar_height_m = 1.0;
  // Poses as the capture guide (docs/capture.md) asks for: the board 1.5-3 m away, turned, tilted
  // and rolled in its own plane up to a diamond, since ring end points on slanted edges pin the
  // LiDAR's height, which a level board's rings (2 degrees apart) leave loose.
  double min_board_distance_m = 1.5;       // board centre from the LiDAR (FewRings overrides)
  double max_board_distance_m = 3.0;
  double max_board_yaw_deg = 35;
  double max_board_pitch_deg = 20;
  double max_board_roll_deg = 40;
  // A field around the board: stones on the ground, maize rows on both sides beyond 1.6 m and a
  // cage wall 12 m ahead; the board then stays in the corridor between the rows, with every corner
  // in plain view of the camera. Drawn from its own random stream, so the board poses and LiDAR
  // noise of a seed do not change with it.
  bool field = false;
  int field_stones = 30;                   // boxes 5-10 cm high
  int field_stems = 60;                    // maize stems, four rows
  bool render_images = false;              // render each camera image (slow: ~1 s at 1280x720)
  std::uint64_t seed = 1;

  LidarCalSceneOptions();
  void validate() const;
};

struct LidarCalPose {
  int index = 0;
  Scene scene;                             // world: z up, ground z = 0
  int board_primitive = -1;
  camera::Pose lidar_from_board;           // truth, centred board frame
  camera::Pose camera_from_board;          // truth
  LidarScan scan;                          // sensor frame
  int board_points = 0;                    // truth: returns on the board
  int board_rings = 0;                     // truth: rings with a return on the board
  std::vector<Eigen::Vector2d> corner_pixels;   // chessboard inner corners, exact projection
  std::vector<Eigen::Vector2d> outline_pixels;  // the 4 outline corners, exact projection
  cv::Mat image;                           // empty unless render_images
};

struct LidarCalScenes {
  LidarCalSceneOptions options;            // as used (defaults resolved, failure applied)
  camera::Pose camera_from_lidar;          // truth
  std::vector<LidarCalPose> poses;
};

LidarCalScenes simulate_lidar_cal(const LidarCalSceneOptions& options);

// Writes image_NNN.png, cloud_NNN.pcd (binary), intrinsics.yaml (OpenCV, readable by
// --intrinsics), truth.yaml (also readable by --intrinsics: the mono camera keys, and for a
// chessboard the board keys board_width/board_height (inner corners), square_size and
// board_margin that `--target chessboard:COLSxROWS:SQUARE:MARGIN` takes) and, for a plain board, image_corners.json with the four outline
// corners per image as a technician would click them (0.5 px noise, a different start corner
// and direction per image). Returns the scenes written.
LidarCalScenes write_lidar_cal_set(LidarCalSceneOptions options, const std::filesystem::path& out);

}  // namespace furrow::synth
