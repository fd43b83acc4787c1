// Overlap errors by sampling both regions on a 1-pixel grid in the normalised frame; candidate
// pairs are pruned by centre distance and size ratio first (an overlap error below 0.4 needs the
// areas within a factor 0.6 of each other).
#include "core/features/evaluation.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "core/util/error.h"

namespace furrow::features {
namespace {

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& p) {
  const double w = H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2);
  return {(H(0, 0) * p.x + H(0, 1) * p.y + H(0, 2)) / w, (H(1, 0) * p.x + H(1, 1) * p.y + H(1, 2)) / w};
}

// Jacobian of the mapping H at p.
cv::Matx22d jacobian(const cv::Matx33d& H, const cv::Point2d& p) {
  const double w = H(2, 0) * p.x + H(2, 1) * p.y + H(2, 2);
  const cv::Point2d q = apply(H, p);
  return {(H(0, 0) - q.x * H(2, 0)) / w, (H(0, 1) - q.x * H(2, 1)) / w, (H(1, 0) - q.y * H(2, 0)) / w,
          (H(1, 1) - q.y * H(2, 1)) / w};
}

bool inside(const cv::Point2d& p, cv::Size s) { return p.x >= 0 && p.y >= 0 && p.x <= s.width - 1 && p.y <= s.height - 1; }

}  // namespace

double overlap_error(const cv::Point2d& c1, double r1, const cv::Point2d& c2, double r2,
                     const cv::Matx33d& H, double normalised_radius_px) {
  const cv::Matx33d Hinv = H.inv();
  const cv::Point2d c2_in_1 = apply(Hinv, c2);
  // Region 2 in image 1: {x : |J (x - c2_in_1)| <= r2} with J = dH at c2_in_1.
  const cv::Matx22d J = jacobian(H, c2_in_1);
  const double f = normalised_radius_px / r1;
  const double R1 = r1 * f;
  const double R2 = r2 * f;
  // Bounding box of region 2 in image 1 coordinates (about its centre, scaled): |x| <= R2 * ||J^-1 e||.
  const cv::Matx22d Ji = J.inv();
  const double ex = R2 * std::hypot(Ji(0, 0), Ji(0, 1)), ey = R2 * std::hypot(Ji(1, 0), Ji(1, 1));
  const cv::Point2d d = c2_in_1 - c1;  // centre offset, unscaled
  const double x0 = std::min(-R1, d.x - ex), x1 = std::max(R1, d.x + ex);
  const double y0 = std::min(-R1, d.y - ey), y1 = std::max(R1, d.y + ey);
  long long in1 = 0, in2 = 0, both = 0;
  const double step = std::max(1.0, std::max(x1 - x0, y1 - y0) / 150.0);
  for (double y = y0; y <= y1; y += step)
    for (double x = x0; x <= x1; x += step) {
      const bool a = x * x + y * y <= R1 * R1;
      const double u = x - d.x, v = y - d.y;
      const double pu = J(0, 0) * u + J(0, 1) * v, pv = J(1, 0) * u + J(1, 1) * v;
      const bool b = pu * pu + pv * pv <= R2 * R2;
      in1 += a;
      in2 += b;
      both += a && b;
    }
  const long long uni = in1 + in2 - both;
  return uni > 0 ? 1.0 - static_cast<double>(both) / static_cast<double>(uni) : 1.0;
}

