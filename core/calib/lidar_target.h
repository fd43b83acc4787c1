// Camera-LiDAR calibration targets: a chessboard on a backing board (inner corners, square size,
// margin of the backing board around the pattern) or a plain rectangle W x H whose four image
// corners are given. Both are described in one board frame the detector and solver share:
// origin at the board's centre, x along the width, y along the height, z = x cross y, metres.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/board/chessboard.h"

namespace furrow::calib {

enum class LidarTargetKind { Chessboard, Rectangle };

struct LidarTarget {
  LidarTargetKind kind = LidarTargetKind::Chessboard;
  board::Chessboard chessboard;  // chessboard only: inner corners and square size
  double margin_m = 0.0;         // chessboard only: backing board beyond the outer squares
  double width_m = 0.0;          // outer size of the board the LiDAR sees (rectangle: W, chessboard: squares + margins)
  double height_m = 0.0;

  // Outline corners in the board frame, in order around the board: (-w/2,-h/2), (w/2,-h/2), (w/2,h/2), (-w/2,h/2).
  std::vector<Eigen::Vector3d> outline() const;
  // Chessboard inner corners in the board frame (OpenCV order, row by row); empty for a rectangle.
  std::vector<Eigen::Vector3d> chessboard_corners() const;
  std::string describe() const;  // "chessboard 8x5, 0.100 m squares, 0.050 m margin (1.000 x 0.700 m)"
};

// Parses `chessboard:COLSxROWS:SQUARE_M[:MARGIN_M]` or `rect:W_MxH_M`. Throws furrow::Error saying
// what is wrong and giving an example.
LidarTarget parse_lidar_target(const std::string& text);
LidarTarget make_chessboard_target(int cols, int rows, double square_m, double margin_m);
LidarTarget make_rectangle_target(double width_m, double height_m);

}  // namespace furrow::calib
