// Mikolajczyk protocol on simulated homography pairs (rotation, scale 1.5-2, blur, noise): SURF's
// repeatability and matching score beside OpenCV SIFT's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/features/detector.h"
#include "core/features/evaluation.h"
#include "core/features/synthetic_texture.h"

namespace furrow::features {
namespace {

TEST(Repeatability, OverlapErrorOfKnownRegions) {
  const cv::Matx33d I = cv::Matx33d::eye();
  EXPECT_NEAR(overlap_error({50, 50}, 10, {50, 50}, 10, I, 30), 0.0, 0.01);
  // Radii 30 and 15 (normalised), same centre: 1 - 15^2/30^2 = 0.75.
  EXPECT_NEAR(overlap_error({50, 50}, 10, {50, 50}, 5, I, 30), 0.75, 0.02);
  // A zoom by 2: the second region of radius 20 maps back onto radius 10.
  const cv::Matx33d zoom(2, 0, 0, 0, 2, 0, 0, 0, 1);
  EXPECT_NEAR(overlap_error({50, 50}, 10, {100, 100}, 20, zoom, 30), 0.0, 0.01);
}

struct Cell {
  const char* name;
  HomographyPairOptions pair;
};

RepeatabilityReport evaluate(const HomographyPair& pair, const DetectorOptions& o, const char* cell, const char* label) {
  const FeatureSet a = detect_features(pair.first, o), b = detect_features(pair.second, o);
  const RepeatabilityReport r = evaluate_homography_pair(a, b, pair.second_from_first, pair.first.size(), pair.second.size());
  std::printf("%s %-22s keypoints %zu/%zu in common %d/%d correspondences %d repeatability %.3f matching score %.3f\n",
              cell, label, a.keypoints.size(), b.keypoints.size(), r.first_in_common, r.second_in_common,
              r.correspondences, r.repeatability, r.matching_score);
  ::testing::Test::RecordProperty(std::string(cell) + "_" + label + "_repeatability", std::to_string(r.repeatability));
  ::testing::Test::RecordProperty(std::string(cell) + "_" + label + "_matching_score", std::to_string(r.matching_score));
  return r;
}

void run_cell(const Cell& cell) {
  const cv::Mat first = make_textured_image({512, 384}, 21);
  const HomographyPair pair = make_homography_pair(first, cell.pair);
  DetectorOptions sift;
  sift.kind = DetectorKind::Sift;
  const RepeatabilityReport rs = evaluate(pair, sift, cell.name, "sift");
  // SURF at Furrow's defaults (side-3 layer, threshold 400): issue 11's criterion.
  const RepeatabilityReport rd = evaluate(pair, DetectorOptions{}, cell.name, "surf_default");
  // The paper's layout (first searched side 15) at OpenCV's create() threshold, 100: reported
  // beside it, and guarded at the level it reached (docs/features.md, "Repeatability").
  DetectorOptions published;
  published.threshold = 100;
  published.surf.finest_layer = false;
  const RepeatabilityReport rp = evaluate(pair, published, cell.name, "surf_published_t100");
  ASSERT_GT(rs.correspondences, 20);
  ASSERT_GT(rd.correspondences, 20);
  EXPECT_GT(rd.matching_score, 0.5);
  EXPECT_GE(rd.repeatability, 0.9 * rs.repeatability) << "SURF " << rd.repeatability << " vs SIFT " << rs.repeatability;
  EXPECT_GE(rp.repeatability, 0.7 * rs.repeatability) << "SURF published, threshold 100: " << rp.repeatability;
}

TEST(Repeatability, Rotate20Scale1_5Blur) { run_cell({"rot20_scale1.5", {20, 1.5, 0, 1.0, 2.0, 1}}); }
TEST(Repeatability, Rotate45Scale2Noise) { run_cell({"rot45_scale2.0", {45, 2.0, 0, 0.8, 3.0, 2}}); }
TEST(Repeatability, Rotate10Scale1_7Perspective) { run_cell({"rot10_scale1.7_persp", {10, 1.7, 2e-4, 1.0, 2.0, 3}}); }

}  // namespace
}  // namespace furrow::features
