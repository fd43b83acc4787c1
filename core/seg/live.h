// One call per frame for the live tuning panel: segmentation (fast path), the navigation lines
// of the chosen methods, their floor deviation when a camera is known, the metrics when a
// ground-truth mask is loaded, and per-stage timings. Fast enough for every slider move on
// 1080p (see `furrow bench segmentation`); the panel draws the histogram with its threshold
// marker, the mask overlay, the triangle and the lines from this result.
#pragma once
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/metrics.h"
#include "core/seg/navline.h"
#include "core/seg/segment.h"

namespace furrow::seg {

struct FrameAnalysisOptions {
  SegmentOptions segment;                           // factor, range, threshold, morphology
  NavOptions nav;                                   // method is overridden by `methods`
  std::vector<NavMethod> methods{NavMethod::Triangle};  // lines to fit; empty: segmentation only
  std::optional<GroundCamera> camera;               // set: lateral and heading on the floor
};

struct FrameAnalysis {
  SegmentResult segmentation;          // mask, histogram, threshold, index range, stage timings
  std::vector<NavLineResult> lines;    // one per method, same order (triangle vertices, boundaries)
  std::vector<GroundLine> ground;      // one per method when a camera is set, else empty
  std::optional<Metrics> metrics;      // when a truth mask was given
  std::vector<StageTiming> timings;    // segmentation stages, then "line: <method>", "metrics"
  double total_ms = 0;
};

// bgr: CV_8UC3. truth_class_mask: empty, or CV_8U of the same size with nonzero = class
// (see class_mask() for mask files of either polarity).
FrameAnalysis analyze_frame(const cv::Mat& bgr, const FrameAnalysisOptions& options, const cv::Mat& truth_class_mask = {});

}  // namespace furrow::seg
