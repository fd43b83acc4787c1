// Navigation lines on drawn masks with known geometry, and the floor conversion against an
// independent projection written here.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/seg/navline.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Mat triangle_mask(cv::Point apex, cv::Point left, cv::Point right, cv::Size size) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  std::vector<cv::Point> poly{apex, left, right};
  cv::fillConvexPoly(m, poly, 255);
  return m;
}

// Pixel of a floor point (robot frame X right, Y forward) for a camera at height h, tilted down.
cv::Point2d project_floor(const cv::Matx33d& K, double h, double tilt_deg, double X, double Y) {
  const double t = tilt_deg * kPi / 180.0;
  // Camera axes in the robot frame: right (1,0,0), down (0,-sin t,-cos t), forward (0,cos t,-sin t).
  const double dz = -h;  // point minus camera centre: (X, Y, -h)
  const double xc = X, yc = -std::sin(t) * Y - std::cos(t) * dz, zc = std::cos(t) * Y - std::sin(t) * dz;
  return {K(0, 0) * xc / zc + K(0, 2), K(1, 1) * yc / zc + K(1, 2)};
}

}  // namespace

TEST(NavLine, TriangleRecoversApexAndMeanSlope) {
  const cv::Point apex(300, 50), left(50, 479), right(600, 479);
  cv::Mat mask = triangle_mask(apex, left, right, {640, 480});
  cv::rectangle(mask, {10, 10, 20, 20}, 255, cv::FILLED);  // a smaller blob that must be ignored
  NavOptions o;
  o.work_width_px = 0;
  const NavLineResult r = fit_navigation_line(mask, o);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_NEAR(r.apex.x, 300, 2.0);
  EXPECT_NEAR(r.apex.y, 50, 2.0);
  const double kl = (50.0 - 300) / 429, kr = (600.0 - 300) / 429;  // dx/dy of the drawn sides
  EXPECT_NEAR(r.k_left, kl, 0.01);
  EXPECT_NEAR(r.k_right, kr, 0.01);
  EXPECT_NEAR(r.line.x_at(479), 300 + 0.5 * (kl + kr) * 429, 2.0);
}

TEST(NavLine, ReducedMaskGivesFullSizePixels) {
  const cv::Mat mask = triangle_mask({960, 200}, {200, 1079}, {1700, 1079}, {1920, 1080});
  NavOptions o;  // default work width reduces 1920 -> 640
  const NavLineResult r = fit_navigation_line(mask, o);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.apex.x, 960, 4.0);
  EXPECT_NEAR(r.apex.y, 200, 4.0);
  EXPECT_NEAR(r.line.x_at(1079), 0.5 * (200 + 1700), 5.0);
}

TEST(NavLine, LeastSquaresAndHoughOnAStraightBand) {
  cv::Mat mask = cv::Mat::zeros(300, 400, CV_8U);
  // A slanted band: centre x = 150 + 0.2 * y, 40 px wide.
  for (int y = 0; y < 300; ++y) cv::line(mask, {static_cast<int>(130 + 0.2 * y), y}, {static_cast<int>(170 + 0.2 * y), y}, 255);
  for (NavMethod m : {NavMethod::LeastSquares, NavMethod::Hough}) {
    NavOptions o;
    o.method = m;
    const NavLineResult r = fit_navigation_line(mask, o);
    ASSERT_TRUE(r.found) << to_string(m) << ": " << r.reason;
    EXPECT_NEAR(r.line.slope_dx_dy, 0.2, 0.01) << to_string(m);
    EXPECT_NEAR(r.line.x_at(100), 170, 1.5) << to_string(m);
  }
}

TEST(NavLine, EmptyMaskIsReportedNotThrown) {
  const NavLineResult r = fit_navigation_line(cv::Mat::zeros(50, 50, CV_8U), NavOptions{});
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_THROW(nav_method_from_string("spline"), Error);
  // A one-pixel-wide line has a degenerate hull: no triangle, a reason, no exception.
  cv::Mat line = cv::Mat::zeros(100, 100, CV_8U);
  line.col(50).setTo(255);
  NavOptions o;
  o.min_region_fraction = 0;
  const NavLineResult t = fit_navigation_line(line, o);
  EXPECT_FALSE(t.found);
  EXPECT_FALSE(t.reason.empty());
}

TEST(NavLine, PixelToGroundHandComputed) {
  GroundCamera cam;
  cam.camera_matrix = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  cam.height_m = 1.0;
  cam.tilt_deg = 0;
  cv::Point2d g;
  ASSERT_TRUE(pixel_to_ground(cam, {320, 490}, g));  // 0.5 rad-slope ray from 1 m lands 2 m ahead
  EXPECT_NEAR(g.x, 0, 1e-12);
  EXPECT_NEAR(g.y, 2.0, 1e-12);
  EXPECT_FALSE(pixel_to_ground(cam, {320, 200}, g));  // above the horizon
  cam.tilt_deg = 30;
  ASSERT_TRUE(pixel_to_ground(cam, {320, 240}, g));
  EXPECT_NEAR(g.y, 1.0 / std::tan(30 * kPi / 180), 1e-9);
  ASSERT_TRUE(pixel_to_ground(cam, {820, 240}, g));  // x = 1 at depth 2 m along the axis
  EXPECT_NEAR(g.x, 2.0, 1e-9);
}

TEST(NavLine, LineToGroundSignsAndValues) {
  GroundCamera cam;
  cam.camera_matrix = {900, 0, 640, 0, 900, 360, 0, 0, 1};
  cam.height_m = 0.45;
  cam.tilt_deg = 8;
  // The camera stands 0.12 m right of a floor line and is turned 7 degrees right of it. In the
  // robot frame the line is X cos(psi) + Y sin(psi) = -0.12 with direction (-sin psi, cos psi).
  const double psi = 7 * kPi / 180;
  auto floor_point = [&](double s) {
    return cv::Point2d(-0.12 * std::cos(psi) - s * std::sin(psi), -0.12 * std::sin(psi) + s * std::cos(psi));
  };
  const cv::Point2d a = floor_point(1.0), b = floor_point(4.0);
  const cv::Point2d pa = project_floor(cam.camera_matrix, 0.45, 8, a.x, a.y);
  const cv::Point2d pb = project_floor(cam.camera_matrix, 0.45, 8, b.x, b.y);
  const ImageLine line{pa.x, pa.y, (pb.x - pa.x) / (pb.y - pa.y)};
  const GroundLine g = line_to_ground(line, cam, 720);
  ASSERT_TRUE(g.valid) << g.reason;
  EXPECT_NEAR(g.heading_deg, 7.0, 1e-6);
  EXPECT_NEAR(g.lateral_m, 0.12, 1e-6);
  // Mirror: camera left of the line and turned left.
  const cv::Point2d qa = project_floor(cam.camera_matrix, 0.45, 8, -a.x, a.y);
  const cv::Point2d qb = project_floor(cam.camera_matrix, 0.45, 8, -b.x, b.y);
  const GroundLine m = line_to_ground({qa.x, qa.y, (qb.x - qa.x) / (qb.y - qa.y)}, cam, 720);
  EXPECT_NEAR(m.heading_deg, -7.0, 1e-6);
  EXPECT_NEAR(m.lateral_m, -0.12, 1e-6);
}

}  // namespace furrow::seg
