// Navigation-line fitting (triangle, least squares, Hough) and ground-plane conversion.
#include "core/seg/navline.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Run-length labelling: runs of class pixels per row, united with the runs of the row above
// that touch them (8-connectivity). Single-threaded and proportional to the number of runs, so
// it stays fast on a loaded machine. Returns the largest region's area and, per row it covers,
// its leftmost and rightmost pixel.
struct Run {
  int y, x0, x1;  // inclusive
};

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

int largest_region_rows(const cv::Mat& mask, std::vector<cv::Point>& lefts, std::vector<cv::Point>& rights) {
  std::vector<Run> runs;
  std::vector<int> row_start(mask.rows + 1, 0);
  for (int y = 0; y < mask.rows; ++y) {
    row_start[y] = static_cast<int>(runs.size());
    const uint8_t* p = mask.ptr<uint8_t>(y);
    int x = 0;
    while (x < mask.cols) {
      while (x < mask.cols && !p[x]) ++x;
      if (x >= mask.cols) break;
      const int x0 = x;
      while (x < mask.cols && p[x]) ++x;
      runs.push_back({y, x0, x - 1});
    }
  }
  row_start[mask.rows] = static_cast<int>(runs.size());
  if (runs.empty()) return 0;
  std::vector<int> parent(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) parent[i] = static_cast<int>(i);
  for (int y = 1; y < mask.rows; ++y) {
    int j = row_start[y - 1];
    for (int i = row_start[y]; i < row_start[y + 1]; ++i) {
      // Runs above that overlap [x0 - 1, x1 + 1]; both lists are sorted by x.
      while (j < row_start[y] && runs[j].x1 < runs[i].x0 - 1) ++j;
      for (int k = j; k < row_start[y] && runs[k].x0 <= runs[i].x1 + 1; ++k) {
        const int a = find_root(parent, i), b = find_root(parent, k);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<int> area(runs.size(), 0);
  int best = -1;
  for (size_t i = 0; i < runs.size(); ++i) {
    const int r = find_root(parent, static_cast<int>(i));
    area[r] += runs[i].x1 - runs[i].x0 + 1;
    if (best < 0 || area[r] > area[best]) best = r;
  }
  for (int y = 0; y < mask.rows; ++y) {
    int lo = INT32_MAX, hi = INT32_MIN;
    for (int i = row_start[y]; i < row_start[y + 1]; ++i)
      if (find_root(parent, i) == best) {
        lo = std::min(lo, runs[i].x0);
        hi = std::max(hi, runs[i].x1);
      }
    if (hi >= lo) {
      lefts.emplace_back(lo, y);
      rights.emplace_back(hi, y);
    }
  }
  return area[best];
}

}  // namespace

std::string to_string(NavMethod method) {
  switch (method) {
    case NavMethod::Triangle:
      return "triangle";
    case NavMethod::LeastSquares:
      return "lsq";
    case NavMethod::Hough:
      return "hough";
  }
  return "triangle";
}

NavMethod nav_method_from_string(const std::string& text) {
  const std::string t = lower(text);
  if (t == "triangle") return NavMethod::Triangle;
  if (t == "lsq" || t == "least-squares") return NavMethod::LeastSquares;
  if (t == "hough") return NavMethod::Hough;
  throw Error("unknown navigation-line method '" + text + "': use triangle, lsq or hough");
}

NavLineResult fit_navigation_line(const cv::Mat& mask, const NavOptions& options) {
  require(!mask.empty() && mask.type() == CV_8UC1, "navigation line needs an 8-bit single-channel mask");
  NavLineResult out;
  out.method = options.method;
  Stopwatch total, stage;

  // Work on a reduced mask when the frame is large; s maps work pixels back to full pixels.
  const int s = options.work_width_px > 0 ? std::max(1, (mask.cols + options.work_width_px - 1) / options.work_width_px) : 1;
  cv::Mat work = mask;
  if (s > 1) cv::resize(mask, work, {mask.cols / s, mask.rows / s}, 0, 0, cv::INTER_NEAREST);
  const auto to_full = [s](double v) { return (v + 0.5) * s - 0.5; };
  out.timings.push_back({"reduce", stage.elapsed_ms()});
  stage.restart();

  // Largest 8-connected region; its outline is the leftmost and rightmost pixel of every row
  // (holes inside do not matter to any of the three methods).
  std::vector<cv::Point> lefts, rights;
  const int best_area = largest_region_rows(work, lefts, rights);
  out.timings.push_back({"largest region", stage.elapsed_ms()});
  stage.restart();
  if (best_area <= 0) {
    out.reason = "the mask has no class pixels";
    out.total_ms = total.elapsed_ms();
    return out;
  }
  out.region_fraction = best_area / static_cast<double>(work.total());
  std::vector<cv::Point> contour = lefts;
  contour.insert(contour.end(), rights.rbegin(), rights.rend());
  out.region.reserve(contour.size());
  for (const cv::Point& p : contour)
    out.region.emplace_back(static_cast<int>(std::lround(to_full(p.x))), static_cast<int>(std::lround(to_full(p.y))));
  out.timings.push_back({"outline", stage.elapsed_ms()});
  stage.restart();
  if (out.region_fraction < options.min_region_fraction) {
    out.reason = cv::format("largest region covers %.2f %% of the image, below the %.2f %% minimum",
                            100 * out.region_fraction, 100 * options.min_region_fraction);
    out.total_ms = total.elapsed_ms();
    return out;
  }

  if (options.method == NavMethod::Triangle) {
    std::vector<cv::Point> hull;
    cv::convexHull(contour, hull);
    std::vector<cv::Point2f> tri;
    if (hull.size() >= 3) {
      try {
        cv::minEnclosingTriangle(hull, tri);
      } catch (const cv::Exception&) {
        tri.clear();  // degenerate (collinear) outline: reported below
      }
    }
    if (tri.size() != 3) {
      out.reason = "no enclosing triangle for the region";
      out.total_ms = total.elapsed_ms();
      return out;
    }
    for (cv::Point2f& p : tri) p = cv::Point2f(static_cast<float>(to_full(p.x)), static_cast<float>(to_full(p.y)));
    out.triangle = tri;
    // Apex (the paper's middle end point): the top vertex; left and right: the other two by x.
    std::sort(tri.begin(), tri.end(), [](const cv::Point2f& a, const cv::Point2f& b) { return a.y < b.y; });
    out.apex = tri[0];
    out.left = tri[1].x <= tri[2].x ? tri[1] : tri[2];
    out.right = tri[1].x <= tri[2].x ? tri[2] : tri[1];
    const double dyl = out.left.y - out.apex.y, dyr = out.right.y - out.apex.y;
    if (std::abs(dyl) < 1e-6 || std::abs(dyr) < 1e-6) {
      out.reason = "degenerate triangle: a base vertex is level with the apex";
      out.total_ms = total.elapsed_ms();
      return out;
    }
    // Eq. 12-14 with slopes as dx/dy: the mean of the boundary slopes is the centre line.
    out.k_left = (out.left.x - out.apex.x) / dyl;
    out.k_right = (out.right.x - out.apex.x) / dyr;
    out.left_boundary = {out.apex.x, out.apex.y, out.k_left};
    out.right_boundary = {out.apex.x, out.apex.y, out.k_right};
    out.line = {out.apex.x, out.apex.y, 0.5 * (out.k_left + out.k_right)};
    out.found = true;
    out.timings.push_back({"triangle", stage.elapsed_ms()});
  } else {
    std::vector<cv::Point2d> mids;
    for (size_t i = 0; i < lefts.size(); ++i) mids.emplace_back(0.5 * (lefts[i].x + rights[i].x), lefts[i].y);
    if (mids.size() < 2) {
      out.reason = "the region spans fewer than 2 rows";
      out.total_ms = total.elapsed_ms();
      return out;
    }
    if (options.method == NavMethod::LeastSquares) {
      double sy = 0, sx = 0, syy = 0, sxy = 0;
      for (const cv::Point2d& p : mids) {
        sy += p.y;
        sx += p.x;
        syy += p.y * p.y;
        sxy += p.x * p.y;
      }
      const double n = static_cast<double>(mids.size());
      const double den = n * syy - sy * sy;
      const double b = den != 0 ? (n * sxy - sx * sy) / den : 0.0;
      const double a = (sx - b * sy) / n;  // x = a + b*y
      out.line = {to_full(a + b * 0), to_full(0), b};
      out.found = true;
    } else {
      // Points as (y, x): a near-vertical navigation line becomes near-horizontal, so the
      // angle range can stay within 45 degrees of it and the accumulator stays small.
      std::vector<cv::Point2f> pts;
      pts.reserve(mids.size());
      for (const cv::Point2d& p : mids) pts.emplace_back(static_cast<float>(p.y), static_cast<float>(p.x));
      const double diag = std::hypot(work.cols, work.rows);
      cv::Mat lines;
      const double step = options.hough_theta_deg * kPi / 180.0;
      cv::HoughLinesPointSet(pts, lines, 1, 2, -diag, diag, options.hough_rho_px, kPi / 4, 3 * kPi / 4, step);
      if (lines.empty()) {
        out.reason = "Hough transform found no line through the midpoints";
      } else {
        const cv::Vec3d l = lines.at<cv::Vec3d>(0);  // votes, rho, theta: y cos + x sin = rho
        const double c = std::cos(l[2]), sn = std::sin(l[2]);
        // In work pixels: x = rho/sn - y*c/sn; map the point (x at y=0) to full pixels.
        out.line = {to_full(l[1] / sn), to_full(0), -c / sn};
        out.found = true;
      }
    }
    for (cv::Point2d& p : mids) p = {to_full(p.x), to_full(p.y)};
    out.midpoints = std::move(mids);
    out.timings.push_back({options.method == NavMethod::LeastSquares ? "lsq fit" : "hough", stage.elapsed_ms()});
  }
  out.total_ms = total.elapsed_ms();
  return out;
}

GroundCamera read_ground_camera(const std::string& path, double height_m, double tilt_deg) {
  GroundCamera cam;
  cam.height_m = height_m;
  cam.tilt_deg = tilt_deg;
  require(height_m > 0, "camera height must be positive (metres above the floor)");
  require(tilt_deg > -89 && tilt_deg < 89, "camera tilt must be between -89 and 89 degrees");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error("cannot read calibration file " + path + ": not OpenCV YAML/XML (" + e.err + ")");
  }
  require(fs.isOpened(), "cannot open calibration file " + path);
  cv::Mat k;
  fs["camera_matrix"] >> k;
  require(!k.empty() && k.rows == 3 && k.cols == 3,
          "calibration file " + path + " has no 3x3 camera_matrix (a calibration export or synth truth.yaml has one)");
  k.convertTo(k, CV_64F);
  cam.camera_matrix = cv::Matx33d(k);
  require(cam.camera_matrix(0, 0) > 0 && cam.camera_matrix(1, 1) > 0, "camera_matrix in " + path + " has fx or fy <= 0");
  cv::Mat d;
  fs["distortion_coefficients"] >> d;
  if (!d.empty() && cv::countNonZero(d != 0) > 0) d.convertTo(cam.distortion, CV_64F);
  return cam;
}

bool pixel_to_ground(const GroundCamera& camera, const cv::Point2d& pixel, cv::Point2d& ground_m) {
  const cv::Matx33d& K = camera.camera_matrix;
  double x, y;
  if (!camera.distortion.empty()) {
    std::vector<cv::Point2d> in{pixel}, out;
    cv::undistortPoints(in, out, cv::Mat(K), camera.distortion);
    x = out[0].x;
    y = out[0].y;
  } else {
    x = (pixel.x - K(0, 2)) / K(0, 0);
    y = (pixel.y - K(1, 2)) / K(1, 1);
  }
  // Ray x*right + y*down + forward, camera pitched down by tilt: its vertical drop per unit.
  const double t = camera.tilt_deg * kPi / 180.0;
  const double drop = y * std::cos(t) + std::sin(t);
  if (drop <= 1e-9) return false;
  const double scale = camera.height_m / drop;
  ground_m = {scale * x, scale * (std::cos(t) - y * std::sin(t))};
  return true;
}

GroundLine line_to_ground(const ImageLine& line, const GroundCamera& camera, int image_height) {
  GroundLine g;
  const cv::Matx33d& K = camera.camera_matrix;
  const double horizon = K(1, 2) - K(1, 1) * std::tan(camera.tilt_deg * kPi / 180.0);
  const double y_near = image_height - 1 - 0.02 * image_height;
  if (y_near <= horizon + 2) {
    g.reason = "the whole image is above the horizon: check the camera tilt";
    return g;
  }
  const double y_far = horizon + 0.35 * (y_near - horizon);
  if (!pixel_to_ground(camera, {line.x_at(y_near), y_near}, g.near_point_m) ||
      !pixel_to_ground(camera, {line.x_at(y_far), y_far}, g.far_point_m)) {
    g.reason = "the line does not reach the floor below the horizon";
    return g;
  }
  cv::Point2d d = g.far_point_m - g.near_point_m;
  const double n = std::hypot(d.x, d.y);
  if (n < 1e-9) {
    g.reason = "the line's two floor points coincide";
    return g;
  }
  d *= 1.0 / n;
  g.heading_deg = -std::atan2(d.x, d.y) * 180.0 / kPi;
  g.lateral_m = g.near_point_m.y * d.x - g.near_point_m.x * d.y;
  g.valid = true;
  return g;
}

}  // namespace furrow::seg
