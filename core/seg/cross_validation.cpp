// Cross-validated recipe tuning: folds by image, per-fold fits, staged choice by held-out IoU.
#include "core/seg/cross_validation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
#include <utility>

#include "core/seg/flatten_light.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {
namespace {

struct Data {
  const std::vector<cv::Mat>& images;
  const std::vector<cv::Mat>& masks;
  std::vector<cv::Mat> chromatic;  // chromatic_image() of every image
  std::map<double, std::vector<cv::Mat>> flattened;  // flatten_light() of every image, by sigma
  const FitOptions& fit;
  std::map<std::tuple<int, double, int>, Factor> factors;  // (source, flatten sigma, fold or -1) -> fit
};

SegmentOptions base_options() {
  SegmentOptions o;
  o.range = RangeMode::MinMax;
  o.threshold = ThresholdSpec{};
  o.morphology = Morphology::None;
  return o;
}

// Best fixed threshold on the training images: class/background histograms of the 8-bit index.
int fit_fixed_threshold(const SegmentOptions& recipe, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& masks,
                        const std::vector<int>& use) {
  std::array<double, 256> cls{}, bg{};
  SegmentOptions o = recipe;
  o.threshold = ThresholdSpec{};
  o.morphology = Morphology::None;
  o.want_index_image = true;
  for (int i : use) {
    const SegmentResult r = segment_fast(images[i], o);
    for (int y = 0; y < r.index_image.rows; ++y) {
      const uint8_t* v = r.index_image.ptr<uint8_t>(y);
      const uint8_t* m = masks[i].ptr<uint8_t>(y);
      for (int x = 0; x < r.index_image.cols; ++x) (m[x] ? cls : bg)[v[x]] += 1;
    }
  }
  double total_cls = 0;
  for (double c : cls) total_cls += c;
  // Class = index > T: TP = class above T, FP = background above T, FN = class at or below T.
  int best_t = 128;
  double best_iou = -1, tp = total_cls, fp = 0;
  for (double b : bg) fp += b;
  for (int t = 0; t < 255; ++t) {
    tp -= cls[t];
    fp -= bg[t];
    const double fn = total_cls - tp;
    const double den = tp + fp + fn;
    const double iou = den > 0 ? tp / den : 1.0;
    if (iou > best_iou) {
      best_iou = iou;
      best_t = t;
    }
  }
  return best_t;
}

// The frames a candidate is fitted and scored on; its deployed recipe converts raw frames itself
// (flatten_light_sigma_px in SegmentOptions), chromatic ones need apply_recipe().
const std::vector<cv::Mat>& input_of(const Data& d, const RecipeCandidate& c) {
  if (c.source == FactorSource::Chromatic) return d.chromatic;
  if (c.flatten_light_sigma_px > 0) return d.flattened.at(c.flatten_light_sigma_px);
  return d.images;
}

Factor factor_for(Data& d, const RecipeCandidate& c, const std::vector<int>& train, int fold, const Progress& progress) {
  if (c.source == FactorSource::Preset) return c.preset;
  const auto key = std::make_tuple(static_cast<int>(c.source), c.flatten_light_sigma_px, fold);
  const auto it = d.factors.find(key);
  if (it != d.factors.end()) return it->second;
  const WeightFamily family = c.source == FactorSource::Integer ? WeightFamily::Integer : WeightFamily::ZeroSum;
  const Factor f = fit_integer_factor(input_of(d, c), d.masks, train, family, base_options(), d.fit, progress);
  d.factors[key] = f;
  return f;
}

SegmentOptions fit_candidate(Data& d, const RecipeCandidate& c, const std::vector<int>& train, int fold,
                             const Progress& progress) {
  SegmentOptions o;
  o.factor = factor_for(d, c, train, fold, progress);
  o.range = c.range;
  o.threshold.kind = c.threshold;
  if (c.threshold == ThresholdKind::Local) o.threshold.window_cols = o.threshold.window_rows = c.local_window_px;
  o.morphology = c.morphology;
  o.morph_kernel_px = c.morph_kernel_px;
  o.smooth_sigma_px = c.smooth_sigma_px;  // the frame is blurred inside the pipeline, after any flattening
  if (c.threshold == ThresholdKind::Fixed) o.threshold.fixed_value = fit_fixed_threshold(o, input_of(d, c), d.masks, train);
  return o;
}

std::string label_of(const RecipeCandidate& c, const SegmentOptions& fitted_all) {
  std::string factor = c.source == FactorSource::Preset ? c.preset.name
                                                        : to_string(c.source) + " " + factor_to_string(fitted_all.factor);
  std::string morph = to_string(c.morphology);
  if (c.morphology != Morphology::None) morph += " " + std::to_string(c.morph_kernel_px);
  std::string label = factor + " | " + to_string(c.range) + " | " + to_string(fitted_all.threshold) + " | " + morph;
  if (c.flatten_light_sigma_px > 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " | flat %g", c.flatten_light_sigma_px);
    label += buf;
  }
  if (c.smooth_sigma_px > 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, " | smooth %g", c.smooth_sigma_px);
    label += buf;
  }
  return label;
}

