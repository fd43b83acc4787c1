// Plausibility checks on imported calibrations; see calibration_check.h for the rules.
#include "core/io/calibration_check.h"

#include <cmath>
#include <sstream>

#include "core/util/error.h"

namespace furrow::io {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

template <int R, int C>
bool all_zero(const cv::Matx<double, R, C>& m) {
  for (int i = 0; i < R * C; ++i)
    if (m.val[i] != 0) return false;
  return true;
}

template <int R, int C>
void require_finite(const cv::Matx<double, R, C>& m, const std::string& what, const std::string& source) {
  for (int i = 0; i < R * C; ++i)
    require(std::isfinite(m.val[i]), "'" + source + "': " + what + " element " + std::to_string(i) + " is " + num(m.val[i]) +
                                         ": every value must be a finite number");
}

}  // namespace

void require_rotation(const cv::Matx33d& R, const std::string& what, const std::string& source) {
  require_finite(R, what, source);
  const cv::Matx33d e = R.t() * R - cv::Matx33d::eye();
  double worst = 0;
  for (double v : e.val) worst = std::max(worst, std::abs(v));
  require(worst <= kRotationTolerance, "'" + source + "': " + what + " is not a rotation: R^T R differs from the identity by " +
                                           num(worst) + " (tolerance " + num(kRotationTolerance) + ")");
  const double det = cv::determinant(R);
  require(std::abs(det - 1) <= kRotationTolerance,
          "'" + source + "': " + what + " is not a rotation: its determinant is " + num(det) + ", not +1" +
              (det < 0 ? " (a reflection)" : ""));
}

namespace {

void check_camera(const CameraRecord& c, const std::string& source) {
  const camera::Intrinsics& in = c.intrinsics;
  const std::string who = c.name == "camera" || c.name.empty() ? std::string("the camera") : "camera '" + c.name + "'";
  auto bad = [&](bool ok, const std::string& message) { require(ok, "'" + source + "': " + who + " " + message); };
  bad(in.width >= 1 && in.height >= 1 && in.width <= kMaxImageSidePx && in.height <= kMaxImageSidePx,
      "image size " + std::to_string(in.width) + "x" + std::to_string(in.height) + " px is impossible: width and height must be 1.." +
          std::to_string(kMaxImageSidePx));
  const char* names[] = {"fx", "fy", "cx", "cy"};
  const double values[] = {in.fx, in.fy, in.cx, in.cy};
  for (int i = 0; i < 4; ++i) bad(std::isfinite(values[i]), std::string(names[i]) + " = " + num(values[i]) + " is not a finite number");
  for (size_t i = 0; i < in.dist.size(); ++i)
    bad(std::isfinite(in.dist[i]), "distortion coefficient " + std::to_string(i) + " = " + num(in.dist[i]) + " is not a finite number");
  bad(in.fx > 0, "fx = " + num(in.fx) + " px: the focal length must be > 0");
  bad(in.fy > 0, "fy = " + num(in.fy) + " px: the focal length must be > 0");
  const double mx = kPrincipalPointMargin * in.width, my = kPrincipalPointMargin * in.height;
  bad(in.cx >= -mx && in.cx <= in.width + mx, "cx = " + num(in.cx) + " px lies outside the " + std::to_string(in.width) +
                                                  " px wide image (allowed " + num(-mx) + " .. " + num(in.width + mx) + ")");
  bad(in.cy >= -my && in.cy <= in.height + my, "cy = " + num(in.cy) + " px lies outside the " + std::to_string(in.height) +
                                                   " px high image (allowed " + num(-my) + " .. " + num(in.height + my) + ")");
  require_rotation(c.rectification, who + " rectification matrix", source);
  require_finite(c.projection, who + " projection matrix", source);
  if (!all_zero(c.projection))
    bad(c.projection(0, 0) > 0 && c.projection(1, 1) > 0, "projection matrix has focal lengths " + num(c.projection(0, 0)) + ", " +
                                                              num(c.projection(1, 1)) + " px: both must be > 0");
}

}  // namespace

void check_calibration(const CalibrationRecord& r, const std::string& source) {
  check_camera(r.cam0, source);
  if (!r.stereo) return;
  check_camera(r.cam1, source);
  require_rotation(r.R, "stereo rotation R (right_from_left)", source);
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(r.T[i]), "'" + source + "': stereo translation T[" + std::to_string(i) + "] = " + num(r.T[i]) +
                                       " is not a finite number");
  require(cv::norm(r.T) > 0, "'" + source + "': stereo translation T is zero: the two cameras cannot be at the same place");
  require_finite(r.E, "essential matrix E", source);
  require_finite(r.F, "fundamental matrix F", source);
  require_finite(r.rectification.Q, "disparity-to-depth matrix Q", source);
  if (!all_zero(r.rectification.R1)) require_rotation(r.rectification.R1, "rectification R1", source);
  if (!all_zero(r.rectification.R2)) require_rotation(r.rectification.R2, "rectification R2", source);
  require_finite(r.rectification.P1, "rectified projection P1", source);
  require_finite(r.rectification.P2, "rectified projection P2", source);
}

}  // namespace furrow::io
