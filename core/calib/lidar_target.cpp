// Target parsing and board-frame geometry for camera-LiDAR calibration.
#include "core/calib/lidar_target.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/util/error.h"

namespace furrow::calib {

namespace {
constexpr const char* kExample = " (examples: chessboard:8x5:0.1:0.05, rect:1.0x0.7)";

double parse_metres(const std::string& s, const std::string& what, const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  require(used == s.size() && !s.empty() && std::isfinite(v), "--target '" + text + "': " + what + " '" + s + "' is not a number" + kExample);
  return v;
}
}  // namespace

LidarTarget make_chessboard_target(int cols, int rows, double square_m, double margin_m) {
  require(cols >= 2 && rows >= 2 && cols <= 100 && rows <= 100, "a chessboard target needs 2..100 inner corners each way");
  require(square_m > 0.005 && square_m < 1.0, "chessboard square size must lie in (0.005, 1) m");
  require(margin_m >= 0 && margin_m < 1.0, "chessboard margin must lie in [0, 1) m");
  LidarTarget t;
  t.kind = LidarTargetKind::Chessboard;
  t.chessboard.cols = cols;
  t.chessboard.rows = rows;
  t.chessboard.square_size_m = square_m;
  t.margin_m = margin_m;
  t.width_m = (cols + 1) * square_m + 2 * margin_m;
  t.height_m = (rows + 1) * square_m + 2 * margin_m;
  return t;
}

LidarTarget make_rectangle_target(double width_m, double height_m) {
  require(width_m >= 0.2 && height_m >= 0.2 && width_m <= 5 && height_m <= 5,
          "a rectangular target must be 0.2..5 m each way: smaller boards hold too few LiDAR rings");
  LidarTarget t;
  t.kind = LidarTargetKind::Rectangle;
  t.width_m = width_m;
  t.height_m = height_m;
  return t;
}

LidarTarget parse_lidar_target(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  require(!parts.empty(), "--target is empty" + std::string(kExample));
  if (parts[0] == "chessboard") {
    require(parts.size() == 3 || parts.size() == 4,
            "--target '" + text + "': a chessboard is chessboard:COLSxROWS:SQUARE_M[:MARGIN_M]" + kExample);
    int cols = 0, rows = 0;
    char x = 0, extra = 0;
    require(std::sscanf(parts[1].c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) == 3 && (x == 'x' || x == 'X'),
            "--target '" + text + "': '" + parts[1] + "' is not COLSxROWS inner corners" + kExample);
    const double square = parse_metres(parts[2], "square size", text);
    const double margin = parts.size() == 4 ? parse_metres(parts[3], "margin", text) : 0.0;
    return make_chessboard_target(cols, rows, square, margin);
  }
  if (parts[0] == "rect") {
    require(parts.size() == 2, "--target '" + text + "': a plain board is rect:W_MxH_M" + kExample);
    const size_t x = parts[1].find_first_of("xX");
    require(x != std::string::npos, "--target '" + text + "': '" + parts[1] + "' is not W_MxH_M" + kExample);
    return make_rectangle_target(parse_metres(parts[1].substr(0, x), "width", text),
                                 parse_metres(parts[1].substr(x + 1), "height", text));
  }
  throw Error("--target '" + text + "': unknown kind '" + parts[0] + "', use chessboard or rect" + kExample);
}

std::vector<Eigen::Vector3d> LidarTarget::outline() const {
  const double w = width_m / 2, h = height_m / 2;
  return {{-w, -h, 0}, {w, -h, 0}, {w, h, 0}, {-w, h, 0}};
}

std::vector<Eigen::Vector3d> LidarTarget::chessboard_corners() const {
  std::vector<Eigen::Vector3d> out;
  if (kind != LidarTargetKind::Chessboard) return out;
  const double s = chessboard.square_size_m;
  const double u0 = -(chessboard.cols - 1) * s / 2, v0 = -(chessboard.rows - 1) * s / 2;
  for (int r = 0; r < chessboard.rows; ++r)
    for (int c = 0; c < chessboard.cols; ++c) out.emplace_back(u0 + c * s, v0 + r * s, 0);
  return out;
}

std::string LidarTarget::describe() const {
  char buf[160];
  if (kind == LidarTargetKind::Chessboard)
    std::snprintf(buf, sizeof buf, "chessboard %dx%d, %.3f m squares, %.3f m margin (%.3f x %.3f m)", chessboard.cols,
                  chessboard.rows, chessboard.square_size_m, margin_m, width_m, height_m);
  else
    std::snprintf(buf, sizeof buf, "plain board %.3f x %.3f m", width_m, height_m);
  return buf;
}

}  // namespace furrow::calib
