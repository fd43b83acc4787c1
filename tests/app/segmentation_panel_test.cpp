// The Segmentation panel rendered headless on a small simulated aisle (images, masks, truth.yaml
// from core/synth), driven with ImGui input like a user: overlay where the true road is, the
// histogram marker drag, factor switching and metrics identical to core/seg's own evaluation.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/panels/segmentation_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/io/workspace.h"
#include "core/seg/metrics.h"
#include "core/seg/preset_io.h"
#include "core/seg/segment.h"
#include "core/synth/farm_dataset.h"

namespace fs = std::filesystem;
using furrow::app::HeadlessWorkbench;
using furrow::app::SegmentationPanel;

namespace {

class SegmentationPanelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow-segpanel-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    setenv("XDG_DATA_HOME", (dir_ / "data").c_str(), 1);
    settings_ = dir_ / "settings.json";
    // The shared aisle, copied so a test may write into its workspace.
    fs::copy(suite_dir() / "aisle", dir_ / "aisle", fs::copy_options::recursive);
  }
  // A small aisle, rendered once for the suite: 3 views with known poses; images/NNN.png,
  // masks/NNN.png, truth.yaml and a workspace listing them with meta masks/truth/factor.
  static fs::path suite_dir() { return fs::temp_directory_path() / ("furrow-segpanel-suite-" + std::to_string(::getpid())); }
  static void SetUpTestSuite() {
    const fs::path dir = suite_dir();
    fs::remove_all(dir);
    // A small aisle: 3 views with known offsets; images/NNN.png, masks/NNN.png, truth.yaml.
    furrow::synth::FarmDatasetOptions o;
    o.kind = furrow::synth::FarmSceneKind::Aisle;
    o.aisle.camera.width = 480;
    o.aisle.camera.height = 270;
    o.aisle.supersample = 1;
    o.seed = 7;
    o.poses = furrow::synth::pair_poses({0.10, -0.05, 0.0}, {5.0, -3.0, 0.0}, 0, 7, o.aisle.lamp_spacing_m);
    furrow::synth::write_farm_dataset(dir / "aisle", o);
    furrow::io::Workspace w = furrow::io::Workspace::create(dir / "aisle");
    furrow::io::Dataset d;
    d.name = "simulated aisle";
    d.kind = furrow::io::DatasetKind::ImageSet;
    for (int i = 0; i < 3; ++i) d.files.push_back("images/00" + std::to_string(i) + ".png");
    d.meta = {{"masks", "masks"}, {"truth", "truth.yaml"}, {"factor", "4B-3R-2G"}};
    w.add_dataset(d);
    w.save();
  }
  static void TearDownTestSuite() { fs::remove_all(suite_dir()); }
  void TearDown() override { fs::remove_all(dir_); }
  void save_png(const std::string& name, const cv::Mat& img) {
    fs::create_directories(FURROW_TEST_OUTPUT_DIR);
    cv::imwrite((fs::path(FURROW_TEST_OUTPUT_DIR) / name).string(), img);
  }
  // Opens the aisle workspace with the Segmentation panel in front.
  SegmentationPanel& open(HeadlessWorkbench& bench) {
    EXPECT_TRUE(bench.shell().open_workspace(dir_ / "aisle"));
    bench.shell().focus("Segmentation");
    bench.render(4);
    auto* panel = dynamic_cast<SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
    EXPECT_NE(panel, nullptr);
    return *panel;
  }
  cv::Mat truth_mask(int i) {
    return cv::imread((dir_ / "aisle" / "masks" / ("00" + std::to_string(i) + ".png")).string(), cv::IMREAD_GRAYSCALE);
  }
  fs::path dir_, settings_;
};

// Mouse press-drag-release in the ImGui old-style input API (1.86).
void drag(HeadlessWorkbench& bench, ImVec2 from, ImVec2 to) {
  ImGuiIO& io = bench.io();
  io.MousePos = from;
  bench.render(1);
  io.MouseDown[0] = true;
  bench.render(1);
  io.MousePos = ImVec2((from.x + to.x) * 0.5f, to.y);
  bench.render(1);
  io.MousePos = to;
  bench.render(1);
  io.MouseDown[0] = false;
  bench.render(1);
  io.MousePos = ImVec2(1, 1);
}

