// Camera model: names, OpenCV conversions, and the double-precision project / unproject pair.
// unproject inverts the distortion by Newton iteration with an analytic Jacobian, so the
// simulator can cast one ray per sample and the round trip holds to ~1e-12 px.
#include "core/camera/camera_model.h"

#include <cmath>
#include <sstream>

#include "core/util/error.h"

namespace furrow::camera {

std::string to_string(Model model) { return model == Model::Pinhole ? "pinhole" : "fisheye"; }

Model model_from_string(const std::string& name) {
  if (name == "pinhole" || name == "radtan" || name == "plumb_bob") return Model::Pinhole;
  if (name == "fisheye" || name == "equidistant" || name == "kannala_brandt") return Model::Fisheye;
  throw Error("unknown camera model '" + name + "': use 'pinhole' (k1 k2 p1 p2 k3) or 'fisheye' (k1..k4)");
}

cv::Matx33d Intrinsics::camera_matrix() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }

cv::Mat Intrinsics::distortion_coefficients() const {
  const int n = model == Model::Pinhole ? 5 : 4;
  cv::Mat d(1, n, CV_64F);
  for (int i = 0; i < n; ++i) d.at<double>(0, i) = dist[static_cast<size_t>(i)];
  return d;
}

Intrinsics Intrinsics::from_opencv(Model model, int width, int height, const cv::Matx33d& K, const cv::Mat& dist) {
  require(width > 0 && height > 0, "camera image size must be positive, got " + std::to_string(width) + "x" +
                                       std::to_string(height));
  Intrinsics in;
  in.model = model;
  in.width = width;
  in.height = height;
  in.fx = K(0, 0);
  in.fy = K(1, 1);
  in.cx = K(0, 2);
  in.cy = K(1, 2);
  require(in.fx > 0 && in.fy > 0, "camera matrix has a non-positive focal length");
  const size_t max_coeffs = model == Model::Pinhole ? 5 : 4;
  if (!dist.empty()) {
    cv::Mat d;
    dist.convertTo(d, CV_64F);
    d = d.reshape(1, 1);
    const size_t n = static_cast<size_t>(d.cols);
    if (model == Model::Pinhole) {
      // OpenCV's rational / thin-prism / tilted models have 8, 12 or 14 terms; their extra terms
      // cannot be dropped silently.
      for (size_t i = 5; i < n; ++i)
        require(d.at<double>(0, static_cast<int>(i)) == 0.0,
                "distortion has " + std::to_string(n) + " non-zero coefficients; Furrow's pinhole model takes k1 k2 p1 p2 k3");
    } else {
      require(n == 4, "fisheye distortion needs exactly 4 coefficients k1..k4, got " + std::to_string(n));
    }
    for (size_t i = 0; i < std::min(n, max_coeffs); ++i) in.dist[i] = d.at<double>(0, static_cast<int>(i));
  }
  return in;
}

Eigen::Vector2d project(const Intrinsics& in, const Eigen::Vector3d& p) {
  const double f[4] = {in.fx, in.fy, in.cx, in.cy};
  Eigen::Vector2d pixel;
  if (!project_point(in.model, f, in.dist.data(), p.data(), pixel.data())) {
    std::ostringstream s;
    s << "cannot project point (" << p.x() << ", " << p.y() << ", " << p.z() << ") m: it is behind the camera";
    throw Error(s.str());
  }
  return pixel;
}

namespace {

// Undistorts pinhole radial-tangential coordinates: solves distort(x, y) = (xd, yd) by Newton.
Eigen::Vector2d undistort_pinhole(const std::array<double, 5>& d, double xd, double yd) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  double x = xd, y = yd;
  for (int it = 0; it < 100; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial = k1 + r2 * (2 * k2 + 3 * k3 * r2);  // d radial / d r2
    const double fx = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x) - xd;
    const double fy = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y - yd;
    const double j00 = radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x;
    const double j01 = 2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y;
    const double j11 = radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x;
    const double det = j00 * j11 - j01 * j01;
    if (std::abs(det) < 1e-15) break;  // distortion folds over here; keep the best estimate
    const double dx = (j11 * fx - j01 * fy) / det;
    const double dy = (j00 * fy - j01 * fx) / det;
    x -= dx;
    y -= dy;
    if (std::abs(dx) + std::abs(dy) < 1e-15 * (1 + std::abs(x) + std::abs(y))) break;
  }
  return {x, y};
}

// Fisheye: theta_d = theta (1 + k1 t^2 + k2 t^4 + k3 t^6 + k4 t^8); solve for theta by Newton.
// Returns nothing when the ray lies at or beyond 90 degrees off axis.
std::optional<Eigen::Vector2d> undistort_fisheye(const std::array<double, 5>& d, double xd, double yd,
                                                 double* theta_out) {
  const double theta_d = std::sqrt(xd * xd + yd * yd);
  *theta_out = 0;
  if (theta_d < 1e-15) return Eigen::Vector2d(xd, yd);
  double theta = theta_d;
  for (int it = 0; it < 100; ++it) {
    const double t2 = theta * theta;
    const double poly = 1 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3])));
    const double dpoly = 1 + t2 * (3 * d[0] + t2 * (5 * d[1] + t2 * (7 * d[2] + 9 * t2 * d[3])));
    if (std::abs(dpoly) < 1e-15) break;
    const double step = (theta * poly - theta_d) / dpoly;
    theta -= step;
    if (std::abs(step) < 1e-15 * (1 + theta)) break;
  }
  *theta_out = theta;
  if (!(theta > 0 && theta < 1.5707963267948966 - 1e-9)) return std::nullopt;
  const double r = std::tan(theta);
  return Eigen::Vector2d(xd * r / theta_d, yd * r / theta_d);
}

}  // namespace

std::optional<Eigen::Vector3d> try_unproject(const Intrinsics& in, const Eigen::Vector2d& pixel) {
  const double xd = (pixel.x() - in.cx) / in.fx;
  const double yd = (pixel.y() - in.cy) / in.fy;
  if (in.model == Model::Pinhole) {
    const Eigen::Vector2d n = undistort_pinhole(in.dist, xd, yd);
    return Eigen::Vector3d(n.x(), n.y(), 1.0);
  }
  double theta = 0;
  const auto n = undistort_fisheye(in.dist, xd, yd, &theta);
  if (!n) return std::nullopt;
  return Eigen::Vector3d(n->x(), n->y(), 1.0);
}

Eigen::Vector3d unproject(const Intrinsics& in, const Eigen::Vector2d& pixel) {
  const auto ray = try_unproject(in, pixel);
  if (!ray) {
    std::ostringstream s;
    s << "pixel (" << pixel.x() << ", " << pixel.y()
      << ") lies outside the fisheye's forward hemisphere: it has no (x, y, 1) ray";
    throw Error(s.str());
  }
  return *ray;
}

}  // namespace furrow::camera
