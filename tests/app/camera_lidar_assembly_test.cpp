// The Camera-LiDAR panel's calibration job and `furrow calibrate lidar` assemble their poses
// through one core path (calib::assemble_lidar_poses): on one simulated plain-board set with
// clicked corners both give the same camera_from_lidar, to the last digit the result file keeps;
// and the pose the panel reads marks the board's returns with the "board" class.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>

#include "app/panels/camera_lidar_jobs.h"
#include "app/panels/camera_lidar_overlay.h"
#include "core/calib/lidar_image.h"
#include "tests/app/cli_runner.h"

namespace fs = std::filesystem;

namespace furrow::app {
namespace {

TEST(CameraLidarAssembly, PanelJobAndCliGiveTheSameExtrinsic) {
  const fs::path dir = fs::path(FURROW_TEST_OUTPUT_DIR) / "lidar_assembly";
  fs::remove_all(dir);
  const test::CliRun synth = test::run_furrow("synth lidarcal --out '" + dir.string() + "' --seed 8 --poses 4 --target rect");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  std::vector<std::string> images, clouds;
  for (int i = 0; i < 4; ++i) {
    images.push_back((dir / ("image_00" + std::to_string(i) + ".png")).string());
    clouds.push_back((dir / ("cloud_00" + std::to_string(i) + ".pcd")).string());
  }
  std::string args = "calibrate lidar --target rect:1.0x0.7 --intrinsics '" + (dir / "intrinsics.yaml").string() + "' --image-corners '" +
                     (dir / "image_corners.json").string() + "' --out '" + (dir / "cli.yaml").string() + "' --images";
  for (const std::string& f : images) args += " '" + f + "'";
  args += " --clouds";
  for (const std::string& f : clouds) args += " '" + f + "'";
  const test::CliRun cli = test::run_furrow(args);
  ASSERT_EQ(cli.exit_code, 0) << cli.output;
  cv::FileStorage fsr((dir / "cli.yaml").string(), cv::FileStorage::READ);
  cv::Mat from_cli;
  fsr["camera_from_lidar"] >> from_cli;
  ASSERT_EQ(from_cli.rows, 4);

  // The panel's job, with the clicks the panel would hold (by image index).
  RigRequest request;
  request.intrinsics = dir / "intrinsics.yaml";
  request.dataset = "lidar_assembly";
  request.target = calib::parse_lidar_target("rect:1.0x0.7");
  const auto by_name = calib::read_image_corners(dir / "image_corners.json");
  for (int i = 0; i < 4; ++i) request.clicks[i] = by_name.at(fs::path(images[static_cast<size_t>(i)]).filename().string());
  request.images = images;
  request.clouds = clouds;
  const RigOutcome panel = calibrate_rig(request, Progress());
  ASSERT_TRUE(panel.solved) << panel.solve_error;
  EXPECT_EQ(panel.solved->result.poses_used, 4);
  const Eigen::Matrix4d m = panel.solved->result.camera_from_lidar.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(m(r, c), from_cli.at<double>(r, c), 1e-12) << r << "," << c;
  for (size_t i = 0; i < 4; ++i) EXPECT_TRUE(panel.solved->inputs[i].lidar.found) << panel.solved->inputs[i].lidar.reason;

  // The pose the panel reads for its overlay: the board's returns get the "board" class, and
  // every point so marked lies on the true board (truth.yaml's lidar_from_board, 2 cm noise).
  const CameraLidarPose pose = read_pose(images[0], clouds[0], dir.string(), 0, Progress(), &request.target);
  ASSERT_TRUE(pose.error.empty()) << pose.error;
  ASSERT_EQ(pose.point_class.size(), pose.cloud.size());
  cv::FileStorage truth((dir / "truth.yaml").string(), cv::FileStorage::READ);
  cv::Mat t;
  truth["poses"][0]["lidar_from_board"] >> t;
  ASSERT_EQ(t.rows, 4);
  const Eigen::Vector3d normal(t.at<double>(0, 2), t.at<double>(1, 2), t.at<double>(2, 2));
  const Eigen::Vector3d origin(t.at<double>(0, 3), t.at<double>(1, 3), t.at<double>(2, 3));
  int board = 0;
  for (size_t i = 0; i < pose.cloud.size(); ++i) {
    if (pose.point_class[i] != kBoardClass) continue;
    ++board;
    const cloud::LidarPoint& q = pose.cloud.points[i];
    EXPECT_LT(std::abs(normal.dot(Eigen::Vector3d(q.x, q.y, q.z) - origin)), 0.1) << i;
    EXPECT_LT((Eigen::Vector3d(q.x, q.y, q.z) - origin).norm(), 0.7) << i;  // within the 1.0 x 0.7 m board
  }
  EXPECT_EQ(board, pose.board_points);
  EXPECT_GT(board, 100);
}

}  // namespace
}  // namespace furrow::app
