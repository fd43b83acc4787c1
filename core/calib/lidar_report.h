// The camera-LiDAR calibration result file: YAML (OpenCV FileStorage) with camera_from_lidar as a
// 4x4 matrix (LiDAR points into the camera frame: x right, y down, z forward), its 1-sigma
// (rotation vector rad, translation m), the range offset, warnings and the per-pose errors.
#pragma once
#include <filesystem>
#include <string>

#include "core/calib/lidar_solver.h"
#include "core/calib/lidar_target.h"

namespace furrow::calib {

std::string lidar_calibration_yaml(const LidarCalResult& result, const LidarTarget& target);
// Written atomically; throws furrow::Error naming the file.
void write_lidar_calibration(const std::filesystem::path& path, const LidarCalResult& result, const LidarTarget& target);
// "rotation_sigma_deg=0.041 translation_sigma_m=0.0032 poses_used=10"
std::string lidar_summary_line(const LidarCalResult& result);

}  // namespace furrow::calib