CandidateScore evaluate(Data& d, const RecipeCandidate& c, const std::vector<int>& fold_of, int folds,
                        const std::string& stage, const Progress& progress) {
  CandidateScore s;
  s.stage = stage;
  s.candidate = c;
  s.chromatic_input = c.source == FactorSource::Chromatic;
  const std::vector<cv::Mat>& input = input_of(d, c);
  Confusion held;
  for (int k = 0; k < folds; ++k) {
    progress.check();
    std::vector<int> train, test;
    for (size_t i = 0; i < fold_of.size(); ++i) (fold_of[i] == k ? test : train).push_back(static_cast<int>(i));
    const SegmentOptions o = fit_candidate(d, c, train, k, progress);
    const Confusion fold = score_recipe(o, input, d.masks, test);
    s.fold_iou.push_back(metrics_from(fold).iou);
    held += fold;
  }
  s.held_out = metrics_from(held);
  std::vector<int> all(fold_of.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  s.recipe = fit_candidate(d, c, all, -1, progress);
  s.in_sample = metrics_from(score_recipe(s.recipe, input, d.masks, all));
  s.recipe.flatten_light_sigma_px = c.flatten_light_sigma_px;  // scored on flattened input; deploys on raw
  s.label = label_of(c, s.recipe);
  return s;
}

int complexity(const RecipeCandidate& c) {
  int k = 0;
  k += c.source == FactorSource::Preset ? 0 : c.source == FactorSource::ZeroSum ? 1 : 2;
  k += c.threshold == ThresholdKind::Otsu ? 0 : c.threshold == ThresholdKind::Local ? 1 : 2;
  k += c.range == RangeMode::MinMax ? 0 : 1;
  k += c.morphology == Morphology::None ? 0 : 1;
  k += c.flatten_light_sigma_px > 0 ? 1 : 0;
  k += c.smooth_sigma_px > 0 ? 1 : 0;
  return k;
}

// Weights summing to (nearly) zero give grey the same index at any brightness, so a change of
// light between the tuning images and the field moves the index less (the finding: a
// tuned factor that was not brightness-invariant fell from 0.88 to 0.20 under other light).
bool brightness_invariant(const Factor& f) {
  const double total = std::abs(f.r) + std::abs(f.g) + std::abs(f.b);
  return f.kind == FactorKind::Linear && total > 0 && std::abs(f.r + f.g + f.b) <= 0.05 * total;
}

std::string explain(const std::vector<CandidateScore>& stage1, const CandidateScore& winner) {
  const CandidateScore* integer = nullptr;
  const CandidateScore* zero_sum = nullptr;
  const CandidateScore* chroma = nullptr;
  const CandidateScore* best_raw = nullptr;  // the best selectable candidate on raw frames
  const double flat = winner.candidate.flatten_light_sigma_px;
  for (const CandidateScore& s : stage1) {
    if (s.candidate.flatten_light_sigma_px != flat) {
      if (flat > 0 && s.candidate.flatten_light_sigma_px == 0 && !s.chromatic_input &&
          (!best_raw || s.held_out.iou > best_raw->held_out.iou))
        best_raw = &s;
      continue;
    }
    if (s.candidate.source == FactorSource::Integer) integer = &s;
    if (s.candidate.source == FactorSource::ZeroSum) zero_sum = &s;
  }
  for (const CandidateScore& s : stage1)
    if (s.candidate.source == FactorSource::Chromatic) chroma = &s;
  char buf[512];
  const auto gap = [](const CandidateScore* s) { return s ? s->in_sample.iou - s->held_out.iou : 0.0; };
  std::string why;
  switch (winner.candidate.source) {
    case FactorSource::ZeroSum:
      if (integer && integer->held_out.iou > winner.held_out.iou)
        std::snprintf(buf, sizeof buf,
                      "zero-sum weights won (held-out IoU %.4f): the free integer fit scored %.4f, within one standard "
                      "error, and zero-sum weights are the simpler, brightness-invariant choice (grey has index 0 at "
                      "any brightness)",
                      winner.held_out.iou, integer->held_out.iou);
      else
        std::snprintf(buf, sizeof buf,
                      "zero-sum weights won (held-out IoU %.4f): they give grey the same index at any brightness, so "
                      "light that changes between images moves the index less than the free integer fit (held-out "
                      "%.4f, in-sample minus held-out %.4f)",
                      winner.held_out.iou, integer ? integer->held_out.iou : 0.0, gap(integer));
      why = buf;
      break;
    case FactorSource::Integer:
      std::snprintf(buf, sizeof buf,
                    "free integer weights won (held-out IoU %.4f against zero-sum %.4f): the class differs from the "
                    "background in brightness as well as in colour, and that held on the unseen images",
                    winner.held_out.iou, zero_sum ? zero_sum->held_out.iou : 0.0);
      why = buf;
      break;
    case FactorSource::Preset:
      std::snprintf(buf, sizeof buf,
                    "the preset %s won (held-out IoU %.4f): no fitted family beat it on unseen images by more than "
                    "one standard error (integer %.4f, zero-sum %.4f), so fitting would only add variance",
                    winner.candidate.preset.name.c_str(), winner.held_out.iou, integer ? integer->held_out.iou : 0.0,
                    zero_sum ? zero_sum->held_out.iou : 0.0);
      why = buf;
      break;
    case FactorSource::Chromatic:
      break;
  }
  if (best_raw) {
    std::snprintf(buf, sizeof buf,
                  "; on light-flattened frames (brightness blur sigma %g px): local light such as cast shadows is "
                  "divided out, and the best recipe on raw frames held out only %.4f",
                  flat, best_raw->held_out.iou);
    why += buf;
  }
  if (chroma && chroma->held_out.iou > winner.held_out.iou) {
    std::snprintf(buf, sizeof buf,
                  "; chromatic coordinates scored higher still (held-out %.4f) but need r,g,b = R/(R+G+B) input, "
                  "which --factor cannot express",
                  chroma->held_out.iou);
    why += buf;
  }
  return why;
}

}  // namespace

