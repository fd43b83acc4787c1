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

// Hand-made descriptors: left a = 0.0 and b = 0.3, right c = 0.1 and d = 0.9 (one dimension,
// padded with zeros). Both left points have c as their nearest, but c's nearest is a, so the
// cross-check keeps a-c only; Laplacian gating with b and d on the other sign pairs b with d.
TEST(Matcher, CrossCheckKeepsOnlyMutualBestAndGatingSplitsBySign) {
  auto set = [](std::vector<float> v, std::vector<int> laplacian) {
    FeatureSet f;
    f.descriptors = cv::Mat::zeros(static_cast<int>(v.size()), 8, CV_32F);
    for (size_t i = 0; i < v.size(); ++i) {
      f.descriptors.at<float>(static_cast<int>(i), 0) = v[i];
      Keypoint k;
      k.x = 10.0f * static_cast<float>(i);
      k.laplacian = laplacian[i];
      f.keypoints.push_back(k);
    }
    return f;
  };
  for (const MatcherKind mk : {MatcherKind::BruteForce, MatcherKind::Flann}) {
    const FeatureSet left = set({0.0f, 0.3f}, {1, 1}), right = set({0.1f, 0.9f}, {1, 1});
    MatchOptions o;
    o.matcher = mk;
    o.ratio = 1.0;
    o.laplacian_gating = false;
    const MatchResult plain = match_features(left, right, o);
    ASSERT_EQ(plain.matches.size(), 2u);
    EXPECT_EQ(plain.matches[1].right, 0) << "b's nearest is c";
    o.cross_check = true;
    const MatchResult mutual = match_features(left, right, o);
    ASSERT_EQ(mutual.matches.size(), 1u);
    EXPECT_EQ(mutual.matches[0].left, 0);
    EXPECT_EQ(mutual.matches[0].right, 0);
    EXPECT_NEAR(mutual.matches[0].distance, 0.1f, 1e-6);
    // b and d dark, a and c bright: with gating b may only meet d, however far.
    const FeatureSet lg = set({0.0f, 0.3f}, {1, -1}), rg = set({0.1f, 0.9f}, {1, -1});
    o.cross_check = false;
    o.laplacian_gating = true;
    const MatchResult gated = match_features(lg, rg, o);
    ASSERT_EQ(gated.matches.size(), 2u);
    EXPECT_EQ(gated.matches[0].right, 0);
    EXPECT_EQ(gated.matches[1].right, 1);
    EXPECT_NEAR(gated.matches[1].distance, 0.6f, 1e-6);
  }
}

TEST(Matcher, GatingAndRatioOnAShiftedPair) {
  const cv::Mat img = make_textured_image({360, 260}, 32);
  const cv::Mat left = img(cv::Rect(0, 0, 320, 240)).clone(), right = img(cv::Rect(17, 9, 320, 240)).clone();
  DetectorOptions d;
  d.threshold = 100;  // enough keypoints for the counts below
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
