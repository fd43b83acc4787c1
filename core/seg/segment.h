// Segmentation of one BGR frame into a class mask (255 = road or plant): colour index, range
// handling, threshold and morphology. Two implementations with one contract:
//  - segment_reference(): the straightforward OpenCV pipeline (float image, cv::transform,
//    cv::normalize, cv::threshold), the yardstick;
//  - segment_fast(): integer index, one histogram pass (min/max come from the histogram), Otsu
//    on the histogram and a compare pass, fused so no float image and no normalise pass exist.
//    It is what the live sliders call; it reports the histogram, threshold and stage timings.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/color_index.h"

namespace furrow::seg {

enum class RangeMode {
  MinMax,  // (v - min) / (max - min) * 255 per frame: the paper's eq. 7
  Clamp    // saturate v to 0..255: the paper's eq. 6
};
std::string to_string(RangeMode mode);       // "minmax" | "clamp"
RangeMode range_mode_from_string(const std::string& text);

enum class ThresholdKind {
  Otsu,   // maximum between-class variance on the 8-bit index (eq. 8-11)
  Fixed,  // index > fixed_value
  Local   // statistical filter of the binocular paper (eq. 19-20) on top of an Otsu mask
};

struct ThresholdSpec {
  ThresholdKind kind = ThresholdKind::Otsu;
  int fixed_value = 128;   // Fixed: pixels with 8-bit index > fixed_value are the class
  int window_cols = 15;    // Local: window width k in pixels (odd or even)
  int window_rows = 15;    // Local: window height l in pixels
  double local_gain = 1.0; // Local: keep a pixel when its window's white share > gain * global white share
};
// "otsu" | "fixed:T" (0..255) | "local:KxL" | "local:KxL:GAIN". Throws furrow::Error otherwise.
ThresholdSpec parse_threshold(const std::string& text);
std::string to_string(const ThresholdSpec& spec);

enum class Morphology { None, Open, Close, OpenClose };
std::string to_string(Morphology morphology);  // "none" | "open" | "close" | "open-close"
Morphology morphology_from_string(const std::string& text);

struct SegmentOptions {
  Factor factor = parse_factor("4B-3R-2G");  // colour index; the class is its high side
  RangeMode range = RangeMode::MinMax;       // how the index is brought to 0..255
  ThresholdSpec threshold;                   // how the 8-bit index becomes a mask
  Morphology morphology = Morphology::None;  // clean-up after thresholding
  int morph_kernel_px = 5;                   // side of the square structuring element
  double flatten_light_sigma_px = 0;         // > 0: flatten_light() the frame first (blur sigma, pixels),
                                             // so cast shadows do not move the index; 0: off
  double smooth_sigma_px = 0;                // > 0: Gaussian blur of the frame (sigma, pixels) after flattening,
                                             // before the index: sensor noise averaged out of the mixed pixels
                                             // at leaf edges (a linear index of a blurred frame is the blurred
                                             // index); 0: off. At most kMaxSmoothSigmaPx.
  bool want_index_image = false;             // fast path: also return the 8-bit index image (for display)
  bool parallel = true;                      // fast path: split rows over the cores (cv::parallel_for_)
  bool allow_avx2 = true;                    // fast path: AVX2 row kernels on CPUs that have them (the same
                                             // masks bit for bit; false: the portable SSE2/NEON kernels)
  int histogram_row_step = 1;                // fast path: histogram from every n-th row (min/max stay exact);
                                             // 1 = exact, the same threshold as the reference pipeline
};

// Smoothing beyond a few pixels blurs plants into soil; the tuner tries 0.5-1 px.
inline constexpr double kMaxSmoothSigmaPx = 10.0;
// A smoothing sigma that is on: finite, > 0 and at most kMaxSmoothSigmaPx (the one rule for the
// pipelines, the tuner and the preset reader).
inline bool smooth_sigma_on_and_valid(double sigma_px) {
  return sigma_px > 0 && sigma_px <= kMaxSmoothSigmaPx;  // false for NaN; inf fails the bound
}
// What SegmentOptions::smooth_sigma_px and a preset may hold: 0 (off) or a sigma that is on.
inline bool smooth_sigma_off_or_valid(double sigma_px) { return sigma_px == 0 || smooth_sigma_on_and_valid(sigma_px); }

struct StageTiming {
  std::string stage;  // e.g. "index+histogram", "otsu", "threshold", "morphology"
  double ms = 0;
};

struct SegmentResult {
  cv::Mat mask;                     // CV_8U, 255 = class, 0 = background, size of the input
  cv::Mat index_image;              // CV_8U 8-bit index (reference always, fast only on request)
  std::array<double, 256> histogram{};  // of the 8-bit index (empty for the G>R and G>B rule)
  int threshold = -1;               // on the 8-bit index: class = index > threshold (-1: rule)
  double index_min = 0, index_max = 0;  // raw index range in this frame, offset included (before range
                                        // handling; approximate when the fast path rounded the weights)
  double class_fraction = 0;        // share of mask pixels that are the class
  bool quantised_weights = false;   // fast path only: non-integer weights were rounded (see docs)
  std::array<int, 3> fast_weights_rgb{};  // fast path: the integer weights of R, G, B it used (the
                                          // factor itself, or the closest direction with sum |w| <= 128)
  std::string kernels;              // fast path with a colour index: the row kernels that ran,
                                    // "avx2" or "portable" (core/seg/index_kernels.h)
  std::vector<StageTiming> timings; // per stage, in order
  double total_ms = 0;
};

// The straightforward OpenCV pipeline. Input CV_8UC3 BGR. Both pipelines run flatten_light()
// first when options.flatten_light_sigma_px > 0 (stage "flatten light"), then smooth_frame()
// when options.smooth_sigma_px > 0 (stage "smooth").
SegmentResult segment_reference(const cv::Mat& bgr, const SegmentOptions& options);

// The fused fast path. For integer weights with sum |w| <= 128 (any offset) it gives the same
// mask, threshold, histogram and index image as segment_reference, bit for bit; other factors
// are rounded (min-max) or handed to the reference (clamp), see docs/segmentation.md. Input
// CV_8UC3 BGR. With options.parallel, rows are split over cv::parallel_for_, i.e. over
// cv::getNumThreads() threads; without it, it runs in the calling thread only.
SegmentResult segment_fast(const cv::Mat& bgr, const SegmentOptions& options);

// The frame blurred by a Gaussian of sigma_px (OpenCV's kernel size for it, edges reflected),
// 8-bit BGR as it came. Throws furrow::Error unless 0 < sigma_px <= kMaxSmoothSigmaPx.
cv::Mat smooth_frame(const cv::Mat& bgr, double sigma_px);

// Otsu's threshold on a 256-bin histogram, the same arithmetic as cv::threshold(THRESH_OTSU):
// class = value > returned threshold.
int otsu_threshold(const std::array<double, 256>& histogram);

// The statistical filter (binocular paper eq. 19-20, intent): out = 255 where the share of 255
// pixels in the k x l window around a pixel exceeds gain * (share of 255 pixels in the image).
cv::Mat statistical_filter(const cv::Mat& binary, int window_cols, int window_rows, double gain);

}  // namespace furrow::seg
