// RANSAC loop and the three minimal solvers. The loop counts every drawn sample; degenerate
// samples (three collinear points of a homography sample) are redrawn without counting.
#include "core/features/ransac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <opencv2/calib3d.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::features {
namespace {

// Hartley normalisation: centroid to the origin, mean distance sqrt(2).
cv::Matx33d normaliser(const std::vector<cv::Point2d>& p, const std::vector<int>& idx) {
  double cx = 0, cy = 0;
  for (int i : idx) {
    cx += p[i].x;
    cy += p[i].y;
  }
  cx /= static_cast<double>(idx.size());
  cy /= static_cast<double>(idx.size());
  double d = 0;
  for (int i : idx) d += std::hypot(p[i].x - cx, p[i].y - cy);
  d /= static_cast<double>(idx.size());
  const double s = d > 1e-12 ? std::sqrt(2.0) / d : 1.0;
  return {s, 0, -s * cx, 0, s, -s * cy, 0, 0, 1};
}

cv::Point2d apply(const cv::Matx33d& T, const cv::Point2d& p) {
  const double w = T(2, 0) * p.x + T(2, 1) * p.y + T(2, 2);
  return {(T(0, 0) * p.x + T(0, 1) * p.y + T(0, 2)) / w, (T(1, 0) * p.x + T(1, 1) * p.y + T(1, 2)) / w};
}

bool fit_homography(const std::vector<cv::Point2d>& l, const std::vector<cv::Point2d>& r, const std::vector<int>& idx,
                    cv::Matx33d& H) {
  const cv::Matx33d Tl = normaliser(l, idx), Tr = normaliser(r, idx);
  cv::Mat A(static_cast<int>(2 * idx.size()), 9, CV_64F, cv::Scalar(0));
  for (size_t k = 0; k < idx.size(); ++k) {
    const cv::Point2d a = apply(Tl, l[idx[k]]), b = apply(Tr, r[idx[k]]);
    double* r0 = A.ptr<double>(static_cast<int>(2 * k));
    double* r1 = A.ptr<double>(static_cast<int>(2 * k + 1));
    r0[0] = -a.x, r0[1] = -a.y, r0[2] = -1, r0[6] = b.x * a.x, r0[7] = b.x * a.y, r0[8] = b.x;
    r1[3] = -a.x, r1[4] = -a.y, r1[5] = -1, r1[6] = b.y * a.x, r1[7] = b.y * a.y, r1[8] = b.y;
  }
  cv::Mat h;
  cv::SVD::solveZ(A, h);
  if (h.empty()) return false;
  const cv::Matx33d Hn(h.ptr<double>());
  H = Tr.inv() * Hn * Tl;
  if (std::abs(H(2, 2)) < 1e-15) return false;
  H *= 1.0 / H(2, 2);
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(H.val[i])) return false;
  return true;
}

bool fit_fundamental(const std::vector<cv::Point2d>& l, const std::vector<cv::Point2d>& r, const std::vector<int>& idx,
                     cv::Matx33d& F) {
  const cv::Matx33d Tl = normaliser(l, idx), Tr = normaliser(r, idx);
  cv::Mat A(static_cast<int>(idx.size()), 9, CV_64F);
  for (size_t k = 0; k < idx.size(); ++k) {
    const cv::Point2d a = apply(Tl, l[idx[k]]), b = apply(Tr, r[idx[k]]);
    double* row = A.ptr<double>(static_cast<int>(k));
    const double v[9] = {b.x * a.x, b.x * a.y, b.x, b.y * a.x, b.y * a.y, b.y, a.x, a.y, 1};
    std::copy(v, v + 9, row);
  }
  cv::Mat f;
  cv::SVD::solveZ(A, f);
  if (f.empty()) return false;
  // Rank 2: drop the smallest singular value.
  cv::Matx33d Fn(f.ptr<double>());
  cv::Mat w, u, vt;
  cv::SVD::compute(cv::Mat(Fn), w, u, vt);
  const cv::Matx33d W(w.at<double>(0), 0, 0, 0, w.at<double>(1), 0, 0, 0, 0);
  Fn = cv::Matx33d(u) * W * cv::Matx33d(vt);
  F = Tr.t() * Fn * Tl;
  const double norm = cv::norm(F);
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  F *= 1.0 / norm;
  return true;
}

