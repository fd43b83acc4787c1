// Fisher discriminant (free or with weights summing to zero), integer rounding and the +-1
// search of the factor auto-tune; chromatic input.
#include "core/seg/tune.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>
#include <tuple>

#include <Eigen/Dense>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {
namespace {

Factor integer_factor(int r, int g, int b) {
  Factor f;
  f.r = r;
  f.g = g;
  f.b = b;
  f.name = factor_to_string(f);
  return f;
}

std::vector<int> all_or(const std::vector<int>& use, size_t n) {
  if (!use.empty()) return use;
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

void check_pairs(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks) {
  require(!images.empty(), "auto-tune needs at least one image with a ground-truth mask");
  require(images.size() == class_masks.size(), "auto-tune got " + std::to_string(images.size()) + " images but " +
                                                   std::to_string(class_masks.size()) + " masks");
}

// Rounds w * scale to integers; for the zero-sum family the rounding error is pushed into the
// component that moved least, so the sum stays exactly zero.
std::array<int, 3> round_weights(const Eigen::Vector3d& w, double scale, bool zero_sum) {
  std::array<int, 3> q{};
  std::array<double, 3> err{};
  for (int i = 0; i < 3; ++i) {
    q[i] = static_cast<int>(std::lround(w(i) * scale));
    err[i] = w(i) * scale - q[i];
  }
  if (zero_sum) {
    int sum = q[0] + q[1] + q[2];
    while (sum != 0) {
      // Move the component whose rounding error points most in the needed direction.
      const int dir = sum > 0 ? -1 : 1;
      int best = 0;
      for (int i = 1; i < 3; ++i)
        if (err[i] * dir > err[best] * dir) best = i;
      q[best] += dir;
      err[best] -= dir;
      sum += dir;
    }
  }
  return q;
}

}  // namespace

std::string to_string(WeightFamily family) { return family == WeightFamily::Integer ? "integer" : "zero-sum"; }

Confusion score_recipe(const SegmentOptions& options, const std::vector<cv::Mat>& images,
                       const std::vector<cv::Mat>& class_masks, const std::vector<int>& use) {
  Confusion total;
  for (int i : all_or(use, images.size())) total += confusion(segment_fast(images[i], options).mask, class_masks[i]);
  return total;
}

Metrics score_factor(const Factor& factor, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                     const SegmentOptions& base) {
  SegmentOptions o = base;
  o.factor = factor;
  return metrics_from(score_recipe(o, images, class_masks, {}));
}

cv::Vec3d fisher_direction(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                           const std::vector<int>& use, bool zero_sum, int sample_stride_px) {
  check_pairs(images, class_masks);
  Eigen::Vector3d sum[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Matrix3d outer[2] = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  double count[2] = {0, 0};
  const int step = std::max(1, sample_stride_px);
  for (int i : all_or(use, images.size())) {
    require(i >= 0 && static_cast<size_t>(i) < images.size(), "auto-tune: image index out of range");
    require(images[i].type() == CV_8UC3, "auto-tune images must be 8-bit BGR");
    require(images[i].size() == class_masks[i].size(), "image " + std::to_string(i) + " and its mask differ in size");
    for (int y = 0; y < images[i].rows; y += step) {
      const uint8_t* p = images[i].ptr<uint8_t>(y);
      const uint8_t* m = class_masks[i].ptr<uint8_t>(y);
      for (int x = 0; x < images[i].cols; x += step) {
        const int c = m[x] ? 1 : 0;
        const Eigen::Vector3d rgb(p[3 * x + 2], p[3 * x + 1], p[3 * x]);
        sum[c] += rgb;
        outer[c] += rgb * rgb.transpose();
        count[c] += 1;
      }
    }
  }
  require(count[0] > 10 && count[1] > 10, "the ground-truth masks hold (almost) only one class: check --positive");
  Eigen::Matrix3d within = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean[2];
  for (int c = 0; c < 2; ++c) {
    mean[c] = sum[c] / count[c];
    within += outer[c] / count[c] - mean[c] * mean[c].transpose();
  }
  within += 1e-6 * within.trace() * Eigen::Matrix3d::Identity();  // keeps a flat channel invertible
  const Eigen::Vector3d d = mean[1] - mean[0];
  Eigen::Vector3d w;
  if (zero_sum) {
    // w = P v with P spanning the plane w.(1,1,1) = 0: Fisher's criterion restricted to it.
    Eigen::Matrix<double, 3, 2> P;
    P << 1, 0, -1, 1, 0, -1;
    const Eigen::Vector2d v = (P.transpose() * within * P).ldlt().solve(P.transpose() * d);
    w = P * v;
  } else {
    w = within.ldlt().solve(d);
  }
  require(w.norm() > 0 && std::isfinite(w.norm()), "auto-tune: the two classes have the same mean colour");
  w.normalize();
  if (w.dot(d) < 0) w = -w;  // class on the high side
  return {w(0), w(1), w(2)};
}

Factor fit_integer_factor(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                          const std::vector<int>& use, WeightFamily family, const SegmentOptions& base,
                          const FitOptions& options, const Progress& progress) {
  const bool zero_sum = family == WeightFamily::ZeroSum;
  const cv::Vec3d dir = fisher_direction(images, class_masks, use, zero_sum, options.sample_stride_px);
  const Eigen::Vector3d w(dir[0], dir[1], dir[2]);
  const int bound = std::max(1, options.max_integer_weight);
  std::set<std::tuple<int, int, int>> seen;
  Factor best_factor;
  double best_iou = -1;
  SegmentOptions o = base;
  auto consider = [&](int r, int g, int b) {
    if (r == 0 && g == 0 && b == 0) return;
    if (std::max({std::abs(r), std::abs(g), std::abs(b)}) > bound || std::abs(r) + std::abs(g) + std::abs(b) > 128) return;
    if (zero_sum && r + g + b != 0) return;
    if (!seen.insert({r, g, b}).second) return;
    progress.check();
    o.factor = integer_factor(r, g, b);
    const double iou = metrics_from(score_recipe(o, images, class_masks, use)).iou;
    if (iou > best_iou) {
      best_iou = iou;
      best_factor = o.factor;
    }
  };
  const double wmax = w.cwiseAbs().maxCoeff();
  for (int k = 1; k <= bound; ++k) {
    const std::array<int, 3> q = round_weights(w, k / wmax, zero_sum);
    consider(q[0], q[1], q[2]);
  }
  require(best_iou >= 0, "auto-tune found no integer factor within the weight bound");
  for (int round = 0; round < options.search_rounds; ++round) {
    const Factor centre = best_factor;
    const double before = best_iou;
    const int cr = static_cast<int>(centre.r), cg = static_cast<int>(centre.g), cb = static_cast<int>(centre.b);
    for (int dr = -1; dr <= 1; ++dr)
      for (int dg = -1; dg <= 1; ++dg)
        for (int db = -1; db <= 1; ++db) consider(cr + dr, cg + dg, cb + db);
    if (best_iou <= before) break;
  }
  return best_factor;
}

cv::Mat chromatic_image(const cv::Mat& bgr) {
  require(!bgr.empty() && bgr.type() == CV_8UC3, "chromatic coordinates need an 8-bit BGR image");
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* p = bgr.ptr<uint8_t>(y);
    uint8_t* q = out.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const int s = p[3 * x] + p[3 * x + 1] + p[3 * x + 2];
      for (int k = 0; k < 3; ++k) q[3 * x + k] = s == 0 ? 85 : static_cast<uint8_t>((510 * p[3 * x + k] + s) / (2 * s));
    }
  }
  return out;
}

