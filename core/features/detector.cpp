// The detector switch: SURF from surf.h, the others through OpenCV's Feature2D.
#include "core/features/detector.h"

#include <cmath>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::features {

DetectorKind detector_from_name(const std::string& name) {
  if (name == "surf") return DetectorKind::Surf;
  if (name == "sift") return DetectorKind::Sift;
  if (name == "orb") return DetectorKind::Orb;
  if (name == "akaze") return DetectorKind::Akaze;
  throw Error("unknown detector '" + name + "' (use surf, sift, orb or akaze)");
}

std::string to_string(DetectorKind kind) {
  switch (kind) {
    case DetectorKind::Surf: return "surf";
    case DetectorKind::Sift: return "sift";
    case DetectorKind::Orb: return "orb";
    case DetectorKind::Akaze: return "akaze";
  }
  return "surf";
}

FeatureSet detect_features(const cv::Mat& image, const DetectorOptions& o) {
  require(!image.empty(), "detect features: the image is empty");
  require(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3),
          "detect features: expected an 8-bit grey or BGR image");
  require(o.max_features >= 0, "detect features: max_features must be >= 0");
  require(std::isnan(o.threshold) || (std::isfinite(o.threshold) && o.threshold >= 0),
          "detect features: the threshold must be a finite number >= 0");
  if (!o.mask.empty())
    require(o.mask.type() == CV_8UC1 && o.mask.size() == image.size(),
            "detect features: the mask must be 8-bit single-channel and the size of the image (" +
                std::to_string(image.cols) + "x" + std::to_string(image.rows) + ")");
  const bool default_threshold = std::isnan(o.threshold);
  if (o.kind == DetectorKind::Surf) {
    SurfOptions s = o.surf;
    if (!default_threshold) s.hessian_threshold = o.threshold;
    if (o.max_features > 0) s.max_features = o.max_features;
    if (!o.mask.empty()) s.mask = o.mask;
    return surf_detect_and_describe(image, s);
  }
  cv::Ptr<cv::Feature2D> f;
  FeatureSet set;
  switch (o.kind) {
    case DetectorKind::Sift:
      f = cv::SIFT::create(o.max_features, 3, default_threshold ? 0.04 : o.threshold);
      set.norm = cv::NORM_L2;
      break;
    case DetectorKind::Orb:
      f = cv::ORB::create(o.max_features > 0 ? o.max_features : 500, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                          default_threshold ? 20 : static_cast<int>(std::lround(o.threshold)));
      set.norm = cv::NORM_HAMMING;
      break;
    case DetectorKind::Akaze:
      f = cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, default_threshold ? 0.001f : static_cast<float>(o.threshold));
      set.norm = cv::NORM_HAMMING;
      break;
    case DetectorKind::Surf: break;
  }
  cv::Mat gray = image;
  if (image.channels() == 3) cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  Stopwatch clock;
  std::vector<cv::KeyPoint> kps;
  f->detect(gray, kps, o.mask);
  if (o.kind == DetectorKind::Akaze && o.max_features > 0) cv::KeyPointsFilter::retainBest(kps, o.max_features);
  set.detect_ms = clock.elapsed_ms();
  clock.restart();
  f->compute(gray, kps, set.descriptors);
  set.describe_ms = clock.elapsed_ms();
  set.keypoints.reserve(kps.size());
  for (const cv::KeyPoint& k : kps) {
    Keypoint kp;
    kp.x = k.pt.x;
    kp.y = k.pt.y;
    kp.size = k.size;
    kp.angle_deg = k.angle < 0 ? 0.0f : k.angle;  // as OpenCV reports it (its convention per detector)
    kp.response = k.response;
    kp.laplacian = 0;
    kp.octave = k.octave;
    set.keypoints.push_back(kp);
  }
  return set;
}

}  // namespace furrow::features
