// Farm scenes of the rig simulator, for the segmentation and navigation-line work: a caged
// poultry-house aisle (concrete road between dark wire cages, lamps every 2.5 m) and maize rows
// (soil, stones, plants in rows). Each pixel's ray is cast onto the scene, so the images, the
// ground-truth masks (255 = road or plant) and the true navigation line are exact for the pose.
//
// World frame: floor z = 0, z up; the aisle (or the inter-row centre line) is the line x = 0,
// running along +y. Pose signs: lateral_offset_m > 0 puts the camera to the RIGHT of the centre
// line; heading_deg > 0 turns it to the RIGHT (clockwise seen from above). core/seg's
// line_to_ground() reports the same signs.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

namespace furrow::synth {

struct FarmCamera {
  int width = 1280;                 // pixels
  int height = 720;
  double diagonal_fov_deg = 78.0;   // Logitech C925E of the poultry-house paper
  double height_m = 0.45;           // optical centre above the floor
  double tilt_deg = 8.0;            // optical axis below the horizontal
  cv::Matx33d camera_matrix() const;  // pinhole, principal point at the image centre, no distortion
};

struct FarmPose {
  double lateral_offset_m = 0;  // camera right of the centre line (+) or left (-)
  double heading_deg = 0;       // camera turned right (+) or left (-) of the centre line
  double along_m = 0;           // position along the aisle or row (moves lamps and plants through view)
};

struct FarmImage {
  cv::Mat image_bgr;   // CV_8UC3
  cv::Mat mask;        // CV_8U, 255 = road (aisle) or plant (rows), at pixel centres
  cv::Vec4d nav_line_px;  // the true centre line: (x, y) of its floor points 1 m and 5 m ahead
};

struct AisleOptions {
  FarmCamera camera;                 // defaults: 0.45 m high, 8 degrees down
  double road_width_m = 1.1;         // concrete road between the cage fronts
  double cage_height_m = 1.9;        // three tiers
  double lamp_spacing_m = 2.5;       // bulbs hung over the aisle centre
  double lamp_height_m = 2.4;
  double aisle_end_m = 60.0;         // end wall, world y
  double debris_density = 1.0;       // scales feed, feathers and droppings on the road
  double noise_sigma = 2.5;          // sensor noise, 8-bit units per channel
  int supersample = 2;               // rays per pixel side (anti-aliasing)
};

struct RowsOptions {
  FarmCamera camera = {1280, 720, 78.0, 1.0, 25.0};  // higher and steeper than in the aisle
  double row_spacing_m = 0.65;
  double plant_spacing_m = 0.25;
  double missing_plant_share = 0.05;  // gaps in the rows
  double stone_density = 1.0;
  double noise_sigma = 2.5;
  int supersample = 2;
};

// Renders one view; `seed` fixes the scene (floor, cages, plants), the pose the camera.
// Deterministic: same options, pose and seed give the same bytes on any thread count.
FarmImage render_aisle(const AisleOptions& options, const FarmPose& pose, uint64_t seed);
FarmImage render_rows(const RowsOptions& options, const FarmPose& pose, uint64_t seed);

}  // namespace furrow::synth
