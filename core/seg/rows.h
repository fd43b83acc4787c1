// Crop rows from a vegetation mask, and the navigation line between them. The mask is mapped to
// a bird's-eye grid on the floor with the calibrated camera (GroundCamera, as for the aisle), so
// rows that converge in the image are parallel there (RowFloor: 12 m deep and +-1.75 m wide for
// straight rows, +-2.5 m for curved ones); then:
//  1. heading: the angle whose perpendicular projection of the plant cells is sharpest
//     (coarse 1 degree, then 0.1 degree);
//  2. spacing: the first strong peak of the projection's autocorrelation within the search range;
//  3. rows: the comb of that spacing that collects most plants, each tooth moved to its local
//     centroid and then fitted as s = a + b t + c t^2 over the cells near it (s across the rows,
//     t along them), so gently curved rows follow the plants;
//     With the stems (by default where the image resolves blades and the plants are blades), the
//     last passes use the plants' stems near the camera instead of their leaves.
//     Curved rows: steps 1-3 over the near floor only, then one bend for all rows over the whole
//     floor, in the frame of their tangent at the camera (row_curve.h).
//  4. navigation: the centre of the two rows either side of the camera, its offset from a comb
//     through every row's offset (rows are sown a fixed pitch apart), or the row the robot
//     straddles; with lateral offset and heading on the floor. A row beside the camera that the
//     mask misses is filled in from the comb of the others.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/navline.h"
#include "core/seg/segment.h"

