// Auto-tune of the colour factor from images with ground-truth masks: Fisher's linear
// discriminant over RGB gives the direction that best separates class from background; it is
// shown as small integer weights ("5B-3R-3G") chosen, with a short +-1 search, by the IoU the
// real pipeline (min-max + Otsu) reaches; every preset is scored the same way beside it.
// The building blocks (Fisher direction, integer fit in a weight family, chromatic input) are
// also what core/seg/cross_validation.h fits per fold; tune_factor() itself scores in-sample.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/metrics.h"
#include "core/seg/segment.h"
#include "core/util/progress.h"

namespace furrow::seg {

struct TuneOptions {
  SegmentOptions base;          // range, threshold and morphology used to score every factor
  int sample_stride_px = 3;     // Fisher statistics from every n-th pixel in x and y
  int max_integer_weight = 8;   // candidates scale the Fisher direction to max |w| = 1..this
  int search_rounds = 4;        // rounds of the +-1 neighbourhood search (0: none)
};

// Families of fitted weights. Integer: any integer weights with max |w| <= the bound. ZeroSum:
// integer weights that also sum to zero (like 2G-R-B): the index of a grey pixel is 0 at any
// brightness, so a brighter or darker frame (or a shadow, to first order) does not move it.
enum class WeightFamily { Integer, ZeroSum };
std::string to_string(WeightFamily family);  // "integer" | "zero-sum"

struct FitOptions {
  int sample_stride_px = 3;    // Fisher statistics from every n-th pixel in x and y
  int max_integer_weight = 8;  // candidates scale the Fisher direction to max |w| = 1..this
  int search_rounds = 4;       // rounds of the +-1 neighbourhood search (0: none)
};

// Unit Fisher direction (R, G, B weights, class side positive) over the images listed in `use`
// (all when empty); zero_sum: the best direction among weights summing to zero.
cv::Vec3d fisher_direction(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                           const std::vector<int>& use, bool zero_sum, int sample_stride_px);

// Integer factor of the family along the Fisher direction, refined by the +-1 search, scored
// by pooled IoU of `base` (factor replaced) over the images in `use` (all when empty).
Factor fit_integer_factor(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                          const std::vector<int>& use, WeightFamily family, const SegmentOptions& base,
                          const FitOptions& options, const Progress& progress = {});

// Chromatic coordinates as an 8-bit BGR image: each channel c becomes 255 * c / (R + G + B)
// (rounded; black pixels become grey 85). A linear factor on this image is a factor over
// r, g, b = R/(R+G+B)...: it ignores brightness entirely, whatever the weights sum to.
cv::Mat chromatic_image(const cv::Mat& bgr);

// Pooled confusion of `options` over the images in `use` (all when empty), fast pipeline.
Confusion score_recipe(const SegmentOptions& options, const std::vector<cv::Mat>& images,
                       const std::vector<cv::Mat>& class_masks, const std::vector<int>& use);

struct FactorScore {
  std::string spec;     // as accepted by parse_factor, e.g. "4B-3R-2G"
  Factor factor;
  Metrics metrics;      // pooled over all images
  bool tuned = false;   // true for the Fisher result
};

struct TuneResult {
  double fisher_r = 0, fisher_g = 0, fisher_b = 0;  // unit Fisher direction, class side positive
  FactorScore tuned;                               // the integer factor found
  std::vector<FactorScore> presets;                // every preset, in preset order
  FactorScore best;                                // the best of presets and tuned, by IoU
  int images = 0;
  double ms = 0;
};

// images: CV_8UC3 BGR; class_masks: CV_8U, nonzero = class (see class_mask()); same sizes.
TuneResult tune_factor(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                       const TuneOptions& options, const Progress& progress = {});

// Pooled metrics of one factor over the images, with the fast pipeline.
Metrics score_factor(const Factor& factor, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                     const SegmentOptions& base);

}  // namespace furrow::seg
