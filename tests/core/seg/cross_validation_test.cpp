// Cross-validated recipe tuning: folds by image, and on rendered scenes whose light differs
// between the tuning and the evaluation half, the tuned recipe beats every preset on the unseen half.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/seg/cross_validation.h"
#include "core/synth/farm_dataset.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"
#include "tests/sanitizer.h"

namespace furrow::seg {
namespace {

struct Set {
  std::vector<cv::Mat> images, masks;
};

synth::FarmLight light(double exposure, double kelvin, double shadow, uint64_t shadow_seed) {
  synth::FarmLight l;
  l.exposure = exposure;
  l.colour_temperature_k = kelvin;
  l.shadow_strength = shadow;
  l.shadow_seed = shadow_seed;
  return l;
}

// Tuning half: moderate, varied light. Evaluation half: light outside that range (dim and warm,
// bright and cold, strong cast shadows) and other poses on another stretch of the same field
// (20 m on: other plants, stones and debris). The same field, so that light is what changes: on
// beds another seed is another crop mix (which rows carry red lettuce). Tuned on seed 51 the
// chosen recipe (light-flattened zero-sum 2R+G-3B) scores 0.7126 on seed 52 under the evaluation
// light against ExG-ExR 0.5447 (0.5184 against 0.5443 before light flattening was tried); 0.7694
// against 2G-R-B 0.5707 on seed 52 under the tuning light; 0.6613 against 2G-R-B 0.3101 on seed
// 51 under the evaluation light (0.5652 before).
const synth::FarmLight kTuneLights[] = {light(1.0, 6500, 0.0, 1), light(0.85, 5200, 0.3, 2), light(1.15, 7800, 0.0, 3),
                                        light(0.95, 6000, 0.4, 4), light(1.05, 7000, 0.2, 5), light(0.9, 5600, 0.0, 6)};
const synth::FarmLight kEvalLights[] = {light(0.6, 3400, 0.6, 11), light(1.45, 11000, 0.0, 12), light(0.75, 4000, 0.5, 13),
                                        light(1.3, 9500, 0.6, 14), light(0.65, 3000, 0.0, 15), light(1.2, 12000, 0.5, 16)};

Set rows_set(const synth::FarmLight* lights, int n, uint64_t seed, double along0) {
  Set s;
  for (int i = 0; i < n; ++i) {
    synth::RowsOptions o;
    o.camera.width = 160;
    o.camera.height = 90;
    o.supersample = 2;
    o.light = lights[i];
    const synth::FarmImage img = render_rows(o, {0.04 * (i % 3 - 1), 3.0 * (i % 4 - 1.5), along0 + 0.9 * i}, seed);
    s.images.push_back(img.image_bgr);
    s.masks.push_back(img.mask);
  }
  return s;
}

Set beds_set(const synth::FarmLight* lights, int n, uint64_t seed, double along0) {
  Set s;
  for (int i = 0; i < n; ++i) {
    synth::BedsOptions o;
    o.camera.width = 160;
    o.camera.height = 90;
    o.supersample = 2;
    o.light = lights[i];
    const synth::FarmImage img = render_beds(o, {0.04 * (i % 3 - 1), 3.0 * (i % 4 - 1.5), along0 + 0.9 * i}, seed);
    s.images.push_back(img.image_bgr);
    s.masks.push_back(img.mask);
  }
  return s;
}

Set aisle_set(const synth::FarmLight* lights, int n, uint64_t seed, double along0) {
  Set s;
  for (int i = 0; i < n; ++i) {
    synth::AisleOptions o;
    o.camera.width = 160;
    o.camera.height = 90;
    o.supersample = 2;
    o.light = lights[i];
    const synth::FarmImage img = render_aisle(o, {0.05 * (i % 3 - 1), 3.0 * (i % 4 - 1.5), along0 + 0.7 * i}, seed);
    s.images.push_back(img.image_bgr);
    s.masks.push_back(img.mask);
  }
  return s;
}

double iou_on(const Set& s, const SegmentOptions& o, bool chromatic) {
  Confusion c;
  for (size_t i = 0; i < s.images.size(); ++i) c += confusion(apply_recipe(s.images[i], o, chromatic), s.masks[i]);
  return metrics_from(c).iou;
}

// Tuned recipe against every preset (default min-max + Otsu) on the unseen-light half. When the
// cross-validation itself chose a preset factor, that preset can only be tied, never beaten.
struct Outcome {
  double tuned = 0;
  std::vector<double> presets;
  std::string chosen_preset;
  double flatten_sigma_px = 0;  // of the chosen recipe
};

// A win must be by more than this IoU: several times the 0.0035 that separates CIVE from 2G-R-B
// on the maize half, two presets the cross-validation cannot tell apart.
constexpr double kMargin = 0.02;

Outcome tune_and_evaluate(const Set& tune, const Set& eval, const char* scene, bool augment = false) {
  RecipeTuneOptions opt;
  opt.augment_light = augment;
  opt.folds = 3;
  opt.fit.search_rounds = 1;
  opt.morph_kernels_px = {3, 5};
  const RecipeTuneResult r = tune_recipe(tune.images, tune.masks, opt);
  EXPECT_EQ(r.folds, 3);
  const double tuned = iou_on(eval, r.best.recipe, r.best.chromatic_input);
  std::printf("%s: best %s held-out %.4f in-sample %.4f; unseen light %.4f\n  why: %s\n", scene, r.best.label.c_str(),
              r.best.held_out.iou, r.best.in_sample.iou, tuned, r.why.c_str());
  Outcome out;
  out.tuned = tuned;
  out.flatten_sigma_px = r.best.recipe.flatten_light_sigma_px;
  if (r.best.candidate.source == FactorSource::Preset && r.best.candidate.morphology == Morphology::None &&
      r.best.candidate.range == RangeMode::MinMax && r.best.candidate.threshold == ThresholdKind::Otsu)
    out.chosen_preset = r.best.candidate.preset.name;
  for (const Factor& f : presets()) {
    SegmentOptions o;
    o.factor = f;
    out.presets.push_back(iou_on(eval, o, false));
    std::printf("  preset %-12s unseen light %.4f\n", f.name.c_str(), out.presets.back());
  }
  // Every candidate carries both figures; held-out never comes from the in-sample fit.
  for (const CandidateScore& c : r.candidates) {
    if (std::getenv("FURROW_TEST_VERBOSE"))
      std::printf("    %-16s %-58s in %.4f held %.4f\n", c.stage.c_str(), c.label.c_str(), c.in_sample.iou,
                  c.held_out.iou);
    EXPECT_EQ(c.fold_iou.size(), 3u) << c.label;
    EXPECT_GE(c.held_out.iou, 0.0);
  }
  return out;
}

// margin > 0: the tuned recipe must beat every preset by more than it (a chosen preset fails);
// margin 0: a chosen preset may tie itself, every other preset must be beaten.
void expect_beats_every_preset(const Outcome& o, const char* scene, double margin) {
  if (margin > 0) {
    EXPECT_EQ(o.chosen_preset, "") << scene << ": a preset chosen can only tie, not beat, the presets";
  }
  for (size_t i = 0; i < o.presets.size(); ++i) {
    if (presets()[i].name == o.chosen_preset)
      EXPECT_EQ(o.tuned, o.presets[i]) << scene << ": the chosen preset " << o.chosen_preset;
    else
      EXPECT_GT(o.tuned, o.presets[i] + margin) << scene << ": against preset " << presets()[i].name;
  }
}

}  // namespace

TEST(CrossValidation, FoldsAreByImage) {
  EXPECT_EQ(assign_folds(5, 2), (std::vector<int>{0, 1, 0, 1, 0}));
  EXPECT_EQ(assign_folds(3, 0), (std::vector<int>{0, 1, 2}));   // leave one image out
  EXPECT_EQ(assign_folds(3, 10), (std::vector<int>{0, 1, 2}));
  EXPECT_THROW(assign_folds(1, 2), Error);
  // Groups stay whole: groups 7, 7, 3, 3, 9 -> folds 0, 0, 1, 1, 2 (leave one group out).
  EXPECT_EQ(assign_folds(5, 0, {7, 7, 3, 3, 9}), (std::vector<int>{0, 0, 1, 1, 2}));
  EXPECT_EQ(assign_folds(5, 2, {7, 7, 3, 3, 9}), (std::vector<int>{0, 0, 1, 1, 0}));
  EXPECT_THROW(assign_folds(3, 2, {1, 1, 1}), Error);
}

// The selection rule on hand-made scores: within one standard error and equally simple, the
// brightness-invariant preset (CIVE, nearly zero-sum) is taken over ExG-ExR (3G-2.4R-B) even
// when ExG-ExR held out 0.0001 higher, as on the maize split of docs/segmentation.md; beyond one
// standard error the higher score still wins.
CandidateScore preset_score(const std::string& name, double held_out, std::vector<double> folds) {
  CandidateScore c;
  c.candidate.source = FactorSource::Preset;
  c.candidate.preset = parse_factor(name);
  c.recipe.factor = c.candidate.preset;
  c.held_out.iou = held_out;
  c.fold_iou = std::move(folds);
  return c;
}

TEST(CrossValidation, EquallySimpleTiesGoToTheBrightnessInvariantFactor) {
  const std::vector<double> spread{0.70, 0.74, 0.68, 0.76};  // standard error 0.018
  std::vector<CandidateScore> c{preset_score("ExG-ExR", 0.7201, spread), preset_score("CIVE", 0.7200, spread)};
  EXPECT_EQ(select_candidate(c, 0, c.size()), 1u);
  // Order does not matter.
  std::swap(c[0], c[1]);
  EXPECT_EQ(select_candidate(c, 0, c.size()), 0u);
  // Beyond one standard error of the best, the invariant factor does not win.
  std::vector<CandidateScore> far{preset_score("ExG-ExR", 0.80, spread), preset_score("CIVE", 0.70, spread)};
  EXPECT_EQ(select_candidate(far, 0, far.size()), 0u);
  // A simpler candidate still beats an invariant but more complex one.
  std::vector<CandidateScore> simpler{preset_score("ExG-ExR", 0.7200, spread), preset_score("2G-R-B", 0.7201, spread)};
  simpler[1].candidate.threshold = ThresholdKind::Fixed;
  EXPECT_EQ(select_candidate(simpler, 0, simpler.size()), 0u);
}

TEST(CrossValidation, RefusesBadSmoothingSigmasBeforeAnyWork) {
  // Checked up front, also when the smoothing stage would not run (factor only).
  const Set s = rows_set(kTuneLights, 2, 4, 0.0);
  for (double bad : {-1.0, 0.0, kMaxSmoothSigmaPx + 1, std::nan("")}) {
    RecipeTuneOptions opt;
    opt.tune_recipe = false;
    opt.smooth_sigmas_px = {0.5, bad};
    EXPECT_THROW(tune_recipe(s.images, s.masks, opt), Error) << bad;
  }
}

TEST(CrossValidation, ZeroSumFitSumsToZero) {
  const Set s = rows_set(kTuneLights, 3, 4, 0.0);
  FitOptions fit;
  fit.search_rounds = 1;
  const Factor f = fit_integer_factor(s.images, s.masks, {0, 1}, WeightFamily::ZeroSum, SegmentOptions{}, fit);
  EXPECT_EQ(f.r + f.g + f.b, 0);
  EXPECT_GT(f.g, 0);  // plants are green
  EXPECT_LE(std::max({std::abs(f.r), std::abs(f.g), std::abs(f.b)}), fit.max_integer_weight);
}

TEST(CrossValidation, TunedRecipeBeatsEveryPresetUnderUnseenLightOnRows) {
  // On maize the presets are at the ceiling of 160x90 renders (thin leaves, mixed pixels): the
  // cross-validation picks one of them rather than a fit that only matches it.
  // No linear recipe lifts above it (docs/segmentation.md: the best integer factor of all on
  // the 320 x 180 evaluation half, chosen by looking at it, scores 0.698 against CIVE 0.693), so
  // a tie with the chosen preset is what this test allows.
  expect_beats_every_preset(tune_and_evaluate(rows_set(kTuneLights, 6, 31, 0.0), rows_set(kEvalLights, 6, 31, 20.0), "rows"),
                            "rows", 0.0);
}

// The maize split of docs/segmentation.md, as `furrow synth rows` writes it: seeds 10, 11, 12 under
// three moderate lights for tuning (4 views each), seeds 10 and 11 20 m further along under two
// lights outside that range for evaluation, 320 x 180.
Set doc_maize_half(bool evaluation) {
  Set s;
  const double tune[3][3] = {{1.0, 6500, 0.0}, {0.85, 5200, 0.3}, {1.15, 7800, 0.2}};
  const double eval[2][3] = {{0.6, 3400, 0.6}, {1.4, 11000, 0.5}};
  for (int i = 0; i < (evaluation ? 2 : 3); ++i) {
    const double* l = evaluation ? eval[i] : tune[i];
    const uint64_t seed = 10 + i;
    synth::RowsOptions o;
    o.camera.width = 320;
    o.camera.height = 180;
    o.light = light(l[0], l[1], l[2], seed + 99);
    for (synth::FarmPose p : synth::pair_poses({}, {}, 4, seed, 4 * o.plant_spacing_m)) {
      p.along_m += evaluation ? 20.0 : 0.0;
      const synth::FarmImage img = render_rows(o, p, seed);
      s.images.push_back(img.image_bgr);
      s.masks.push_back(img.mask);
    }
  }
  return s;
}

TEST(CrossValidation, MaizeAt320x180WinsBySmoothingBeforeTheIndex) {
  // At 320 x 180 a maize leaf edge spans a few pixels; half a pixel of blur averages the sensor
  // noise out of those mixed pixels, and the cross-validation takes it on the tuning half alone.
  // Without the smoothing stage this split was a tie with CIVE (0.6930 both), as the test above
  // still is at 160 x 90, where leaves are a pixel wide and blur only loses them.
  if (test::kUnderSanitizer) GTEST_SKIP() << "20 renders at 320 x 180; the release suite runs it";
  const Set tune = doc_maize_half(false), eval = doc_maize_half(true);
  RecipeTuneOptions opt;
  opt.folds = 4;
  const RecipeTuneResult r = tune_recipe(tune.images, tune.masks, opt);
  EXPECT_GT(r.best.recipe.smooth_sigma_px, 0) << r.best.label;
  EXPECT_LE(r.best.recipe.smooth_sigma_px, 1.0) << r.best.label;
  const double tuned = iou_on(eval, r.best.recipe, r.best.chromatic_input);
  std::printf("maize 320x180: best %s held-out %.4f; unseen light %.4f\n", r.best.label.c_str(), r.best.held_out.iou, tuned);
  // The same recipe without the smoothing, image by image: the gain is not one lucky image.
  SegmentOptions unsmoothed = r.best.recipe;
  unsmoothed.smooth_sigma_px = 0;
  int better = 0;
  for (size_t i = 0; i < eval.images.size(); ++i) {
    const Set one{{eval.images[i]}, {eval.masks[i]}};
    better += iou_on(one, r.best.recipe, false) > iou_on(one, unsmoothed, false) ? 1 : 0;
  }
  EXPECT_GE(better, 6) << "of 8 unseen-light images";
  for (const Factor& f : presets()) {
    SegmentOptions o;
    o.factor = f;
    const double p = iou_on(eval, o, false);
    std::printf("  preset %-12s unseen light %.4f\n", f.name.c_str(), p);
    // 0.004: above the 0.0025 an oracle threshold per image gains over Otsu on this half.
    EXPECT_GT(tuned, p + 0.004) << "against preset " << f.name;
  }
}

TEST(CrossValidation, BedsWithRedLettuceTunedFarAheadOnTheTuningLight) {
  // Red and green heads: no preset separates both from dark soil, a fitted factor does.
  const Set tune = beds_set(kTuneLights, 6, 51, 0.0);
  RecipeTuneOptions opt;
  opt.folds = 3;
  opt.fit.search_rounds = 2;
  opt.tune_recipe = false;
  const RecipeTuneResult r = tune_recipe(tune.images, tune.masks, opt);
  double best_preset = 0;
  for (const CandidateScore& c : r.candidates)
    if (c.candidate.source == FactorSource::Preset) best_preset = std::max(best_preset, c.held_out.iou);
  EXPECT_NE(r.best.candidate.source, FactorSource::Preset);
  EXPECT_GT(r.best.held_out.iou, best_preset + 0.2);
}

TEST(CrossValidation, TunedRecipeBeatsEveryPresetUnderUnseenLightOnBeds) {
  expect_beats_every_preset(tune_and_evaluate(beds_set(kTuneLights, 6, 51, 0.0), beds_set(kEvalLights, 6, 51, 20.0), "beds"),
                            "beds", kMargin);
}

TEST(CrossValidation, BedsUnderStrongCastShadowsWinWithLightFlattening) {
  // The evaluation half of the same field 20 m on under neutral light with cast shadows of
  // strength 0.6 (the tuning half has at most 0.4). A shadow scales plants and soil alike, so
  // an index whose soil is far from 0 (the fitted yellow-blue ones) sees shadowed heads as sunlit
  // soil; tuned on raw frames only (flattening off, as before) the recipe scores 0.4650 on seed 53
  // against ExG-ExR 0.6178 (0.4647 against ExG-ExR 0.5432 on seed 52). The tune now also tries
  // light-flattened frames and, since they win on its own held-out folds, deploys them.
  const synth::FarmLight shadows[] = {light(1.0, 6500, 0.6, 21), light(0.9, 6000, 0.6, 22), light(1.1, 7000, 0.6, 23),
                                      light(1.0, 6500, 0.6, 24), light(0.9, 6000, 0.6, 25), light(1.1, 7000, 0.6, 26)};
  const std::vector<uint64_t> seeds = test::kUnderSanitizer ? std::vector<uint64_t>{53} : std::vector<uint64_t>{52, 53};
  for (uint64_t seed : seeds) {
    const std::string scene = "beds, seed " + std::to_string(seed) + ", cast shadows";
    const Outcome o = tune_and_evaluate(beds_set(kTuneLights, 6, seed, 0.0), beds_set(shadows, 6, seed, 20.0), scene.c_str());
    EXPECT_GT(o.flatten_sigma_px, 0) << scene << ": the chosen recipe does not flatten the light";
    expect_beats_every_preset(o, scene.c_str(), kMargin);
  }
}

TEST(CrossValidation, TunedRecipeBeatsEveryPresetUnderUnseenLightOnAisle) {
  expect_beats_every_preset(
      tune_and_evaluate(aisle_set(kTuneLights, 6, 41, 0.0), aisle_set(kEvalLights, 6, 41, 20.0), "aisle"), "aisle", kMargin);
}

}  // namespace furrow::seg