double transfer_error2(const cv::Matx33d& H, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Point2d p = apply(H, a);
  const double dx = p.x - b.x, dy = p.y - b.y;
  return std::isfinite(dx) && std::isfinite(dy) ? dx * dx + dy * dy : std::numeric_limits<double>::infinity();
}

double sampson2(const cv::Matx33d& F, const cv::Point2d& a, const cv::Point2d& b) {
  const cv::Vec3d xl(a.x, a.y, 1), xr(b.x, b.y, 1);
  const cv::Vec3d Fx = F * xl, Ftx = F.t() * xr;
  const double e = xr.dot(Fx);
  const double d = Fx[0] * Fx[0] + Fx[1] * Fx[1] + Ftx[0] * Ftx[0] + Ftx[1] * Ftx[1];
  return d > 0 ? e * e / d : std::numeric_limits<double>::infinity();
}

bool collinear(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c) {
  return std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) < 1e-6 * (1 + cv::norm(b - a) * cv::norm(c - a));
}

struct Problem {
  const std::vector<cv::Point2d>& l;
  const std::vector<cv::Point2d>& r;
  const RansacOptions& o;

  int sample_size() const {
    return o.model == RansacModel::Homography ? 4 : o.model == RansacModel::Fundamental ? 8 : 1;
  }
  bool degenerate(const std::vector<int>& s) const {
    if (o.model != RansacModel::Homography) return false;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        for (int c = b + 1; c < 4; ++c)
          if (collinear(l[s[a]], l[s[b]], l[s[c]]) || collinear(r[s[a]], r[s[b]], r[s[c]])) return true;
    return false;
  }
  bool disparity_ok(int i) const {
    const double d = l[i].x - r[i].x;
    return d > 0 && (o.max_disparity_px <= 0 || d <= o.max_disparity_px);
  }
  bool fit(const std::vector<int>& idx, cv::Matx33d& M, double& offset) const {
    switch (o.model) {
      case RansacModel::Homography: return fit_homography(l, r, idx, M);
      case RansacModel::Fundamental: return fit_fundamental(l, r, idx, M);
      case RansacModel::Rectified: {
        std::vector<double> dy;
        for (int i : idx)
          if (disparity_ok(i)) dy.push_back(r[i].y - l[i].y);
        if (dy.empty()) return false;
        std::nth_element(dy.begin(), dy.begin() + static_cast<long>(dy.size() / 2), dy.end());
        offset = dy[dy.size() / 2];
        return std::abs(offset) <= o.row_tolerance_px;
      }
    }
    return false;
  }
  bool inlier(int i, const cv::Matx33d& M, double offset) const {
    const double t2 = o.threshold_px * o.threshold_px;
    switch (o.model) {
      case RansacModel::Homography: return transfer_error2(M, l[i], r[i]) <= t2;
      case RansacModel::Fundamental: return sampson2(M, l[i], r[i]) <= t2;
      case RansacModel::Rectified:
        return std::abs(r[i].y - l[i].y - offset) <= o.row_tolerance_px && disparity_ok(i);
    }
    return false;
  }
  int classify(const cv::Matx33d& M, double offset, std::vector<uint8_t>* mask) const {
    int count = 0;
    for (int i = 0; i < static_cast<int>(l.size()); ++i) {
      const bool in = inlier(i, M, offset);
      count += in;
      if (mask) (*mask)[static_cast<size_t>(i)] = in;
    }
    return count;
  }
};

