// Chessboard geometry and its printed pattern.
#include "core/synth/chessboard.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace furrow::synth {

void Chessboard::validate() const {
  require(cols >= 2 && rows >= 2, "chessboard needs at least 2x2 inner corners, got " + std::to_string(cols) + "x" +
                                      std::to_string(rows));
  require(cols != rows, "a square chessboard (" + std::to_string(cols) + "x" + std::to_string(rows) +
                            ") has no defined corner order: use different inner-corner counts, e.g. 9x6");
  require(cols % 2 == 0 || rows % 2 == 0,
          std::to_string(cols) + "x" + std::to_string(rows) +
              " inner corners are both odd: the board looks the same turned 180 degrees, so detectors may number "
              "its corners from either end; use one even count, e.g. 9x6 or 8x5");
  require(square_size_m > 0, "chessboard square size must be positive (metres)");
  require(margin_m >= 0, "chessboard margin must not be negative");
  require(black_reflectance >= 0 && white_reflectance <= 1 && black_reflectance < white_reflectance,
          "chessboard reflectances must satisfy 0 <= black < white <= 1");
}

std::vector<Eigen::Vector3d> Chessboard::corners() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(cols * rows));
  for (int i = 0; i < cols * rows; ++i) out.emplace_back(i % cols * square_size_m, i / cols * square_size_m, 0.0);
  return out;
}

std::vector<Eigen::Vector3d> Chessboard::paper_corners() const {
  const Eigen::Vector2d a = paper_min(), b = paper_max();
  return {{a.x(), a.y(), 0}, {b.x(), a.y(), 0}, {b.x(), b.y(), 0}, {a.x(), b.y(), 0}};
}

int Chessboard::region(double u, double v) const {
  const double s = square_size_m;
  if (u >= -s && u < cols * s && v >= -s && v < rows * s) {
    const int i = static_cast<int>(std::floor(u / s)) + 1;  // 0..cols
    const int j = static_cast<int>(std::floor(v / s)) + 1;  // 0..rows
    return i + j * (cols + 1);
  }
  const Eigen::Vector2d a = paper_min(), b = paper_max();
  if (u >= a.x() && u <= b.x() && v >= a.y() && v <= b.y()) return -1;
  return -2;
}

double Chessboard::reflectance(double u, double v) const {
  const int r = region(u, v);
  if (r == -2) return -1;
  if (r == -1) return white_reflectance;
  const int i = r % (cols + 1), j = r / (cols + 1);
  return ((i + j) % 2 == 0) ? black_reflectance : white_reflectance;
}

}  // namespace furrow::synth
