// Per-pose assembly for the camera-LiDAR solve; see lidar_poses.h.
#include "core/calib/lidar_poses.h"

#include <filesystem>

#include "core/board/detect.h"
#include "core/calib/lidar_image.h"
#include "core/cloud/cloud_file.h"
#include "core/util/error.h"

namespace furrow::calib {

namespace {
std::string base(const std::string& path) { return std::filesystem::path(path).filename().string(); }
}  // namespace

ImageCorners corners_by_index(const std::vector<std::string>& images,
                              const std::map<std::string, std::array<Eigen::Vector2d, 4>>& by_file_name) {
  ImageCorners out;
  for (size_t i = 0; i < images.size(); ++i)
    if (const auto it = by_file_name.find(base(images[i])); it != by_file_name.end()) out[i] = it->second;
  return out;
}

std::vector<LidarCalPoseInput> assemble_lidar_poses(const camera::Intrinsics& intrinsics, const LidarTarget& target,
                                                    const std::vector<std::string>& images, const std::vector<std::string>& clouds,
                                                    const ImageCorners& corners, const LidarPoseAssemblyOptions& options,
                                                    const Progress& progress) {
  require(!images.empty() && images.size() == clouds.size(),
          "there are " + std::to_string(images.size()) + " images but " + std::to_string(clouds.size()) +
              " clouds: give one cloud per image, in the same order");
  std::vector<LidarCalPoseInput> poses(images.size());
  for (size_t i = 0; i < poses.size(); ++i) poses[i].name = base(images[i]) + " + " + base(clouds[i]);
  const double n = static_cast<double>(poses.size());
  if (target.kind == LidarTargetKind::Chessboard) {
    const board::DetectionSet set =
        board::detect_chessboard_files(images, target.chessboard, board::DetectOptions{}, progress.sub(0.0, 0.6));
    const std::vector<Eigen::Vector3d> object = target.chessboard_corners();
    for (size_t i = 0; i < poses.size(); ++i) {
      const board::ImageDetection& d = set.images[i];
      if (!d.found()) {
        poses[i].image_reason = "chessboard " + target.chessboard.size_text() + " " + board::to_string(d.status) +
                                (d.reason.empty() ? "" : ": " + d.reason);
        continue;
      }
      std::vector<Eigen::Vector2d> px;
      for (const cv::Point2f& c : d.corners) px.emplace_back(c.x, c.y);
      poses[i].image = board_pose_from_points(intrinsics, object, px);
    }
  } else {
    for (size_t i = 0; i < poses.size(); ++i) {
      const auto it = corners.find(i);
      if (it == corners.end()) {
        poses[i].image_reason = "no corners for " + base(images[i]) + options.missing_corners_hint;
        continue;
      }
      try {
        poses[i].image = board_pose_from_clicks(intrinsics, target, it->second);
      } catch (const Error& e) {
        poses[i].image_reason = e.what();
      }
    }
  }
  for (size_t i = 0; i < poses.size(); ++i) {
    progress.check();
    progress.report(0.6 + 0.4 * static_cast<double>(i) / n, "board in " + base(clouds[i]));
    try {
      poses[i].lidar = detect_lidar_board(cloud::read_cloud(clouds[i]).cloud, target, options.board);
    } catch (const Cancelled&) {
      throw;
    } catch (const Error& e) {
      poses[i].lidar.reason = e.what();
    }
  }
  progress.report(1.0, "boards found");
  return poses;
}

}  // namespace furrow::calib
