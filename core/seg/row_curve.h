// Curved crop rows fitted together over the whole floor. Rows sown side by side bend together, so
// one shape s = b t + c t^2 is shared by every row and each row has only its own offset a: the
// plants of all rows, near and far, set the bend the navigation line is carried back to the camera
// with. Fitting the bend row by row over the near floor left it 12-22 % short or long, field by
// field, and at the camera the line was off by up to 6.5 cm (docs/segmentation.md, "Curved rows").
//
// Three things keep the common fit unbiased:
//  - from the second pass on, the frame is turned to the rows' tangent at the camera's floor point
//    (t = 0), where a bend seen from a turned camera is a parabola and not a tilted one;
//  - a row counts its cells only where its whole window lies on the floor the image sees, so a
//    row that leaves the image or the grid is not pulled back inside it;
//  - a cell counts less where one image row spans more floor than a plant (far away), in
//    proportion: there the image row, not the cell, is the unit of evidence.
#pragma once
#include <functional>
#include <vector>

#include "core/seg/rows.h"

namespace furrow::seg {

// A plant cell on the floor, in the robot frame (X right, Y ahead, metres), and its weight.
struct FloorPlant {
  float x = 0, y = 0, w = 0;
};

struct CommonCurveOptions {
  double spacing_m = 0.65;        // the row spacing
  double window = 0.4;            // a row's cells lie within this share of the spacing of its curve
  double kernel = 0.2;            // and weigh exp(-z^2/2), z the offset in this share of the spacing
  bool bend = true;               // s = a + b t + c t^2; false: s = a + b t
  double near_m = 0, far_m = 1;   // the floor ahead the grid covers (the frame is turned over it)
  double check_step_m = 0.01;     // step along the rows of the window check
  int max_passes = 8;             // passes until the curve moves less than the tolerance
  double tolerance_m = 2e-4;      // largest move of a row between passes, at the near or far end
  int min_cells = 20;             // a row with fewer cells keeps its offset from the rows it came with
};

struct CommonCurveResult {
  bool ok = false;                // false: too few rows with cells; rows and psi as given
  double psi_rad = 0;             // the row frame's heading from the robot frame
  std::vector<CropRow> rows;      // a, b, c in that frame (same order as given)
  int passes = 0;
};

// Weighted least squares s = a + b t (+ c t^2 when `bend`) over points (t, s, w), t scaled for
// conditioning; a, b, c into `row` (its other fields kept). False when the system is singular or
// the result is not finite. Each row's own fit (rows.cpp) and the frame's turns here use it.
bool fit_row(const std::vector<cv::Vec3d>& pts, bool bend, CropRow& row);

// rows: a, b, c in the frame turned psi_rad from the robot frame (s = x cos psi + y sin psi,
// t = -x sin psi + y cos psi). seen(X, Y): the floor point is on the grid and in the image.
// Returns ok = false, the rows as given, for fewer than two rows with cells, options that are not
// a floor (far_m <= near_m, a step <= 0, NaN) or a window check over more than a million steps.
CommonCurveResult fit_common_curve(const std::vector<FloorPlant>& plants, const std::vector<CropRow>& rows, double psi_rad,
                                   const std::function<bool(double, double)>& seen, const CommonCurveOptions& options);

}  // namespace furrow::seg
