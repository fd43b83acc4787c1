// The workbench shell rendered headless through EGL, driven with ImGui input like a user.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/shell/headless.h"
#include "app/shell/shell.h"

namespace fs = std::filesystem;
using furrow::app::HeadlessWorkbench;

namespace {

class ShellTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow-shell-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("XDG_DATA_HOME", (dir_ / "data").c_str(), 1);
    settings_ = dir_ / "settings.json";
  }
  void save_png(const std::string& name, const cv::Mat& img) {
    fs::create_directories(FURROW_TEST_OUTPUT_DIR);
    cv::imwrite((fs::path(FURROW_TEST_OUTPUT_DIR) / name).string(), img);
  }
  fs::path dir_, settings_;
};

double mean_brightness(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return cv::mean(g)[0];
}

TEST_F(ShellTest, EveryPanelRendersAloneAndInTheShell) {
  HeadlessWorkbench bench(1024, 700, settings_);
  ASSERT_TRUE(bench.shell().open_demo(/*simulate=*/false));
  for (const std::string& name : bench.shell().panel_names()) {
    const cv::Mat alone = bench.render(3, name);
    ASSERT_EQ(alone.cols, 1024);
    cv::Mat grey;
    cv::cvtColor(alone, grey, cv::COLOR_BGR2GRAY);
    double lo, hi;
    cv::minMaxLoc(grey, &lo, &hi);
    EXPECT_GT(hi - lo, 60) << name << " rendered flat";
    save_png("panel_" + name + ".png", alone);
  }
}

TEST_F(ShellTest, CtrlTSwitchesToTheLightThemeAndThePictureFollows) {
  HeadlessWorkbench bench(800, 500, settings_);
  bench.shell().open_demo(/*simulate=*/false);
  const cv::Mat dark = bench.render(3);
  EXPECT_EQ(bench.shell().context().settings.theme, "dark");
  ImGuiIO& io = bench.io();
  io.KeyCtrl = true;
  io.KeysDown['T'] = true;
  bench.render(1);
  io.KeysDown['T'] = false;
  io.KeyCtrl = false;
  const cv::Mat light = bench.render(3);
  EXPECT_EQ(bench.shell().context().settings.theme, "light");
  EXPECT_GT(mean_brightness(light), mean_brightness(dark) + 80) << "dark " << mean_brightness(dark);
}

TEST_F(ShellTest, ClosedPanelsAndRegionSizesAreRestoredOnTheNextStart) {
  {
    HeadlessWorkbench bench(800, 500, settings_);
    auto& s = bench.shell().context().settings;
    s.panel_open["Log"] = false;
    s.left_width = 410;
    bench.render(2);
    bench.shell().save_settings();
  }
  HeadlessWorkbench again(800, 500, settings_);
  EXPECT_FALSE(again.shell().context().settings.panel_open.at("Log"));
  EXPECT_FLOAT_EQ(again.shell().context().settings.left_width, 410);
}

TEST_F(ShellTest, DroppedImagesBecomeADatasetAndClickingItSelectsIt) {
  HeadlessWorkbench bench(1000, 640, settings_);
  furrow::app::Shell& shell = bench.shell();
  shell.open_demo(/*simulate=*/false);
  const size_t before = shell.context().workspace.datasets.size();
  fs::create_directories(dir_ / "drop");
  cv::imwrite((dir_ / "drop" / "a.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite((dir_ / "drop" / "b.png").string(), cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)));
  shell.add_files({dir_ / "drop" / "a.png", dir_ / "drop" / "b.png"});
  ASSERT_EQ(shell.context().workspace.datasets.size(), before + 1);
  EXPECT_EQ(shell.context().workspace.datasets.back().name, "drop");
  EXPECT_TRUE(shell.context().workspace.dirty());

  // Click down the Workspace column like a user looking for the rows: some click must select.
  shell.context().selected_dataset.reset();
  bench.render(3);
  ImGuiIO& io = bench.io();
  float hit_y = -1;
  for (float y = 40; y < 260 && hit_y < 0; y += 6) {
    io.MousePos = ImVec2(150, y);
    bench.render(1);
    io.MouseDown[0] = true;
    bench.render(1);
    io.MouseDown[0] = false;
    bench.render(1);
    if (shell.context().selected_dataset) hit_y = y;
  }
  ASSERT_GE(hit_y, 0) << "no click in the Workspace column selected a dataset";
  EXPECT_FALSE(shell.context().selected_result.has_value());
}

TEST_F(ShellTest, OpeningACorruptWorkspaceKeepsTheCurrentOneAndLogsWhy) {
  HeadlessWorkbench bench(800, 500, settings_);
  furrow::app::Shell& shell = bench.shell();
  shell.open_demo(/*simulate=*/false);
  const std::string before = shell.context().workspace.root().string();
  fs::create_directories(dir_ / "bad");
  std::ofstream(dir_ / "bad" / "workspace.json") << "{ not json";
  EXPECT_FALSE(shell.open_workspace(dir_ / "bad"));
  EXPECT_EQ(shell.context().workspace.root().string(), before);
  EXPECT_NE(shell.context().log.last().text.find("not valid JSON"), std::string::npos) << shell.context().log.last().text;
}

}  // namespace

namespace {

TEST_F(ShellTest, CtrlOOpensTheWorkspaceDialogAndTypingAPathOpensIt) {
  // A second workspace to open by typing its path, as a user would.
  furrow::io::Workspace other = furrow::io::Workspace::create(dir_ / "other");
  other.title = "other rig";
  other.save();
  HeadlessWorkbench bench(1000, 700, settings_);
  furrow::app::Shell& shell = bench.shell();
  shell.open_demo(/*simulate=*/false);
  bench.render(2);
  ImGuiIO& io = bench.io();
  io.KeyCtrl = true;
  io.KeysDown['O'] = true;
  bench.render(1);
  io.KeysDown['O'] = false;
  io.KeyCtrl = false;
  const cv::Mat with_dialog = bench.render(3);
  save_png("dialog_open.png", with_dialog);
  for (char c : (dir_ / "other").string()) io.AddInputCharacter(static_cast<unsigned>(c));
  bench.render(2);
  io.KeysDown[257] = true;  // Enter
  bench.render(1);
  io.KeysDown[257] = false;
  bench.render(2);
  EXPECT_EQ(shell.context().workspace.title, "other rig") << shell.context().log.last().text;
}

}  // namespace
