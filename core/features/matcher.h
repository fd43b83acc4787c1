// Descriptor matching between two FeatureSets: OpenCV brute force or FLANN, Lowe's ratio test,
// cross-check, and SURF's Laplacian-sign gating (only blobs of the same polarity are compared).
#pragma once
#include <string>
#include <vector>

#include "core/features/keypoint.h"

namespace furrow::features {

enum class MatcherKind { BruteForce, Flann };
MatcherKind matcher_from_name(const std::string& name);  // bf | flann

struct MatchOptions {
  MatcherKind matcher = MatcherKind::BruteForce;
  double ratio = 0.8;            // keep when best < ratio * second best; >= 1 turns the test off
  bool cross_check = false;      // keep only mutual best matches
  bool laplacian_gating = true;  // compare only keypoints with the same laplacian sign (SURF)
};

struct Match {
  int left = 0, right = 0;  // keypoint indices
  float distance = 0;       // descriptor distance (L2 or Hamming)
};

struct MatchResult {
  std::vector<Match> matches;  // ordered by left index
  double ms = 0;
};

// Throws furrow::Error when the two sets' descriptors differ in type or length.
MatchResult match_features(const FeatureSet& left, const FeatureSet& right, const MatchOptions& options);

}  // namespace furrow::features
