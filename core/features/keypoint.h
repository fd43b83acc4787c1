// The keypoints and descriptors every detector in core/features returns (SURF, SIFT, ORB, AKAZE),
// so matching, RANSAC, the CLI and the panel never depend on which detector produced them.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

namespace furrow::features {

struct Keypoint {
  float x = 0, y = 0;     // image pixels, pixel centres at integers (OpenCV's convention)
  float size = 0;         // diameter in pixels as OpenCV's KeyPoint.size; SURF: the filter side
  float angle_deg = 0;    // orientation in [0, 360), image axes (x right, y down); 0 for upright
  float response = 0;     // detector strength (SURF: Hessian determinant, see docs/features.md)
  int laplacian = 0;      // SURF: sign of the Hessian trace, +1 or -1; 0 for detectors without one
  int octave = 0;
};

struct FeatureSet {
  std::vector<Keypoint> keypoints;
  cv::Mat descriptors;        // one row per keypoint: CV_32F (SURF, SIFT) or CV_8U (ORB, AKAZE)
  int norm = cv::NORM_L2;     // distance for the descriptors: cv::NORM_L2 or cv::NORM_HAMMING
  double detect_ms = 0, describe_ms = 0;
};

}  // namespace furrow::features
