// Shared solver helpers: distortion manifolds, single-view pose fits, robust statistics.
#include "core/calib/solver_detail.h"

#include <sstream>

#include <algorithm>
#include <cmath>

#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>

#include "core/calib/reprojection.h"

namespace furrow::calib::detail {

std::vector<int> fixed_distortion_indices(camera::Model model, bool estimate_k3) {
  if (model == camera::Model::Fisheye) return {4};
  if (!estimate_k3) return {4};
  return {};
}

std::vector<std::string> distortion_names(camera::Model model, bool estimate_k3) {
  const char* pinhole_names[] = {"k1", "k2", "p1", "p2", "k3"};
  const char* fisheye_names[] = {"k1", "k2", "k3", "k4", ""};
  const std::vector<int> fixed = fixed_distortion_indices(model, estimate_k3);
  std::vector<std::string> names;
  for (int i = 0; i < 5; ++i)
    if (std::find(fixed.begin(), fixed.end(), i) == fixed.end())
      names.push_back(model == camera::Model::Fisheye ? fisheye_names[i] : pinhole_names[i]);
  return names;
}

void set_distortion_manifold(ceres::Problem& problem, double* dist, camera::Model model, bool estimate_k3) {
  const std::vector<int> fixed = fixed_distortion_indices(model, estimate_k3);
  if (!fixed.empty()) problem.SetManifold(dist, new ceres::SubsetManifold(5, fixed));
}

Pose fit_pose(const camera::Intrinsics& in, const std::vector<cv::Point3f>& object_points,
              const std::vector<cv::Point2f>& image_points) {
  const cv::Matx33d K(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  std::vector<cv::Point2f> normalized;
  if (in.model == camera::Model::Fisheye) {
    const cv::Vec4d D(in.dist[0], in.dist[1], in.dist[2], in.dist[3]);
    cv::fisheye::undistortPoints(image_points, normalized, K, D);
  } else {
    const cv::Mat D = (cv::Mat_<double>(1, 5) << in.dist[0], in.dist[1], in.dist[2], in.dist[3], in.dist[4]);
    cv::undistortPoints(image_points, normalized, K, D);
  }
  cv::Vec3d rvec, tvec;
  cv::solvePnP(object_points, normalized, cv::Matx33d::eye(), cv::noArray(), rvec, tvec);
  Pose pose{rvec[0], rvec[1], rvec[2], tvec[0], tvec[1], tvec[2]};
  double intr[4] = {in.fx, in.fy, in.cx, in.cy};
  double dist[5];
  std::copy(in.dist.begin(), in.dist.end(), dist);
  ceres::Problem problem;
  for (size_t k = 0; k < object_points.size(); ++k)
    problem.AddResidualBlock(CornerResidual::create(in.model, image_points[k], object_points[k]), nullptr, intr, dist,
                             pose.data());
  problem.SetParameterBlockConstant(intr);
  problem.SetParameterBlockConstant(dist);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(50), &problem, &summary);
  return pose;
}

cv::Matx33d rotation_of(const Pose& pose) {
  double R[9];
  ceres::AngleAxisToRotationMatrix(pose.data(), R);  // column-major
  return cv::Matx33d(R[0], R[3], R[6], R[1], R[4], R[7], R[2], R[5], R[8]);
}

double tilt_deg(const Pose& pose) {
  const cv::Matx33d R = rotation_of(pose);
  const double nz = std::abs(R(2, 2));  // board normal (board z) in the camera frame, its z component
  return std::acos(std::clamp(nz, 0.0, 1.0)) * 180.0 / M_PI;
}

void median_mad(std::vector<double> values, double& median, double& scaled_mad) {
  median = scaled_mad = 0;
  if (values.empty()) return;
  auto med = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  median = med(values);
  for (double& v : values) v = std::abs(v - median);
  scaled_mad = 1.4826 * med(values);
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_SCHUR;
  o.max_num_iterations = max_iterations;
  o.function_tolerance = 1e-12;
  o.parameter_tolerance = 1e-12;
  o.gradient_tolerance = 1e-12;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

std::string decimals(double value, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

}  // namespace furrow::calib::detail
