// Helpers shared by the mono and stereo solvers (not part of the panel-facing interface).
#pragma once
#include <array>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"

namespace furrow::calib::detail {

using Pose = std::array<double, 6>;  // angle-axis (3) + translation (3), camera_from_board

// Distortion entries held constant: fisheye has 4 coefficients, pinhole may fix k3.
std::vector<int> fixed_distortion_indices(camera::Model model, bool estimate_k3);
// Names of the free distortion coefficients, in the tangent order of the distortion block.
std::vector<std::string> distortion_names(camera::Model model, bool estimate_k3);
void set_distortion_manifold(ceres::Problem& problem, double* dist, camera::Model model, bool estimate_k3);

// camera_from_board of one view with the intrinsics held fixed (PnP on undistorted points, then Ceres).
Pose fit_pose(const camera::Intrinsics& intrinsics, const std::vector<cv::Point3f>& object_points,
              const std::vector<cv::Point2f>& image_points);

// Angle between the board normal and the optical axis, degrees.
double tilt_deg(const Pose& pose);
cv::Matx33d rotation_of(const Pose& pose);

// Median and 1.4826 * MAD of a list.
void median_mad(std::vector<double> values, double& median, double& scaled_mad);

ceres::Solver::Options solver_options(int max_iterations);

// A number with a fixed count of decimals, for warnings and summaries.
std::string decimals(double value, int digits = 3);

}  // namespace furrow::calib::detail
