// The camera side of camera-LiDAR calibration: the board's pose in the camera frame from its
// image points (chessboard corners from core/board, or four clicked corners of a plain board),
// and the reading of `--image-corners` files.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/lidar_target.h"
#include "core/camera/camera_model.h"
#include "core/camera/pose.h"

namespace furrow::calib {

struct BoardInImage {
  std::vector<Eigen::Vector3d> object_points;  // board frame (calib::LidarTarget's), same order as image_points
  std::vector<Eigen::Vector2d> image_points;   // pixels
  camera::Pose camera_from_board;
  double rms_px = 0;
};

// solvePnP (IPPE for the planar start, then Levenberg-Marquardt) for points of a planar board.
BoardInImage board_pose_from_points(const camera::Intrinsics& intrinsics, const std::vector<Eigen::Vector3d>& object_points,
                                    const std::vector<Eigen::Vector2d>& image_points);

// Four corners clicked in order around a plain board, either direction, from any corner: tries
// the eight assignments to the target's outline and keeps the one that reprojects best (the
// others put the width on the height edge or see the board from behind). Throws furrow::Error
// when no assignment fits within `max_rms_px` (the corners are not in order around the board,
// or the board size is wrong).
BoardInImage board_pose_from_clicks(const camera::Intrinsics& intrinsics, const LidarTarget& target,
                                    const std::array<Eigen::Vector2d, 4>& clicks, double max_rms_px = 8.0);

// `{"<image file name>": [[u,v],[u,v],[u,v],[u,v]], ...}`. Throws furrow::Error naming the file
// and the entry for malformed JSON, a wrong count, a non-number or NaN.
std::map<std::string, std::array<Eigen::Vector2d, 4>> read_image_corners(const std::filesystem::path& path);
std::map<std::string, std::array<Eigen::Vector2d, 4>> parse_image_corners(const std::string& text, const std::string& name);

}  // namespace furrow::calib
