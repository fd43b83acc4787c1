// The Camera-LiDAR panel's "Check / refine extrinsic" section on a simulated targetless set
// (core/synth/lidar_street_scene.h) whose extrinsic file is 2 deg / 5 cm off the truth: the job
// finds it drifted, the "after" overlay draws the points through the refined extrinsic, "before"
// through the file's, the refined one is near the truth, and "Use refined" makes it the panel's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "app/panels/camera_lidar_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/io/extrinsic_file.h"
#include "core/io/workspace.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_street_scene.h"

namespace fs = std::filesystem;

namespace {

TEST(CameraLidarRefinePanel, ChecksTheDriftedExtrinsicAndOverlaysBeforeAndAfter) {
  const fs::path dir = fs::temp_directory_path() / ("furrow-clrefine-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  furrow::synth::LidarStreetOptions o;
  o.camera = furrow::synth::resized(furrow::synth::default_camera(), 640, 360);
  o.seed = 2;
  o.frames = 2;  // few, so the test stays fast under ASan: the accuracy is the core test's
  const auto scenes = furrow::synth::write_lidar_street_set(o, dir / "street", 2.0, 0.05);
  setenv("XDG_DATA_HOME", (dir / "data").c_str(), 1);
  {
    furrow::io::Workspace w = furrow::io::Workspace::create(dir);
    furrow::io::Dataset d;
    d.name = "street";
    d.kind = furrow::io::DatasetKind::ImageSet;
    for (int i = 0; i < 2; ++i) d.files.push_back("street/image_00" + std::to_string(i) + ".png");
    d.meta = {{"clouds", "street"}, {"intrinsics", "street/intrinsics.yaml"}, {"extrinsic", "street/extrinsic_start.yaml"}};
    w.add_dataset(d);
    w.save();
  }
  furrow::app::HeadlessWorkbench bench(1280, 800, dir / "settings.json");
  furrow::app::Shell& shell = bench.shell();
  ASSERT_TRUE(shell.open_workspace(dir));
  auto& ctx = shell.context();
  ASSERT_TRUE(ctx.open_dataset(0));
  auto* panel = dynamic_cast<furrow::app::CameraLidarPanel*>(shell.find_panel("Camera-LiDAR"));
  ASSERT_NE(panel, nullptr);
  auto settle = [&] {
    for (int i = 0; i < 200; ++i) {
      EXPECT_TRUE(ctx.jobs.wait_idle(std::chrono::seconds(20)));
      bench.render(2);
      if (!panel->busy() && !panel->refine().busy() && panel->rig() && panel->frame()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    bench.render(2);
  };
  settle();
  ASSERT_NE(panel->rig(), nullptr) << panel->last_error();
  const furrow::camera::Pose start = furrow::synth::perturb_extrinsic(scenes.camera_from_lidar, 2.0, 0.05);
  ASSERT_LT(panel->camera_from_lidar().rotation_angle_deg_to(start), 1e-6);  // the file's extrinsic

  furrow::app::CameraLidarRefineRequest request{panel->rig()->intrinsics, panel->camera_from_lidar(), {}, {}};
  for (int i = 0; i < 2; ++i) {
    request.images.push_back(dir / "street" / ("image_00" + std::to_string(i) + ".png"));
    request.clouds.push_back(dir / "street" / ("cloud_00" + std::to_string(i) + ".pcd"));
  }
  panel->refine().start(ctx, request);
  settle();
  const furrow::calib::LidarRefineResult* r = panel->refine().result();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->verdict, furrow::calib::RefineVerdict::Drifted) << r->reason;
  // Back near the truth: measured 0.385 deg and 2.70 cm for seed 2 with 2 frames
  // (FURROW_REFINE_FRAMES=2 in tests/core/calib/lidar_refine_test.cpp's DISABLED_MeasureOverSeeds).
  EXPECT_LT(r->refined_camera_from_lidar.rotation_angle_deg_to(scenes.camera_from_lidar), 0.5);
  EXPECT_LT((r->refined_camera_from_lidar.translation - scenes.camera_from_lidar.translation).norm(), 0.03);

  // "after": the overlay's points are the cloud through the refined extrinsic.
  ASSERT_TRUE(panel->refine().showing_refined());
  const auto& frame = *panel->frame();
  const auto after = furrow::cloud::project_cloud(frame.cloud, panel->rig()->intrinsics, r->refined_camera_from_lidar);
  ASSERT_EQ(panel->projection().points.size(), after.points.size());
  ASSERT_FALSE(after.points.empty());
  EXPECT_NEAR(panel->projection().points[0].u, after.points[0].u, 1e-4);
  const cv::Mat shot = bench.render(3);
  if (const char* out = std::getenv("FURROW_REFINE_SCREENSHOT")) cv::imwrite(out, shot);
  // "before": through the file's extrinsic again.
  panel->refine().set_show_refined(false);
  panel->refresh_overlay();
  bench.render(2);
  const auto before = furrow::cloud::project_cloud(frame.cloud, panel->rig()->intrinsics, start);
  ASSERT_EQ(panel->projection().points.size(), before.points.size());
  EXPECT_NEAR(panel->projection().points[0].u, before.points[0].u, 1e-4);
  EXPECT_GT(std::abs(before.points[0].u - after.points[0].u) + std::abs(before.points[0].v - after.points[0].v), 3.0);
  // "Use refined": the panel's extrinsic becomes the refined one, and the overlay follows it.
  panel->nudge().x_cm = 3;
  panel->use_refined_extrinsic();
  bench.render(2);
  EXPECT_TRUE(panel->nudge().is_zero());
  EXPECT_LT(panel->camera_from_lidar().rotation_angle_deg_to(r->refined_camera_from_lidar), 1e-9);
  EXPECT_EQ(panel->camera_from_lidar().translation, r->refined_camera_from_lidar.translation);
  EXPECT_FALSE(panel->refine().showing_refined());
  ASSERT_EQ(panel->projection().points.size(), after.points.size());
  EXPECT_NEAR(panel->projection().points[0].u, after.points[0].u, 1e-4);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
