// Reference and fused fast segmentation pipelines; see segment.h for the contract.
#include "core/seg/segment.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/seg/flatten_light.h"
#include "core/seg/index_kernels.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

int parse_int(const std::string& text, const std::string& what) {
  try {
    size_t used = 0;
    const int v = std::stoi(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw Error("cannot read " + what + " from '" + text + "': expected a whole number");
}

void apply_morphology(cv::Mat& mask, const SegmentOptions& options) {
  if (options.morphology == Morphology::None) return;
  require(options.morph_kernel_px >= 1, "morphology kernel must be at least 1 px");
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {options.morph_kernel_px, options.morph_kernel_px});
  if (options.morphology == Morphology::Open || options.morphology == Morphology::OpenClose)
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
  if (options.morphology == Morphology::Close || options.morphology == Morphology::OpenClose)
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
}

void check_input(const cv::Mat& bgr) {
  require(!bgr.empty(), "empty image given to segmentation");
  require(bgr.type() == CV_8UC3, "segmentation needs an 8-bit 3-channel BGR image, got type " +
                                     std::to_string(bgr.type()) + " (convert grey or 16-bit images first)");
}

// Finishes a result whose mask is set: thresholds with local filter / morphology, fraction, total.
// class_pixels >= 0: the class count is already known (from the histogram) and the mask is final.
void finish(SegmentResult& result, const SegmentOptions& options, Stopwatch& stage, const Stopwatch& total,
            int64_t class_pixels = -1) {
  if (options.threshold.kind == ThresholdKind::Local) {
    stage.restart();
    result.mask = statistical_filter(result.mask, options.threshold.window_cols, options.threshold.window_rows,
                                     options.threshold.local_gain);
    result.timings.push_back({"statistical filter", stage.elapsed_ms()});
  }
  if (options.morphology != Morphology::None) {
    stage.restart();
    apply_morphology(result.mask, options);
    result.timings.push_back({"morphology", stage.elapsed_ms()});
  }
  const bool mask_changed = options.threshold.kind == ThresholdKind::Local || options.morphology != Morphology::None;
  const int64_t count = (class_pixels >= 0 && !mask_changed) ? class_pixels : cv::countNonZero(result.mask);
  result.class_fraction = static_cast<double>(count) / static_cast<double>(result.mask.total());
  result.total_ms = total.elapsed_ms();
}

// --- fast path kernels -------------------------------------------------------------------

using kernels::IntWeights;
using kernels::kMaxWeightSum;

void check_factor(const Factor& f) {
  require(std::isfinite(f.r) && std::isfinite(f.g) && std::isfinite(f.b) && std::isfinite(f.offset),
          "colour factor '" + f.name + "' has a weight or offset that is not a finite number");
}

// Largest-remainder apportionment of the magnitudes `mag` (summing to `target`) into integers
// summing to exactly `target`: floor each, then give the missing units to the largest
// fractional parts (never to a zero weight). Each result is within 1 of its magnitude.
std::array<int, 3> apportion(const std::array<double, 3>& mag, int target) {
  std::array<int, 3> units{};
  int total = 0;
  for (int i = 0; i < 3; ++i) {
    units[i] = std::min(target, static_cast<int>(std::floor(mag[i])));
    total += units[i];
  }
  std::array<int, 3> order{0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mag[a] - units[a] > mag[b] - units[b]; });
  for (int k = 0; total < target && k < 3; ++k)
    if (mag[order[k]] > 0) {
      ++units[order[k]];
      ++total;
    }
  return units;
}

