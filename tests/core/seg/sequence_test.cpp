// Sequence analysis over a capture: the stability statistics on hand-made series, and over a
// small rendered aisle and maize field whose true lateral offsets and headings are known.
#include "core/seg/sequence.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "core/dataset/image_sets.h"
#include "core/synth/farm_dataset.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

namespace fs = std::filesystem;
const double nan = std::numeric_limits<double>::quiet_NaN();

TEST(Sequence, StabilityStatsSkipFramesWithoutAFloorValue) {
  SequenceSeries s;
  s.lateral_m = {0.1, 0.3, nan, 0.2};
  s.heading_deg = {1.0, 3.0, nan, -1.0};
  s.ms = {2, 2, 2, 6};
  s.found = {1, 1, 0, 1};
  const StabilityStats st = stability_stats(s);
  EXPECT_EQ(st.frames, 4);
  EXPECT_EQ(st.found, 3);
  EXPECT_EQ(st.on_floor, 3);
  EXPECT_DOUBLE_EQ(st.lateral_mean_m, 0.2);
  EXPECT_NEAR(st.lateral_std_m, std::sqrt(0.02 / 3), 1e-12);
  EXPECT_DOUBLE_EQ(st.heading_mean_deg, 1.0);
  EXPECT_NEAR(st.heading_std_deg, std::sqrt(8.0 / 3), 1e-12);
  EXPECT_DOUBLE_EQ(st.ms_per_frame, 3.0);
}

TEST(Sequence, FollowsTheTrueOffsetOfARenderedAisle) {
  const fs::path d = fs::temp_directory_path() / ("furrow-sequence-" + std::to_string(::getpid()));
  fs::remove_all(d);
  synth::FarmDatasetOptions o;
  o.aisle.camera.width = 320;
  o.aisle.camera.height = 180;
  o.poses = synth::pair_poses({-0.10, 0.0, 0.12}, {0.0}, 0, 3, 2.0);
  const synth::FarmDatasetReport rep = synth::write_farm_dataset(d, o);
  dataset::ImageMaskSet set = dataset::ImageMaskSet::from_folders(d / "images", d / "masks");
  SequenceOptions so;
  so.methods = {NavMethod::Triangle, NavMethod::LeastSquares};
  const SequenceResult r = analyse_sequence(set, rep.truth_path, so, 0, Progress{});
  ASSERT_EQ(r.frames, 3);
  ASSERT_EQ(r.series.size(), 2u);
  ASSERT_EQ(r.true_lateral_m.size(), 3u);
  EXPECT_EQ(r.name[1], "001");
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(r.iou[static_cast<size_t>(i)], 0.7);
    ASSERT_TRUE(std::isfinite(r.series[0].lateral_m[static_cast<size_t>(i)])) << r.series[0].reason[static_cast<size_t>(i)];
    EXPECT_NEAR(r.series[0].lateral_m[static_cast<size_t>(i)], r.true_lateral_m[static_cast<size_t>(i)], 0.03) << i;
  }
  EXPECT_FALSE(r.camera_source.find("assumed") == 0);  // the camera came from truth.yaml
  SequenceOptions no_camera = so;
  no_camera.assume_camera = false;
  const SequenceResult n = analyse_sequence(set, {}, no_camera, 2, Progress{});
  EXPECT_EQ(n.frames, 2);
  EXPECT_TRUE(std::isnan(n.series[0].lateral_m[0]));
  EXPECT_EQ(n.series[0].found[0], 1);
  fs::remove_all(d);
}

