// Camera + VLP-16 calibration scenes with exact truth for both camera-LiDAR targets (a
// chessboard on a backing board, or a plain W x H rectangle), and the failure cases technicians
// meet: boards so far that only 3-4 rings cross them, all boards parallel, clutter and a wall
// just behind the board, a LiDAR mounted upside down, a range offset. Fast by design: only the
// camera's sector is ray cast and images are rendered only when asked for (the corner pixels
// come from projecting the truth). Same options and seed, same output.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/synth/chessboard.h"
#include "core/synth/lidar.h"
#include "core/synth/scene.h"

namespace furrow::synth {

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
  double min_board_distance_m = 2.0;       // board centre from the LiDAR (FewRings overrides)
  double max_board_distance_m = 4.0;
  double max_board_yaw_deg = 35;
  double max_board_pitch_deg = 20;
  double max_board_roll_deg = 10;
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
// --intrinsics), truth.yaml and, for a plain board, image_corners.json with the four outline
// corners per image as a technician would click them (0.5 px noise, a different start corner
// and direction per image). Returns the scenes written.
LidarCalScenes write_lidar_cal_set(LidarCalSceneOptions options, const std::filesystem::path& out);

}  // namespace furrow::synth