// Integer weights for the int16 kernels. Small integer factors are used as they are. Any other
// factor only needs the right direction (min-max normalisation ignores scale), so it becomes the
// integer vector with sum |w| = k <= 128 whose direction is closest to the factor's: for each k,
// the magnitudes scaled to sum k are apportioned by largest remainder (sum exactly k, each
// within 1 of its scaled value; plain rounding of 128 can give 129, and 255 * 129 overflows
// int16), and the k with the smallest L1 distance between the two unit-sum directions wins
// (the smallest such k on ties: fewer histogram bins). 1.3,-2.7,0.9 becomes 13,-27,9 exactly.
IntWeights integer_weights(const Factor& f, bool& quantised) {
  check_factor(f);
  const std::array<double, 3> in{f.r, f.g, f.b};
  std::array<int, 3> out{};
  quantised = !f.is_small_integer();
  if (!quantised) {
    for (int i = 0; i < 3; ++i) out[i] = static_cast<int>(std::lround(in[i]));
  } else {
    // Divide by the largest magnitude first so that huge or subnormal weights stay finite.
    const double top = std::max({std::abs(in[0]), std::abs(in[1]), std::abs(in[2])});
    require(top > 0, "colour factor '" + f.name + "' has all weights zero");
    std::array<double, 3> unit{};  // magnitudes with sum 1
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += (unit[i] = std::abs(in[i]) / top);
    for (double& u : unit) u /= sum;
    double best_distance = INFINITY;
    std::array<int, 3> best{};
    for (int k = 1; k <= kMaxWeightSum; ++k) {
      const std::array<int, 3> units = apportion({unit[0] * k, unit[1] * k, unit[2] * k}, k);
      double distance = 0;
      for (int i = 0; i < 3; ++i) distance += std::abs(static_cast<double>(units[i]) / k - unit[i]);
      if (distance < best_distance - 1e-12) {
        best_distance = distance;
        best = units;
      }
    }
    for (int i = 0; i < 3; ++i) out[i] = in[i] < 0 ? -best[i] : best[i];
  }
  const IntWeights w = kernels::int_weights(out[0], out[1], out[2]);
  require(std::abs(w.r) + std::abs(w.g) + std::abs(w.b) <= kMaxWeightSum,
          "internal error: fast-path weights of '" + f.name + "' exceed the int16 range");
  return w;
}

// Histogram of biased index values in four interleaved 16-bit tables: neighbouring pixels often
// share a value (a uniform road), and one table would serialise their increments; 16-bit counts
// keep all four in L1. Every pixel is counted, the tail of a row included, and the tables are
// flushed into 64-bit totals before any counter can pass 65535, whatever the width.
class SplitHistogram {
 public:
  explicit SplitHistogram(int bins) : bins_(bins), tables_(4 * static_cast<size_t>(bins), 0), totals_(bins, 0) {}

  void add(const uint16_t* v, int n) {
    constexpr int kChunk = 4 * 16384;  // pixels per step: at most 16384 increments per table
    for (int x0 = 0; x0 < n; x0 += kChunk) {
      const int len = std::min(kChunk, n - x0);
      const int per_table = (len + 3) / 4;
      if (pending_ + per_table > 65535) flush();
      const uint16_t* p = v + x0;
      uint16_t* h0 = tables_.data();
      uint16_t* h1 = h0 + bins_;
      uint16_t* h2 = h1 + bins_;
      uint16_t* h3 = h2 + bins_;
      int x = 0;
      for (; x + 4 <= len; x += 4) {
        ++h0[p[x]];
        ++h1[p[x + 1]];
        ++h2[p[x + 2]];
        ++h3[p[x + 3]];
      }
      uint16_t* tail[3] = {h0, h1, h2};
      for (int k = 0; x < len; ++x, ++k) ++tail[k][p[x]];
      pending_ += per_table;
    }
  }

  // Flushes and hands over the totals.
  std::vector<uint64_t> take() {
    flush();
    return std::move(totals_);
  }

 private:
  void flush() {
    if (pending_ == 0) return;
    const size_t b = static_cast<size_t>(bins_);
    for (size_t i = 0; i < b; ++i) {
      totals_[i] += static_cast<uint64_t>(tables_[i]) + tables_[i + b] + tables_[i + 2 * b] + tables_[i + 3 * b];
      tables_[i] = tables_[i + b] = tables_[i + 2 * b] = tables_[i + 3 * b] = 0;
    }
    pending_ = 0;
  }

