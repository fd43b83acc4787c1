// The two edge sets the targetless refinement matches: LiDAR depth-discontinuity points per scan
// line (Levinson & Thrun's X_i = max(r_{i-1} - r_i, r_{i+1} - r_i, 0)^(1/2)) and Canny image edges.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "core/calib/lidar_refine.h"
#include "core/util/error.h"

namespace furrow::calib {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Point indices per scan line. With a ring field, one line per ring; without, elevation angles
// sorted and split where consecutive ones differ by more than 0.3 degrees (beams are >= 1 degree
// apart on 16- and 32-beam units, and a return lies exactly on its beam's cone).
std::vector<std::vector<uint32_t>> scan_lines(const cloud::PointCloud& cloud) {
  std::vector<std::vector<uint32_t>> lines;
  const size_t n = cloud.points.size();
  if (cloud.has_ring) {
    std::map<int, std::vector<uint32_t>> by_ring;
    for (size_t i = 0; i < n; ++i) by_ring[cloud.points[i].ring].push_back(static_cast<uint32_t>(i));
    for (auto& [ring, idx] : by_ring) lines.push_back(std::move(idx));
    return lines;
  }
  std::vector<std::pair<float, uint32_t>> el(n);
  for (size_t i = 0; i < n; ++i) {
    const cloud::LidarPoint& p = cloud.points[i];
    el[i] = {static_cast<float>(std::atan2(p.z, std::hypot(p.x, p.y)) * kRadToDeg), static_cast<uint32_t>(i)};
  }
  std::sort(el.begin(), el.end());
  for (size_t i = 0; i < n; ++i) {
    if (i == 0 || el[i].first - el[i - 1].first > 0.3f) lines.emplace_back();
    lines.back().push_back(el[i].second);
  }
  return lines;
}

double azimuth_deg(const cloud::LidarPoint& p, bool has_azimuth) {
  if (has_azimuth) return p.azimuth_deg;
  const double a = std::atan2(p.y, p.x) * kRadToDeg;
  return a < 0 ? a + 360 : a;
}

}  // namespace

std::vector<LidarEdgePoint> lidar_edge_points(const cloud::PointCloud& cloud, const LidarRefineOptions& o) {
  std::vector<LidarEdgePoint> out;
  if (cloud.points.empty()) return out;
  std::vector<std::vector<uint32_t>> lines = scan_lines(cloud);
  std::vector<double> az(cloud.points.size());
  for (size_t i = 0; i < az.size(); ++i) az[i] = azimuth_deg(cloud.points[i], cloud.has_azimuth);
  // The azimuth step: the median gap between consecutive returns of a line.
  std::vector<double> gaps;
  for (auto& line : lines) {
    std::sort(line.begin(), line.end(), [&](uint32_t a, uint32_t b) { return az[a] < az[b]; });
    for (size_t k = 1; k < line.size(); k += 7) gaps.push_back(az[line[k]] - az[line[k - 1]]);
  }
  if (gaps.empty()) return out;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  const double step = std::max(1e-3, gaps[gaps.size() / 2]);
  const double adjacent = 2.5 * step;  // farther apart: returns are missing in between
  // A gap this wide is where a sector scan (or a cloud cropped to the camera's view) ends, not
  // sky behind an object: no edge there, or the crop's borders would pull the image's borders.
  constexpr double kSectorEndDeg = 90;
  const double jump_cap = o.max_range_jump_m;
  for (const auto& line : lines) {
    const size_t m = line.size();
    if (m < 3) continue;
    std::vector<double> r(m);
    for (size_t k = 0; k < m; ++k) {
      const cloud::LidarPoint& p = cloud.points[line[k]];
      r[k] = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    }
    for (size_t k = 0; k < m; ++k) {
      double jump = 0;
      for (int side : {-1, 1}) {
        // The line is cyclic: the first and last returns are neighbours across 0 degrees.
        const bool at_end = (side < 0 && k == 0) || (side > 0 && k + 1 == m);
        const size_t j = at_end ? (side < 0 ? m - 1 : 0) : k + side;
        const double gap = at_end ? 360 - std::abs(az[line[j]] - az[line[k]]) : std::abs(az[line[j]] - az[line[k]]);
        if (gap >= kSectorEndDeg) continue;
        if (gap > adjacent) {
          if (o.missing_return_is_edge) jump = std::max(jump, jump_cap);
        } else {
          jump = std::max(jump, r[j] - r[k]);
        }
      }
      if (jump < o.min_range_jump_m) continue;
      const cloud::LidarPoint& p = cloud.points[line[k]];
      out.push_back({p.x, p.y, p.z, static_cast<float>(std::sqrt(std::min(jump, jump_cap)))});
    }
  }
  return out;
}

cv::Mat image_edges(const cv::Mat& image, const LidarRefineOptions& o) {
  require(!image.empty(), "the image is empty");
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else if (image.channels() == 1)
    grey = image;
  else
    throw Error("the image has " + std::to_string(image.channels()) + " channels: give a grey or colour image");
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 256);
  require(grey.depth() == CV_8U, "the image must be 8- or 16-bit");
  cv::Mat blurred, edges;
  if (o.image_blur_sigma_px > 0)
    cv::GaussianBlur(grey, blurred, cv::Size(), o.image_blur_sigma_px);
  else
    blurred = grey;
  cv::Canny(blurred, edges, o.canny_low, o.canny_high, 3, true);
  return edges;
}

}  // namespace furrow::calib
