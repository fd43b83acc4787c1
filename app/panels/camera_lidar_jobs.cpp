// The Camera-LiDAR panel's work, apart from the UI; see camera_lidar_jobs.h.
#include "app/panels/camera_lidar_jobs.h"

#include "app/panels/camera_lidar_overlay.h"
#include "core/calib/lidar_board_cloud.h"
#include "core/calib/lidar_poses.h"
#include "core/dataset/cloud_captures.h"
#include "core/io/calibration_file.h"
#include "core/io/yolo_file.h"
#include "core/util/error.h"

namespace furrow::app {

namespace fs = std::filesystem;

RigOutcome calibrate_rig(const RigRequest& request, const Progress& progress) {
  const fs::path& intrinsics = request.intrinsics;
  const fs::path& extrinsic = request.extrinsic;
  const std::string& name = request.dataset;
  const calib::LidarTarget& target = request.target;
  const auto& clicks = request.clicks;
  const std::vector<std::string>& images = request.images;
  const std::vector<std::string>& clouds = request.clouds;
  require(!intrinsics.empty(), "dataset '" + name + "' names no camera: add \"intrinsics\": \"<calibration file>\" to its meta");
  progress.report(0.02, "reading " + intrinsics.filename().string());
  auto rig = std::make_shared<CameraLidarRig>();
  const io::CalibrationRecord cam = io::read_calibration(intrinsics);
  rig->intrinsics = cam.cam0.intrinsics;
  std::string extrinsic_error;
  bool have_extrinsic = false;
  if (!extrinsic.empty()) {
    try {
      rig->extrinsic = io::read_extrinsic(extrinsic);
      rig->source = extrinsic.filename().string();
      have_extrinsic = true;
    } catch (const Error& e) {
      extrinsic_error = e.what();
    }
  }
  // The board in every image and in every cloud: the same assembly as `furrow calibrate lidar`.
  auto solved = std::make_shared<CameraLidarSolve>();
  solved->target = target;
  calib::ImageCorners corners;
  for (const auto& [index, c] : clicks)
    if (index >= 0) corners[static_cast<size_t>(index)] = c;
  calib::LidarPoseAssemblyOptions assembly;
  assembly.missing_corners_hint = ": turn on \"click corners\" and click the board's four corners in order";
  solved->inputs = calib::assemble_lidar_poses(rig->intrinsics, target, images, clouds, corners, assembly, progress.sub(0.05, 0.9));
  progress.report(0.9, "solving");
  std::string solve_error;
  try {
    solved->result = calib::calibrate_camera_lidar(rig->intrinsics, cam.cam0.sigma, solved->target, solved->inputs);
    rig->extrinsic.camera_from_lidar = solved->result.camera_from_lidar;
    std::array<double, 6> sigma{};
    for (int k = 0; k < 6; ++k) sigma[static_cast<size_t>(k)] = solved->result.sigma(k);
    rig->extrinsic.sigma = sigma;
    rig->extrinsic.lidar_range_offset_m = solved->result.range_offset_m;
    rig->source = "the solve (" + std::to_string(solved->result.poses_used) + " poses)";
  } catch (const Cancelled&) {
    throw;
  } catch (const Error& e) {
    solve_error = e.what();
    solved.reset();
    // Without a solve the overlay needs an extrinsic from a file.
    require(have_extrinsic, "calibration failed: " + solve_error +
                                (extrinsic_error.empty() ? "; and no extrinsic to show instead (meta \"extrinsic\")" : "; " + extrinsic_error));
  }
  progress.report(1.0, "done");
  return {rig, solved, solve_error};
}

CameraLidarPose read_pose(const fs::path& image, const fs::path& cloud_file, const std::string& where, int index,
                          const Progress& progress, const calib::LidarTarget* target) {
  CameraLidarPose pose;
  pose.index = index;
  progress.report(0.1, "reading");
  try {
    dataset::Frame frame = dataset::ImageCloudPairs({image}, {cloud_file}, where).read(0);
    pose.image = std::move(frame.image);
    pose.cloud = std::move(*frame.cloud);
  } catch (const Error& e) {
    pose.error = e.what();
  }
  if (pose.error.empty()) {
    progress.report(0.5, "ground and obstacles");
    try {
      cloud::ObstacleResult o = cloud::detect_obstacles(pose.cloud);
      if (o.point_class.size() == o.filtered.size()) {
        pose.cloud = std::move(o.filtered);
        pose.point_class = std::move(o.point_class);
        pose.obstacles = std::move(o.obstacles);
      }
    } catch (const Error& e) {
      pose.obstacle_note = e.what();  // e.g. no ground in view: the points are still shown, unclassified
    }
    if (target) {
      progress.report(0.7, "board");
      try {
        const calib::LidarBoardDetection board = calib::detect_lidar_board(pose.cloud, *target);
        if (board.found) {
          if (pose.point_class.size() != pose.cloud.size()) pose.point_class.assign(pose.cloud.size(), cloud::kDropped);
          for (uint32_t i : board.point_indices)
            if (i < pose.point_class.size()) pose.point_class[i] = kBoardClass;
          pose.board_points = static_cast<int>(board.point_indices.size());
        }
      } catch (const Error&) {
        // no board in this cloud: its points keep their ground and obstacle classes
      }
    }
    if (const fs::path labels = find_detection_file(image); !labels.empty()) {
      pose.detections_file = labels.string();
      try {
        pose.detections = io::read_yolo(labels, pose.image.cols, pose.image.rows);
      } catch (const Error& e) {
        pose.error = e.what();
      }
    }
  }
  progress.report(1.0, "done");
  return pose;
}

}  // namespace furrow::app