  int bins_;
  std::vector<uint16_t> tables_;
  std::vector<uint64_t> totals_;
  int pending_ = 0;  // the most increments any one table received since the last flush
};

inline void green_rule_row(const uint8_t* bgr, int n, uint8_t* mask) {
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= n; x += 16) {
    cv::v_uint8x16 b8, g8, r8;
    cv::v_load_deinterleave(bgr + 3 * x, b8, g8, r8);
    cv::v_store(mask + x, (g8 > r8) & (g8 > b8));
  }
#endif
  for (; x < n; ++x) mask[x] = (bgr[3 * x + 1] > bgr[3 * x + 2] && bgr[3 * x + 1] > bgr[3 * x]) ? 255 : 0;
}

// Row bands for the two cores. More bands than cores, so that when another process holds a
// core the thread that is running picks up the remaining bands instead of waiting.
constexpr int kStripes = 8;

}  // namespace

std::string to_string(RangeMode mode) { return mode == RangeMode::MinMax ? "minmax" : "clamp"; }

RangeMode range_mode_from_string(const std::string& text) {
  const std::string t = lower(text);
  if (t == "minmax" || t == "min-max" || t == "normalise" || t == "normalize") return RangeMode::MinMax;
  if (t == "clamp" || t == "saturate") return RangeMode::Clamp;
  throw Error("unknown range handling '" + text + "': use minmax or clamp");
}

ThresholdSpec parse_threshold(const std::string& text) {
  const std::string t = lower(text);
  ThresholdSpec spec;
  if (t == "otsu") return spec;
  if (t.rfind("fixed:", 0) == 0) {
    spec.kind = ThresholdKind::Fixed;
    spec.fixed_value = parse_int(t.substr(6), "the fixed threshold");
    require(spec.fixed_value >= 0 && spec.fixed_value <= 255,
            "fixed threshold " + std::to_string(spec.fixed_value) + " is outside 0..255");
    return spec;
  }
  if (t.rfind("local:", 0) == 0) {
    spec.kind = ThresholdKind::Local;
    std::string rest = t.substr(6);
    const size_t colon = rest.find(':');
    if (colon != std::string::npos) {
      try {
        spec.local_gain = std::stod(rest.substr(colon + 1));
      } catch (const std::exception&) {
        throw Error("cannot read the gain of '" + text + "': expected local:KxL:GAIN such as local:15x15:1.0");
      }
      rest = rest.substr(0, colon);
    }
    const size_t x = rest.find('x');
    require(x != std::string::npos, "threshold '" + text + "' needs a window: local:KxL such as local:15x15");
    spec.window_cols = parse_int(rest.substr(0, x), "the window width K");
    spec.window_rows = parse_int(rest.substr(x + 1), "the window height L");
    require(spec.window_cols >= 1 && spec.window_rows >= 1, "local window must be at least 1x1 pixels");
    require(spec.local_gain > 0, "local gain must be positive");
    return spec;
  }
  throw Error("unknown threshold '" + text + "': use otsu, fixed:T (T in 0..255) or local:KxL (window in pixels)");
}

std::string to_string(const ThresholdSpec& spec) {
  switch (spec.kind) {
    case ThresholdKind::Otsu:
      return "otsu";
    case ThresholdKind::Fixed:
      return "fixed:" + std::to_string(spec.fixed_value);
    case ThresholdKind::Local: {
      std::string s = "local:" + std::to_string(spec.window_cols) + "x" + std::to_string(spec.window_rows);
      if (spec.local_gain != 1.0) s += ":" + cv::format("%g", spec.local_gain);
      return s;
    }
  }
  return "otsu";
}

std::string to_string(Morphology m) {
  switch (m) {
    case Morphology::None:
      return "none";
    case Morphology::Open:
      return "open";
    case Morphology::Close:
      return "close";
    case Morphology::OpenClose:
      return "open-close";
  }
  return "none";
}

Morphology morphology_from_string(const std::string& text) {
  const std::string t = lower(text);
  if (t == "none" || t.empty()) return Morphology::None;
  if (t == "open") return Morphology::Open;
  if (t == "close") return Morphology::Close;
  if (t == "open-close" || t == "openclose" || t == "open+close") return Morphology::OpenClose;
  throw Error("unknown morphology '" + text + "': use none, open, close or open-close");
}

