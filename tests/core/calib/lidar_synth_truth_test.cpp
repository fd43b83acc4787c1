// `furrow synth lidar` output read back the way the acceptance check and the panel read it: the
// target built from truth.yaml's board keys (make_chessboard_target) must be the board the
// simulator placed, so the board found in each written cloud has a size error near zero.
// (Before: `synth lidar` built its board with the mono paper margin of 2 cm while the panel and
// lidarcal took the 5 cm backing board, and the two simulators disagreed.)
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <unistd.h>

#include <opencv2/core.hpp>

#include "core/calib/lidar_board_cloud.h"
#include "core/calib/lidar_target.h"
#include "core/cloud/cloud_file.h"
#include "core/io/calibration_file.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_board_scene.h"

namespace furrow::calib {
namespace {

namespace fs = std::filesystem;

TEST(LidarSynthTruth, TargetFromTruthYamlFitsTheSimulatedBoard) {
  synth::LidarCalSceneOptions o;  // what `synth lidar` builds: the default board, the field around it
  o.camera = synth::resized(synth::default_camera(), 320, 180);  // same field of view, fast to render
  o.poses = 4;
  o.seed = 5;
  o.field = true;
  const fs::path dir = fs::temp_directory_path() / ("furrow_lidar_synth_truth_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const synth::LidarCalScenes scenes = synth::write_lidar_cal_set(o, dir);

  cv::FileStorage f((dir / "truth.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  const LidarTarget target = make_chessboard_target(static_cast<int>(f["board_width"]), static_cast<int>(f["board_height"]),
                                                    static_cast<double>(f["square_size"]), static_cast<double>(f["board_margin"]));
  // The outer size the LiDAR sees, from the board the simulator placed (paper extent in its frame).
  const synth::Chessboard& b = scenes.options.board.chessboard;
  EXPECT_NEAR(target.width_m, b.paper_max().x() - b.paper_min().x(), 1e-9);
  EXPECT_NEAR(target.height_m, b.paper_max().y() - b.paper_min().y(), 1e-9);
  EXPECT_NEAR(target.width_m, 1.0, 1e-9);  // the documented 1.0 x 0.7 m lidar board
  EXPECT_NEAR(target.height_m, 0.7, 1e-9);
  // truth.yaml is an --intrinsics file too.
  EXPECT_NEAR(io::read_calibration(dir / "truth.yaml").cam0.intrinsics.fx, o.camera.fx, 1e-9);

  double width_sum_mm = 0;
  for (const synth::LidarCalPose& p : scenes.poses) {
    const LidarBoardDetection d = detect_lidar_board(cloud::read_cloud(dir / ("cloud_00" + std::to_string(p.index) + ".pcd")).cloud, target);
    ASSERT_TRUE(d.found) << "pose " << p.index << ": " << d.reason;
    // Sides crossed by rings are found to about one column (1 cm at 3 m); sides the rings run
    // along to a ring gap (2 degrees: 5-10 cm at 1.5-3 m).
    EXPECT_LT(std::abs(d.width_error_mm), 45) << "pose " << p.index;
    EXPECT_LT(std::abs(d.height_error_mm), 1000 * d.ring_spacing_m + 30) << "pose " << p.index;
    EXPECT_LT((d.centre - p.lidar_from_board.translation).norm(), 0.06) << "pose " << p.index;
    width_sum_mm += d.width_error_mm;
  }
  // A margin off by the 3 cm between the mono paper and the backing board moves this by 60 mm.
  EXPECT_GT(width_sum_mm / static_cast<double>(scenes.poses.size()), -15);
  EXPECT_LT(width_sum_mm / static_cast<double>(scenes.poses.size()), 35);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace furrow::calib