RansacReport run_magsac(const std::vector<cv::Point2d>& l, const std::vector<cv::Point2d>& r, const RansacOptions& o) {
  require(o.model != RansacModel::Rectified,
          "RANSAC: OpenCV's MAGSAC has no rectified-row model; use --ransac adaptive or fixed:N with it");
  RansacReport rep;
  rep.sample_size = o.model == RansacModel::Homography ? 4 : 8;
  rep.iterations = -1;
  rep.inliers.assign(l.size(), 0);
  if (static_cast<int>(l.size()) < rep.sample_size) return rep;
  std::vector<cv::Point2f> lf(l.begin(), l.end()), rf(r.begin(), r.end());
  cv::Mat mask, M;
  if (o.model == RansacModel::Homography)
    M = cv::findHomography(lf, rf, cv::USAC_MAGSAC, o.threshold_px, mask, o.max_iterations, o.confidence);
  else
    M = cv::findFundamentalMat(lf, rf, cv::USAC_MAGSAC, o.threshold_px, o.confidence, o.max_iterations, mask);
  if (M.empty() || M.rows != 3 || M.cols != 3) return rep;
  M.convertTo(M, CV_64F);
  rep.model = cv::Matx33d(M.ptr<double>());
  for (int i = 0; i < mask.rows * mask.cols; ++i) rep.inliers[static_cast<size_t>(i)] = mask.ptr<uchar>()[i] ? 1 : 0;
  rep.success = true;
  return rep;
}

}  // namespace

RansacModel ransac_model_from_name(const std::string& name) {
  if (name == "homography") return RansacModel::Homography;
  if (name == "fundamental") return RansacModel::Fundamental;
  if (name == "rectified") return RansacModel::Rectified;
  throw Error("unknown model '" + name + "' (use homography, fundamental or rectified)");
}

std::string to_string(RansacModel model) {
  switch (model) {
    case RansacModel::Homography: return "homography";
    case RansacModel::Fundamental: return "fundamental";
    case RansacModel::Rectified: return "rectified";
  }
  return "homography";
}

long long ransac_iterations_needed(double w, int n, double p, long long cap) {
  if (w >= 1) return 1;
  const double wn = std::pow(w, n);
  if (!(wn > 0)) return cap;
  const double k = std::log(1 - p) / std::log1p(-wn);
  if (!std::isfinite(k) || k >= static_cast<double>(cap)) return cap;
  return std::max<long long>(1, static_cast<long long>(std::ceil(k)));
}

