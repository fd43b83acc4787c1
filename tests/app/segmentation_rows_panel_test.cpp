// The Segmentation panel on simulated maize rows, rendered headless: the scene's truth.yaml
// switches it to crop-row navigation with the scene's camera, the detected rows and the
// navigation line are drawn where core/seg found them (each in its colour), the readouts match
// the true pose, and the stability job gives the rows' per-frame lateral offset and heading.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "app/panels/segmentation_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/io/workspace.h"
#include "core/synth/farm_dataset.h"
#include "core/synth/farm_scene.h"

namespace fs = std::filesystem;
using furrow::app::HeadlessWorkbench;
using furrow::app::SegmentationPanel;

namespace {

const double kTrueLateral[3] = {-0.10, 0.05, 0.12};
const double kTrueHeading[3] = {4.0, -6.0, 0.0};

class SegmentationRowsPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow-segrows-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("XDG_DATA_HOME", (dir_ / "data").c_str(), 1);
    settings_ = dir_ / "settings.json";
    furrow::synth::FarmDatasetOptions o;
    o.kind = furrow::synth::FarmSceneKind::Rows;
    o.rows.camera.width = 320;
    o.rows.camera.height = 180;
    o.rows.supersample = 1;
    o.seed = 3;
    o.poses = furrow::synth::pair_poses({kTrueLateral[0], kTrueLateral[1], kTrueLateral[2]},
                                        {kTrueHeading[0], kTrueHeading[1], kTrueHeading[2]}, 0, 3, 2.0);
    write_workspace(dir_ / "maize", "simulated maize", o);
  }
  // A workspace at `folder` holding the rendered set as one image dataset with its masks and truth.
  static void write_workspace(const fs::path& folder, const std::string& name, const furrow::synth::FarmDatasetOptions& o) {
    furrow::synth::write_farm_dataset(folder, o);
    furrow::io::Workspace w = furrow::io::Workspace::create(folder);
    furrow::io::Dataset d;
    d.name = name;
    d.kind = furrow::io::DatasetKind::ImageSet;
    for (size_t i = 0; i < o.poses.size(); ++i) d.files.push_back("images/00" + std::to_string(i) + ".png");
    d.meta = {{"masks", "masks"}, {"truth", "truth.yaml"}, {"factor", "2G-R-B"}};
    w.add_dataset(d);
    w.save();
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The maize workspace open in the Segmentation panel, its first frame analysed; null on failure.
  SegmentationPanel* open_panel(HeadlessWorkbench& bench) {
    if (!bench.shell().open_workspace(dir_ / "maize")) return nullptr;
    bench.shell().focus("Segmentation");
    bench.render(4);
    return dynamic_cast<SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
  }
  static void save_png(const std::string& name, const cv::Mat& img) {
    fs::create_directories(FURROW_TEST_OUTPUT_DIR);
    cv::imwrite((fs::path(FURROW_TEST_OUTPUT_DIR) / name).string(), img);
  }
  fs::path dir_, settings_;
};

// Share of the polyline's middle points (image pixels) whose screen pixel is near `bgr`, and
// that changed from the picture without lines (so the colour is the overlay, not the field).
double share_drawn(SegmentationPanel& panel, const std::vector<cv::Point2d>& polyline, const cv::Mat& with,
                   const cv::Mat& without, cv::Vec3b bgr, int& samples) {
  int hit = 0;
  samples = 0;
  const size_t n = polyline.size();
  for (size_t i = n / 5; i + n / 5 < n; ++i) {
    const ImVec2 s = panel.view().image_to_screen(polyline[i]);
    const int x = int(s.x), y = int(s.y);
    if (x < 0 || y < 0 || x >= with.cols || y >= with.rows) continue;
    ++samples;
    const cv::Vec3b a = with.at<cv::Vec3b>(y, x), b = without.at<cv::Vec3b>(y, x);
    const double d = cv::norm(cv::Vec3d(a[0], a[1], a[2]) - cv::Vec3d(bgr[0], bgr[1], bgr[2]));
    const double change = cv::norm(cv::Vec3d(a[0], a[1], a[2]) - cv::Vec3d(b[0], b[1], b[2]));
    if (d < 60 && change > 40) ++hit;
  }
  return samples > 0 ? double(hit) / samples : 0.0;
}

