// The Calibration and Stereo panels driven headless like a technician would: the demo
// workspace's 13 real OpenCV chessboard captures (9x6, 25 mm) are detected and calibrated in a
// job, the per-view chart is clicked, a view is switched off and the solve re-run, and the
// stereo panel's cursor read-out is checked against the rectification.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/panels/calibration_panel.h"
#include "app/panels/stereo_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/io/calibration_file.h"
#include "widgets/image_view.h"

namespace fs = std::filesystem;
using furrow::app::CalibrationPanel;
using furrow::app::HeadlessWorkbench;
using furrow::app::StereoPanel;

namespace {

constexpr int kPageDown = 267;  // GLFW key code the headless workbench maps to ImGuiKey_PageDown

class CalibrationPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists("/usr/share/doc/opencv-doc/examples/data/left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
    dir_ = fs::temp_directory_path() / ("furrow-calpanel-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("XDG_DATA_HOME", (dir_ / "data").c_str(), 1);
    settings_ = dir_ / "settings.json";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static void save_png(const std::string& name, const cv::Mat& img) {
    fs::create_directories(FURROW_TEST_OUTPUT_DIR);
    cv::imwrite((fs::path(FURROW_TEST_OUTPUT_DIR) / name).string(), img);
  }
  // Renders until the panel's jobs are done and their continuations have run.
  static cv::Mat settle(HeadlessWorkbench& bench) {
    // A job may finish between a frame's pump and the check, so always wait and render once more.
    cv::Mat img = bench.render(3);
    int rounds = 0;
    do {
      EXPECT_TRUE(bench.shell().context().jobs.wait_idle(std::chrono::seconds(15)));
      img = bench.render(3);
    } while (bench.shell().context().jobs.active_count() > 0 && ++rounds < 4);
    return img;
  }
  static void click(HeadlessWorkbench& bench, ImVec2 at) {
    ImGuiIO& io = bench.io();
    io.MousePos = at;
    bench.render(1);
    io.MouseDown[0] = true;
    bench.render(1);
    io.MouseDown[0] = false;
    bench.render(1);
  }
  fs::path dir_, settings_;
};

// Pixels close to a colour (BGR), to check that an overlay was actually drawn.
int count_near(const cv::Mat& bgr, cv::Vec3b colour, int tolerance) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(colour[0] - tolerance, colour[1] - tolerance, colour[2] - tolerance),
              cv::Scalar(colour[0] + tolerance, colour[1] + tolerance, colour[2] + tolerance), mask);
  return cv::countNonZero(mask);
}

TEST_F(CalibrationPanelTest, ChessboardDatasetsOpenInTheCalibrationPanelsAndOthersInImages) {
  HeadlessWorkbench bench(900, 600, settings_);
  furrow::app::Shell& shell = bench.shell();
  ASSERT_TRUE(shell.open_demo(/*simulate=*/false));
  auto& ctx = shell.context();
  const auto mono = ctx.workspace.find_dataset("opencv left camera");
  const auto stereo = ctx.workspace.find_dataset("opencv stereo pairs");
  ASSERT_TRUE(mono && stereo);
  ASSERT_TRUE(ctx.open_dataset(*mono));
  EXPECT_EQ(ctx.settings.active_tab["center"], "Calibration");
  ASSERT_TRUE(ctx.open_dataset(*stereo));
  EXPECT_EQ(ctx.settings.active_tab["center"], "Stereo");
  // Plain photos (no board in meta, no calibration-like names) are left to the Images panel.
  furrow::io::Dataset photos;
  photos.name = "field photos";
  photos.files = {"/tmp/IMG_0001.png", "/tmp/IMG_0002.png"};
  const size_t photos_index = ctx.workspace.datasets.size();
  ctx.workspace.add_dataset(photos);
  EXPECT_FALSE(shell.find_panel("Calibration")->can_open(ctx.workspace, ctx.workspace.datasets[photos_index]));
  ASSERT_TRUE(ctx.open_dataset(photos_index));
  EXPECT_EQ(ctx.settings.active_tab["center"], "Images");
}

