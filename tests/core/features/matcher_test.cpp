// Matching on an image against itself and a shifted copy: every keypoint finds its own twin, and
// Laplacian gating never pairs blobs of opposite polarity.
#include <gtest/gtest.h>

#include "core/features/detector.h"
#include "core/features/matcher.h"
#include "core/features/synthetic_texture.h"
#include "core/util/error.h"

namespace furrow::features {
namespace {

TEST(Matcher, SelfMatchesAreIdentityForEveryMatcher) {
  const cv::Mat img = make_textured_image({320, 240}, 31);
  for (const DetectorKind kind : {DetectorKind::Surf, DetectorKind::Sift, DetectorKind::Orb, DetectorKind::Akaze}) {
    DetectorOptions d;
    d.kind = kind;
    const FeatureSet f = detect_features(img, d);
    ASSERT_GT(f.keypoints.size(), 30u) << to_string(kind);
    MatchOptions o;
    o.ratio = 1.0;  // identical descriptors can tie only with duplicates
    o.cross_check = true;
    const MatchResult m = match_features(f, f, o);
    int identity = 0;
    for (const Match& x : m.matches) identity += x.left == x.right;
    EXPECT_GE(identity, static_cast<int>(0.95 * f.keypoints.size())) << to_string(kind);
  }
}

TEST(Matcher, GatingAndRatioOnAShiftedPair) {
  const cv::Mat img = make_textured_image({360, 260}, 32);
  const cv::Mat left = img(cv::Rect(0, 0, 320, 240)).clone(), right = img(cv::Rect(17, 9, 320, 240)).clone();
  DetectorOptions d;
  const FeatureSet a = detect_features(left, d), b = detect_features(right, d);
  for (const MatcherKind mk : {MatcherKind::BruteForce, MatcherKind::Flann}) {
    MatchOptions o;
    o.matcher = mk;
    const MatchResult m = match_features(a, b, o);
    ASSERT_GT(m.matches.size(), 50u);
    int correct = 0;
    for (const Match& x : m.matches) {
      EXPECT_EQ(a.keypoints[x.left].laplacian, b.keypoints[x.right].laplacian);
      const Keypoint &p = a.keypoints[x.left], &q = b.keypoints[x.right];
      correct += std::hypot(p.x - 17 - q.x, p.y - 9 - q.y) < 1.5;
    }
    EXPECT_GT(static_cast<double>(correct) / m.matches.size(), 0.9);
  }
  FeatureSet orb = detect_features(left, {DetectorKind::Orb});
  EXPECT_THROW(match_features(a, orb, {}), Error);
}

}  // namespace
}  // namespace furrow::features