TEST_F(SegmentationRowsPanelTest, DrawsTheRowsAndTheNavigationLineAndTracksThePose) {
  HeadlessWorkbench bench(1400, 900, settings_);
  SegmentationPanel* found = open_panel(bench);
  ASSERT_NE(found, nullptr);
  SegmentationPanel& panel = *found;
  // The truth.yaml of a rows scene: crop-row navigation with its camera (1.0 m, 25 deg).
  EXPECT_EQ(panel.options().navigation, furrow::seg::Navigation::Rows);
  EXPECT_DOUBLE_EQ(panel.options().camera_height_m, 1.0);
  EXPECT_DOUBLE_EQ(panel.options().tilt_deg, 25.0);
  ASSERT_NE(panel.analysis(), nullptr);
  ASSERT_TRUE(panel.analysis()->rows.has_value());
  const furrow::seg::RowsResult& rows = *panel.analysis()->rows;
  ASSERT_TRUE(rows.found) << rows.reason;
  EXPECT_TRUE(panel.analysis()->lines.empty());
  EXPECT_NEAR(rows.ground.lateral_m, kTrueLateral[0], 0.02);
  EXPECT_NEAR(rows.ground.heading_deg, kTrueHeading[0], 1.0);
  ASSERT_GE(rows.rows.size(), 2u);

  auto o = panel.options();
  o.show_mask = false;
  panel.set_options(o);
  const cv::Mat with = bench.render(3);
  save_png("segpanel_rows.png", with);
  o.show_lines = false;
  panel.set_options(o);
  const cv::Mat without = bench.render(3);
  // Cyan rows (BGR 255, 230, 40), the navigation line orange-red (BGR 30, 80, 255).
  for (size_t k = 0; k < rows.rows.size(); ++k) {
    int samples = 0;
    const double share = share_drawn(panel, rows.rows[k].polyline_px, with, without, cv::Vec3b(255, 230, 40), samples);
    ASSERT_GT(samples, 10) << "row " << k;
    EXPECT_GT(share, 0.8) << "row " << k << " drawn at " << share * 100 << " % of its points";
  }
  int samples = 0;
  const double nav = share_drawn(panel, rows.nav.polyline_px, with, without, cv::Vec3b(30, 80, 255), samples);
  ASSERT_GT(samples, 10);
  EXPECT_GT(nav, 0.8) << "navigation line drawn at " << nav * 100 << " % of its points";

  // The stability plot covers the rows: one series, per-frame lateral offset and heading.
  o.show_lines = true;
  panel.set_options(o);
  auto& context = bench.shell().context();
  panel.start_sequence_job(context);
  ASSERT_TRUE(context.jobs.wait_idle(std::chrono::seconds(60)));
  panel.show_tab(1);
  save_png("segpanel_rows_stability.png", bench.render(3));
  ASSERT_TRUE(panel.sequence().has_value()) << context.log.last().text;
  const auto& seq = *panel.sequence();
  ASSERT_EQ(seq.frames, 3);
  ASSERT_EQ(seq.series.size(), 1u);
  EXPECT_TRUE(seq.series[0].rows);
  for (size_t i = 0; i < 3; ++i) {
    std::printf("frame %zu %s: lateral %.4f (true %.4f) heading %.3f (true %.3f)\n", i, seq.name[i].c_str(),
                seq.series[0].lateral_m[i], seq.true_lateral_m.empty() ? NAN : seq.true_lateral_m[i], seq.series[0].heading_deg[i],
                seq.true_heading_deg.empty() ? NAN : seq.true_heading_deg[i]);
    ASSERT_EQ(seq.series[0].found[i], 1) << seq.series[0].reason[i];
    EXPECT_NEAR(seq.series[0].lateral_m[i], kTrueLateral[i], 0.02) << "frame " << i;
    EXPECT_NEAR(seq.series[0].heading_deg[i], kTrueHeading[i], 1.0) << "frame " << i;
  }
}

