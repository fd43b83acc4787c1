// A textured stereo field scene with exact per-pixel disparity: a flat field with crop rows seen
// by a rectified, level stereo rig at a known height, plus an optional fronto-parallel obstacle.
// For a level camera at height h the ground at image row y lies at Z = f h / (y - cy), so its
// disparity d = b (y - cy) / h depends on the row only and the right image is the left one shifted
// along each row: the truth is exact, no renderer approximation. Used by the stereo positioning
// tests and the Features panel's demo pair.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

namespace furrow::synth {

struct StereoFieldOptions {
  cv::Size size{640, 480};
  double focal_px = 500;
  double baseline_m = 0.12;
  double camera_height_m = 1.0;    // above the field, optical axis level
  double horizon_row_px = 140;     // cy: rows above show a textured backdrop at infinity (disparity 0)
  double row_spacing_m = 0.75;     // crop rows run along Z, at lateral X = k * spacing + row_offset_m
  double row_offset_m = 0.2;
  double row_width_m = 0.25;
  bool obstacle = true;            // a fronto-parallel textured board standing on the field
  double obstacle_depth_m = 4.0;
  cv::Rect obstacle_box{380, 120, 120, 110};  // left-image pixels
  double noise_sigma = 1.0;        // grey levels, independent per image
  uint64_t seed = 1;
};

struct StereoField {
  cv::Mat left, right;          // CV_8UC1, rectified
  cv::Mat disparity_px;         // CV_32F, left image: x_right = x_left - d; 0 at infinity
  cv::Mat depth_m;              // CV_32F, left image; +inf at infinity
  cv::Mat obstacle_mask;        // CV_8U, left pixels on the obstacle
  double focal_px = 0, baseline_m = 0;
  cv::Point2d principal_px;     // cx = width / 2, cy = horizon_row_px
  cv::Vec3d obstacle_centre_m;  // left camera frame (x right, y down, z forward): centre of the board face
};

// Throws furrow::Error for a non-positive size, focal length, baseline or height, or an obstacle
// box outside the image.
StereoField make_stereo_field(const StereoFieldOptions& options);

}  // namespace furrow::synth