// A bent scene says so (the panel then fits curved rows); a curvature that is no number is none.
TEST(Sequence, ABentSceneSaysItsRowsBend) {
  const fs::path d = fs::temp_directory_path() / ("furrow-sequence-bent-" + std::to_string(::getpid()));
  fs::remove_all(d);
  synth::FarmDatasetOptions o;
  o.kind = synth::FarmSceneKind::Beds;
  o.beds.camera.width = 32;
  o.beds.camera.height = 24;
  o.beds.supersample = 1;
  o.beds.curvature_per_m = -0.02;
  o.poses = {synth::FarmPose{0.05, 2.0, 1.5}};
  const synth::FarmDatasetReport rep = synth::write_farm_dataset(d, o);
  const std::optional<SceneSetup> setup = read_scene_setup(rep.truth_path);
  ASSERT_TRUE(setup.has_value());
  EXPECT_EQ(setup->navigation(), Navigation::Rows);
  EXPECT_DOUBLE_EQ(setup->curvature_per_m, -0.02);
  for (const char* bad : {".nan", ".inf", "3.0"}) {
    std::ofstream(d / "bad.yaml") << "%YAML:1.0\n---\nscene: beds\ncurvature_per_m: " << bad << "\n";
    const std::optional<SceneSetup> b = read_scene_setup(d / "bad.yaml");
    ASSERT_TRUE(b.has_value()) << bad;
    EXPECT_EQ(b->curvature_per_m, 0.0) << bad;
  }
  fs::remove_all(d);
}

TEST(Sequence, CropRowNavigationFollowsTheTruePoseOfRenderedMaize) {
  const fs::path d = fs::temp_directory_path() / ("furrow-sequence-rows-" + std::to_string(::getpid()));
  fs::remove_all(d);
  synth::FarmDatasetOptions o;
  o.kind = synth::FarmSceneKind::Rows;
  o.rows.camera.width = 160;
  o.rows.camera.height = 90;
  o.rows.supersample = 1;
  o.seed = 3;
  o.poses = synth::pair_poses({-0.12, 0.05, 0.10}, {4.0, -6.0, 0.0}, 0, 3, 2.0);
  const synth::FarmDatasetReport rep = synth::write_farm_dataset(d, o);
  const std::optional<SceneSetup> setup = read_scene_setup(rep.truth_path);
  ASSERT_TRUE(setup.has_value());
  EXPECT_EQ(setup->scene, "rows");
  EXPECT_EQ(setup->navigation(), Navigation::Rows);
  EXPECT_DOUBLE_EQ(setup->camera_height_m, o.rows.camera.height_m);
  EXPECT_DOUBLE_EQ(setup->tilt_deg, o.rows.camera.tilt_deg);
  EXPECT_EQ(setup->curvature_per_m, 0.0);  // straight rows write no curvature
  EXPECT_FALSE(read_scene_setup({}).has_value());

  dataset::ImageMaskSet set = dataset::ImageMaskSet::from_folders(d / "images", d / "masks");
  SequenceOptions so;
  so.segment.factor = parse_factor("2G-R-B");
  so.navigation = Navigation::Rows;
  so.camera_height_m = setup->camera_height_m;
  so.tilt_deg = setup->tilt_deg;
  const SequenceResult r = analyse_sequence(set, rep.truth_path, so, 0, Progress{});
  ASSERT_EQ(r.frames, 3);
  ASSERT_EQ(r.series.size(), 1u);
  EXPECT_TRUE(r.series[0].rows);
  ASSERT_EQ(r.true_lateral_m.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(r.series[0].found[i], 1) << r.series[0].reason[i];
    EXPECT_NEAR(r.series[0].lateral_m[i], r.true_lateral_m[i], 0.02) << i;
    EXPECT_NEAR(r.series[0].heading_deg[i], r.true_heading_deg[i], 1.0) << i;
  }
  // The frame analysis carries the rows (left to right) and the line between rows -1 and 0.
  const dataset::Frame f = set.read(0);
  const ScaledFrameAnalysis a = analyse_scaled_frame(f.image, f.truth, so, floor_camera_for(rep.truth_path, f.image.size()));
  ASSERT_TRUE(a.rows.has_value());
  ASSERT_TRUE(a.rows->found) << a.rows->reason;
  EXPECT_TRUE(a.lines.empty());
  ASSERT_GE(a.rows->rows.size(), 2u);
  for (size_t k = 1; k < a.rows->rows.size(); ++k) EXPECT_LT(a.rows->rows[k - 1].bottom_px.x, a.rows->rows[k].bottom_px.x);
  fs::remove_all(d);
}

}  // namespace
}  // namespace furrow::seg
