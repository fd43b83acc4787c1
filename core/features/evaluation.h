// Detector evaluation on an image pair related by a known homography, after Mikolajczyk et al.
// ("A comparison of affine region detectors", IJCV 2005; Mikolajczyk & Schmid, PAMI 2005):
// repeatability and matching score with the overlap-error criterion.
#pragma once
#include <opencv2/core.hpp>

#include "core/features/keypoint.h"

namespace furrow::features {

struct RepeatabilityOptions {
  double max_overlap_error = 0.4;   // a correspondence when 1 - intersection/union < this
  double normalised_radius_px = 30; // the first region is scaled to this radius, the second by the same factor
  double region_scale = 0.5;        // region radius = region_scale * keypoint size
};

struct RepeatabilityReport {
  int first_in_common = 0, second_in_common = 0;  // keypoints whose region lies inside both images
  int correspondences = 0;                         // one-to-one, overlap error below the bound
  double repeatability = 0;                        // correspondences / min(first, second in common)
  int correct_matches = 0;                         // nearest-descriptor matches that are correspondences
  double matching_score = 0;                       // correct_matches / min(first, second in common)
};

RepeatabilityReport evaluate_homography_pair(const FeatureSet& first, const FeatureSet& second,
                                             const cv::Matx33d& second_from_first, cv::Size first_size,
                                             cv::Size second_size, const RepeatabilityOptions& options = {});

// Overlap error of two regions: circle (c1, r1) in the first image and circle (c2, r2) in the second,
// the latter mapped into the first through H^-1 linearised at its centre; both scaled by
// normalised_radius_px / r1 about their centres (Mikolajczyk's normalisation).
double overlap_error(const cv::Point2d& c1, double r1, const cv::Point2d& c2, double r2,
                     const cv::Matx33d& second_from_first, double normalised_radius_px);

}  // namespace furrow::features
