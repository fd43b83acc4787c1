// The Camera-LiDAR panel driven headless on a small rig with known geometry: a pinhole camera
// without distortion looking along the LiDAR's x axis, a ground plane, a wall and one low
// obstacle. Every point the panel draws is checked against pinhole arithmetic done here, a
// nudge must move the points by the pixels it implies, the obstacle is labelled with its
// distance and bearing and paired with the YOLO box over it, and Save writes the nudged extrinsic.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <opencv2/imgcodecs.hpp>

#include "app/panels/camera_lidar_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/cloud/cloud_file.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/io/workspace.h"
#include "widgets/image_view.h"

namespace fs = std::filesystem;
using furrow::app::CameraLidarPanel;
using furrow::app::HeadlessWorkbench;

namespace {

constexpr int kPageDown = 267;
constexpr double kF = 500, kCx = 320, kCy = 240;
constexpr int kW = 640, kH = 480;

// camera x = -lidar y, camera y = -lidar z, camera z = lidar x: the camera looks along the LiDAR's x.
furrow::camera::Pose axis_swap() {
  Eigen::Matrix3d r;
  r << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return {r, Eigen::Vector3d::Zero()};
}

furrow::cloud::PointCloud rig_cloud() {
  furrow::cloud::PointCloud c;
  auto add = [&](float x, float y, float z) {
    furrow::cloud::LidarPoint p;
    p.x = x, p.y = y, p.z = z;
    p.intensity = 100;
    c.points.push_back(p);
  };
  for (int i = 0; i <= 26; ++i)
    for (int j = 0; j <= 24; ++j) add(1.5f + 0.25f * i, -3.0f + 0.25f * j, -1.0f);  // ground, 1 m below the LiDAR
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 15; ++j) add(7.0f, -2.0f + 0.1f * i, -0.5f + 0.1f * j);     // wall 7 m ahead, above the band
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (const float z : {-0.94f, -0.92f}) add(3.9f + 0.05f * i, 0.9f + 0.05f * j, z);  // obstacle 6-8 cm high at (4, 1)
  return c;
}

class CameraLidarPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow-clpanel-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "rig/images");
    fs::create_directories(dir_ / "rig/clouds");
    fs::create_directories(dir_ / "rig/labels");
    setenv("XDG_DATA_HOME", (dir_ / "data").c_str(), 1);
    cloud_ = rig_cloud();
    for (const char* stem : {"000", "001"}) {
      cv::imwrite((dir_ / "rig/images" / (std::string(stem) + ".png")).string(), cv::Mat(kH, kW, CV_8UC3, cv::Scalar(60, 70, 80)));
      furrow::cloud::write_cloud(dir_ / "rig/clouds" / (std::string(stem) + ".pcd"), cloud_);
    }
    // A YOLO box centred on the obstacle's image position (u = cx - f*1/4, v = cy + f*0.93/4).
    std::ofstream(dir_ / "rig/labels/000.txt") << "0 " << 195.0 / kW << " " << 356.25 / kH << " " << 36.0 / kW << " " << 16.0 / kH
                                              << " 0.9\n";
    furrow::io::CalibrationRecord cam;
    cam.cam0.intrinsics = furrow::camera::Intrinsics::from_opencv(furrow::camera::Model::Pinhole, kW, kH,
                                                                  cv::Matx33d(kF, 0, kCx, 0, kF, kCy, 0, 0, 1), cv::Mat::zeros(1, 5, CV_64F));
    furrow::io::write_calibration(cam, furrow::io::Format::OpenCv, dir_ / "rig/camera.yaml");
    furrow::io::ExtrinsicRecord ext;
    ext.camera_from_lidar = axis_swap();
    furrow::io::write_extrinsic(ext, furrow::io::ExtrinsicFormat::Yaml, dir_ / "rig/camera_from_lidar.yaml");
    furrow::io::Workspace w = furrow::io::Workspace::create(dir_);
    furrow::io::Dataset d;
    d.name = "rig";
    d.kind = furrow::io::DatasetKind::ImageSet;
    d.files = {"rig/images/000.png", "rig/images/001.png"};
    d.meta = {{"clouds", "rig/clouds"}, {"intrinsics", "rig/camera.yaml"}, {"extrinsic", "rig/camera_from_lidar.yaml"}};
    w.add_dataset(d);
    w.save();
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // Renders until the jobs are done and the selected frame is read.
  static void settle(HeadlessWorkbench& bench, CameraLidarPanel& panel) {
    for (int i = 0; i < 100; ++i) {
      EXPECT_TRUE(bench.shell().context().jobs.wait_idle(std::chrono::seconds(10)));
      bench.render(2);
      if (!panel.busy() && panel.rig() && panel.frame() && panel.frame()->index == panel.selected_image()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    bench.render(2);
  }
  // Pixels of every cloud point in front of the camera and inside the image, by pinhole arithmetic.
  std::map<uint32_t, cv::Point2d> expected_pixels(const Eigen::Vector3d& lidar_shift_m) const {
    std::map<uint32_t, cv::Point2d> out;
    for (size_t i = 0; i < cloud_.points.size(); ++i) {
      const auto& p = cloud_.points[i];
      const double x = -(p.y + lidar_shift_m.y()), y = -(p.z + lidar_shift_m.z()), z = p.x + lidar_shift_m.x();
      if (z < 0.05) continue;
      const double u = kCx + kF * x / z, v = kCy + kF * y / z;
      if (u >= -0.5 && u < kW - 0.5 && v >= -0.5 && v < kH - 0.5) out[static_cast<uint32_t>(i)] = {u, v};
    }
    return out;
  }
  fs::path dir_;
  furrow::cloud::PointCloud cloud_;
};

TEST_F(CameraLidarPanelTest, DrawsEveryProjectedPointWhereThePinholePutsItAndANudgeMovesThem) {
  HeadlessWorkbench bench(1000, 680, dir_ / "settings.json");
  furrow::app::Shell& shell = bench.shell();
  ASSERT_TRUE(shell.open_workspace(dir_));
  auto& ctx = shell.context();
  ASSERT_TRUE(ctx.open_dataset(0));
  EXPECT_EQ(ctx.settings.active_tab["center"], "Camera-LiDAR");
  auto* panel = dynamic_cast<CameraLidarPanel*>(shell.find_panel("Camera-LiDAR"));
  ASSERT_NE(panel, nullptr);
  settle(bench, *panel);
  ASSERT_NE(panel->rig(), nullptr) << panel->last_error();
  ASSERT_NE(panel->frame(), nullptr);
  ASSERT_TRUE(panel->frame()->error.empty()) << panel->frame()->error;
  ASSERT_EQ(panel->frame()->cloud.size(), cloud_.size());  // no point dropped by the obstacle filters

  // Every point in view is drawn, at its pinhole pixel, and nothing else.
  const auto expected = expected_pixels(Eigen::Vector3d::Zero());
  ASSERT_GT(expected.size(), 800u);
  const auto& projected = panel->projection().points;
  ASSERT_EQ(projected.size(), expected.size());
  const furrow::widgets::OverlayLayer* layer = const_cast<furrow::widgets::ImageView&>(panel->image_view()).find_layer("LiDAR points");
  ASSERT_NE(layer, nullptr);
  ASSERT_EQ(layer->points.size(), expected.size());
  for (size_t k = 0; k < projected.size(); ++k) {
    const auto it = expected.find(projected[k].index);
    ASSERT_NE(it, expected.end()) << "point " << projected[k].index << " drawn but out of view";
    EXPECT_NEAR(layer->points[k].position.x, it->second.x, 1e-3);
    EXPECT_NEAR(layer->points[k].position.y, it->second.y, 1e-3);
  }

  // Moving the LiDAR 10 cm to the left (+y) shifts each point left by f * 0.1 / depth.
  panel->nudge().y_cm = 10;
  panel->refresh_overlay();
  bench.render(2);
  const auto shifted = expected_pixels(Eigen::Vector3d(0, 0.1, 0));
  ASSERT_EQ(panel->projection().points.size(), shifted.size());
  int checked = 0;
  for (const auto& p : panel->projection().points) {
    const auto before = expected.find(p.index), after = shifted.find(p.index);
    ASSERT_NE(after, shifted.end());
    EXPECT_NEAR(p.u, after->second.x, 1e-3);
    if (before == expected.end()) continue;
    const double depth = cloud_.points[p.index].x;
    EXPECT_NEAR(p.u - before->second.x, -kF * 0.1 / depth, 1e-3);
    EXPECT_NEAR(p.v, before->second.y, 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 700);

  // The obstacle at (4, 1) m: 4.12 m away, 14.0 deg to the left, paired with the YOLO box over it.
  panel->nudge() = {};
  panel->refresh_overlay();
  bench.render(2);
  ASSERT_EQ(panel->frame()->detections.size(), 1u);
  ASSERT_EQ(panel->fused().size(), 1u);
  const furrow::cloud::FusedObstacle& o = panel->fused()[0];
  EXPECT_NEAR(o.distance_m, std::hypot(4.0, 1.0), 0.01);
  EXPECT_NEAR(o.bearing_deg, std::atan2(1.0, 4.0) * 180 / M_PI, 0.2);
  EXPECT_TRUE(o.in_image);
  EXPECT_EQ(o.detection, 0);
  EXPECT_EQ(furrow::app::obstacle_label(o), "4.1 m  +14 deg");

  // PageDown opens the second pose.
  ImGuiIO& io = bench.io();
  io.KeysDown[kPageDown] = true;
  bench.render(1);
  io.KeysDown[kPageDown] = false;
  settle(bench, *panel);
  EXPECT_EQ(panel->selected_image(), 1);
  EXPECT_EQ(panel->frame()->index, 1);
  EXPECT_TRUE(panel->frame()->detections.empty());  // no labels/001.txt

  // "click corners": a click on the image lands as that image pixel; the fifth starts over.
  panel->set_click_corners(true);
  const cv::Point2d targets[] = {{100, 80}, {500, 90}, {510, 400}, {90, 380}, {320, 240}};
  for (const cv::Point2d& t : targets) {
    const ImVec2 at = panel->image_view().image_to_screen(t);
    io.MousePos = at;
    bench.render(1);
    io.MouseDown[0] = true;
    bench.render(1);
    io.MouseDown[0] = false;
    bench.render(1);
  }
  ASSERT_EQ(panel->corner_clicks().count(1), 1u);
  const auto& clicks = panel->corner_clicks().at(1);
  ASSERT_EQ(clicks.size(), 1u);  // four, then the fifth started over
  // Within 1.5 screen pixels (the canvas is placed on whole pixels), in image pixels at this zoom.
  const double tol = 1.5 / panel->image_view().scale();
  EXPECT_NEAR(clicks[0].x, 320, tol);
  EXPECT_NEAR(clicks[0].y, 240, tol);
  panel->set_click_corners(false);

  // Save writes the nudged extrinsic; reading it back gives the pose the overlay used.
  panel->nudge().x_cm = 5;
  panel->nudge().yaw_deg = 1;
  const furrow::camera::Pose shown = panel->camera_from_lidar();
  panel->save_extrinsic(ctx, furrow::io::ExtrinsicFormat::Tf);
  ASSERT_TRUE(ctx.jobs.wait_idle(std::chrono::seconds(10)));
  bench.render(2);
  ASSERT_FALSE(ctx.workspace.results.empty()) << ctx.log.last().text;
  const furrow::io::ExtrinsicRecord back = furrow::io::read_extrinsic(ctx.workspace.resolve(ctx.workspace.results.back().file));
  EXPECT_LT((back.camera_from_lidar.translation - shown.translation).norm(), 1e-6);
  EXPECT_LT(back.camera_from_lidar.rotation_angle_deg_to(shown), 1e-4);
  EXPECT_GT(shown.rotation_angle_deg_to(axis_swap()), 0.99);
}

TEST(CameraLidarNudge, TurnsAndMovesInTheLidarFrame) {
  furrow::app::ExtrinsicNudge n;
  n.yaw_deg = 90;
  n.x_cm = 100;
  // A point 1 m ahead of the nudged LiDAR: turned to +y, then moved 1 m forward.
  const Eigen::Vector3d p = furrow::app::apply_nudge(furrow::camera::Pose(), n) * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR((p - Eigen::Vector3d(1, 1, 0)).norm(), 0, 1e-12);
}

}  // namespace