RepeatabilityReport evaluate_homography_pair(const FeatureSet& first, const FeatureSet& second, const cv::Matx33d& H,
                                             cv::Size size1, cv::Size size2, const RepeatabilityOptions& o) {
  require(o.max_overlap_error > 0 && o.max_overlap_error < 1, "repeatability: overlap error bound must be in (0, 1)");
  const cv::Matx33d Hinv = H.inv();
  // As in Mikolajczyk's evaluation code, a keypoint counts only when its whole region lies inside
  // its own image and, mapped through H, inside the other one.
  auto region_inside = [&](const Keypoint& k, const cv::Matx33d& to_other, cv::Size own, cv::Size other) {
    const double r = o.region_scale * k.size;
    const cv::Point2d p(k.x, k.y);
    if (!inside(p + cv::Point2d(-r, -r), own) || !inside(p + cv::Point2d(r, r), own)) return false;
    const cv::Point2d q = apply(to_other, p);
    const double rq = r * std::sqrt(std::abs(cv::determinant(jacobian(to_other, p))));
    return inside(q + cv::Point2d(-rq, -rq), other) && inside(q + cv::Point2d(rq, rq), other);
  };
  std::vector<int> a_idx, b_idx;
  for (int i = 0; i < static_cast<int>(first.keypoints.size()); ++i)
    if (region_inside(first.keypoints[i], H, size1, size2)) a_idx.push_back(i);
  for (int i = 0; i < static_cast<int>(second.keypoints.size()); ++i)
    if (region_inside(second.keypoints[i], Hinv, size2, size1)) b_idx.push_back(i);
  RepeatabilityReport rep;
  rep.first_in_common = static_cast<int>(a_idx.size());
  rep.second_in_common = static_cast<int>(b_idx.size());
  const int denom = std::min(rep.first_in_common, rep.second_in_common);
  if (denom == 0) return rep;

  // Candidate pairs with their overlap errors.
  std::vector<std::tuple<double, int, int>> pairs;  // error, a, b
  std::vector<std::vector<std::pair<int, double>>> good_of_a(first.keypoints.size());
  for (int ia : a_idx) {
    const Keypoint& ka = first.keypoints[ia];
    const cv::Point2d pa(ka.x, ka.y), pa2 = apply(H, pa);
    const double scale = std::sqrt(std::abs(cv::determinant(jacobian(H, pa))));
    const double ra = o.region_scale * ka.size;
    for (int ib : b_idx) {
      const Keypoint& kb = second.keypoints[ib];
      const double rb = o.region_scale * kb.size;
      const double ratio = rb / (ra * scale);
      if (ratio < 0.7 || ratio > 1.0 / 0.7) continue;
      if (std::hypot(kb.x - pa2.x, kb.y - pa2.y) > ra * scale + rb) continue;
      const double e = overlap_error(pa, ra, {kb.x, kb.y}, rb, H, o.normalised_radius_px);
      if (e < o.max_overlap_error) {
        pairs.emplace_back(e, ia, ib);
        good_of_a[static_cast<size_t>(ia)].push_back({ib, e});
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<uint8_t> used_a(first.keypoints.size(), 0), used_b(second.keypoints.size(), 0);
  for (const auto& [e, ia, ib] : pairs) {
    if (used_a[static_cast<size_t>(ia)] || used_b[static_cast<size_t>(ib)]) continue;
    used_a[static_cast<size_t>(ia)] = used_b[static_cast<size_t>(ib)] = 1;
    ++rep.correspondences;
  }
  rep.repeatability = static_cast<double>(rep.correspondences) / denom;

  // Matching score: nearest neighbour in descriptor space among the second image's common keypoints.
  if (!first.descriptors.empty() && !second.descriptors.empty() && first.descriptors.type() == second.descriptors.type()) {
    cv::Mat da(static_cast<int>(a_idx.size()), first.descriptors.cols, first.descriptors.type());
    cv::Mat db(static_cast<int>(b_idx.size()), second.descriptors.cols, second.descriptors.type());
    for (size_t i = 0; i < a_idx.size(); ++i) first.descriptors.row(a_idx[i]).copyTo(da.row(static_cast<int>(i)));
    for (size_t i = 0; i < b_idx.size(); ++i) second.descriptors.row(b_idx[i]).copyTo(db.row(static_cast<int>(i)));
    std::vector<cv::DMatch> nn;
    cv::BFMatcher(first.norm).match(da, db, nn);
    for (const cv::DMatch& m : nn) {
      const int ia = a_idx[static_cast<size_t>(m.queryIdx)], best_b = b_idx[static_cast<size_t>(m.trainIdx)];
      for (const auto& [ib, e] : good_of_a[static_cast<size_t>(ia)])
        if (ib == best_b) {
          ++rep.correct_matches;
          break;
        }
    }
    rep.matching_score = static_cast<double>(rep.correct_matches) / denom;
  }
  return rep;
}

}  // namespace furrow::features
