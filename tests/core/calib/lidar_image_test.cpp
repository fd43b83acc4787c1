// Camera side of camera-LiDAR calibration: target strings, the four clicked corners of a plain
// board in any order (start corner and direction), and the image-corner file's errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/calib/lidar_image.h"
#include "core/calib/lidar_target.h"
#include "core/synth/capture_set.h"
#include "core/util/error.h"

namespace furrow::calib {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(LidarTarget, ParsesBothKindsAndTheBackingBoard) {
  const LidarTarget c = parse_lidar_target("chessboard:8x5:0.1:0.05");
  EXPECT_EQ(c.kind, LidarTargetKind::Chessboard);
  EXPECT_EQ(c.chessboard.cols, 8);
  EXPECT_DOUBLE_EQ(c.width_m, 9 * 0.1 + 0.1);  // 9 squares across 8 inner corners, plus 2 margins
  EXPECT_DOUBLE_EQ(c.height_m, 6 * 0.1 + 0.1);
  const LidarTarget nomargin = parse_lidar_target("chessboard:9x6:0.025");
  EXPECT_DOUBLE_EQ(nomargin.width_m, 0.25);
  const LidarTarget r = parse_lidar_target("rect:1.2x0.8");
  EXPECT_EQ(r.kind, LidarTargetKind::Rectangle);
  EXPECT_DOUBLE_EQ(r.width_m, 1.2);
  EXPECT_DOUBLE_EQ(r.height_m, 0.8);
  EXPECT_NE(error_of([] { parse_lidar_target("chessboard:8x5"); }).find("chessboard:COLSxROWS:SQUARE_M[:MARGIN_M]"), std::string::npos);
  EXPECT_NE(error_of([] { parse_lidar_target("rect:1.2"); }).find("W_MxH_M"), std::string::npos);
  EXPECT_NE(error_of([] { parse_lidar_target("rect:1.2xabc"); }).find("height 'abc' is not a number"), std::string::npos);
  EXPECT_NE(error_of([] { parse_lidar_target("circle:1"); }).find("unknown kind 'circle'"), std::string::npos);
  // Corners centred on the board: symmetric about the origin.
  const auto corners = c.chessboard_corners();
  ASSERT_EQ(corners.size(), 40u);
  EXPECT_NEAR((corners.front() + corners.back()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(corners[1].x() - corners[0].x(), 0.1, 1e-12);
}

TEST(LidarImage, ClickedCornersInAnyOrderGiveTheSamePlane) {
  const camera::Intrinsics cam = synth::default_camera();
  const LidarTarget t = make_rectangle_target(1.0, 0.7);
  const camera::Pose truth = camera::Pose::from_rotation_vector({0.2, -0.4, 0.1}, {0.3, 0.1, 3.0});
  std::array<Eigen::Vector2d, 4> px;
  for (size_t k = 0; k < 4; ++k) px[k] = camera::project(cam, truth * t.outline()[k]);
  for (int start = 0; start < 4; ++start)
    for (int step : {1, 3}) {
      std::array<Eigen::Vector2d, 4> clicks;
      for (int k = 0; k < 4; ++k) clicks[static_cast<size_t>(k)] = px[static_cast<size_t>((start + k * step) % 4)];
      const BoardInImage b = board_pose_from_clicks(cam, t, clicks);
      EXPECT_LT(b.rms_px, 1e-3);
      EXPECT_NEAR((b.camera_from_board.translation - truth.translation).norm(), 0.0, 1e-4);
      EXPECT_GT(std::abs(b.camera_from_board.rotation.col(2).dot(truth.rotation.col(2))), 1 - 1e-8);
    }
  // Corners not in order around the board (two swapped) are refused.
  std::array<Eigen::Vector2d, 4> crossed = {px[0], px[2], px[1], px[3]};
  EXPECT_NE(error_of([&] { board_pose_from_clicks(cam, t, crossed); }).find("click them in order around the board"), std::string::npos);
}

TEST(LidarImage, ImageCornerFileErrorsNameTheFileAndEntry) {
  const auto ok = parse_image_corners(R"({"a.png": [[1,2],[3,4],[5,6],[7,8.5]]})", "c.json");
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_DOUBLE_EQ(ok.at("a.png")[3].y(), 8.5);
  EXPECT_NE(error_of([] { parse_image_corners("{\"a.png\": [[1,2],", "c.json"); }).find("c.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error_of([] { parse_image_corners("[1,2]", "c.json"); }).find("c.json: expected a JSON object"), std::string::npos);
  EXPECT_NE(error_of([] { parse_image_corners(R"({"a.png": [[1,2],[3,4],[5,6]]})", "c.json"); })
                .find("entry \"a.png\" must hold exactly four"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_image_corners(R"({"a.png": [[1,2],[3,4],[5,"x"],[7,8]]})", "c.json"); }).find("corner 3 is not [u,v]"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_image_corners("{}", "c.json"); }).find("no images listed"), std::string::npos);
  // A number beyond double's range made nlohmann throw out_of_range, which escaped (fuzz finding).
  EXPECT_NE(error_of([] { parse_image_corners(R"({"a.png": [[1e400,2],[3,4],[5,6],[7,8]]})", "c.json"); }).find("c.json: not valid JSON"),
            std::string::npos);
}

}  // namespace
}  // namespace furrow::calib
