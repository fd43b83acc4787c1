// The per-pose input of the camera-LiDAR solve, assembled from paired files: image i with cloud i,
// the board in each image (chessboard corners detected, or a plain board's four clicked corners)
// and the board in each cloud. One path for `furrow calibrate lidar` and the Camera-LiDAR panel,
// so both solve exactly the same problem from the same files.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/lidar_board_cloud.h"
#include "core/calib/lidar_solver.h"
#include "core/calib/lidar_target.h"
#include "core/camera/camera_model.h"
#include "core/util/progress.h"

namespace furrow::calib {

// A plain board's four corners per image, keyed by the image's index in the pose list.
using ImageCorners = std::map<size_t, std::array<Eigen::Vector2d, 4>>;

struct LidarPoseAssemblyOptions {
  LidarBoardOptions board;            // the board in the cloud (ROI hint, ring limits, ...)
  // Said after "no corners for IMAGE" when a plain board's image has none, e.g. where they come from.
  std::string missing_corners_hint;
};

// Throws furrow::Error when images and clouds differ in count or are empty. A pose whose image or
// cloud cannot be read or holds no board is kept, with the reason (image_reason, lidar.reason),
// so the report can say why it was not used.
std::vector<LidarCalPoseInput> assemble_lidar_poses(const camera::Intrinsics& intrinsics, const LidarTarget& target,
                                                    const std::vector<std::string>& images, const std::vector<std::string>& clouds,
                                                    const ImageCorners& corners, const LidarPoseAssemblyOptions& options = {},
                                                    const Progress& progress = Progress());

// `--image-corners` entries (keyed by image file name) to the index of each image in `images`;
// images without an entry get none.
ImageCorners corners_by_index(const std::vector<std::string>& images,
                              const std::map<std::string, std::array<Eigen::Vector2d, 4>>& by_file_name);

}  // namespace furrow::calib