// The chosen selectable (non-chromatic) candidate in [from, to) (cross_validation.h): the one-standard-error
// rule over the best one's fold IoUs, then the simplest, then (between equally simple ones) the
// brightness-invariant factor, since no fold can show light the tuning images lack, then the
// higher held-out IoU. On maize the presets ExG-ExR (3G-2.4R-B) and CIVE (nearly zero-sum) held
// out within 0.0001 of each other; ExG-ExR then lost by 0.05 under warm, dim light.
size_t select_candidate(const std::vector<CandidateScore>& all, size_t from, size_t to) {
  to = std::min(to, all.size());
  size_t best = to;
  for (size_t i = from; i < to; ++i) {
    if (all[i].chromatic_input) continue;
    if (best == to || all[i].held_out.iou > all[best].held_out.iou + 1e-12) best = i;
  }
  if (best == to) return best;
  const std::vector<double>& f = all[best].fold_iou;
  double mean = 0, var = 0;
  for (double v : f) mean += v;
  mean /= static_cast<double>(f.size());
  for (double v : f) var += (v - mean) * (v - mean);
  const double se = f.size() > 1 ? std::sqrt(var / static_cast<double>(f.size() - 1) / static_cast<double>(f.size())) : 0.0;
  size_t pick = best;
  for (size_t i = from; i < to; ++i) {
    if (all[i].chromatic_input || all[i].held_out.iou < all[best].held_out.iou - se) continue;
    const int ci = complexity(all[i].candidate), cp = complexity(all[pick].candidate);
    const bool bi = brightness_invariant(all[i].recipe.factor), bp = brightness_invariant(all[pick].recipe.factor);
    if (ci < cp || (ci == cp && bi && !bp) || (ci == cp && bi == bp && all[i].held_out.iou > all[pick].held_out.iou))
      pick = i;
  }
  return pick;
}

