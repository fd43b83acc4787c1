// Corner coverage heat map and capture suggestions.
#include "core/calib/coverage.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace furrow::calib {

Coverage compute_coverage(const std::vector<std::vector<cv::Point2f>>& corners_per_view, cv::Size image_size,
                          const std::vector<cv::Matx33d>& rotations, const CoverageOptions& options) {
  require(options.cells_x > 0 && options.cells_y > 0, "coverage grid needs at least one cell");
  require(image_size.width > 0 && image_size.height > 0, "coverage needs the image size");
  Coverage c;
  c.image_size = image_size;
  c.counts = cv::Mat::zeros(options.cells_y, options.cells_x, CV_32S);
  // 3x3 regions for suggestions in words.
  int regions[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (const auto& view : corners_per_view)
    for (const cv::Point2f& p : view) {
      if (!(p.x >= 0 && p.y >= 0 && p.x < image_size.width && p.y < image_size.height)) continue;
      const int cx = std::min(options.cells_x - 1, static_cast<int>(p.x * options.cells_x / image_size.width));
      const int cy = std::min(options.cells_y - 1, static_cast<int>(p.y * options.cells_y / image_size.height));
      ++c.counts.at<int>(cy, cx);
      ++regions[std::min(2, static_cast<int>(p.y * 3 / image_size.height))][std::min(2, static_cast<int>(p.x * 3 / image_size.width))];
    }
  c.covered_fraction = static_cast<double>(cv::countNonZero(c.counts)) / static_cast<double>(c.counts.total());

  for (const cv::Matx33d& R : rotations) {
    const cv::Vec3d n(R(0, 2), R(1, 2), R(2, 2));  // board normal in the camera frame
    const double nz = std::abs(n[2]) > 1e-12 ? std::abs(n[2]) : 1e-12;
    c.max_tilt_about_x_deg = std::max(c.max_tilt_about_x_deg, std::atan(std::abs(n[1]) / nz) * 180 / M_PI);
    c.max_tilt_about_y_deg = std::max(c.max_tilt_about_y_deg, std::atan(std::abs(n[0]) / nz) * 180 / M_PI);
  }

  // Emptiest regions first (corners, edges and centre named as a technician would say them).
  const char* names[3][3] = {{"top-left corner", "top edge", "top-right corner"},
                             {"left edge", "centre", "right edge"},
                             {"bottom-left corner", "bottom edge", "bottom-right corner"}};
  int total = 0;
  for (auto& row : regions)
    for (int v : row) total += v;
  std::vector<std::pair<int, std::string>> sparse;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x)
      if (regions[y][x] * 9 * 4 < total || total == 0) sparse.push_back({regions[y][x], names[y][x]});  // < 1/4 of the mean
  std::stable_sort(sparse.begin(), sparse.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [count, name] : sparse)
    c.suggestions.push_back("put the board in the " + name + " of the image (" + std::to_string(count) + " corners there so far)");
  if (!rotations.empty() && c.max_tilt_about_x_deg < options.min_tilt_deg)
    c.suggestions.push_back("tilt the board about its horizontal axis (top edge away from the camera) by 30-45 deg");
  if (!rotations.empty() && c.max_tilt_about_y_deg < options.min_tilt_deg)
    c.suggestions.push_back("tilt the board about its vertical axis (one side away from the camera) by 30-45 deg");
  return c;
}

}  // namespace furrow::calib
