// Simulated camera + LiDAR calibration captures: a chessboard on a stand in a field (ground,
// stones, maize stems, a cage wall), seen by a VLP-16 and by a camera with a known
// camera_from_lidar. Writes cloud_NNN.pcd (binary: x y z intensity ring azimuth),
// image_NNN.png (colour) and truth.yaml. Same seed, same bytes.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/cloud/point_cloud.h"
#include "core/synth/capture_set.h"
#include "core/synth/chessboard.h"
#include "core/synth/imaging.h"
#include "core/synth/lidar.h"
#include "core/synth/scene.h"
#include "core/util/progress.h"

namespace furrow::synth {

// Camera 12 cm below and 5 cm ahead of the LiDAR, looking along its x axis, with a small
// mounting misalignment (about 1.3 degrees).
camera::Pose default_camera_from_lidar();
// An 8x5 board of 10 cm squares (1.0 m x 0.7 m with margins): large enough for several rings,
// and one even count so the detector's corner order is unambiguous.
Chessboard default_lidar_board();

struct LidarSetOptions {
  camera::Intrinsics camera = default_camera();          // truth: camera_matrix, distortion_coefficients
  SpinningLidar lidar;                                    // VLP-16 defaults
  camera::Pose camera_from_lidar = default_camera_from_lidar();  // truth: camera_from_lidar
  Chessboard board = default_lidar_board();
  bool board_stand = true;                                // legs under the board
  double lidar_height_m = 1.0;                            // LiDAR origin above the ground
  double min_board_distance_m = 2.5;                      // board centre distance range from the LiDAR
  double max_board_distance_m = 6.0;
  double max_board_yaw_deg = 35;                          // board turned about the vertical
  double max_board_pitch_deg = 15;                        // board leaned back or forward
  int stones = 30;                                        // boxes 5-10 cm high on the ground
  int stems = 60;                                         // maize stems in two rows beside the board
  bool wall = true;                                       // a cage wall 12 m ahead
  ImagingOptions imaging;
  int views = 10;                                         // board placements
  std::uint64_t seed = 1;

  void validate() const;
};

struct LidarView {
  int index = 0;
  Scene scene;                         // world frame: z up, ground z = 0
  camera::Pose world_from_lidar;
  camera::Pose lidar_from_board;
  int board_primitive = -1;            // index in scene.primitives
  LidarScan scan;                      // sensor-frame cloud + per-point primitive
  CameraShot shot;                     // image, camera_from_board, corner pixels
  std::string cloud_file;
};

void generate_lidar_views(const LidarSetOptions& options, const Progress& progress,
                          const std::function<void(LidarView&&)>& sink);
// Writes cloud_NNN.pcd, image_NNN.png and truth.yaml (camera intrinsics under the mono keys,
// camera_from_lidar 4x4, LiDAR model, per-view lidar_from_board, corners in pixels and in the
// LiDAR frame, board point and ring counts).
SetReport write_lidar_set(const LidarSetOptions& options, const std::filesystem::path& out, const Progress& progress);

}  // namespace furrow::synth
