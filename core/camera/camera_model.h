// Camera models shared by the rig simulator and the calibration solvers:
// pinhole with radial-tangential distortion (OpenCV's k1 k2 p1 p2 k3) and fisheye
// (equidistant / Kannala-Brandt k1..k4, OpenCV's cv::fisheye). The projection is templated on
// the scalar so Ceres can differentiate it with Jets; the same code renders and calibrates.
#pragma once
#include <array>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace furrow::camera {

enum class Model { Pinhole, Fisheye };

std::string to_string(Model model);    // "pinhole" | "fisheye"
Model model_from_string(const std::string& name);  // throws furrow::Error on an unknown name

// Intrinsics of one camera. Pixel coordinates: origin at the centre of the top-left pixel,
// x right, y down (OpenCV's convention). Camera frame: z forward, x right, y down.
struct Intrinsics {
  Model model = Model::Pinhole;
  int width = 0;   // image size in pixels
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  // Pinhole: k1 k2 p1 p2 k3 (OpenCV order). Fisheye: k1 k2 k3 k4, the fifth is unused (0).
  std::array<double, 5> dist{};

  cv::Matx33d camera_matrix() const;
  cv::Mat distortion_coefficients() const;  // 1x5 pinhole, 1x4 fisheye, CV_64F
  static Intrinsics from_opencv(Model model, int width, int height, const cv::Matx33d& K, const cv::Mat& dist);
};

// Distorts normalised coordinates (x, y) = (X/Z, Y/Z). Templated for Ceres Jets.
// `dist` points at 5 coefficients as in Intrinsics::dist.
template <typename T>
void distort_normalized(Model model, const T* dist, const T& x, const T& y, T& xd, T& yd) {
  using std::atan;
  using std::sqrt;
  if (model == Model::Pinhole) {
    const T r2 = x * x + y * y;
    const T radial = T(1) + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
    xd = x * radial + T(2) * dist[2] * x * y + dist[3] * (r2 + T(2) * x * x);
    yd = y * radial + dist[2] * (r2 + T(2) * y * y) + T(2) * dist[3] * x * y;
  } else {
    const T r2 = x * x + y * y;
    if (r2 < T(1e-18)) {  // on the axis theta/r -> 1; avoids 0/0 in value and derivative
      xd = x;
      yd = y;
      return;
    }
    const T r = sqrt(r2);
    const T theta = atan(r);
    const T t2 = theta * theta;
    const T theta_d = theta * (T(1) + t2 * (dist[0] + t2 * (dist[1] + t2 * (dist[2] + t2 * dist[3]))));
    const T scale = theta_d / r;
    xd = x * scale;
    yd = y * scale;
  }
}

// Projects a point in the camera frame to pixels. `fxfycxcy` points at 4 values.
// Returns false for points at or behind the camera (z <= 0).
template <typename T>
bool project_point(Model model, const T* fxfycxcy, const T* dist, const T* p_camera, T* pixel) {
  if (!(p_camera[2] > T(0))) return false;
  const T x = p_camera[0] / p_camera[2];
  const T y = p_camera[1] / p_camera[2];
  T xd, yd;
  distort_normalized(model, dist, x, y, xd, yd);
  pixel[0] = fxfycxcy[0] * xd + fxfycxcy[2];
  pixel[1] = fxfycxcy[1] * yd + fxfycxcy[3];
  return true;
}

// Convenience double versions. project() throws furrow::Error for points behind the camera.
Eigen::Vector2d project(const Intrinsics& intrinsics, const Eigen::Vector3d& p_camera);
// Inverse of distortion by Newton iteration: returns the normalised ray (x, y, 1) of a pixel.
// Round-trips project() to 1e-9 px over the image for realistic distortion.
Eigen::Vector3d unproject(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel);
// As unproject, but returns nothing instead of throwing for a pixel with no forward ray
// (a fisheye pixel beyond 90 degrees off axis); for per-pixel loops such as the renderer.
std::optional<Eigen::Vector3d> try_unproject(const Intrinsics& intrinsics, const Eigen::Vector2d& pixel);

}  // namespace furrow::camera