TEST_F(SegmentationPanelTest, MaskOverlayTintsWhereTheTrueRoadIs) {
  HeadlessWorkbench bench(1400, 900, settings_);
  SegmentationPanel& panel = open(bench);
  ASSERT_NE(panel.analysis(), nullptr) << "no frame analysed on the first render";
  auto o = panel.options();
  o.mask_colour[0] = 1.0f, o.mask_colour[1] = 0.0f, o.mask_colour[2] = 1.0f;  // magenta: absent from the aisle
  o.mask_alpha = 0.6f;
  o.show_lines = false;
  o.show_mask = true;
  panel.set_options(o);
  const cv::Mat with = bench.render(3);
  o.show_mask = false;
  panel.set_options(o);
  const cv::Mat without = bench.render(3);
  save_png("segpanel_overlay.png", with);
  const cv::Mat truth = truth_mask(0);
  ASSERT_FALSE(truth.empty());
  ASSERT_EQ(panel.view().image().size(), truth.size());
  int road = 0, road_tinted = 0, back = 0, back_tinted = 0;
  for (int y = 4; y < truth.rows; y += 9)
    for (int x = 4; x < truth.cols; x += 9) {
      const ImVec2 s = panel.view().image_to_screen(cv::Point2d(x, y));
      const int sx = int(s.x), sy = int(s.y);
      ASSERT_TRUE(sx >= 0 && sy >= 0 && sx < with.cols && sy < with.rows);
      const cv::Vec3b a = with.at<cv::Vec3b>(sy, sx), b = without.at<cv::Vec3b>(sy, sx);
      // Magenta pulls R and B up and G down: "magentaness" = (R + B) / 2 - G.
      const double tint = (a[2] + a[0]) / 2.0 - a[1] - ((b[2] + b[0]) / 2.0 - b[1]);
      const bool tinted = tint > 40;
      if (truth.at<uchar>(y, x) > 127) road++, road_tinted += tinted;
      else back++, back_tinted += tinted;
    }
  ASSERT_GT(road, 50);
  ASSERT_GT(back, 50);
  EXPECT_GT(road_tinted, 0.85 * road) << road_tinted << " of " << road << " road samples tinted";
  EXPECT_LT(back_tinted, 0.15 * back) << back_tinted << " of " << back << " background samples tinted";
  // Not blank: the image itself has contrast under the overlay.
  cv::Mat grey;
  cv::cvtColor(without, grey, cv::COLOR_BGR2GRAY);
  double lo, hi;
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_GT(hi - lo, 80);
}

TEST_F(SegmentationPanelTest, DraggingTheHistogramMarkerFixesTheThresholdAndChangesThePicture) {
  HeadlessWorkbench bench(1400, 900, settings_);
  SegmentationPanel& panel = open(bench);
  ASSERT_NE(panel.analysis(), nullptr);
  ASSERT_EQ(panel.options().segment.threshold.kind, furrow::seg::ThresholdKind::Otsu);
  const int otsu = panel.analysis()->segment.threshold;
  const double share_before = panel.analysis()->segment.class_fraction;
  const cv::Mat before = bench.render(2);
  const furrow::widgets::PlotFrame f = panel.histogram_frame();
  ASSERT_GT(f.max.x - f.min.x, 50) << "histogram not drawn";
  const int target = otsu > 128 ? 60 : 220;
  const float y = (f.min.y + f.max.y) * 0.5f;
  drag(bench, ImVec2(f.x_to_screen(otsu + 0.5), y), ImVec2(f.x_to_screen(target + 0.2), y));
  const cv::Mat after = bench.render(3);
  save_png("segpanel_fixed_threshold.png", after);
  EXPECT_EQ(panel.options().segment.threshold.kind, furrow::seg::ThresholdKind::Fixed);
  EXPECT_NEAR(panel.options().segment.threshold.fixed_value, target, 1);
  ASSERT_NE(panel.analysis(), nullptr);
  EXPECT_NEAR(panel.analysis()->segment.threshold, target, 1);
  EXPECT_GT(std::abs(panel.analysis()->segment.class_fraction - share_before), 0.05);
  // The mask overlay over the image changed.
  const ImVec2 a = panel.view().canvas_min(), b = panel.view().canvas_max();
  const cv::Rect canvas(int(a.x), int(a.y), int(b.x - a.x), int(b.y - a.y));
  cv::Mat diff;
  cv::absdiff(before(canvas), after(canvas), diff);
  EXPECT_GT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 3.0);
}