TuneResult tune_factor(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                       const TuneOptions& options, const Progress& progress) {
  check_pairs(images, class_masks);
  Stopwatch watch;
  TuneResult result;
  result.images = static_cast<int>(images.size());
  const cv::Vec3d w = fisher_direction(images, class_masks, {}, false, options.sample_stride_px);
  result.fisher_r = w[0];
  result.fisher_g = w[1];
  result.fisher_b = w[2];
  progress.report(0.1, "fisher");
  FitOptions fit;
  fit.sample_stride_px = options.sample_stride_px;
  fit.max_integer_weight = options.max_integer_weight;
  fit.search_rounds = options.search_rounds;
  const Factor tuned = fit_integer_factor(images, class_masks, {}, WeightFamily::Integer, options.base, fit, progress);
  result.tuned = {tuned.name, tuned, score_factor(tuned, images, class_masks, options.base), true};
  progress.report(0.8, "integer weights");
  for (const Factor& f : presets()) {
    progress.check();
    result.presets.push_back({f.name, f, score_factor(f, images, class_masks, options.base), false});
  }
  result.best = result.tuned;
  for (const FactorScore& p : result.presets)
    if (p.metrics.iou > result.best.metrics.iou) result.best = p;
  progress.report(1.0, "done");
  result.ms = watch.elapsed_ms();
  return result;
}

}  // namespace furrow::seg
