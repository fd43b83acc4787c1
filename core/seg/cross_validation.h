// Segmentation recipe tuning judged on images it did not see: k-fold cross-validation by image
// (never by pixel; leave-one-image-out when folds >= images). Every candidate recipe is fitted
// on the training folds only (its weights by Fisher + integer search, a fixed threshold by the
// best training IoU) and scored on the held-out fold; the pooled held-out confusion gives the
// held-out metrics, a fit on all images scored on all images the in-sample ones. The choice is
// made by held-out IoU, one stage at a time:
//   1. factor: every preset, fitted integer weights, fitted zero-sum weights (brightness
//      invariant), fitted weights over chromatic coordinates (min-max + Otsu, no morphology),
//      the presets and the two fitted RGB families again on light-flattened frames
//      (flatten_light.h: cast shadows divided out), their weights fitted on the flattened frames;
//   2. range (min-max, clamp) x threshold (Otsu, fixed fitted, local) with the stage-1 winner;
//   then the spatial steps on top of that pixel rule:
//   3. smoothing: the frame Gaussian-blurred before the index (sigmas 0.5, 0.7, 1 px) or not,
//      the factor as stage 1 fitted it and the threshold as stage 2 chose it (refitted per fold);
//   4. morphology (none, open, close, open-close; kernels 3 and 5) on top of stage 3.
// Within a stage the simplest candidate whose held-out IoU is within one standard error (over
// the folds) of the best is taken (preset < zero-sum < integer; Otsu < local < fixed; min-max <
// clamp; no morphology < morphology; raw frames < flattened; unsmoothed < smoothed): a fitted parameter must earn its
// place by more than noise. Between equally simple ones a brightness-invariant factor (weights
// summing to zero) goes first: no fold can show light the tuning images lack.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/metrics.h"
#include "core/seg/segment.h"
#include "core/seg/tune.h"
#include "core/util/progress.h"

namespace furrow::seg {

// Image i goes to fold i % folds (interleaved, so a sequence's neighbours land in different
// folds). folds <= 0 or >= images: leave-one-image-out. Needs at least 2 images.
// With groups (one id per image, e.g. a capture session or a light), whole groups go to folds
// instead: the g-th distinct group to fold g % folds; folds <= 0 or >= groups: leave one group out.
std::vector<int> assign_folds(int images, int folds, const std::vector<int>& groups = {});

enum class FactorSource {
  Preset,    // a preset factor as it is
  Integer,   // Fisher direction as integer weights, max |w| <= bound
  ZeroSum,   // the same with weights summing to zero
  Chromatic  // zero-sum integer weights over chromatic coordinates (input = chromatic_image())
};
std::string to_string(FactorSource source);  // "preset" | "integer" | "zero-sum" | "chromatic"

// What is fitted per fold: the factor (unless a preset) and, for ThresholdKind::Fixed, T.
struct RecipeCandidate {
  FactorSource source = FactorSource::Preset;
  Factor preset;                              // used when source == Preset
  RangeMode range = RangeMode::MinMax;
  ThresholdKind threshold = ThresholdKind::Otsu;
  int local_window_px = 15;                   // ThresholdKind::Local: square window
  Morphology morphology = Morphology::None;
  int morph_kernel_px = 5;
  double flatten_light_sigma_px = 0;          // > 0: scored on flatten_light() frames (not chromatic)
  double smooth_sigma_px = 0;                 // > 0: SegmentOptions::smooth_sigma_px (blur before the index)
};

struct CandidateScore {
  std::string stage;        // "factor", "range+threshold", "smoothing", "morphology"
  std::string label;        // e.g. "zero-sum 2G-R-B | minmax | otsu | none"
  RecipeCandidate candidate;
  SegmentOptions recipe;    // fitted on all images (what `best` deploys)
  bool chromatic_input = false;  // recipe applies to chromatic_image(bgr), not to bgr
  Metrics in_sample;        // fitted on all images, scored on all
  Metrics held_out;         // pooled over folds, each fold scored by a fit without it
  std::vector<double> fold_iou;  // held-out IoU per fold
};

struct RecipeTuneOptions {
  int folds = 5;                  // <= 0 or >= images (groups): leave-one-image-out (-group-out)
  std::vector<int> groups;        // empty, or a group id per image: folds keep groups whole
  FitOptions fit;                 // Fisher sampling, integer bound, search rounds
  int local_window_px = 15;       // window of the local threshold candidate
  std::vector<int> morph_kernels_px{3, 5};
  bool tune_recipe = true;        // false: stage 1 only (factor with min-max + Otsu)
  bool augment_light = false;     // also score every image under five other lights (see light_variants)
  // Light flattening tried in stage 1: blur sigmas as fractions of the first image's width
  // (0.05: 16 px at 320 wide, larger than a plant, smaller than a cast shadow); empty: never.
  std::vector<double> flatten_light_width_fractions{0.05};
  // Smoothing tried in stage 3 (Gaussian sigmas, pixels); empty: never. On thin maize leaves at
  // 320 x 180, 0.5 px averages sensor noise out of the mixed edge pixels; 1.4 px already blurs
  // leaves into soil (docs/segmentation.md).
  std::vector<double> smooth_sigmas_px{0.5, 0.7, 1.0};
};

// The image under other light, for tuning against light the tuning set does not show: exposure
// x0.6 and x1.5, a warm white balance (R x1.25, B x0.7; about 3500 K from 6500 K), a cold one
// (R x0.8, B x1.3; about 11000 K) and a sky-lit shadow (x0.45, bluish), 8-bit saturated. The mask is unchanged, so with
// augment_light each image's variants stay in its fold and count as held-out together.
std::vector<cv::Mat> light_variants(const cv::Mat& bgr);

struct RecipeTuneResult {
  int images = 0, folds = 0;
  std::vector<CandidateScore> candidates;  // every candidate of every stage, in order
  CandidateScore best_factor;              // stage 1 winner (selectable by --factor)
  CandidateScore best;                     // final winner (by held-out IoU, selectable only)
  std::string why;                         // which factor family won and why (and what smoothing gained)
  double ms = 0;
};

// The selection rule above over candidates [from, to) (chromatic-input ones are not selectable):
// the index of the chosen one, or `to` when none is selectable.
size_t select_candidate(const std::vector<CandidateScore>& candidates, size_t from, size_t to);

RecipeTuneResult tune_recipe(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                             const RecipeTuneOptions& options, const Progress& progress = {});

// The mask of a fitted recipe (chromatic input converted first).
cv::Mat apply_recipe(const cv::Mat& bgr, const SegmentOptions& recipe, bool chromatic_input);

}  // namespace furrow::seg