TEST_F(SegmentationPanelTest, SwitchingTheFactorChangesIoU) {
  HeadlessWorkbench bench(1200, 800, settings_);
  SegmentationPanel& panel = open(bench);
  ASSERT_NE(panel.analysis(), nullptr);
  ASSERT_TRUE(panel.analysis()->has_truth);
  EXPECT_EQ(panel.options().segment.factor.name, "4B-3R-2G");
  const double iou_aisle = panel.analysis()->metrics.iou;
  EXPECT_GT(iou_aisle, 0.8) << "4B-3R-2G should find the concrete road";
  auto o = panel.options();
  o.preset = 2;  // R-G: made for something else
  o.segment.factor = furrow::seg::parse_factor("R-G");
  panel.set_options(o);
  bench.render(2);
  EXPECT_GT(std::abs(panel.analysis()->metrics.iou - iou_aisle), 0.02)
      << "IoU " << iou_aisle << " -> " << panel.analysis()->metrics.iou;
}

TEST_F(SegmentationPanelTest, MetricsMatchCoreEvaluationOfTheSameFrame) {
  HeadlessWorkbench bench(1200, 800, settings_);
  SegmentationPanel& panel = open(bench);
  panel.step(bench.shell().context(), +1);
  for (int i = 0; i < 200 && panel.shown_frame() != 1; ++i) bench.render(1);
  ASSERT_EQ(panel.current_frame(), 1);
  ASSERT_EQ(panel.shown_frame(), 1);
  ASSERT_NE(panel.analysis(), nullptr);
  ASSERT_TRUE(panel.analysis()->has_truth);
  // Independently: read frame 001 and its mask from disk, segment, compare.
  const cv::Mat img = cv::imread((dir_ / "aisle" / "images" / "001.png").string(), cv::IMREAD_COLOR);
  const cv::Mat truth = furrow::seg::class_mask(truth_mask(1), 255);
  const furrow::seg::SegmentResult r = furrow::seg::segment_fast(img, panel.options().segment);
  const furrow::seg::Metrics m = furrow::seg::metrics_from(furrow::seg::confusion(r.mask, truth));
  const furrow::seg::Metrics& p = panel.analysis()->metrics;
  EXPECT_DOUBLE_EQ(p.pa, m.pa);
  EXPECT_DOUBLE_EQ(p.cpa, m.cpa);
  EXPECT_DOUBLE_EQ(p.mpa, m.mpa);
  EXPECT_DOUBLE_EQ(p.iou, m.iou);
  EXPECT_DOUBLE_EQ(p.miou, m.miou);
  // The truth pose of frame 001 is (-0.05 m, -3 deg): the triangle line lands near it.
  ASSERT_FALSE(panel.analysis()->lines.empty());
  const auto& g = panel.analysis()->lines.front().ground;
  ASSERT_TRUE(g.valid) << g.reason;
  EXPECT_NEAR(g.lateral_m, -0.05, 0.05);
  EXPECT_NEAR(g.heading_deg, -3.0, 2.0);
}

TEST_F(SegmentationPanelTest, ClaimsOnlySegmentationSetsAndVideos) {
  HeadlessWorkbench bench(800, 500, settings_);
  SegmentationPanel& panel = open(bench);
  furrow::io::Dataset plain;
  plain.kind = furrow::io::DatasetKind::ImageSet;
  plain.files = {"/usr/share/doc/opencv-doc/examples/data/left01.jpg"};
  EXPECT_FALSE(panel.can_open(bench.shell().context().workspace, plain));
  furrow::io::Dataset with_sibling;  // images/ beside masks/ in the workspace folder
  with_sibling.kind = furrow::io::DatasetKind::ImageSet;
  with_sibling.files = {"images/000.png"};
  EXPECT_TRUE(panel.can_open(bench.shell().context().workspace, with_sibling));
  furrow::io::Dataset video;
  video.kind = furrow::io::DatasetKind::Video;
  video.files = {"run.mp4"};
  EXPECT_TRUE(panel.can_open(bench.shell().context().workspace, video));
  furrow::io::Dataset stereo;
  stereo.kind = furrow::io::DatasetKind::StereoPairs;
  stereo.files = {"images/000.png"};
  EXPECT_FALSE(panel.can_open(bench.shell().context().workspace, stereo));
}

}  // namespace