int otsu_threshold(const std::array<double, 256>& h) {
  // Same loop as OpenCV's getThreshVal_Otsu_8u so both pipelines pick the same threshold.
  double count = 0, mu = 0;
  for (int i = 0; i < 256; ++i) {
    count += h[i];
    mu += i * h[i];
  }
  if (count <= 0) return 0;
  const double scale = 1.0 / count;
  mu *= scale;
  double mu1 = 0, q1 = 0, max_sigma = 0;
  int best = 0;
  for (int i = 0; i < 256; ++i) {
    const double p_i = h[i] * scale;
    mu1 *= q1;
    q1 += p_i;
    const double q2 = 1.0 - q1;
    if (std::min(q1, q2) < FLT_EPSILON || std::max(q1, q2) > 1.0 - FLT_EPSILON) continue;
    mu1 = (mu1 + i * p_i) / q1;
    const double mu2 = (mu - q1 * mu1) / q2;
    const double sigma = q1 * q2 * (mu1 - mu2) * (mu1 - mu2);
    if (sigma > max_sigma) {
      max_sigma = sigma;
      best = i;
    }
  }
  return best;
}

cv::Mat statistical_filter(const cv::Mat& binary, int window_cols, int window_rows, double gain) {
  require(binary.type() == CV_8UC1, "statistical filter needs an 8-bit mask");
  require(window_cols >= 1 && window_rows >= 1, "statistical filter window must be at least 1x1");
  const double global_share = static_cast<double>(cv::countNonZero(binary)) / static_cast<double>(binary.total());
  cv::Mat share;
  // Mean of 0/1 over the window = n / (k*l) of eq. 19; borders replicate the edge pixels.
  cv::Mat ones;
  binary.convertTo(ones, CV_32F, 1.0 / 255.0);
  cv::boxFilter(ones, share, CV_32F, {window_cols, window_rows}, {-1, -1}, true, cv::BORDER_REPLICATE);
  cv::Mat out;
  cv::compare(share, gain * global_share, out, cv::CMP_GT);
  return out;
}

cv::Mat smooth_frame(const cv::Mat& bgr, double sigma_px) {
  require(!bgr.empty() && bgr.type() == CV_8UC3, "smoothing needs an 8-bit BGR image");
  if (!smooth_sigma_on_and_valid(sigma_px))
    throw Error("smoothing sigma must lie in (0, " + std::to_string(int(kMaxSmoothSigmaPx)) + "] pixels, got " +
                std::to_string(sigma_px));
  cv::Mat out;
  cv::GaussianBlur(bgr, out, cv::Size(0, 0), sigma_px, sigma_px, cv::BORDER_REFLECT_101);
  return out;
}

namespace {

// The pipeline on the frame after its pre-steps (light flattening, then smoothing), each pre-step
// a stage of its own in the timings.
template <typename Pipeline>
SegmentResult after_pre_steps(const cv::Mat& bgr, const SegmentOptions& options, Pipeline pipeline) {
  Stopwatch stage;
  cv::Mat frame = bgr;
  std::vector<StageTiming> pre;
  if (options.flatten_light_sigma_px > 0) {
    frame = flatten_light(frame, options.flatten_light_sigma_px);
    pre.push_back({"flatten light", stage.elapsed_ms()});
    stage.restart();
  }
  if (options.smooth_sigma_px > 0) {
    frame = smooth_frame(frame, options.smooth_sigma_px);
    pre.push_back({"smooth", stage.elapsed_ms()});
  }
  SegmentOptions rest = options;
  rest.flatten_light_sigma_px = 0;
  rest.smooth_sigma_px = 0;
  SegmentResult result = pipeline(frame, rest);
  for (const StageTiming& t : pre) result.total_ms += t.ms;
  result.timings.insert(result.timings.begin(), pre.begin(), pre.end());
  return result;
}

// True when a pre-step is on; throws for a sigma that is not a number of pixels. Messages are
// built only on failure: this runs on every frame of the live view.
bool check_pre_steps(const SegmentOptions& options) {
  if (!(std::isfinite(options.flatten_light_sigma_px) && options.flatten_light_sigma_px >= 0))
    throw Error("light flattening sigma must be 0 (off) or a positive number of pixels, got " +
                std::to_string(options.flatten_light_sigma_px));
  if (!smooth_sigma_off_or_valid(options.smooth_sigma_px))
    throw Error("smoothing sigma must be 0 (off) or a number of pixels up to " + std::to_string(int(kMaxSmoothSigmaPx)) +
                ", got " + std::to_string(options.smooth_sigma_px));
  return options.flatten_light_sigma_px > 0 || options.smooth_sigma_px > 0;
}

}  // namespace