namespace furrow::seg {

enum class RowNavMode {
  Between,  // centre line of the nearest rows left and right of the camera
  Straddle  // the row nearest to the camera (a robot whose wheels run either side of it)
};

enum class RowStems {
  Off,   // the leaf mass: what coarse images show best
  On,    // the stems up to stem_depth_m, the leaf mass beyond
  Auto   // On where the image resolves the blades (stem_max_pixel_m) and the plants are blades
         // (stem_max_thickness_m), else Off
};
std::string to_string(RowStems stems);        // "off" | "on" | "auto"
RowStems row_stems_from_string(const std::string& text);

// The bird's-eye grid's extent on the floor.
struct RowFloor {
  double half_width_m;     // lateral extent either side of the camera
  double depth_m;          // forward extent from the nearest floor the image shows
  double max_range_m;      // never map floor farther than this (far pixels are smeared)
  double max_footprint_m;  // nor where one image row spans more floor than this (a coarse image's
                           // usable depth is shorter)
};

struct RowOptions {
  double min_spacing_m = 0.25;     // search range of the row spacing
  double max_spacing_m = 1.2;
  double spacing_hint_m = 0;       // > 0: use this spacing instead of estimating it
  // The floor the rows are fitted over (RowFloor, above): deep and wide, because the lateral error
  // at the camera is mostly the common slope's (and bend's) error carried back, and every plant
  // seen farther off or in another row steadies them (docs/segmentation.md, "The floor"). Curved
  // rows' floor is wider: their bend carries the outer rows sideways.
  RowFloor straight_floor{1.75, 12.0, 14.0, 1.0};
  RowFloor curved_floor{2.5, 12.0, 14.0, 1.0};
  double curved_seed_depth_m = 6.0;  // curved: heading, spacing and each row's own fit over this much
                                     // of the floor (farther, a straight projection of bent rows
                                     // blurs); then the common curve over all of it (row_curve.h)
  double curved_footprint_m = 0.07;  // curved, common curve: a cell counts in proportion less where
                                     // one image row spans more floor than this
  RowFloor& active_floor() { return curved ? curved_floor : straight_floor; }
  const RowFloor& active_floor() const { return curved ? curved_floor : straight_floor; }
  double cell_m = 0.01;            // bird's-eye cell side
  double max_heading_deg = 25.0;   // heading search range, either side
  bool curved = false;             // rows may bend: s = a + b t + c t^2, one bend for all rows
                                   // (row_curve.h), kept when it is real (sagitta >= 5 % of the
                                   // spacing), over curved_floor; straight rows are measured better
                                   // without it (docs/segmentation.md)
  double min_row_support = 0.35;   // a row's plant density must reach this share of the densest row
  double min_row_length = 0.3;     // share of the grid depth a row must be seen over
  RowStems stems = RowStems::Auto; // fit the rows to the plants' stems near the camera, found by votes
                                   // along the blades (core/seg/row_stems.h), or to their leaf mass
  double stem_max_pixel_m = 0.006; // Auto: the stems where one pixel spans at most this much floor across
                                   // at stem_depth_m ahead (0.50 cm at 1280 x 720 from the maize rig,
                                   // 0.99 cm at 640 x 360, where the stems are no better: docs/segmentation.md)
  double stem_max_thickness_m = 0.035; // Auto: and where the plants are blades: plant area over boundary on
                                   // the floor to stem_depth_m at most this (1 cm cells; maize 2.6 cm,
                                   // lettuce heads 5.0 cm at 1280 x 720), not solid heads
  double stem_depth_m = 4.5;       // stems up to this far ahead; the vote-weighted cells beyond
  double stem_weight_cells = 300;  // one stem counts as this many cells (about one plant's leaf area)
  double stem_trim_mad = 2.0;      // stems farther off their row than this many MADs are dropped
  RowNavMode nav = RowNavMode::Between;
  bool fill_missing_rows = true;   // Between: a row the mask misses beside the camera (a gap in the
                                   // planting, a variety the factor does not see) is placed from the
                                   // comb of three or more others, between rows seen either side
};

// One row on the floor in the row frame: s across the rows (metres, + to the right), t along
// them (metres ahead), both from the camera's floor point; s(t) = a + b t + c t^2.
struct CropRow {
  double a = 0, b = 0, c = 0;
  double s_at(double t) const { return a + (b + c * t) * t; }
  double support = 0;                   // mean plant density near the row, 0..1
  cv::Point2d top_px, bottom_px;        // far and near end in the image (inside the image)
  std::vector<cv::Point2d> polyline_px; // the row in the image, near to far
};

struct RowsResult {
  bool found = false;
  std::string reason;                   // why no navigation line (rows may still be listed)
  double spacing_m = 0;                 // estimated (or the hint)
  double rows_heading_deg = 0;          // camera heading relative to the rows (same sign as GroundLine);
                                        // curved: to their tangent at the camera (to within
                                        // the common curve's last turn)
  std::vector<CropRow> rows;            // left to right
  int left_row = -1, right_row = -1;    // the rows the navigation line runs between (equal: straddled;
                                        // -1 with a line found: that row was filled in)
  int filled_rows = 0;                  // rows beside the line placed from the others' pitch (0-2)
  CropRow nav;                          // the navigation line as a row (its polyline and ends)
  ImageLine nav_line;                   // straight image line through nav's ends
  GroundLine ground;                    // lateral_m, heading_deg of the navigation line
  double near_m = 0, far_m = 0;         // floor distances the grid covered
  bool used_stems = false;              // the rows were fitted to the stems (RowOptions::stems)
  double stem_pixel_m = 0;              // floor one pixel spans across the view at stem_depth_m ahead
  double plant_thickness_m = 0;         // Auto stems at a fine enough pixel: plant area over boundary there
  std::vector<StageTiming> timings;
  double total_ms = 0;
};

// mask: CV_8U, nonzero = plant. Never throws for a mask without rows: found = false, reason set.
// Throws furrow::Error when the camera cannot see the floor (tilt, height) or the options are bad.
RowsResult detect_rows(const cv::Mat& mask, const GroundCamera& camera, const RowOptions& options);

// A pinhole GroundCamera for an image of this size from a diagonal field of view (principal
// point at the centre, no distortion): what `furrow rows` uses without --calib.
GroundCamera ground_camera_from_fov(int width, int height, double diagonal_fov_deg, double height_m, double tilt_deg);

// u of a polyline (ordered by v, either way) at image row v; false outside its v range.
bool polyline_u_at(const std::vector<cv::Point2d>& polyline_px, double v, double& u);

}  // namespace furrow::seg
