// Every CLI command and its panel give the same numbers on the same data: `furrow segment eval`
// against the Segmentation panel's per-frame metrics, `furrow navline` against its Stability tab,
// and `furrow calibrate mono|stereo` against the Calibration and Stereo panels' jobs. The CLI is
// the real executable; the panels run headless on a workspace listing the same files.
#include <gtest/gtest.h>

#include "tests/app/cli_runner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "app/panels/calibration_panel.h"
#include "app/panels/segmentation_panel.h"
#include "app/panels/stereo_panel.h"
#include "app/shell/headless.h"
#include "app/shell/shell.h"
#include "core/io/calibration_file.h"
#include "core/io/workspace.h"
#include "core/seg/sequence.h"
#include "core/synth/farm_dataset.h"

namespace fs = std::filesystem;
using furrow::app::HeadlessWorkbench;

namespace {

using furrow::test::CliRun;
using furrow::test::run_furrow;

// CSV rows as name -> columns (the header names the columns).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < cells.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

class CliPanelParity : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("furrow-parity-" + std::to_string(::getpid()) + "-" +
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
  // A small simulated aisle (images, masks, truth.yaml) and a workspace listing it.
  void write_aisle(int width = 400, int height = 225) {
    furrow::synth::FarmDatasetOptions o;
    o.aisle.camera.width = width;
    o.aisle.camera.height = height;
    o.aisle.supersample = 1;
    o.seed = 11;
    o.poses = furrow::synth::pair_poses({0.08, -0.04, 0.0}, {4.0, -2.0, 0.0}, 0, 11, o.aisle.lamp_spacing_m);
    furrow::synth::write_farm_dataset(dir_ / "aisle", o);
    furrow::io::Workspace w = furrow::io::Workspace::create(dir_ / "aisle");
    furrow::io::Dataset d;
    d.name = "aisle";
    for (int i = 0; i < 3; ++i) d.files.push_back("images/00" + std::to_string(i) + ".png");
    d.meta = {{"masks", "masks"}, {"truth", "truth.yaml"}, {"factor", "4B-3R-2G"}};
    w.add_dataset(d);
    w.save();
  }
  fs::path dir_, settings_;
};

TEST_F(CliPanelParity, SegmentEvalGivesTheSegmentationPanelsMetricsPerImage) {
  write_aisle();
  const fs::path csv = dir_ / "eval.csv";
  const CliRun r = run_furrow("segment eval --factor 4B-3R-2G --images '" + (dir_ / "aisle/images").string() + "' --masks '" +
                              (dir_ / "aisle/masks").string() + "' --csv '" + csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 3u) << r.output;

  HeadlessWorkbench bench(1280, 800, settings_);
  ASSERT_TRUE(bench.shell().open_workspace(dir_ / "aisle"));
  bench.shell().focus("Segmentation");
  bench.render(4);
  auto* panel = dynamic_cast<furrow::app::SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
  ASSERT_NE(panel, nullptr);
  for (int i = 0; i < 3; ++i) {
    if (i > 0) panel->step(bench.shell().context(), 1);
    for (int k = 0; k < 50 && panel->shown_frame() != i; ++k) bench.render(1);
    bench.render(1);
    ASSERT_EQ(panel->shown_frame(), i);
    ASSERT_NE(panel->analysis(), nullptr);
    ASSERT_TRUE(panel->analysis()->has_truth);
    const furrow::seg::Metrics& m = panel->analysis()->metrics;
    const auto& row = rows[static_cast<size_t>(i)];
    EXPECT_EQ(row.at("image"), "00" + std::to_string(i) + ".png");
    // The CSV has 6 decimals: equal numbers differ by at most half a unit of the last one.
    EXPECT_NEAR(std::stod(row.at("IoU")), m.iou, 5e-7) << "image " << i;
    EXPECT_NEAR(std::stod(row.at("PA")), m.pa, 5e-7) << "image " << i;
    EXPECT_NEAR(std::stod(row.at("CPA")), m.cpa, 5e-7) << "image " << i;
    EXPECT_NEAR(std::stod(row.at("MPA")), m.mpa, 5e-7) << "image " << i;
    EXPECT_NEAR(std::stod(row.at("MIoU")), m.miou, 5e-7) << "image " << i;
    EXPECT_EQ(std::stoi(row.at("threshold")), panel->analysis()->segment.threshold) << "image " << i;
  }
}

TEST_F(CliPanelParity, NavlineGivesTheStabilityTabsDeviationsAndStatistics) {
  write_aisle();
  HeadlessWorkbench bench(1280, 800, settings_);
  ASSERT_TRUE(bench.shell().open_workspace(dir_ / "aisle"));
  bench.shell().focus("Segmentation");
  bench.render(4);
  auto* panel = dynamic_cast<furrow::app::SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
  ASSERT_NE(panel, nullptr);
  auto o = panel->options();
  o.lines = furrow::app::LineChoice::All;
  panel->set_options(o);
  bench.render(2);
  panel->start_sequence_job(bench.shell().context());
  ASSERT_TRUE(bench.shell().context().jobs.wait_idle(std::chrono::seconds(60)));
  bench.render(2);
  ASSERT_TRUE(panel->sequence().has_value());
  const furrow::seg::SequenceResult& seq = *panel->sequence();
  ASSERT_EQ(seq.frames, 3);
  ASSERT_EQ(seq.series.size(), 3u);

  // The panel's settings as flags: its camera height and tilt, its frame width limit.
  const fs::path csv = dir_ / "nav.csv";
  std::ostringstream args;
  args << "navline --factor 4B-3R-2G --method triangle,lsq,hough --input '" << (dir_ / "aisle/images").string() << "' --calib '"
       << (dir_ / "aisle/truth.yaml").string() << "' --camera-height " << o.camera_height_m << " --tilt-deg " << o.tilt_deg
       << " --max-width " << o.max_width_px << " --csv '" << csv.string() << "'";
  const CliRun r = run_furrow(args.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), 9u) << r.output;  // 3 frames x 3 methods
  int compared = 0;
  for (size_t i = 0; i < 3; ++i)
    for (size_t k = 0; k < 3; ++k) {
      const auto& row = rows[i * 3 + k];
      const furrow::seg::SequenceSeries& s = seq.series[k];
      EXPECT_EQ(row.at("frame"), seq.name[i]);
      EXPECT_EQ(row.at("method"), furrow::seg::to_string(s.method));
      if (!std::isfinite(s.lateral_m[i])) {
        EXPECT_EQ(row.at("lateral_m"), "") << "frame " << i << " method " << k;
        continue;
      }
      // 5 decimals in the CSV.
      EXPECT_NEAR(std::stod(row.at("lateral_m")), s.lateral_m[i], 5e-6) << "frame " << i << " method " << k;
      EXPECT_NEAR(std::stod(row.at("heading_deg")), s.heading_deg[i], 5e-6) << "frame " << i << " method " << k;
      ++compared;
    }
  EXPECT_GE(compared, 6) << "most lines should reach the floor in the simulated aisle";
  // The summary table: the same statistics the panel shows (4 decimals for metres).
  for (const furrow::seg::SequenceSeries& s : seq.series) {
    const furrow::seg::StabilityStats st = furrow::seg::stability_stats(s);
    char expected[120];
    std::snprintf(expected, sizeof expected, "%7d%7d%16.4f%15.4f", st.frames, st.found, st.lateral_mean_m, st.lateral_std_m);
    EXPECT_NE(r.output.find(furrow::seg::to_string(s.method)), std::string::npos);
    EXPECT_NE(r.output.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << r.output;
  }
}

// The live budget halves only the preview (it runs on the UI thread); the Stability job keeps the
// panel's max_width_px, so its numbers are the CLI's whatever the preview came down to.
TEST_F(CliPanelParity, StabilityKeepsTheFullWidthWhenThePreviewIsReduced) {
  write_aisle(1000, 562);
  HeadlessWorkbench bench(1280, 800, settings_);
  ASSERT_TRUE(bench.shell().open_workspace(dir_ / "aisle"));
  bench.shell().focus("Segmentation");
  bench.render(4);
  auto* panel = dynamic_cast<furrow::app::SegmentationPanel*>(bench.shell().find_panel("Segmentation"));
  ASSERT_NE(panel, nullptr);
  ASSERT_NE(panel->analysis(), nullptr);
  ASSERT_EQ(panel->analysis()->image.cols, 1000);
  const auto stability = [&] {
    panel->start_sequence_job(bench.shell().context());
    EXPECT_TRUE(bench.shell().context().jobs.wait_idle(std::chrono::seconds(60)));
    bench.render(2);
    return panel->sequence();
  };
  const std::optional<furrow::seg::SequenceResult> full = stability();
  ASSERT_TRUE(full.has_value());
  ASSERT_EQ(full->frames, 3);

  auto o = panel->options();
  o.live_budget_ms = 0;  // every frame is over budget: three of them halve the preview
  for (int i = 0; i < 4; ++i) {
    panel->set_options(o);
    bench.render(1);
  }
  ASSERT_NE(panel->analysis(), nullptr);
  ASSERT_EQ(panel->analysis()->image.cols, 500);

  const std::optional<furrow::seg::SequenceResult> after = stability();
  ASSERT_TRUE(after.has_value());
  ASSERT_EQ(after->series.size(), full->series.size());
  int compared = 0;
  for (size_t k = 0; k < full->series.size(); ++k)
    for (int i = 0; i < full->frames; ++i) {
      const double a = full->series[k].lateral_m[i], b = after->series[k].lateral_m[i];
      if (!std::isfinite(a) && !std::isfinite(b)) continue;
      EXPECT_EQ(a, b) << "frame " << i;
      ++compared;
    }
  EXPECT_GT(compared, 0);
}

// OpenCV's sample chessboard captures (opencv-doc), copied into a workspace with the board in meta.
class CalibrationParity : public CliPanelParity {
 protected:
  void SetUp() override {
    if (!fs::exists(kSamples / "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
    CliPanelParity::SetUp();
  }
  void TearDown() override {
    bench_.reset();  // the workbench writes its settings into dir_ as it closes
    CliPanelParity::TearDown();
  }
  std::vector<fs::path> copy_samples(const std::string& side) {
    std::vector<fs::path> out;
    for (int i = 1; i <= 14 && out.size() < 8; ++i) {  // 8 views: enough for a solve, quick under ASan
      char name[32];
      std::snprintf(name, sizeof name, "%s%02d.jpg", side.c_str(), i);
      if (!fs::exists(kSamples / name)) continue;
      fs::create_directories(dir_ / "ws/captures");
      fs::copy_file(kSamples / name, dir_ / "ws/captures" / name);
      out.push_back(dir_ / "ws/captures" / name);
    }
    return out;
  }
  static std::string joined(const std::vector<fs::path>& files) {
    std::string s;
    for (const fs::path& f : files) s += " '" + f.string() + "'";
    return s;
  }
  // Renders until the panel's jobs are done and their continuations have run.
  static void settle(HeadlessWorkbench& bench) {
    bench.render(3);
    int rounds = 0;
    do {
      EXPECT_TRUE(bench.shell().context().jobs.wait_idle(std::chrono::seconds(30)));
      bench.render(3);
    } while (bench.shell().context().jobs.active_count() > 0 && ++rounds < 4);
  }
  // Saves a workspace listing `d` (board 9x6, 25 mm) and opens it headless with `panel` in front,
  // its calibration job done.
  template <class P>
  P* open_in(furrow::io::Workspace& w, furrow::io::Dataset d, const std::string& panel) {
    d.meta = {{"board", "9x6"}, {"square_size_m", 0.025}};
    w.add_dataset(d);
    w.save();
    bench_ = std::make_unique<HeadlessWorkbench>(1400, 900, settings_);
    EXPECT_TRUE(bench_->shell().open_workspace(w.root()));
    bench_->shell().focus(panel);
    settle(*bench_);
    return dynamic_cast<P*>(bench_->shell().find_panel(panel));
  }
  std::unique_ptr<HeadlessWorkbench> bench_;
  inline static const fs::path kSamples = "/usr/share/doc/opencv-doc/examples/data";
};

TEST_F(CalibrationParity, CalibrateMonoGivesTheCalibrationPanelsIntrinsics) {
  const std::vector<fs::path> files = copy_samples("left");
  ASSERT_EQ(files.size(), 8u);
  furrow::io::Workspace w = furrow::io::Workspace::create(dir_ / "ws");
  furrow::io::Dataset d;
  d.name = "left camera";
  for (const fs::path& f : files) d.files.push_back(w.relative(f));
  const fs::path out = dir_ / "mono.yaml";
  const CliRun r = run_furrow("calibrate mono --board 9x6 --square 0.025 --out '" + out.string() + "'" + joined(files));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const furrow::io::CalibrationRecord cli = furrow::io::read_calibration(out);

  auto* panel = open_in<furrow::app::CalibrationPanel>(w, d, "Calibration");
  ASSERT_NE(panel, nullptr);
  ASSERT_NE(panel->result(), nullptr) << panel->last_error();
  const furrow::calib::MonoResult& p = *panel->result();
  EXPECT_EQ(cli.frames, p.views_used);
  EXPECT_NEAR(cli.pixel_rms, p.pixel_rms, 1e-9);
  const furrow::camera::Intrinsics& a = cli.cam0.intrinsics;
  const furrow::camera::Intrinsics& b = p.intrinsics;
  EXPECT_NEAR(a.fx, b.fx, 1e-6);
  EXPECT_NEAR(a.fy, b.fy, 1e-6);
  EXPECT_NEAR(a.cx, b.cx, 1e-6);
  EXPECT_NEAR(a.cy, b.cy, 1e-6);
  for (size_t k = 0; k < 5; ++k) EXPECT_NEAR(a.dist[k], b.dist[k], 1e-9) << "k" << k;
}

TEST_F(CalibrationParity, CalibrateStereoGivesTheStereoPanelsExtrinsics) {
  const std::vector<fs::path> lefts = copy_samples("left"), rights = copy_samples("right");
  ASSERT_EQ(lefts.size(), rights.size());
  ASSERT_EQ(lefts.size(), 8u);
  furrow::io::Workspace w = furrow::io::Workspace::create(dir_ / "ws");
  furrow::io::Dataset d;
  d.name = "stereo rig";
  d.kind = furrow::io::DatasetKind::StereoPairs;
  for (size_t i = 0; i < lefts.size(); ++i) d.files.push_back(w.relative(lefts[i])), d.right_files.push_back(w.relative(rights[i]));
  const fs::path out = dir_ / "stereo.yaml";
  const CliRun r = run_furrow("calibrate stereo --board 9x6 --square 0.025 --out '" + out.string() + "' --left" + joined(lefts) +
                              " --right" + joined(rights));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const furrow::io::CalibrationRecord cli = furrow::io::read_calibration(out);

  auto* panel = open_in<furrow::app::StereoPanel>(w, d, "Stereo");
  ASSERT_NE(panel, nullptr);
  ASSERT_NE(panel->solved(), nullptr) << panel->last_error();
  const furrow::calib::StereoResult& p = panel->solved()->result;
  EXPECT_NEAR(cli.pixel_rms, p.pixel_rms, 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(cli.T[k], p.T[k], 1e-9) << "T" << k;
  EXPECT_NEAR(cli.cam0.intrinsics.fx, p.left_intrinsics.fx, 1e-6);
  EXPECT_NEAR(cli.cam1.intrinsics.fx, p.right_intrinsics.fx, 1e-6);
}

}  // namespace
