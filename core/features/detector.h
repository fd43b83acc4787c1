// One detector interface for SURF (Furrow's own) and OpenCV's SIFT, ORB and AKAZE, so the CLI,
// the bench and the panel switch detectors by name and compare them on equal terms.
#pragma once
#include <string>

#include <opencv2/core.hpp>

#include "core/features/keypoint.h"
#include "core/features/surf.h"

namespace furrow::features {

enum class DetectorKind { Surf, Sift, Orb, Akaze };

DetectorKind detector_from_name(const std::string& name);  // surf | sift | orb | akaze; throws on others
std::string to_string(DetectorKind kind);

struct DetectorOptions {
  DetectorKind kind = DetectorKind::Surf;
  int max_features = 0;     // > 0: the strongest N only (ORB: OpenCV's default 500 when 0)
  // Detector threshold in the detector's own units; NaN: its default. SURF: Hessian response
  // (OpenCV hessianThreshold units, default 400); SIFT: contrastThreshold (0.04); ORB:
  // fastThreshold (20); AKAZE: threshold (0.001).
  double threshold = NAN;
  cv::Mat mask;             // optional CV_8UC1 of the image size: detect only where nonzero
  SurfOptions surf;         // SURF-only settings (extended, upright, octaves, steps, parallel)
};

// Detects and describes an 8-bit grey or BGR image. Throws furrow::Error on bad input.
FeatureSet detect_features(const cv::Mat& image, const DetectorOptions& options);

}  // namespace furrow::features
