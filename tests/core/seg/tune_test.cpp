// Auto-tune on rendered aisles, and preset YAML round trip.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/seg/preset_io.h"
#include "core/seg/tune.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::seg {

TEST(Tune, FisherFactorAtLeastAsGoodAs4B3R2GOnAisles) {
  synth::AisleOptions a;
  a.camera.width = 320;
  a.camera.height = 180;
  std::vector<cv::Mat> images, masks;
  const synth::FarmPose poses[3] = {{0.10, 0, 0.4}, {-0.15, 5, 1.3}, {0.0, -10, 2.2}};
  for (const synth::FarmPose& p : poses) {
    const synth::FarmImage img = synth::render_aisle(a, p, 21);
    images.push_back(img.image_bgr);
    masks.push_back(img.mask);
  }
  const TuneResult r = tune_factor(images, masks, TuneOptions{});
  ASSERT_EQ(r.presets.size(), presets().size());
  double paper = -1;
  for (const FactorScore& s : r.presets)
    if (s.spec == "4B-3R-2G") paper = s.metrics.iou;
  ASSERT_GT(paper, 0.5);  // the paper's factor works on the aisle
  EXPECT_GE(r.tuned.metrics.iou, paper);
  EXPECT_GE(r.best.metrics.iou, r.tuned.metrics.iou);
  // The road is bluish: the Fisher direction weights B up and R, G down, like 4B-3R-2G.
  EXPECT_GT(r.fisher_b, 0);
  EXPECT_LT(r.fisher_r, 0);
  // The tuned SPEC reads back.
  EXPECT_EQ(factor_to_string(parse_factor(r.tuned.spec)), r.tuned.spec);
}

TEST(Tune, NeedsBothClasses) {
  std::vector<cv::Mat> images{cv::Mat(20, 20, CV_8UC3, cv::Scalar(1, 2, 3))};
  std::vector<cv::Mat> masks{cv::Mat::zeros(20, 20, CV_8U)};
  EXPECT_THROW(tune_factor(images, masks, TuneOptions{}), Error);
}

TEST(PresetIo, RoundTrip) {
  const std::filesystem::path dir = std::filesystem::path(FURROW_TEST_OUTPUT_DIR) / "seg";
  std::filesystem::create_directories(dir);
  SegmentOptions o;
  o.factor = parse_factor("5B-3R-3G");
  o.range = RangeMode::Clamp;
  o.threshold = parse_threshold("local:15x9:1.5");
  o.morphology = Morphology::OpenClose;
  o.morph_kernel_px = 7;
  o.flatten_light_sigma_px = 12;
  o.smooth_sigma_px = 0.7;
  save_preset(dir / "preset.yaml", o);
  const SegmentOptions back = load_preset(dir / "preset.yaml");
  EXPECT_EQ(back.factor.r, -3);
  EXPECT_EQ(back.factor.g, -3);
  EXPECT_EQ(back.factor.b, 5);
  EXPECT_EQ(back.range, RangeMode::Clamp);
  EXPECT_EQ(back.threshold.kind, ThresholdKind::Local);
  EXPECT_EQ(back.threshold.window_rows, 9);
  EXPECT_DOUBLE_EQ(back.threshold.local_gain, 1.5);
  EXPECT_EQ(back.morphology, Morphology::OpenClose);
  EXPECT_EQ(back.morph_kernel_px, 7);
  EXPECT_EQ(back.flatten_light_sigma_px, 12.0);
  EXPECT_EQ(back.smooth_sigma_px, 0.7);
  EXPECT_THROW(load_preset(dir / "missing.yaml"), Error);
}

}  // namespace furrow::seg
