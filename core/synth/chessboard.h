// The simulated calibration target: a printed chessboard with a white margin, described the
// way OpenCV's detector is told about it (inner corners cols x rows = patternSize).
// Board frame: origin at the first inner corner, x along a row (cols), y down the columns
// (rows), z = x cross y, pointing away from a camera that sees the printed face. Corner i sits
// at (i % cols * s, i / cols * s, 0), the order cv::findChessboardCorners returns for a board
// that appears upright (x to the right, y down in the image).
#pragma once
#include <vector>

#include <Eigen/Core>

namespace furrow::synth {

struct Chessboard {
  int cols = 9;                    // inner corners along x (cv::Size patternSize.width)
  int rows = 6;                    // inner corners along y (patternSize.height)
  double square_size_m = 0.025;    // edge of one square
  double margin_m = 0.02;          // white border beyond the outer squares (the detector needs it)
  double black_reflectance = 0.04; // matte black print, linear reflectance 0..1
  double white_reflectance = 0.80; // matte white paper

  // Throws furrow::Error for a board the detector could not use (fewer than 2x2 corners, ...).
  void validate() const;
  // Inner corners in the board frame, OpenCV order (row by row).
  std::vector<Eigen::Vector3d> corners() const;
  // Outer edge of the paper (squares plus margin) in the board frame, metres: [min, max] in x and y.
  Eigen::Vector2d paper_min() const { return {-square_size_m - margin_m, -square_size_m - margin_m}; }
  Eigen::Vector2d paper_max() const {
    return {cols * square_size_m + margin_m, rows * square_size_m + margin_m};
  }
  Eigen::Vector3d centre() const { return {(cols - 1) * square_size_m / 2, (rows - 1) * square_size_m / 2, 0}; }
  // The four paper corners in the board frame (for visibility checks).
  std::vector<Eigen::Vector3d> paper_corners() const;
  // Linear reflectance of the board at board coordinates (u, v) metres; negative when (u, v)
  // is off the paper. The square left of and above the first inner corner is black.
  double reflectance(double u, double v) const;
  // Region label at (u, v): a square index >= 0, -1 for the margin, -2 off the paper. Two points
  // with the same label >= 0 lie in one square; used to skip supersampling of uniform pixels.
  int region(double u, double v) const;
};

}  // namespace furrow::synth
