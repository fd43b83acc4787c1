// Navigation line from a road or crop mask, and its conversion to lateral deviation and
// heading error on the ground plane.
//  - triangle: the poultry-house paper's method (eq. 12-14): largest region, its minimum
//    enclosing triangle, left and right boundaries through the apex, navigation line through the
//    apex with the mean slope. Slopes are dx/dy (see docs/segmentation.md for why).
//  - lsq: row-wise midpoints of the largest region fitted by least squares (x = a + b*y).
//  - hough: the same midpoints voted by a Hough transform (cv::HoughLinesPointSet).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/segment.h"

namespace furrow::seg {

enum class NavMethod { Triangle, LeastSquares, Hough };
std::string to_string(NavMethod method);  // "triangle" | "lsq" | "hough"
NavMethod nav_method_from_string(const std::string& text);

struct NavOptions {
  NavMethod method = NavMethod::Triangle;
  int work_width_px = 640;            // masks wider than this are reduced (nearest, integer factor) first:
                                      // region labelling costs scale with the pixel count; results are
                                      // always in full-size pixels (0: never reduce)
  double min_region_fraction = 0.01;  // the largest region must cover this share of the image
  double hough_rho_px = 1.0;          // Hough resolution in work pixels
  double hough_theta_deg = 0.25;      // Hough angle resolution
};

// An image line x = x0 + slope_dx_dy * (y - y0): dx/dy because navigation lines are near vertical.
struct ImageLine {
  double x0 = 0, y0 = 0;     // a point on the line, pixels (full-size image)
  double slope_dx_dy = 0;    // dx/dy
  double x_at(double y) const { return x0 + slope_dx_dy * (y - y0); }
};

struct NavLineResult {
  bool found = false;
  std::string reason;                   // why no line was found (empty when found)
  NavMethod method = NavMethod::Triangle;
  ImageLine line;                       // the navigation line
  // Triangle method: vertices, apex (xM, yM), left (xL, yL), right (xR, yR), slopes, boundaries.
  std::vector<cv::Point2f> triangle;
  cv::Point2d apex, left, right;
  double k_left = 0, k_right = 0;       // dx/dy of the left and right boundaries
  ImageLine left_boundary, right_boundary;
  std::vector<cv::Point2d> midpoints;   // lsq and hough: row midpoints used, full-size pixels
  std::vector<cv::Point> region;        // outline of the largest region, full-size pixels
  double region_fraction = 0;           // its area over the image area
  std::vector<StageTiming> timings;
  double total_ms = 0;
};

// Mask: CV_8U, nonzero = class. Never throws for an empty or tiny region: returns found=false.
NavLineResult fit_navigation_line(const cv::Mat& mask, const NavOptions& options);

// A camera above a flat floor: intrinsics, height, downward tilt; no roll.
struct GroundCamera {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  // fx 0 cx; 0 fy cy; 0 0 1
  cv::Mat distortion;                               // empty or OpenCV's k1 k2 p1 p2 [k3]
  double height_m = 0.45;                           // optical centre above the floor
  double tilt_deg = 8.0;                            // optical axis below the horizontal
};

// Reads camera_matrix (and distortion_coefficients when present) with cv::FileStorage from an
// OpenCV YAML/XML file such as a calibration export or a synth truth.yaml.
GroundCamera read_ground_camera(const std::string& path, double height_m, double tilt_deg);

// Robot frame on the floor below the camera: X right, Y forward. Signs (same as the simulator):
// lateral_m > 0 when the camera stands to the RIGHT of the line (the line passes on its left);
// heading_deg > 0 when the camera is turned to the RIGHT (clockwise from above) of the line.
struct GroundLine {
  bool valid = false;
  std::string reason;
  double lateral_m = 0;
  double heading_deg = 0;
  cv::Point2d near_point_m, far_point_m;  // the two back-projected points, robot frame
};

// Floor point (robot frame) seen at a pixel; false when the pixel is at or above the horizon.
bool pixel_to_ground(const GroundCamera& camera, const cv::Point2d& pixel, cv::Point2d& ground_m);

// Back-projects two points of the line (rows between the horizon and the bottom row) to the floor.
GroundLine line_to_ground(const ImageLine& line, const GroundCamera& camera, int image_height);

}  // namespace furrow::seg
