// Camera–LiDAR extrinsic files: the transform `camera_from_lidar` (maps LiDAR points into the
// camera frame: x right, y down, z forward) with its 1σ, in the forms a robot loads:
//   yaml  Furrow/OpenCV-style YAML: camera_from_lidar as a 4x4 opencv-matrix, sigma, frames
//   json  the same keys in JSON
//   tf    one line "x y z qx qy qz qw parent child", the arguments of ROS's
//         static_transform_publisher (parent = camera, child = lidar: the child's pose in the parent)
//   urdf  a fixed <joint> with <origin xyz rpy>, parent link camera, child link lidar
// Every reader checks the rotation is orthonormal with det +1 and every number finite.
#pragma once
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "core/camera/pose.h"

namespace furrow::io {

struct ExtrinsicRecord {
  camera::Pose camera_from_lidar;
  // 1σ of the rotation vector (rad, 3) and of the translation (m, 3), where a solver gave it;
  // -1 marks a direction the poses left unconstrained.
  std::optional<std::array<double, 6>> sigma;
  std::string parent_frame = "camera";  // the frame points are mapped into
  std::string child_frame = "lidar";
  double lidar_range_offset_m = 0;      // added to every LiDAR range before the transform
};

enum class ExtrinsicFormat { Yaml, Json, Tf, Urdf };
ExtrinsicFormat extrinsic_format_from_name(const std::string& name);  // yaml json tf urdf

std::string encode_extrinsic(const ExtrinsicRecord& record, ExtrinsicFormat format);
void write_extrinsic(const ExtrinsicRecord& record, ExtrinsicFormat format, const std::filesystem::path& path);

// Recognises the format by content. Throws furrow::Error naming `source` and what is wrong.
ExtrinsicRecord decode_extrinsic(const std::string& text, const std::string& source);
ExtrinsicRecord read_extrinsic(const std::filesystem::path& path);
// True when `text` looks like an extrinsic file (so `furrow export` can tell it from a calibration).
bool looks_like_extrinsic(const std::string& text);

}  // namespace furrow::io