TEST_F(CalibrationPanelTest, CalibratesTheDemoSetAndTheChartAndToggleDriveTheView) {
  HeadlessWorkbench bench(1500, 950, settings_);
  furrow::app::Shell& shell = bench.shell();
  ASSERT_TRUE(shell.open_demo(/*simulate=*/false));
  ASSERT_TRUE(shell.focus("Calibration"));
  auto* panel = dynamic_cast<CalibrationPanel*>(shell.find_panel("Calibration"));
  ASSERT_NE(panel, nullptr);

  // The first frame starts detection + calibration as a job by itself.
  bench.render(3);
  EXPECT_TRUE(panel->busy() || panel->result()) << "no job started on the first frame";
  const cv::Mat shot = settle(bench);
  save_png("calibration_panel.png", shot);
  ASSERT_NE(panel->detections(), nullptr) << panel->last_error();
  ASSERT_NE(panel->result(), nullptr) << panel->last_error();
  EXPECT_FALSE(panel->busy());
  EXPECT_EQ(panel->detections()->images.size(), 13u);
  EXPECT_EQ(panel->detections()->found_count, 13);  // every opencv-doc left capture holds the whole board
  EXPECT_EQ(panel->result()->views.size(), 13u);
  EXPECT_TRUE(panel->view_chart_drawn());
  // OpenCV's published calibration of these images: fx = 535.92 px.
  EXPECT_NEAR(panel->result()->intrinsics.fx, 535.92, 535.92 * 0.005);

  // Non-blank, and the detected corners (green discs) are on screen.
  cv::Mat grey;
  cv::cvtColor(shot, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  EXPECT_GT(stddev[0], 20.0);
  EXPECT_GT(count_near(shot, cv::Vec3b(120, 220, 90), 12), 200) << "no corner overlay drawn";

  // Clicking bar 7 of the per-view chart opens view 7 (image 8).
  ASSERT_EQ(panel->selected_image(), 0);
  const furrow::widgets::PlotFrame f = panel->view_chart_frame();
  ASSERT_GT(f.max.x - f.min.x, 50.0f);
  click(bench, ImVec2(f.x_to_screen(7.5), 0.5f * (f.min.y + f.max.y)));
  EXPECT_EQ(panel->selected_image(), 7);
  EXPECT_EQ(panel->selected_view(), 7);

  // PageDown steps to the next view.
  ImGuiIO& io = bench.io();
  io.MousePos = ImVec2(5, 5);
  io.KeysDown[kPageDown] = true;
  bench.render(1);
  io.KeysDown[kPageDown] = false;
  bench.render(1);
  EXPECT_EQ(panel->selected_image(), 8);

  // Switching view 3 off by hand and re-solving leaves one view fewer in the solve.
  const int used_before = panel->result()->views_used;
  panel->set_view_included(3, false);
  settle(bench);
  ASSERT_NE(panel->result(), nullptr) << panel->last_error();
  EXPECT_EQ(panel->result()->views_used, used_before - 1);
  EXPECT_FALSE(panel->result()->views[3].used);
  EXPECT_EQ(panel->result()->views[3].exclusion, "excluded by hand");
  panel->set_view_included(3, true);
  settle(bench);
  EXPECT_EQ(panel->result()->views_used, used_before);

  // Export (what the JSON button does): a file in the workspace folder and a result in the tree.
  auto& ctx = shell.context();
  const size_t results_before = ctx.workspace.results.size();
  furrow::app::submit_mono_export(ctx, std::make_shared<furrow::calib::MonoResult>(*panel->result()),
                                  furrow::board::parse_chessboard("9x6", 0.025), "opencv left camera",
                                  furrow::app::ExportFormat::Json);
  settle(bench);
  ASSERT_EQ(ctx.workspace.results.size(), results_before + 1) << ctx.log.last().text;
  const furrow::io::ResultItem& item = ctx.workspace.results.back();
  EXPECT_EQ(item.kind, furrow::io::ResultKind::Calibration);
  EXPECT_NEAR(item.summary.value("rms_px", 0.0), panel->result()->pixel_rms, 1e-9);
  const fs::path file = ctx.workspace.resolve(item.file);
  ASSERT_TRUE(fs::exists(file)) << file;
  EXPECT_EQ(file.parent_path(), ctx.workspace.root());
  EXPECT_NEAR(furrow::io::read_calibration(file).cam0.intrinsics.fx, panel->result()->intrinsics.fx, 1e-6);
}

TEST_F(CalibrationPanelTest, StereoPanelShowsTheBaselineAndTheVerticalDisparityUnderTheCursor) {
  HeadlessWorkbench bench(1500, 950, settings_);
  furrow::app::Shell& shell = bench.shell();
  ASSERT_TRUE(shell.open_demo(/*simulate=*/false));
  ASSERT_TRUE(shell.focus("Stereo"));
  auto* panel = dynamic_cast<StereoPanel*>(shell.find_panel("Stereo"));
  ASSERT_NE(panel, nullptr);
  const cv::Mat shot = settle(bench);
  save_png("stereo_panel.png", shot);
  ASSERT_NE(panel->solved(), nullptr) << panel->last_error();
  const auto& r = panel->solved()->result;
  EXPECT_GE(r.pairs_used, 12);
  // The opencv-doc rig: baseline about 83.6 mm (OpenCV's stereo_calib sample).
  EXPECT_NEAR(r.baseline_m, 0.0836, 0.0836 * 0.03);

  // Point at corner 20 of the shown (rectified) left image: the read-out is that corner, and a
  // good rectification puts it on the same row in the right image.
  bench.render(3);  // the rectified images are read off the UI thread
  for (int i = 0; i < 50 && panel->left_image_view().image().empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    bench.render(1);
  }
  ASSERT_FALSE(panel->left_image_view().image().empty());
  const auto& corners = panel->solved()->left_rectified.at(0);
  ASSERT_GT(corners.size(), 20u);
  const ImVec2 at = panel->left_image_view().image_to_screen(cv::Point2d(corners[20].x, corners[20].y));
  bench.io().MousePos = at;
  bench.render(2);
  const StereoPanel::CursorCorner& c = panel->cursor_corner();
  ASSERT_TRUE(c.valid) << "no corner read-out with the cursor at " << at.x << "," << at.y;
  EXPECT_EQ(c.corner, 20);
  EXPECT_LT(std::abs(c.vertical_px), 1.0);
  EXPECT_GT(c.disparity_px, 0.0);
  EXPECT_GT(c.depth_m, 0.1);
  EXPECT_LT(c.depth_m, 2.0);
  // Moving to another corner updates it.
  const ImVec2 at2 = panel->left_image_view().image_to_screen(cv::Point2d(corners[0].x, corners[0].y));
  bench.io().MousePos = at2;
  bench.render(2);
  EXPECT_EQ(panel->cursor_corner().corner, 0);

  // ROS export of a stereo result writes the left file and the right one beside it.
  auto& ctx = shell.context();
  furrow::app::submit_stereo_export(ctx, std::make_shared<furrow::calib::StereoResult>(r),
                                    furrow::board::parse_chessboard("9x6", 0.025), "opencv stereo pairs",
                                    furrow::app::ExportFormat::Ros);
  settle(bench);
  ASSERT_FALSE(ctx.workspace.results.empty()) << ctx.log.last().text;
  const furrow::io::ResultItem& item = ctx.workspace.results.back();
  EXPECT_EQ(item.kind, furrow::io::ResultKind::StereoCalibration);
  EXPECT_NEAR(item.summary.value("baseline_mm", 0.0), r.baseline_m * 1000, 1e-9);
  const fs::path left = ctx.workspace.resolve(item.file);
  EXPECT_TRUE(fs::exists(left)) << left;
  EXPECT_TRUE(fs::exists(furrow::io::ros_right_path(left))) << furrow::io::ros_right_path(left);
}

}  // namespace