std::string to_string(FactorSource source) {
  switch (source) {
    case FactorSource::Preset:
      return "preset";
    case FactorSource::Integer:
      return "integer";
    case FactorSource::ZeroSum:
      return "zero-sum";
    case FactorSource::Chromatic:
      return "chromatic";
  }
  return "preset";
}

std::vector<int> assign_folds(int images, int folds, const std::vector<int>& groups) {
  require(images >= 2, "cross-validation needs at least 2 images (got " + std::to_string(images) +
                           "): with one image nothing is left to test on");
  std::vector<int> out(images);
  if (groups.empty()) {
    const int k = (folds <= 0 || folds >= images) ? images : std::max(2, folds);
    for (int i = 0; i < images; ++i) out[i] = i % k;
    return out;
  }
  require(static_cast<int>(groups.size()) == images,
          "cross-validation got " + std::to_string(groups.size()) + " group ids for " + std::to_string(images) + " images");
  std::vector<int> distinct;  // in order of first appearance
  for (int g : groups)
    if (std::find(distinct.begin(), distinct.end(), g) == distinct.end()) distinct.push_back(g);
  const int n = static_cast<int>(distinct.size());
  require(n >= 2, "cross-validation by group needs at least 2 groups (all images are in one): nothing is left to test on");
  const int k = (folds <= 0 || folds >= n) ? n : std::max(2, folds);
  for (int i = 0; i < images; ++i)
    out[i] = static_cast<int>(std::find(distinct.begin(), distinct.end(), groups[i]) - distinct.begin()) % k;
  return out;
}

cv::Mat apply_recipe(const cv::Mat& bgr, const SegmentOptions& recipe, bool chromatic_input) {
  return segment_fast(chromatic_input ? chromatic_image(bgr) : bgr, recipe).mask;
}

std::vector<cv::Mat> light_variants(const cv::Mat& bgr) {
  require(!bgr.empty() && bgr.type() == CV_8UC3, "light variants need an 8-bit BGR image");
  // B, G, R gains; the last is the whole frame in a sky-lit shadow (dim and bluish).
  const cv::Vec3d gains[5] = {{0.6, 0.6, 0.6}, {1.5, 1.5, 1.5}, {0.7, 1.0, 1.25}, {1.3, 1.0, 0.8}, {0.52, 0.45, 0.40}};
  std::vector<cv::Mat> out;
  for (const cv::Vec3d& g : gains) {
    cv::Mat v;
    cv::transform(bgr, v, cv::Matx33d(g[0], 0, 0, 0, g[1], 0, 0, 0, g[2]));
    out.push_back(v);
  }
  return out;
}

