// The crop scenes' rows and the centre lines between them, straight or bent (farm_scene.h):
// where row k lies, and a camera's pose from the centre line beside it and back.
#include <cmath>

#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {

double crop_row_x_m(int k, double y_m, double row_spacing_m, double curvature_per_m) {
  return (k + 0.5) * row_spacing_m + 0.5 * curvature_per_m * y_m * y_m;
}

FarmPose pose_from_centre_line(const FarmPose& pose, double curvature_per_m, double row_spacing_m) {
  const double k = curvature_per_m, y0 = pose.along_m;
  require(std::isfinite(k) && std::isfinite(y0) && std::isfinite(pose.lateral_offset_m) && row_spacing_m > 0,
          "the pose, the curvature and the row spacing must be finite (spacing positive)");
  if (k == 0) return pose;
  // The centre line the camera stands between: rows sit at (r + 0.5) spacing + k/2 y^2, centre
  // lines at m spacing + k/2 y^2; x0 is the camera's x from the nearest one.
  const double x0 = pose.lateral_offset_m - row_spacing_m * std::round((pose.lateral_offset_m - 0.5 * k * y0 * y0) / row_spacing_m);
  // The foot y of the distance: the root of (y - y0) + (k y^2 / 2 - x0) k y near y0, by Newton
  // from y0. The camera lies within half a spacing of the line, so with the bend's radius over a
  // spacing the distance is convex there (derivative about 1 + k^2 y^2).
  require(std::abs(k) * row_spacing_m < 1, "the bend is too tight for the rows (its radius under one row spacing)");
  double y = y0;
  bool converged = false;
  for (int i = 0; i < 100 && !converged; ++i) {
    const double f = (y - y0) + (0.5 * k * y * y - x0) * k * y, df = 1 + 1.5 * k * k * y * y - k * x0;
    if (!(df > 0)) break;
    const double step = f / df;
    y -= step;
    converged = std::abs(step) < 1e-12 * (1 + std::abs(y));
  }
  require(converged && std::isfinite(y), "no nearest point on the bent centre line (Newton did not converge)");
  const double theta = std::atan(k * y);  // the tangent's angle from world y, + to the right
  FarmPose out = pose;
  out.lateral_offset_m = (x0 - 0.5 * k * y * y) * std::cos(theta) - (y0 - y) * std::sin(theta);
  out.heading_deg = pose.heading_deg - theta * 180.0 / 3.14159265358979323846;
  out.along_m = y;
  return out;
}

FarmPose pose_along_centre_line(const FarmPose& from_line, double curvature_per_m) {
  const double k = curvature_per_m, y = from_line.along_m;
  require(std::isfinite(k) && std::isfinite(y) && std::isfinite(from_line.lateral_offset_m) && std::isfinite(from_line.heading_deg),
          "the pose and the curvature must be finite");
  if (k == 0) return from_line;
  const double theta = std::atan(k * y);  // the tangent's angle from world y, + to the right
  FarmPose out;
  // Along the line's normal to the right, (cos theta, -sin theta), from its point at y.
  out.lateral_offset_m = 0.5 * k * y * y + from_line.lateral_offset_m * std::cos(theta);
  out.along_m = y - from_line.lateral_offset_m * std::sin(theta);
  out.heading_deg = from_line.heading_deg + theta * 180.0 / 3.14159265358979323846;
  return out;
}

}  // namespace furrow::synth
