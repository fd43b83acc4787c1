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
#include <vector>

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

// Scene light, applied to every ray before vignetting and noise, so the tune/evaluate halves of a
// test can differ in exposure, colour temperature and cast shadows with unchanged truth.
struct FarmLight {
  double exposure = 1.0;               // multiplies all channels
  double colour_temperature_k = 6500;  // white balance of the light; 6500 K leaves colours as rendered
  double shadow_strength = 0.0;        // 0: none; 0.6: shadowed floor gets 40 % of the light
  double shadow_scale_m = 1.2;         // size of the cast-shadow blobs on the floor (trees, the robot)
  uint64_t shadow_seed = 99;           // shadow pattern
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
  FarmLight light;
};

struct RowsOptions {
  FarmCamera camera = {1280, 720, 78.0, 1.0, 25.0};  // higher and steeper than in the aisle
  double row_spacing_m = 0.65;
  double plant_spacing_m = 0.25;
  double missing_plant_share = 0.05;  // gaps in the rows
  double stone_density = 1.0;
  double curvature_per_m = 0.0;       // rows bend as x = x_row + curvature/2 * y^2 (world y, metres)
  double noise_sigma = 2.5;
  int supersample = 2;
  FarmLight light;
};

// Vegetable beds: lettuce-like heads (green and red varieties) in rows on dark, moist soil with
// black drip tape between the rows and sparse weeds (weeds are plants in the mask, not rows).
struct BedsOptions {
  FarmCamera camera = {1280, 720, 78.0, 0.8, 30.0};
  double row_spacing_m = 0.45;
  double plant_spacing_m = 0.30;
  double missing_plant_share = 0.05;
  double red_variety_share = 0.3;     // share of rows with red-leaf heads
  double weed_density = 1.0;
  double curvature_per_m = 0.0;
  double noise_sigma = 2.5;
  int supersample = 2;
  FarmLight light;
};

// Renders one view; `seed` fixes the scene (floor, cages, plants), the pose the camera.
// Deterministic: same options, pose and seed give the same bytes on any thread count.
FarmImage render_aisle(const AisleOptions& options, const FarmPose& pose, uint64_t seed);
FarmImage render_rows(const RowsOptions& options, const FarmPose& pose, uint64_t seed);
FarmImage render_beds(const BedsOptions& options, const FarmPose& pose, uint64_t seed);

// Whether a maize leaf covers the floor point (x_m, y_m) (world frame) in render_rows' scene:
// the plants themselves, without camera or pixels, for tests that measure what a row fit to the
// leaves can know about the sown line (leaves spread unevenly around each stem).
bool rows_leaf_at(const RowsOptions& options, uint64_t seed, double x_m, double y_m);

// The stems of render_rows' plants inside a window of the floor (world frame), with the row each
// belongs to (row k sown at x = (k + 0.5) * spacing): each stem lies within 2 cm of it, so a fit
// to the stems shows how well the plants themselves mark the sown line.
struct RowsStem {
  double x_m = 0, y_m = 0;
  int64_t row = 0;
};
std::vector<RowsStem> rows_stems(const RowsOptions& options, uint64_t seed, double x_min_m, double x_max_m,
                                 double y_min_m, double y_max_m);

// World x of crop row k at world y in the rows and beds scenes: rows sit at (k + 0.5) * spacing,
// so the camera at x = 0 stands between rows -1 and 0.
double crop_row_x_m(int k, double y_m, double row_spacing_m, double curvature_per_m);

// The camera's pose from the centre line of bent rows it stands between, x = m * spacing +
// curvature/2 * y^2 (m = 0 between rows -1 and 0; far along a bend the camera's world x lies
// between other rows): lateral_offset_m its signed distance from the line (+ right), heading_deg its
// heading from the line's tangent at the foot of that distance (+ turned right), along_m that
// foot's y. What a navigation line at the camera measures; with no bend, the pose itself. Throws
// furrow::Error for input that is no number or a bend whose radius is under one row spacing.
FarmPose pose_from_centre_line(const FarmPose& pose, double curvature_per_m, double row_spacing_m);

// The inverse, on the centre line between rows -1 and 0: the world pose of a camera
// `from_line.lateral_offset_m` right of x = curvature/2 * y^2 at y = from_line.along_m, turned
// `from_line.heading_deg` from its tangent there. With no bend, the pose itself.
FarmPose pose_along_centre_line(const FarmPose& from_line, double curvature_per_m);

// Pixel where the floor point (x_m, y_m) (world frame) appears; false when it is behind the camera.
bool project_floor_point(const FarmCamera& camera, const FarmPose& pose, double x_m, double y_m, cv::Point2d& pixel);

}  // namespace furrow::synth
