// Fisher discriminant, integer rounding and the +-1 search of the factor auto-tune.
#include "core/seg/tune.h"

#include <algorithm>
#include <cmath>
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

}  // namespace

Metrics score_factor(const Factor& factor, const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                     const SegmentOptions& base) {
  SegmentOptions o = base;
  o.factor = factor;
  Confusion total;
  for (size_t i = 0; i < images.size(); ++i) total += confusion(segment_fast(images[i], o).mask, class_masks[i]);
  return metrics_from(total);
}

TuneResult tune_factor(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& class_masks,
                       const TuneOptions& options, const Progress& progress) {
  require(!images.empty(), "auto-tune needs at least one image with a ground-truth mask");
  require(images.size() == class_masks.size(), "auto-tune got " + std::to_string(images.size()) + " images but " +
                                                   std::to_string(class_masks.size()) + " masks");
  Stopwatch watch;
  TuneResult result;
  result.images = static_cast<int>(images.size());

  // Class statistics over sampled pixels.
  Eigen::Vector3d sum[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Matrix3d outer[2] = {Eigen::Matrix3d::Zero(), Eigen::Matrix3d::Zero()};
  double count[2] = {0, 0};
  const int step = std::max(1, options.sample_stride_px);
  for (size_t i = 0; i < images.size(); ++i) {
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
  Eigen::Vector3d w = within.ldlt().solve(mean[1] - mean[0]);
  w.normalize();
  result.fisher_r = w(0);
  result.fisher_g = w(1);
  result.fisher_b = w(2);
  progress.report(0.1, "fisher");

  // Integer candidates along the Fisher direction, scored by the real pipeline.
  std::set<std::tuple<int, int, int>> seen;
  FactorScore best;
  best.metrics.iou = -1;
  auto consider = [&](int r, int g, int b) {
    if ((r == 0 && g == 0 && b == 0) || std::abs(r) + std::abs(g) + std::abs(b) > 128) return;
    if (!seen.insert({r, g, b}).second) return;
    progress.check();
    const Factor f = integer_factor(r, g, b);
    const Metrics m = score_factor(f, images, class_masks, options.base);
    if (m.iou > best.metrics.iou) best = {f.name, f, m, true};
  };
  const double wmax = w.cwiseAbs().maxCoeff();
  for (int k = 1; k <= options.max_integer_weight; ++k) {
    const double s = k / wmax;
    consider(static_cast<int>(std::lround(w(0) * s)), static_cast<int>(std::lround(w(1) * s)),
             static_cast<int>(std::lround(w(2) * s)));
  }
  progress.report(0.4, "integer weights");
  for (int round = 0; round < options.search_rounds; ++round) {
    const Factor centre = best.factor;
    const double before = best.metrics.iou;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dg = -1; dg <= 1; ++dg)
        for (int db = -1; db <= 1; ++db)
          consider(static_cast<int>(centre.r) + dr, static_cast<int>(centre.g) + dg, static_cast<int>(centre.b) + db);
    progress.report(0.4 + 0.4 * (round + 1) / std::max(1, options.search_rounds), "neighbourhood search");
    if (best.metrics.iou <= before) break;
  }
  result.tuned = best;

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
