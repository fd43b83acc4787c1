// YAML result file and summary line for camera-LiDAR calibration.
#include "core/calib/lidar_report.h"

#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>

#include "core/io/atomic_file.h"

namespace furrow::calib {

namespace {
// FileStorage cannot hold inf: an unconstrained sigma is written as -1 and named in the warnings.
double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
}  // namespace

std::string lidar_calibration_yaml(const LidarCalResult& r, const LidarTarget& target) {
  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "generator" << "furrow calibrate lidar";
  fs << "target" << target.describe();
  fs << "camera_from_lidar" << cv::Mat(r.camera_from_lidar.cv_matrix());
  cv::Mat sigma(1, 6, CV_64F);
  for (int k = 0; k < 6; ++k) sigma.at<double>(0, k) = finite_or(r.sigma(k), -1);
  fs << "camera_from_lidar_sigma" << sigma;
  fs << "camera_from_lidar_sigma_order" << "rotation vector x y z (rad, left perturbation in the camera frame), translation x y z (m); -1 = unconstrained";
  cv::Mat cov(6, 6, CV_64F);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) cov.at<double>(i, j) = finite_or(r.covariance(i, j), -1);
  fs << "camera_from_lidar_covariance" << cov;
  fs << "rotation_sigma_deg" << finite_or(r.rotation_sigma_deg, -1);
  fs << "translation_sigma_m" << finite_or(r.translation_sigma_m, -1);
  fs << "range_offset_estimated" << static_cast<int>(r.range_offset_estimated);
  fs << "range_offset_m" << r.range_offset_m;
  fs << "range_offset_sigma_m" << finite_or(r.range_offset_sigma_m, -1);
  fs << "intrinsics_uncertainty_included" << static_cast<int>(r.intrinsics_uncertainty_used);
  fs << "pixel_sigma_px" << r.pixel_sigma_px;
  fs << "lidar_plane_sigma_m" << r.plane_sigma_m;
  fs << "poses_used" << r.poses_used;
  fs << "warnings" << "[";
  for (const std::string& w : r.warnings) fs << w;
  fs << "]";
  fs << "poses" << "[";
  for (const LidarPoseReport& p : r.poses) {
    fs << "{" << "name" << p.name << "used" << static_cast<int>(p.used);
    if (!p.used) fs << "exclusion" << p.exclusion;
    fs << "rings" << p.rings << "lidar_points" << p.lidar_points << "plane_rms_mm" << p.plane_rms_mm;
    fs << "width_error_mm" << p.width_error_mm << "height_error_mm" << p.height_error_mm;
    if (p.used) {
      fs << "image_rms_px" << p.image_rms_px << "normal_angle_deg" << p.normal_angle_deg;
      fs << "centroid_distance_m" << p.centroid_distance_m << "corner_reprojection_px" << finite_or(p.corner_reprojection_px, -1);
      fs << "leave_one_out_rotation_deg" << p.loo_rotation_deg << "leave_one_out_translation_m" << p.loo_translation_m;
    }
    fs << "warnings" << "[";
    for (const std::string& w : p.warnings) fs << w;
    fs << "]" << "}";
  }
  fs << "]";
  return fs.releaseAndGetString();
}

void write_lidar_calibration(const std::filesystem::path& path, const LidarCalResult& r, const LidarTarget& target) {
  io::write_file_atomic(path, lidar_calibration_yaml(r, target));
}

std::string lidar_summary_line(const LidarCalResult& r) {
  char b[160];
  std::snprintf(b, sizeof b, "rotation_sigma_deg=%.4f translation_sigma_m=%.4f poses_used=%d", r.rotation_sigma_deg, r.translation_sigma_m,
                r.poses_used);
  return b;
}

}  // namespace furrow::calib
