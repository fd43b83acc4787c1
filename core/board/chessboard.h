// The chessboard calibration target: its inner-corner grid, square size and the board-frame
// coordinates of its corners (the object points every solver uses).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::board {

// A chessboard given by its INNER corners (a board of 10x7 squares has 9x6 inner corners).
// Board frame: origin at the first inner corner, x along a row (cols), y down the rows, z = 0
// on the board plane, metres.
struct Chessboard {
  int cols = 9;                 // inner corners along a row
  int rows = 6;                 // inner corners down a column
  double square_size_m = 0.025; // edge of one square

  cv::Size pattern_size() const { return {cols, rows}; }
  int corner_count() const { return cols * rows; }
  std::string size_text() const { return std::to_string(cols) + "x" + std::to_string(rows); }
  // Corner i = r * cols + c sits at (c, r, 0) * square_size_m; the order OpenCV's detector returns.
  std::vector<cv::Point3f> object_points() const;
};

// Parses "COLSxROWS" (e.g. "9x6") and a square size; throws furrow::Error with a fix-it message.
Chessboard parse_chessboard(const std::string& cols_x_rows, double square_size_m);

}  // namespace furrow::board
