// Where the corners of a calibration set fell in the image, and what to capture next:
// the emptiest image regions and the board tilts that are missing.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::calib {

struct CoverageOptions {
  int cells_x = 8;  // grid columns over the image width
  int cells_y = 6;  // grid rows over the image height
  double min_tilt_deg = 20.0;  // a set should hold boards tilted at least this much each way
};

struct Coverage {
  cv::Mat counts;                 // CV_32S, cells_y x cells_x: corners per cell (heat map)
  cv::Size image_size;
  double covered_fraction = 0;    // share of cells holding at least one corner
  double max_tilt_about_x_deg = 0;  // largest |tilt| of a board about the camera x axis (top/bottom away)
  double max_tilt_about_y_deg = 0;  // largest |tilt| about the camera y axis (left/right away)
  std::vector<std::string> suggestions;  // "what to capture next", most useful first
};

// `corners_per_view` in pixels; `camera_from_board_rotations` (one per view, may be empty) give tilts.
Coverage compute_coverage(const std::vector<std::vector<cv::Point2f>>& corners_per_view, cv::Size image_size,
                          const std::vector<cv::Matx33d>& camera_from_board_rotations, const CoverageOptions& options = {});

}  // namespace furrow::calib