SegmentResult segment_reference(const cv::Mat& bgr, const SegmentOptions& options) {
  check_input(bgr);
  if (check_pre_steps(options)) return after_pre_steps(bgr, options, segment_reference);
  SegmentResult result;
  Stopwatch total, stage;
  const Factor& f = options.factor;
  check_factor(f);
  if (f.kind == FactorKind::GreenDominant) {
    std::vector<cv::Mat> ch;
    cv::split(bgr, ch);
    cv::Mat g_r, g_b;
    cv::compare(ch[1], ch[2], g_r, cv::CMP_GT);
    cv::compare(ch[1], ch[0], g_b, cv::CMP_GT);
    cv::bitwise_and(g_r, g_b, result.mask);
    result.timings.push_back({"rule G>R and G>B", stage.elapsed_ms()});
    finish(result, options, stage, total);
    return result;
  }
  cv::Mat as_float, index;
  bgr.convertTo(as_float, CV_32F);
  result.timings.push_back({"convert to float", stage.elapsed_ms()});
  stage.restart();
  const cv::Matx14f weights(static_cast<float>(f.b), static_cast<float>(f.g), static_cast<float>(f.r),
                            static_cast<float>(f.offset));
  cv::transform(as_float, index, weights);
  cv::minMaxLoc(index, &result.index_min, &result.index_max);
  result.timings.push_back({"transform", stage.elapsed_ms()});
  stage.restart();
  if (options.range == RangeMode::MinMax)
    cv::normalize(index, result.index_image, 0, 255, cv::NORM_MINMAX, CV_8U);
  else
    index.convertTo(result.index_image, CV_8U);
  result.timings.push_back({options.range == RangeMode::MinMax ? "normalize" : "clamp", stage.elapsed_ms()});
  stage.restart();
  const bool fixed = options.threshold.kind == ThresholdKind::Fixed;
  result.threshold = static_cast<int>(cv::threshold(result.index_image, result.mask, fixed ? options.threshold.fixed_value : 0,
                                                    255, fixed ? cv::THRESH_BINARY : cv::THRESH_BINARY | cv::THRESH_OTSU));
  result.timings.push_back({fixed ? "threshold" : "otsu threshold", stage.elapsed_ms()});
  {
    cv::Mat hist;
    const int channels[] = {0};
    const int sizes[] = {256};
    const float range[] = {0, 256};
    const float* ranges[] = {range};
    cv::calcHist(&result.index_image, 1, channels, cv::Mat(), hist, 1, sizes, ranges);
    for (int i = 0; i < 256; ++i) result.histogram[i] = hist.at<float>(i);
  }
  stage.restart();
  finish(result, options, stage, total);
  return result;
}