RecipeTuneResult tune_recipe(const std::vector<cv::Mat>& images_in, const std::vector<cv::Mat>& masks_in,
                             const RecipeTuneOptions& options_in, const Progress& progress) {
  require(images_in.size() == masks_in.size(), "auto-tune got " + std::to_string(images_in.size()) + " images but " +
                                                   std::to_string(masks_in.size()) + " masks");
  if (options_in.augment_light) {
    // Each image and its variants form one group, so folds still hold out whole images.
    std::vector<cv::Mat> images, masks;
    RecipeTuneOptions options = options_in;
    options.augment_light = false;
    options.groups.clear();
    for (size_t i = 0; i < images_in.size(); ++i) {
      require(images_in[i].type() == CV_8UC3, "auto-tune images must be 8-bit BGR");
      const int group = options_in.groups.empty() ? static_cast<int>(i) : options_in.groups.at(i);
      images.push_back(images_in[i]);
      masks.push_back(masks_in[i]);
      options.groups.push_back(group);
      for (cv::Mat& v : light_variants(images_in[i])) {
        images.push_back(std::move(v));
        masks.push_back(masks_in[i]);
        options.groups.push_back(group);
      }
    }
    if (options_in.groups.empty() && (options.folds <= 0 || options.folds >= static_cast<int>(images_in.size())))
      options.folds = 0;
    RecipeTuneResult r = tune_recipe(images, masks, options, progress);
    r.images = static_cast<int>(images_in.size());
    return r;
  }
  const std::vector<cv::Mat>& images = images_in;
  const std::vector<cv::Mat>& class_masks = masks_in;
  const RecipeTuneOptions& options = options_in;
  Stopwatch watch;
  RecipeTuneResult result;
  result.images = static_cast<int>(images.size());
  const std::vector<int> fold_of = assign_folds(result.images, options.folds, options.groups);
  result.folds = *std::max_element(fold_of.begin(), fold_of.end()) + 1;
  for (size_t i = 0; i < images.size(); ++i) {
    require(images[i].type() == CV_8UC3, "auto-tune images must be 8-bit BGR");
    require(images[i].size() == class_masks[i].size(), "image " + std::to_string(i) + " and its mask differ in size");
  }
  Data d{images, class_masks, {}, {}, options.fit, {}};
  for (const cv::Mat& im : images) d.chromatic.push_back(chromatic_image(im));
  std::vector<double> sigmas;  // light-flattening blurs in pixels, distinct
  for (double fraction : options.flatten_light_width_fractions) {
    require(std::isfinite(fraction) && fraction > 0 && fraction <= 1,
            "light-flattening blur fractions of the image width must lie in (0, 1], got " + std::to_string(fraction));
    const double sigma = std::max(1.0, std::round(fraction * images[0].cols));
    if (std::find(sigmas.begin(), sigmas.end(), sigma) != sigmas.end()) continue;
    sigmas.push_back(sigma);
    std::vector<cv::Mat>& flat = d.flattened[sigma];
    for (const cv::Mat& im : images) flat.push_back(flatten_light(im, sigma));
  }

  std::vector<double> smooth_sigmas;  // distinct, checked before any work
  for (double sigma : options.smooth_sigmas_px) {
    require(smooth_sigma_on_and_valid(sigma), "smoothing sigmas must lie in (0, " +
                                                  std::to_string(static_cast<int>(kMaxSmoothSigmaPx)) + "] pixels, got " +
                                                  std::to_string(sigma));
    if (std::find(smooth_sigmas.begin(), smooth_sigmas.end(), sigma) == smooth_sigmas.end()) smooth_sigmas.push_back(sigma);
  }

  // Stage 1: the factor.
  std::vector<RecipeCandidate> stage1;
  for (const Factor& f : presets()) {
    RecipeCandidate c;
    c.preset = f;
    stage1.push_back(c);
  }
  for (FactorSource s : {FactorSource::Integer, FactorSource::ZeroSum, FactorSource::Chromatic}) {
    RecipeCandidate c;
    c.source = s;
    stage1.push_back(c);
  }
  // The same on light-flattened frames (the G>R and G>B rule compares channels of one pixel, which
  // flattening scales alike, and chromatic input already ignores brightness).
  for (double sigma : sigmas) {
    for (const Factor& f : presets()) {
      if (f.kind == FactorKind::GreenDominant) continue;
      RecipeCandidate c;
      c.preset = f;
      c.flatten_light_sigma_px = sigma;
      stage1.push_back(c);
    }
    for (FactorSource s : {FactorSource::Integer, FactorSource::ZeroSum}) {
      RecipeCandidate c;
      c.source = s;
      c.flatten_light_sigma_px = sigma;
      stage1.push_back(c);
    }
  }
  const double stages = options.tune_recipe ? 4.0 : 1.0;
  for (size_t i = 0; i < stage1.size(); ++i) {
    result.candidates.push_back(evaluate(d, stage1[i], fold_of, result.folds, "factor", progress));
    progress.report((i + 1.0) / stage1.size() / stages, "factor");
  }
  size_t best = select_candidate(result.candidates, 0, result.candidates.size());
  result.best_factor = result.candidates[best];
  result.why = explain(result.candidates, result.best_factor);

  if (options.tune_recipe && result.best_factor.candidate.threshold != ThresholdKind::Local &&
      result.best_factor.candidate.source != FactorSource::Chromatic &&
      result.best_factor.candidate.preset.kind != FactorKind::GreenDominant) {
    // Stage 2: range x threshold with the stage-1 factor (refitted per fold as before).
    const size_t from2 = result.candidates.size();
    const RecipeCandidate base = result.best_factor.candidate;
    std::vector<RecipeCandidate> stage2;
    for (RangeMode range : {RangeMode::MinMax, RangeMode::Clamp})
      for (ThresholdKind t : {ThresholdKind::Otsu, ThresholdKind::Fixed, ThresholdKind::Local}) {
        RecipeCandidate c = base;
        c.range = range;
        c.threshold = t;
        c.local_window_px = options.local_window_px;
        stage2.push_back(c);
      }
    for (size_t i = 0; i < stage2.size(); ++i) {
      result.candidates.push_back(evaluate(d, stage2[i], fold_of, result.folds, "range+threshold", progress));
      progress.report((1.0 + (i + 1.0) / stage2.size()) / stages, "range and threshold");
    }
    best = select_candidate(result.candidates, from2, result.candidates.size());
    // Stage 3: smoothing before the index on top of stage 2 (that recipe as it is among the candidates).
    const CandidateScore pixel_rule = result.candidates[best];
    const size_t from3 = result.candidates.size();
    result.candidates.push_back(pixel_rule);
    result.candidates.back().stage = "smoothing";
    for (size_t i = 0; i < smooth_sigmas.size(); ++i) {
      const double sigma = smooth_sigmas[i];
      RecipeCandidate c = pixel_rule.candidate;
      c.smooth_sigma_px = sigma;
      result.candidates.push_back(evaluate(d, c, fold_of, result.folds, "smoothing", progress));
      progress.report((2.0 + (i + 1.0) / smooth_sigmas.size()) / stages, "smoothing");
    }
    best = select_candidate(result.candidates, from3, result.candidates.size());
    const CandidateScore smoothed = result.candidates[best];  // a copy: the vector grows below
    if (smoothed.candidate.smooth_sigma_px > 0) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "; smoothing the frame (Gaussian sigma %g px) before the index raised the held-out IoU from %.4f "
                    "to %.4f, more than one standard error: it averages sensor noise out of mixed edge pixels",
                    smoothed.candidate.smooth_sigma_px, pixel_rule.held_out.iou, smoothed.held_out.iou);
      result.why += buf;
    }
    // Stage 4: morphology on top.
    const size_t from4 = result.candidates.size();
    const RecipeCandidate base4 = smoothed.candidate;
    result.candidates.push_back(smoothed);
    result.candidates.back().stage = "morphology";
    for (Morphology m : {Morphology::Open, Morphology::Close, Morphology::OpenClose})
      for (int k : options.morph_kernels_px) {
        RecipeCandidate c = base4;
        c.morphology = m;
        c.morph_kernel_px = k;
        result.candidates.push_back(evaluate(d, c, fold_of, result.folds, "morphology", progress));
      }
    progress.report(1.0, "morphology");
    best = select_candidate(result.candidates, from4, result.candidates.size());
  }
  progress.report(1.0, "done");
  result.best = result.candidates[best];
  result.ms = watch.elapsed_ms();
  return result;
}

}  // namespace furrow::seg
