// Deterministic textured images and homography pairs with known truth, for the feature tests,
// `furrow bench features` and the Mikolajczyk repeatability evaluation.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

namespace furrow::features {

// Grey 8-bit image of Gaussian blobs (dark and bright, sigma 1.5..14 px) on
// band-limited noise; the same seed gives the same image.
cv::Mat make_textured_image(cv::Size size, uint64_t seed);

struct HomographyPairOptions {
  double rotation_deg = 0;
  double scale = 1;            // > 1 zooms in
  double perspective = 0;      // small projective terms (1/px), e.g. 1e-4
  double blur_sigma_px = 0;    // Gaussian blur applied to the warped image
  double noise_sigma = 0;      // additive Gaussian noise, grey levels
  uint64_t seed = 1;
};

struct HomographyPair {
  cv::Mat first, second;
  cv::Matx33d second_from_first;  // x_second ~ H x_first
};

// The second image is the first warped by H (about the image centre) then blurred and noised.
HomographyPair make_homography_pair(const cv::Mat& first, const HomographyPairOptions& options);

}  // namespace furrow::features
