// Smoothing before the index: it averages sensor noise out of mixed edge pixels, both pipelines
// run it after light flattening, and a sigma that is not a small number of pixels is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/seg/flatten_light.h"
#include "core/seg/metrics.h"
#include "core/seg/segment.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

// Thin plant strokes on soil as a camera sees them: each pixel the mean of 2 x 2 samples (the
// farm renderer's anti-aliasing), the truth from the ray through the pixel centre, sensor noise
// of `noise` grey levels. Strokes 3-6.3 px wide at several slopes (maize leaves 3 m ahead in a
// 320 x 180 frame), so a good share of the plant pixels are mixed edge pixels.
struct Strokes {
  cv::Mat bgr, truth;
};

Strokes thin_strokes(double noise, unsigned seed) {
  const int w = 240, h = 160;
  const cv::Vec3d soil(31, 38, 47), plant(28, 128, 61);  // BGR
  const auto inside = [](double x, double y) {
    for (int k = 0; k < 12; ++k) {
      const double a = 0.3 + 0.21 * k, width = 3.0 + 0.3 * k;
      const double cx = 20.0 * (k % 6) + 20, cy = 40.0 + 80 * (k / 6);
      const double d = std::abs(-(x - cx) * std::sin(a) + (y - cy) * std::cos(a));
      const double along = (x - cx) * std::cos(a) + (y - cy) * std::sin(a);
      if (d < 0.5 * width && std::abs(along) < 35) return true;
    }
    return false;
  };
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise);
  Strokes s{cv::Mat(h, w, CV_8UC3), cv::Mat(h, w, CV_8U)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double share = 0;
      for (double dy : {-0.25, 0.25})
        for (double dx : {-0.25, 0.25}) share += inside(x + dx, y + dy) ? 0.25 : 0;
      const cv::Vec3d c = soil * (1 - share) + plant * share;
      for (int k = 0; k < 3; ++k) s.bgr.at<cv::Vec3b>(y, x)[k] = cv::saturate_cast<uint8_t>(c[k] + n(rng));
      s.truth.at<uint8_t>(y, x) = inside(x, y) ? 255 : 0;
    }
  return s;
}

double iou_of(const Strokes& s, const SegmentOptions& o) { return metrics_from(confusion(segment_fast(s.bgr, o).mask, s.truth)).iou; }

// Measured: plain 0.910, smoothed 0.943, 2 px blur 0.695 at noise 12 (seed 1). The same on
// maize renders is the CrossValidation.MaizeAt320x180... test: there it needs the renderer's
// sensor noise (without noise, +0.0004; docs/segmentation.md).
TEST(Smooth, HalfAPixelLiftsTheIoUOfNoisyMixedEdges) {
  SegmentOptions plain;
  plain.factor = parse_factor("2G-R-B");
  SegmentOptions smooth = plain;
  smooth.smooth_sigma_px = 0.5;
  SegmentOptions blurred = plain;
  blurred.smooth_sigma_px = 2.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Strokes s = thin_strokes(12.0, seed);
    const double p = iou_of(s, plain), q = iou_of(s, smooth), r = iou_of(s, blurred);
    EXPECT_GT(q, p + 0.01) << "seed " << seed << ": plain " << p << ", smoothed " << q;
    // Blur wider than the strokes merges them into soil: the option is a small step, not a cure.
    EXPECT_LT(r, p) << "seed " << seed;
  }
  // Without sensor noise there is nothing to average and little to gain.
  const Strokes clean = thin_strokes(0.0, 1);
  EXPECT_LT(std::abs(iou_of(clean, smooth) - iou_of(clean, plain)), 0.03);
}

TEST(Smooth, BothPipelinesRunItAfterLightFlattening) {
  const Strokes s = thin_strokes(6.0, 4);
  SegmentOptions o;
  o.factor = parse_factor("2G-R-B");
  o.flatten_light_sigma_px = 8;
  o.smooth_sigma_px = 0.7;
  SegmentOptions plain = o;
  plain.flatten_light_sigma_px = 0;
  plain.smooth_sigma_px = 0;
  const cv::Mat pre = smooth_frame(flatten_light(s.bgr, 8), 0.7);
  for (bool reference : {false, true}) {
    const SegmentResult r = reference ? segment_reference(s.bgr, o) : segment_fast(s.bgr, o);
    const SegmentResult p = reference ? segment_reference(pre, plain) : segment_fast(pre, plain);
    EXPECT_EQ(cv::countNonZero(r.mask != p.mask), 0) << (reference ? "reference" : "fast");
    EXPECT_EQ(r.threshold, p.threshold);
    ASSERT_GE(r.timings.size(), 2u);
    EXPECT_EQ(r.timings[0].stage, "flatten light");
    EXPECT_EQ(r.timings[1].stage, "smooth");
  }
  EXPECT_EQ(cv::countNonZero(segment_fast(s.bgr, o).mask != segment_reference(s.bgr, o).mask), 0);
  // Smoothing alone is its own first stage, and it changes the frame it is given.
  o.flatten_light_sigma_px = 0;
  EXPECT_EQ(segment_fast(s.bgr, o).timings.front().stage, "smooth");
  EXPECT_GT(cv::norm(smooth_frame(s.bgr, 0.7), s.bgr, cv::NORM_L1), 0);
}

TEST(Smooth, RefusesASigmaThatIsNotAFewPixels) {
  const Strokes s = thin_strokes(0.0, 1);
  for (double bad : {-1.0, kMaxSmoothSigmaPx + 1, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    SegmentOptions o;
    o.smooth_sigma_px = bad;
    try {
      segment_fast(s.bgr, o);
      ADD_FAILURE() << "accepted sigma " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("smoothing sigma"), std::string::npos) << e.what();
    }
    EXPECT_THROW(segment_reference(s.bgr, o), Error) << bad;
  }
  EXPECT_THROW(smooth_frame(s.bgr, 0), Error);
  EXPECT_THROW(smooth_frame(cv::Mat(4, 4, CV_8UC1, cv::Scalar(9)), 1), Error);
}

}  // namespace
}  // namespace furrow::seg