namespace {

TEST_F(SegmentationPanelTest, StabilityAndAutoTuneJobsFillTheirTabs) {
  HeadlessWorkbench bench(1600, 1000, settings_);
  SegmentationPanel& panel = open(bench);
  auto o = panel.options();
  o.lines = furrow::app::LineChoice::All;
  panel.set_options(o);
  bench.render(2);
  ASSERT_NE(panel.analysis(), nullptr);
  EXPECT_EQ(panel.analysis()->lines.size(), 3u);
  save_png("segpanel_all_methods.png", bench.render(2));

  auto& context = bench.shell().context();
  panel.start_sequence_job(context);
  panel.start_tune_job(context);
  ASSERT_TRUE(context.jobs.wait_idle(std::chrono::seconds(60)));
  panel.show_tab(1);
  const cv::Mat stability = bench.render(3);
  save_png("segpanel_stability.png", stability);
  ASSERT_TRUE(panel.sequence().has_value()) << context.log.last().text;
  const auto& seq = *panel.sequence();
  ASSERT_EQ(seq.frames, 3);
  ASSERT_EQ(seq.series.size(), 3u);
  ASSERT_EQ(seq.true_lateral_m.size(), 3u) << "truth.yaml poses not matched by stem";
  const double true_lateral[3] = {0.10, -0.05, 0.0};  // the poses written in SetUp
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(seq.true_lateral_m[size_t(i)], true_lateral[i]);
    EXPECT_NEAR(seq.series[0].lateral_m[size_t(i)], true_lateral[i], 0.05) << "triangle, frame " << i;
  }

  panel.show_tab(2);
  save_png("segpanel_autotune.png", bench.render(3));
  ASSERT_TRUE(panel.tune_result().has_value()) << context.log.last().text;
  const auto& t = *panel.tune_result();
  EXPECT_EQ(t.images, 3);
  EXPECT_EQ(t.folds, 3);  // leave one image out
  // Stage 1 scores every preset and the three fitted families, each with both IoU columns.
  ASSERT_GE(t.candidates.size(), furrow::seg::presets().size() + 3);
  for (const auto& c : t.candidates) EXPECT_EQ(c.fold_iou.size(), 3u) << c.label;
  EXPECT_FALSE(t.why.empty());
  double paper = -1;
  for (const auto& c : t.candidates)
    if (c.stage == "factor" && c.label.rfind("4B-3R-2G |", 0) == 0) paper = c.held_out.iou;
  EXPECT_GE(t.best.held_out.iou + 1e-9, paper) << "chosen recipe worse than 4B-3R-2G on held-out images";
}

}  // namespace

namespace {

TEST_F(SegmentationPanelTest, SavedPresetIsAWorkspaceResultAndLoadsBack) {
  HeadlessWorkbench bench(1000, 700, settings_);
  SegmentationPanel& panel = open(bench);
  auto& context = bench.shell().context();
  auto o = panel.options();
  o.segment.factor = furrow::seg::parse_factor("5B-3R-3G");
  o.preset = -1;
  o.segment.threshold = furrow::seg::parse_threshold("fixed:140");
  o.segment.morphology = furrow::seg::Morphology::Close;
  o.segment.morph_kernel_px = 7;
  panel.set_options(o);
  panel.set_preset_name("tuned aisle");
  panel.save_preset(context);
  ASSERT_EQ(context.workspace.results.size(), 1u) << context.log.last().text;
  const furrow::io::ResultItem& r = context.workspace.results[0];
  EXPECT_EQ(r.kind, furrow::io::ResultKind::Preset);
  EXPECT_EQ(r.name, "tuned aisle");
  const fs::path file = context.workspace.resolve(r.file);
  ASSERT_TRUE(fs::exists(file));
  // Saved into the manifest too, and readable by the robot's loader (core/seg preset io).
  EXPECT_EQ(furrow::io::Workspace::load(dir_ / "aisle").results.size(), 1u);
  const furrow::seg::SegmentOptions back = furrow::seg::load_preset(file);
  EXPECT_DOUBLE_EQ(back.factor.b, 5);
  EXPECT_DOUBLE_EQ(back.factor.r, -3);
  EXPECT_EQ(back.threshold.fixed_value, 140);
  EXPECT_EQ(back.morphology, furrow::seg::Morphology::Close);

  // Change everything, then load the file back through the panel.
  panel.set_options(furrow::app::SegPanelOptions{});
  bench.render(2);
  EXPECT_EQ(panel.options().segment.threshold.kind, furrow::seg::ThresholdKind::Otsu);
  panel.load_preset(context, file);
  bench.render(2);
  EXPECT_EQ(panel.options().segment.threshold.kind, furrow::seg::ThresholdKind::Fixed);
  EXPECT_EQ(panel.options().segment.threshold.fixed_value, 140);
  EXPECT_EQ(panel.options().segment.morph_kernel_px, 7);
  EXPECT_DOUBLE_EQ(panel.options().segment.factor.g, -3);
  ASSERT_NE(panel.analysis(), nullptr);
  EXPECT_EQ(panel.analysis()->segment.threshold, 140);
}

}  // namespace