RansacReport ransac(const std::vector<cv::Point2d>& l, const std::vector<cv::Point2d>& r, const RansacOptions& o) {
  require(l.size() == r.size(), "RANSAC: left and right point lists differ in length");
  require(o.confidence > 0 && o.confidence < 1, "RANSAC: confidence must be in (0, 1)");
  require(std::isfinite(o.threshold_px) && o.threshold_px > 0, "RANSAC: the threshold must be > 0 pixels");
  require(o.max_iterations >= 1 && o.fixed_iterations >= 1, "RANSAC: iteration counts must be >= 1");
  require(std::isfinite(o.row_tolerance_px) && o.row_tolerance_px > 0 && std::isfinite(o.max_disparity_px),
          "RANSAC: the row tolerance must be > 0 and the disparity bound finite");
  for (size_t i = 0; i < l.size(); ++i)
    require(std::isfinite(l[i].x) && std::isfinite(l[i].y) && std::isfinite(r[i].x) && std::isfinite(r[i].y),
            "RANSAC: match " + std::to_string(i) + " has a non-finite coordinate");
  Stopwatch clock;
  const Problem problem{l, r, o};
  const int N = static_cast<int>(l.size());
  const int n = problem.sample_size();
  RansacReport rep;
  if (o.mode == RansacMode::Magsac) {
    rep = run_magsac(l, r, o);
  } else {
    rep.sample_size = n;
    rep.inliers.assign(l.size(), 0);
    if (N >= n) {
      std::mt19937_64 rng(o.seed);
      std::uniform_int_distribution<int> pick(0, N - 1);
      long long needed = o.mode == RansacMode::Fixed ? o.fixed_iterations : o.max_iterations;
      int best = -1;
      double best_offset = 0;
      cv::Matx33d best_model = cv::Matx33d::eye();
      std::vector<int> sample(static_cast<size_t>(n));
      int it = 0;
      while (it < needed) {
        bool drawn = false;
        for (int attempt = 0; attempt < 100 && !drawn; ++attempt) {
          for (int k = 0; k < n; ++k) {
            int v;
            do v = pick(rng);
            while (std::find(sample.begin(), sample.begin() + k, v) != sample.begin() + k);
            sample[static_cast<size_t>(k)] = v;
          }
          drawn = !problem.degenerate(sample);
        }
        ++it;
        cv::Matx33d M;
        double offset = 0;
        if (!drawn || !problem.fit(sample, M, offset)) {
          if (o.trace)
            rep.trace.push_back({std::max(best, 0), ransac_iterations_needed(static_cast<double>(std::max(best, 0)) / N, n,
                                                                             o.confidence, o.max_iterations)});
          continue;
        }
        int count = problem.classify(M, offset, nullptr);
        if (count > best) {
          // Local optimisation (Chum et al. 2003): re-fit the new best on its inliers, so the
          // inlier ratio that drives eq. 22 is not held down by the noise of a minimal sample.
          if (o.refine && count > n) {
            std::vector<uint8_t> mask(l.size(), 0);
            problem.classify(M, offset, &mask);
            std::vector<int> in;
            for (int i = 0; i < N; ++i)
              if (mask[static_cast<size_t>(i)]) in.push_back(i);
            cv::Matx33d M2;
            double offset2 = 0;
            if (problem.fit(in, M2, offset2)) {
              const int count2 = problem.classify(M2, offset2, nullptr);
              if (count2 > count) {
                count = count2;
                M = M2;
                offset = offset2;
              }
            }
          }
          best = count;
          best_model = M;
          best_offset = offset;
          rep.best_found_at = it;
          if (o.mode == RansacMode::Adaptive)
            needed = ransac_iterations_needed(static_cast<double>(count) / N, n, o.confidence, o.max_iterations);
        }
        if (o.trace)
          rep.trace.push_back({std::max(best, 0), ransac_iterations_needed(static_cast<double>(std::max(best, 0)) / N, n,
                                                                           o.confidence, o.max_iterations)});
      }
      rep.iterations = it;
      if (best >= n) {
        rep.sampled_inlier_ratio = static_cast<double>(best) / N;
        rep.model = best_model;
        rep.row_offset_px = best_offset;
        problem.classify(best_model, best_offset, &rep.inliers);
        if (o.refine) {
          std::vector<int> in;
          for (int i = 0; i < N; ++i)
            if (rep.inliers[static_cast<size_t>(i)]) in.push_back(i);
          cv::Matx33d M;
          double offset = 0;
          std::vector<uint8_t> mask(l.size(), 0);
          if (problem.fit(in, M, offset) && problem.classify(M, offset, &mask) >= best) {
            rep.model = M;
            rep.row_offset_px = offset;
            rep.inliers.swap(mask);
          }
        }
        rep.success = true;
      }
    }
  }
  rep.inlier_count = static_cast<int>(std::count(rep.inliers.begin(), rep.inliers.end(), 1));
  rep.inlier_ratio = N > 0 ? static_cast<double>(rep.inlier_count) / N : 0.0;
  rep.predicted_iterations = rep.success ? ransac_iterations_needed(rep.inlier_ratio, rep.sample_size, o.confidence, o.max_iterations) : 0;
  rep.ms = clock.elapsed_ms();
  return rep;
}

}  // namespace furrow::features
