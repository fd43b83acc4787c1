// Chessboard geometry and the "9x6" parser.
#include "core/board/chessboard.h"

#include <cmath>
#include <regex>

#include "core/util/error.h"

namespace furrow::board {

std::vector<cv::Point3f> Chessboard::object_points() const {
  std::vector<cv::Point3f> points;
  points.reserve(static_cast<size_t>(corner_count()));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      points.emplace_back(static_cast<float>(c * square_size_m), static_cast<float>(r * square_size_m), 0.f);
  return points;
}

Chessboard parse_chessboard(const std::string& cols_x_rows, double square_size_m) {
  const std::regex pattern(R"(\s*(\d+)\s*[xX]\s*(\d+)\s*)");
  std::smatch m;
  require(std::regex_match(cols_x_rows, m, pattern),
          "board size '" + cols_x_rows + "' is not COLSxROWS of inner corners, e.g. 9x6");
  Chessboard board;
  board.cols = std::stoi(m[1].str());
  board.rows = std::stoi(m[2].str());
  require(board.cols >= 2 && board.rows >= 2 && board.cols <= 100 && board.rows <= 100,
          "board size '" + cols_x_rows + "' needs 2..100 inner corners each way (count inner corners, not squares)");
  require(std::isfinite(square_size_m) && square_size_m > 0 && square_size_m < 10,
          "square size " + std::to_string(square_size_m) + " m is not a positive length in metres (e.g. 0.025)");
  board.square_size_m = square_size_m;
  return board;
}

}  // namespace furrow::board