// The "Fit to" choice reaches the row detector: the live result is recomputed with the stems
// (another line, still on the rows) and the leaf mass gives the default's line again.
TEST_F(SegmentationRowsPanelTest, StemsSwitchRefitsTheRows) {
  HeadlessWorkbench bench(1400, 900, settings_);
  SegmentationPanel* panel = open_panel(bench);
  ASSERT_NE(panel, nullptr);
  ASSERT_TRUE(panel->analysis() && panel->analysis()->rows && panel->analysis()->rows->found);
  const double leaf_lateral_m = panel->analysis()->rows->ground.lateral_m;
  auto o = panel->options();
  EXPECT_EQ(o.row_stems, furrow::seg::RowStems::Auto);  // the default: the leaf mass at 320 x 180
  EXPECT_FALSE(panel->analysis()->rows->used_stems);
  o.row_stems = furrow::seg::RowStems::On;
  panel->set_options(o);
  bench.render(3);
  ASSERT_TRUE(panel->analysis() && panel->analysis()->rows && panel->analysis()->rows->found);
  const double stem_lateral_m = panel->analysis()->rows->ground.lateral_m;
  EXPECT_NE(stem_lateral_m, leaf_lateral_m);
  EXPECT_NEAR(stem_lateral_m, kTrueLateral[0], 0.04);  // 320 x 180 does not resolve the blades: a looser bound
  o.row_stems = furrow::seg::RowStems::Off;
  panel->set_options(o);
  bench.render(3);
  ASSERT_TRUE(panel->analysis() && panel->analysis()->rows);
  EXPECT_EQ(panel->analysis()->rows->ground.lateral_m, leaf_lateral_m);
}

// A scene whose rows bend says so: the panel turns Bend on, fits one bend for all rows, and
// measures the line from its tangent at the camera; Bend off fits straight rows to the same frame.
TEST_F(SegmentationRowsPanelTest, ABentSceneTurnsOnCurvedRowsAndTheLineFollowsTheBend) {
  furrow::synth::FarmDatasetOptions o;
  o.kind = furrow::synth::FarmSceneKind::Rows;
  o.rows.camera.width = 320;
  o.rows.camera.height = 180;
  o.rows.curvature_per_m = 0.03;
  o.seed = 5;
  const furrow::synth::FarmPose pose{0.06, -4.0, 1.5};
  o.poses = {pose};
  write_workspace(dir_ / "bent", "bent maize", o);

  HeadlessWorkbench bench(1400, 900, settings_);
  ASSERT_TRUE(bench.shell().open_workspace(dir_ / "bent"));
  bench.shell().focus("Segmentation");
  bench.render(4);
  auto* panel = dynamic_cast<SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
  ASSERT_NE(panel, nullptr);
  EXPECT_TRUE(panel->options().curved_rows);
  ASSERT_TRUE(panel->analysis() && panel->analysis()->rows && panel->analysis()->rows->found);
  const furrow::seg::RowsResult bent = *panel->analysis()->rows;
  save_png("segpanel_bent_rows.png", bench.render(2));
  const furrow::synth::FarmPose truth = furrow::synth::pose_from_centre_line(pose, 0.03, o.rows.row_spacing_m);
  EXPECT_NEAR(bent.rows.front().c, 0.015, 0.003);  // the bend kept, near the sown kappa / 2
  EXPECT_NEAR(bent.ground.lateral_m, truth.lateral_offset_m, 0.02);
  EXPECT_NEAR(bent.ground.heading_deg, truth.heading_deg, 1.0);

  auto opts = panel->options();
  opts.curved_rows = false;
  panel->set_options(opts);
  bench.render(3);
  ASSERT_TRUE(panel->analysis() && panel->analysis()->rows && panel->analysis()->rows->found);
  const furrow::seg::RowsResult straight = *panel->analysis()->rows;
  EXPECT_EQ(straight.rows.front().c, 0.0);
  std::printf("bent frame: heading error %.2f deg with Bend, %.2f deg without\n", bent.ground.heading_deg - truth.heading_deg,
              straight.ground.heading_deg - truth.heading_deg);
  EXPECT_GT(std::abs(straight.ground.heading_deg - truth.heading_deg), 2.0);  // a straight fit averages the bend
}

}  // namespace
