// SURF (Bay, Ess, Tuytelaars, Van Gool, "Speeded-Up Robust Features", CVIU 2008), written here
// because Debian's OpenCV has no xfeatures2d. Fast-Hessian detector on box filters, Haar-wavelet
// orientation and the 64/128-value descriptor; where Furrow departs from OpenCV contrib or
// OpenSURF, docs/features.md says so and why.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "core/features/integral_image.h"
#include "core/features/keypoint.h"

namespace furrow::features {

struct SurfOptions {
  // Minimum Hessian response, in OpenCV's hessianThreshold units: the determinant of the
  // area-normalised box responses (intensities 0..255) times (81/15)^2, which equals OpenCV
  // contrib's value for a blob (Dxy = 0) at the 9x9 filter. 400: the middle of the 300-500 that
  // OpenCV's SURF documentation calls a good value (its create() default, 100, keeps about twice
  // SIFT's keypoints, and the weak ones are the least repeatable: docs/features.md, Repeatability).
  double hessian_threshold = 400;
  int octaves = 4;               // paper: filter sides 9-15-21-27, 15-27-39-51, 27-51-75-99, 51-99-147-195
  int initial_step_px = 2;       // sampling step of octave 0, doubled per octave (SURF binary/OpenSURF: 2; OpenCV: 1)
  // A side-3 layer below octave 0 so side 9 is searched too (not in the paper, which starts at
  // side 15): on zoomed pairs the second image's finest keypoints otherwise have no partner.
  bool finest_layer = true;
  int max_features = 0;          // > 0: keep only the strongest N (by response) before describing
  bool extended = false;         // 128 values instead of 64
  bool upright = false;          // U-SURF: no orientation, angle 0
  cv::Mat mask;                  // optional CV_8UC1, image size: detect only where nonzero
  bool parallel = true;          // rows of each response layer, NMS rows and keypoints via cv::parallel_for_
};

struct SurfReport {
  double integral_ms = 0, hessian_ms = 0, extrema_ms = 0;
  double descriptor_ms = 0;     // orientation and descriptor (one pass)
  int candidates = 0;            // 3x3x3 maxima above threshold, before interpolation
  int rejected_interpolation = 0;
  int rejected_mask = 0;
};

// Keypoints only (size, response, laplacian set; angle 0).
std::vector<Keypoint> surf_detect(const IntegralImage& integral, const SurfOptions& options,
                                  SurfReport* report = nullptr);
// Sets each keypoint's angle (unless upright) and returns one descriptor row per keypoint
// (CV_32F, 64 or 128 values, unit length). Keypoints whose orientation window lies wholly
// outside the image are removed.
cv::Mat surf_describe(const IntegralImage& integral, std::vector<Keypoint>& keypoints,
                      const SurfOptions& options, SurfReport* report = nullptr);

// Detect and describe an 8-bit image (grey or BGR).
FeatureSet surf_detect_and_describe(const cv::Mat& image, const SurfOptions& options,
                                    SurfReport* report = nullptr);

// Box-filter side of layer `layer` (0..3) of octave `octave` as published: 3 (2^(o+1) (l+1) + 1).
int surf_filter_side(int octave, int layer);

// The factor that turns the paper's determinant into OpenCV's hessianThreshold units.
constexpr double kSurfResponseScale = (81.0 / 15.0) * (81.0 / 15.0);

}  // namespace furrow::features