SegmentResult segment_fast(const cv::Mat& bgr, const SegmentOptions& options) {
  check_input(bgr);
  if (check_pre_steps(options)) return after_pre_steps(bgr, options, segment_fast);
  const Factor& f = options.factor;
  check_factor(f);
  if (f.kind == FactorKind::Linear && !f.is_small_integer() && options.range == RangeMode::Clamp) {
    // Clamping is not scale-invariant, so rounded weights would change the answer: stay exact.
    return segment_reference(bgr, options);
  }
  SegmentResult result;
  Stopwatch total, stage;
  const int rows = bgr.rows, cols = bgr.cols;
  // nstripes for cv::parallel_for_; running the body in this thread when not parallel.
  const auto for_rows = [&options](const cv::Range& range, const std::function<void(const cv::Range&)>& body, int stripes) {
    if (options.parallel)
      cv::parallel_for_(range, body, stripes);
    else
      body(range);
  };
  result.mask.create(rows, cols, CV_8U);

  if (f.kind == FactorKind::GreenDominant) {
    for_rows(cv::Range(0, rows), [&](const cv::Range& r) {
      for (int y = r.start; y < r.end; ++y) green_rule_row(bgr.ptr<uint8_t>(y), cols, result.mask.ptr<uint8_t>(y));
    }, kStripes);
    result.timings.push_back({"rule G>R and G>B", stage.elapsed_ms()});
    finish(result, options, stage, total);
    return result;
  }

  const IntWeights w = integer_weights(f, result.quantised_weights);
  result.fast_weights_rgb = {w.r, w.g, w.b};
  const kernels::Isa isa = kernels::pick_isa(w, options.allow_avx2);
  result.kernels = kernels::to_string(isa);
  const int bins = w.hi - w.lo + 1;  // biased index values 0 .. hi - lo, at most 32641

  // Pass 1: biased index per pixel into a row buffer, then one histogram over those values.
  // The histogram gives min and max (first and last non-empty bins) for free.
  // Small frames use fewer bands: each band clears and sums its own histogram (up to 32641 bins).
  const int64_t pixels = int64_t{rows} * cols;
  const int stripes = static_cast<int>(std::clamp<int64_t>(pixels / 65536, 1, kStripes));
  std::vector<std::vector<uint64_t>> partial(stripes);
  std::vector<int> stripe_min(stripes, INT32_MAX), stripe_max(stripes, INT32_MIN);
  const int hist_step = std::max(1, options.histogram_row_step);
  for_rows(cv::Range(0, stripes), [&](const cv::Range& r) {
    for (int s = r.start; s < r.end; ++s) {
      const int y0 = static_cast<int>(int64_t{rows} * s / stripes);
      const int y1 = static_cast<int>(int64_t{rows} * (s + 1) / stripes);
      if (y0 == y1) continue;
      SplitHistogram hist(bins);
      std::vector<uint16_t> row(cols);
      for (int y = y0; y < y1; ++y) {
        kernels::index_row(bgr.ptr<uint8_t>(y), cols, w, row.data(), isa);
        if (y % hist_step != 0) {  // outside the histogram sample: only the exact range
          const auto [lo, hi] = std::minmax_element(row.begin(), row.end());
          stripe_min[s] = std::min<int>(stripe_min[s], *lo);
          stripe_max[s] = std::max<int>(stripe_max[s], *hi);
          continue;
        }
        hist.add(row.data(), cols);
      }
      partial[s] = hist.take();
    }
  }, stripes);
  std::vector<uint64_t> raw(bins, 0);
  for (const auto& p : partial)
    for (size_t i = 0; i < p.size(); ++i) raw[i] += p[i];
  // Row 0 is always in the histogram sample, so at least one bin is filled.
  int first = 0, last = bins - 1;
  while (first < last && raw[first] == 0) ++first;
  while (last > first && raw[last] == 0) --last;
  for (int k = 0; k < stripes; ++k) {
    if (stripe_min[k] != INT32_MAX) first = std::min(first, stripe_min[k]);
    if (stripe_max[k] != INT32_MIN) last = std::max(last, stripe_max[k]);
  }
  result.timings.push_back({"index+histogram", stage.elapsed_ms()});
  stage.restart();

  // Map every index value present to its 8-bit value with the reference's own OpenCV calls
  // (cv::normalize / convertTo on a float table of the values), so the rounding, FMA or not,
  // is theirs bit for bit. The float value of a raw index v is what cv::transform computes:
  // v exactly (integer weights, |v| <= 32640) plus the offset, rounded once to float. An image
  // shorter than any SIMD vector takes OpenCV's scalar path, so the table then has rows as
  // long as the image (a strided Mat) to take the same one.
  const float offset_f = result.quantised_weights ? 0.0f : static_cast<float>(f.offset);
  const auto as_float = [&](int biased) { return static_cast<float>(biased + w.lo) + offset_f; };
  const int values = last - first + 1;
  const int row_len = pixels < 64 ? static_cast<int>(pixels) : std::max(values, 64);
  const int table_rows = (values + row_len - 1) / row_len;
  cv::Mat storage(table_rows, row_len + 1, CV_32F, cv::Scalar(as_float(first)));
  cv::Mat table_f = storage.colRange(0, row_len), table_u8;
  for (int k = 0; k < values; ++k) table_f.at<float>(k / row_len, k % row_len) = as_float(first + k);
  if (options.range == RangeMode::MinMax)
    cv::normalize(table_f, table_u8, 0, 255, cv::NORM_MINMAX, CV_8U);
  else
    table_f.convertTo(table_u8, CV_8U);
  std::vector<uint8_t> to_u8(values);
  for (int k = 0; k < values; ++k) to_u8[k] = table_u8.at<uint8_t>(k / row_len, k % row_len);

  if (!result.quantised_weights) {
    result.index_min = as_float(first);
    result.index_max = as_float(last);
  } else {
    // Back in the factor's units (approximately: the weights were rounded).
    const double sum = std::abs(f.r) + std::abs(f.g) + std::abs(f.b);
    const int sum_int = std::abs(w.r) + std::abs(w.g) + std::abs(w.b);
    const double unit = std::isfinite(sum) ? sum / sum_int : 1.0;
    result.index_min = (first + w.lo) * unit + f.offset;
    result.index_max = (last + w.lo) * unit + f.offset;
  }
  for (int k = 0; k < values; ++k) result.histogram[to_u8[k]] += static_cast<double>(raw[first + k]);
  result.threshold =
      options.threshold.kind == ThresholdKind::Fixed ? options.threshold.fixed_value : otsu_threshold(result.histogram);
  // The 8-bit index is monotonic in the raw index, so "u8 > T" is "biased > cut" for one cut.
  int cut = first - 1;
  for (int k = 0; k < values; ++k) {
    require(k == 0 || to_u8[k] >= to_u8[k - 1], "internal error: the 8-bit index table is not monotonic");
    if (to_u8[k] <= result.threshold) cut = first + k;
  }
  result.timings.push_back({options.threshold.kind == ThresholdKind::Fixed ? "lut" : "otsu", stage.elapsed_ms()});
  stage.restart();

  // Pass 2: index again (cheaper than storing it) and compare.
  const auto cut16 = static_cast<int16_t>(cut);  // -1 .. 32640
  for_rows(cv::Range(0, rows), [&](const cv::Range& r) {
    for (int y = r.start; y < r.end; ++y) kernels::threshold_row(bgr.ptr<uint8_t>(y), cols, w, cut16, result.mask.ptr<uint8_t>(y), isa);
  }, kStripes);
  result.timings.push_back({"threshold", stage.elapsed_ms()});

  if (options.want_index_image) {
    stage.restart();
    result.index_image.create(rows, cols, CV_8U);
    std::vector<uint16_t> row(cols);
    for (int y = 0; y < rows; ++y) {
      kernels::index_row(bgr.ptr<uint8_t>(y), cols, w, row.data(), isa);
      uint8_t* out = result.index_image.ptr<uint8_t>(y);
      for (int x = 0; x < cols; ++x) out[x] = to_u8[row[x] - first];
    }
    result.timings.push_back({"index image", stage.elapsed_ms()});
  }
  stage.restart();
  int64_t class_pixels = -1;
  if (hist_step == 1) {
    class_pixels = 0;
    for (int u = cut + 1; u <= last; ++u) class_pixels += static_cast<int64_t>(raw[u]);
  }
  finish(result, options, stage, total, class_pixels);
  return result;
}

}  // namespace furrow::seg
