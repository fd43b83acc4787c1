// RANSAC over point matches with the adaptive iteration count of the binocular-navigation paper
// (Zhu et al., eq. 21-22): k = log(1 - p) / log(1 - w^n), recomputed whenever a sample raises the
// inlier ratio w. Models: homography (4-point DLT), fundamental matrix (normalised 8-point) and
// the rectified-pair row constraint; OpenCV's USAC MAGSAC++ alongside for comparison.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::features {

enum class RansacMode { Adaptive, Fixed, Magsac };
enum class RansacModel { Homography, Fundamental, Rectified };
RansacModel ransac_model_from_name(const std::string& name);  // homography | fundamental | rectified
std::string to_string(RansacModel model);

struct RansacOptions {
  RansacMode mode = RansacMode::Adaptive;
  RansacModel model = RansacModel::Homography;
  int fixed_iterations = 1000;   // RansacMode::Fixed: exactly this many samples
  double confidence = 0.99;      // p of eq. 21: probability that one sample is all inliers
  double threshold_px = 2.0;     // homography: transfer error; fundamental: Sampson distance
  int max_iterations = 100000;   // cap on the adaptive count
  uint64_t seed = 1;             // the sampler is seeded: same input, same answer
  // Rectified model: |y_l - y_r - row_offset| <= row_tolerance_px and 0 < x_l - x_r <= max_disparity_px,
  // where max_disparity_px = f * b / Z_min (0: no upper bound). The model is the residual row
  // offset of the rectification (one-point samples), itself within +-row_tolerance_px.
  double row_tolerance_px = 2.0;
  double max_disparity_px = 0;
  bool refine = true;            // re-fit each new best on its inliers (LO-RANSAC) and the final model
  bool trace = false;            // fill RansacReport::trace (one entry per sample; not for MAGSAC)
};

// One sample of the loop, for the iteration/inlier plot: the best model's inlier count so far
// and the iteration count eq. 22 predicts at that inlier ratio (the loop's current target).
struct RansacTraceEntry {
  int best_inliers = 0;
  long long needed_iterations = 0;
};

struct RansacReport {
  bool success = false;
  cv::Matx33d model = cv::Matx33d::eye();  // right_from_left homography, or F (x_r^T F x_l = 0)
  double row_offset_px = 0;                // rectified model
  std::vector<uint8_t> inliers;            // one per match, 1 = inlier
  int inlier_count = 0;
  double inlier_ratio = 0;                 // final, after refinement
  int sample_size = 0;                     // n of eq. 21-22: 4, 8 or 1
  int iterations = 0;                      // samples drawn; -1 when OpenCV (MAGSAC) does not say
  int best_found_at = 0;                   // iteration of the best sample
  double sampled_inlier_ratio = 0;         // w of the best (locally re-fitted) sample: what stopped the loop
  long long predicted_iterations = 0;      // eq. 22 at the final inlier ratio
  double ms = 0;
  std::vector<RansacTraceEntry> trace;     // RansacOptions::trace: entry k after sample k + 1
};

// Eq. 22 rounded up: samples needed so that with probability p one is all inliers, at inlier
// ratio w and sample size n; 1 when w = 1, `cap` when w = 0.
long long ransac_iterations_needed(double inlier_ratio, int sample_size, double confidence, long long cap);

// left[i] matches right[i]. Throws furrow::Error on mismatched sizes or non-finite points.
RansacReport ransac(const std::vector<cv::Point2d>& left, const std::vector<cv::Point2d>& right,
                    const RansacOptions& options);

}  // namespace furrow::features
