// Matching per Laplacian group: with gating on, the keypoints are split by sign and each group is
// matched on its own, which works for FLANN too (FLANN ignores match masks).
#include "core/features/matcher.h"

#include <algorithm>
#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::features {
namespace {

cv::Ptr<cv::DescriptorMatcher> make_matcher(MatcherKind kind, int norm) {
  if (kind == MatcherKind::BruteForce) return cv::makePtr<cv::BFMatcher>(norm, false);
  if (norm == cv::NORM_HAMMING) return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::LshIndexParams>(12, 20, 2));
  return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4), cv::makePtr<cv::flann::SearchParams>(64));
}

cv::Mat rows_of(const cv::Mat& m, const std::vector<int>& idx) {
  cv::Mat out(static_cast<int>(idx.size()), m.cols, m.type());
  for (size_t i = 0; i < idx.size(); ++i) m.row(idx[i]).copyTo(out.row(static_cast<int>(i)));
  return out;
}

}  // namespace

MatcherKind matcher_from_name(const std::string& name) {
  if (name == "bf" || name == "bruteforce") return MatcherKind::BruteForce;
  if (name == "flann") return MatcherKind::Flann;
  throw Error("unknown matcher '" + name + "' (use bf or flann)");
}

MatchResult match_features(const FeatureSet& left, const FeatureSet& right, const MatchOptions& o) {
  require(std::isfinite(o.ratio) && o.ratio > 0, "match: the ratio must be a number > 0");
  require(left.descriptors.rows == static_cast<int>(left.keypoints.size()) &&
              right.descriptors.rows == static_cast<int>(right.keypoints.size()),
          "match: each keypoint needs one descriptor row");
  MatchResult result;
  if (left.keypoints.empty() || right.keypoints.empty()) return result;
  require(left.descriptors.type() == right.descriptors.type() && left.descriptors.cols == right.descriptors.cols &&
              left.norm == right.norm,
          "match: the two images' descriptors differ (same detector and settings on both sides?)");
  Stopwatch clock;
  const int groups[3] = {-1, 0, 1};
  for (const int g : groups) {
    if (!o.laplacian_gating && g != 0) continue;  // one group holding everything
    std::vector<int> li, ri;
    for (int i = 0; i < static_cast<int>(left.keypoints.size()); ++i)
      if (!o.laplacian_gating || left.keypoints[i].laplacian == g) li.push_back(i);
    for (int i = 0; i < static_cast<int>(right.keypoints.size()); ++i)
      if (!o.laplacian_gating || right.keypoints[i].laplacian == g) ri.push_back(i);
    if (li.empty() || ri.empty()) continue;
    const cv::Mat ld = rows_of(left.descriptors, li), rd = rows_of(right.descriptors, ri);
    const int k = ri.size() >= 2 ? 2 : 1;
    std::vector<std::vector<cv::DMatch>> knn;
    make_matcher(o.matcher, left.norm)->knnMatch(ld, rd, knn, k);
    std::vector<int> reverse_best;
    if (o.cross_check) {
      std::vector<std::vector<cv::DMatch>> back;
      make_matcher(o.matcher, left.norm)->knnMatch(rd, ld, back, 1);
      reverse_best.assign(ri.size(), -1);
      for (const auto& b : back)
        if (!b.empty()) reverse_best[static_cast<size_t>(b[0].queryIdx)] = b[0].trainIdx;
    }
    for (const auto& m : knn) {
      if (m.empty()) continue;
      if (o.ratio < 1 && ri.size() >= 2) {
        // FLANN's LSH may return one neighbour only; without a second the test cannot pass.
        if (m.size() < 2 || !(m[0].distance < o.ratio * m[1].distance)) continue;
      }
      if (o.cross_check && reverse_best[static_cast<size_t>(m[0].trainIdx)] != m[0].queryIdx) continue;
      result.matches.push_back({li[static_cast<size_t>(m[0].queryIdx)], ri[static_cast<size_t>(m[0].trainIdx)], m[0].distance});
    }
  }
  std::sort(result.matches.begin(), result.matches.end(), [](const Match& a, const Match& b) { return a.left < b.left; });
  result.ms = clock.elapsed_ms();
  return result;
}

}  // namespace furrow::features
