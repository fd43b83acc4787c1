// The Camera-LiDAR panel's work, apart from the UI: calibrating camera_from_lidar from every pose
// (the chessboard or the clicked corners in each image, the board in each cloud, the lidarcal
// solver; a file's extrinsic when the solve is refused) and reading one pose (image, cloud, its
// ground and obstacles, its YOLO detections). Run on the job runner's workers: no ImGui, no panel.
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/board/chessboard.h"
#include "core/calib/lidar_solver.h"
#include "core/calib/lidar_target.h"
#include "core/cloud/filters.h"
#include "core/io/extrinsic_file.h"
#include "core/io/yolo_file.h"
#include "core/util/progress.h"

namespace furrow::app {

// The camera and the extrinsic the overlay uses, and where they came from.
struct CameraLidarRig {
  camera::Intrinsics intrinsics;
  io::ExtrinsicRecord extrinsic;
  std::string source;  // "truth.yaml", "the solve (10 poses)", ...
};

// What the calibration solved: the result and the per-pose inputs (board in the image and in the cloud).
struct CameraLidarSolve {
  calib::LidarTarget target;
  std::vector<calib::LidarCalPoseInput> inputs;  // one per dataset image, in order
  calib::LidarCalResult result;
};

struct RigRequest {
  std::filesystem::path intrinsics;  // any calibration file Furrow reads (or a synth truth.yaml)
  std::filesystem::path extrinsic;   // shown when the solve is refused; may be empty
  std::string dataset;               // for messages
  calib::LidarTarget target;         // for a chessboard also what to detect in the images
  std::map<int, std::array<Eigen::Vector2d, 4>> clicks;  // plain board: image index -> its four corners
  std::vector<std::string> images, clouds;               // clouds[i] was taken with images[i]
};

struct RigOutcome {
  std::shared_ptr<CameraLidarRig> rig;
  std::shared_ptr<CameraLidarSolve> solved;  // null when the solve was refused
  std::string solve_error;                   // why
};
// Throws furrow::Error when there is no camera, or neither a solve nor an extrinsic file.
RigOutcome calibrate_rig(const RigRequest& request, const Progress& progress);

// One pose, read and analysed.
struct CameraLidarPose {
  int index = -1;
  cv::Mat image;
  cloud::PointCloud cloud;             // after detect_obstacles' filters (all finite points by default)
  std::vector<uint8_t> point_class;    // per cloud point (cloud::PointClass or kBoardClass); empty when neither ground nor board was found
  int board_points = 0;                // points marked kBoardClass
  std::vector<cloud::Cluster> obstacles;
  std::vector<io::Detection> detections;
  std::string detections_file;         // empty when the image has none
  std::string error;                   // why the frame (or its detections) could not be read
  std::string obstacle_note;           // why there are no obstacles (no ground found), empty otherwise
};
// Never throws for a bad file: `error` says what is wrong. With a target, the points of the board
// found in the cloud get class kBoardClass (camera_lidar_overlay.h) over ground or obstacle.
CameraLidarPose read_pose(const std::filesystem::path& image, const std::filesystem::path& cloud_file,
                          const std::string& where, int index, const Progress& progress,
                          const calib::LidarTarget* target = nullptr);

}  // namespace furrow::app
