// The fast path against the reference pipeline over random images and random factors, odd sizes
// (widths 1..67, the SIMD body and every length of scalar tail): bit-identical results where the
// factor is integral, the bound derived in docs/segmentation.md where it is rounded, and
// histograms that count every pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/seg/segment.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

double histogram_total(const std::array<double, 256>& h) {
  double n = 0;
  for (double v : h) n += v;
  return n;
}

Factor linear_factor(double r, double g, double b, double offset = 0) {
  Factor f;
  f.kind = FactorKind::Linear;
  f.r = r;
  f.g = g;
  f.b = b;
  f.offset = offset;
  f.name = "test";
  return f;
}

// Uniform noise, sometimes with a flat block and saturated last columns (the SIMD tail).
cv::Mat random_image(cv::RNG& rng, int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  if (rng.uniform(0, 3) == 0)
    img(cv::Rect(0, 0, (width + 1) / 2, (height + 1) / 2))
        .setTo(cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)));
  if (rng.uniform(0, 2) == 0) img.colRange(std::max(0, width - 3), width).setTo(cv::Scalar::all(255));
  return img;
}

double random_offset(cv::RNG& rng) {
  switch (rng.uniform(0, 3)) {
    case 0:
      return 0;
    case 1:
      return rng.uniform(-300, 301);
    default:
      return rng.uniform(-300.0, 300.0);
  }
}

// Integer weights with sum |w| <= 128 (the exact domain), not all zero.
Factor random_integral_factor(cv::RNG& rng) {
  for (;;) {
    const int r = rng.uniform(-45, 46), g = rng.uniform(-45, 46), b = rng.uniform(-45, 46);
    if ((r != 0 || g != 0 || b != 0) && std::abs(r) + std::abs(g) + std::abs(b) <= 128)
      return linear_factor(r, g, b, random_offset(rng));
  }
}

// Weights the fast path must round: fractions, or integers whose sum |w| exceeds 128.
Factor random_rounded_factor(cv::RNG& rng) {
  if (rng.uniform(0, 4) == 0) return linear_factor(rng.uniform(-200, 201), rng.uniform(-200, 201), 150, random_offset(rng));
  double w[3];
  for (double& v : w) v = rng.uniform(0, 5) == 0 ? 0.0 : rng.uniform(-5.0, 5.0);
  if (w[0] == 0 && w[1] == 0 && w[2] == 0) w[2] = 0.5;
  return linear_factor(w[0], w[1], w[2], random_offset(rng));
}

SegmentOptions random_options(cv::RNG& rng, const Factor& f, RangeMode range) {
  SegmentOptions o;
  o.factor = f;
  o.range = range;
  if (rng.uniform(0, 2) == 0) o.threshold = parse_threshold("fixed:" + std::to_string(rng.uniform(0, 256)));
  o.parallel = rng.uniform(0, 2) == 0;
  return o;
}

std::string describe(const cv::Mat& img, const SegmentOptions& o) {
  return cv::format("%dx%d factor (%g, %g, %g) offset %g, %s, %s", img.cols, img.rows, o.factor.r, o.factor.g,
                    o.factor.b, o.factor.offset, to_string(o.range).c_str(), to_string(o.threshold).c_str());
}

// Mask, threshold, histogram, index image and range all equal to the reference pipeline's.
void expect_identical(const cv::Mat& img, SegmentOptions o, const std::string& what) {
  o.want_index_image = true;
  const SegmentResult ref = segment_reference(img, o), fast = segment_fast(img, o);
  ASSERT_EQ(fast.threshold, ref.threshold) << what;
  ASSERT_EQ(cv::countNonZero(fast.mask != ref.mask), 0) << what;
  if (o.factor.kind == FactorKind::GreenDominant) return;
  ASSERT_EQ(cv::countNonZero(fast.index_image != ref.index_image), 0) << what;
  for (int i = 0; i < 256; ++i) ASSERT_EQ(fast.histogram[i], ref.histogram[i]) << what << ", bin " << i;
  ASSERT_EQ(histogram_total(fast.histogram), static_cast<double>(img.total())) << what;
  ASSERT_EQ(fast.index_min, ref.index_min) << what;
  ASSERT_EQ(fast.index_max, ref.index_max) << what;
  ASSERT_DOUBLE_EQ(fast.class_fraction, cv::countNonZero(ref.mask) / static_cast<double>(img.total())) << what;
}

// Rounded weights (min-max). The fast path must equal the reference pipeline run with the
// rounded weights it reports, those must be within 1 of the weights scaled to their sum k <= 128,
// and against the reference with the true weights a mask pixel may differ only where the
// derived bound allows (docs/segmentation.md, "Rounded weights").
void expect_within_rounding_bound(const cv::Mat& img, const SegmentOptions& o, const std::string& what) {
  const SegmentResult fast = segment_fast(img, o);
  ASSERT_TRUE(fast.quantised_weights) << what;
  ASSERT_EQ(histogram_total(fast.histogram), static_cast<double>(img.total())) << what;
  const Factor& f = o.factor;
  int sum_rounded = 0;
  for (int v : fast.fast_weights_rgb) sum_rounded += std::abs(v);
  ASSERT_GE(sum_rounded, 1) << what;
  ASSERT_LE(sum_rounded, 128) << what;  // 255 * 128 = 32640 fits int16; 129 would not
  // The rounded weights are the factor scaled to their sum k, each within 1.
  const double s = sum_rounded / (std::abs(f.r) + std::abs(f.g) + std::abs(f.b));
  const double scaled[3] = {s * f.r, s * f.g, s * f.b};
  double e[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = fast.fast_weights_rgb[i] - scaled[i];
    ASSERT_LT(std::abs(e[i]), 1.0) << what << ", weight " << i;
  }

  SegmentOptions rounded = o;
  rounded.factor = linear_factor(fast.fast_weights_rgb[0], fast.fast_weights_rgb[1], fast.fast_weights_rgb[2]);
  expect_identical(img, rounded, what + " (as its rounded weights)");
  ASSERT_EQ(cv::countNonZero(segment_reference(img, rounded).mask != fast.mask), 0) << what;

  const SegmentResult ref = segment_reference(img, o);
  // E: largest error of the rounded index against s times the true index over this image.
  double big_e = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      big_e = std::max(big_e, std::abs(e[0]) * p[2] + std::abs(e[1]) * p[1] + std::abs(e[2]) * p[0]);
    }
  const double range = s * (ref.index_max - ref.index_min);
  if (range <= 2 * big_e) return;  // the bound says nothing for so flat a frame
  // |u8_fast - u8_ref| <= 255 * 4E / (R - 2E) + 1 (two roundings to 8 bit) + 0.01 (float error).
  const double d = 255.0 * 4.0 * big_e / (range - 2 * big_e) + 1.0 + 0.01;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const bool r = ref.mask.at<uint8_t>(y, x) != 0, q = fast.mask.at<uint8_t>(y, x) != 0;
      if (r == q) continue;
      const double u = ref.index_image.at<uint8_t>(y, x);
      if (r)
        ASSERT_TRUE(u > ref.threshold && u <= fast.threshold + d) << what << " at " << x << "," << y << ": u8 " << u;
      else
        ASSERT_TRUE(u <= ref.threshold && u > fast.threshold - d) << what << " at " << x << "," << y << ": u8 " << u;
    }
}

}  // namespace

TEST(FastPath, IntegralFactorsBitIdenticalToReference) {
  cv::RNG rng(20261214);
  for (int width = 1; width <= 67; ++width)
    for (int k = 0; k < 2; ++k) {
      const int height = 2 * rng.uniform(0, 9) + 1;
      const cv::Mat img = random_image(rng, width, height);
      for (RangeMode range : {RangeMode::MinMax, RangeMode::Clamp}) {
        const SegmentOptions o = random_options(rng, random_integral_factor(rng), range);
        expect_identical(img, o, describe(img, o));
        if (HasFatalFailure()) return;
      }
    }
}

TEST(FastPath, RoundedFactorsWithinDerivedBound) {
  cv::RNG rng(8);
  for (int width = 1; width <= 67; ++width) {
    const int height = 2 * rng.uniform(0, 9) + 1;
    const cv::Mat img = random_image(rng, width, height);
    const SegmentOptions o = random_options(rng, random_rounded_factor(rng), RangeMode::MinMax);
    expect_within_rounding_bound(img, o, describe(img, o));
    // Clamp is not scale-invariant: the fast path hands rounded factors to the reference.
    const SegmentOptions c = random_options(rng, random_rounded_factor(rng), RangeMode::Clamp);
    expect_identical(img, c, describe(img, c));
    if (HasFatalFailure()) return;
  }
}

TEST(FastPath, AllPresetsOnOddSizes) {
  cv::RNG rng(5);
  for (int width : {1, 3, 16, 17, 35, 67})
    for (int height : {1, 7}) {
      const cv::Mat img = random_image(rng, width, height);
      for (const Factor& f : presets())
        for (RangeMode range : {RangeMode::MinMax, RangeMode::Clamp})
          for (const char* t : {"otsu", "fixed:100"}) {
            SegmentOptions o;
            o.factor = f;
            o.range = range;
            o.threshold = parse_threshold(t);
            const std::string what = f.name + " " + describe(img, o);
            if (f.kind == FactorKind::Linear && !f.is_small_integer() && range == RangeMode::MinMax)
              expect_within_rounding_bound(img, o, what);
            else
              expect_identical(img, o, what);
            if (HasFatalFailure()) return;
          }
    }
}

TEST(FastPath, HistogramCountsEveryPixelOfTallNarrowImages) {
  // Widths = 3 (mod 4) put three tail pixels in each row; a flat image makes one counter take
  // them all. The 16-bit tables used to overflow there and lose 65536 pixels per stripe.
  // Three flat colours: the lost counts would also move Otsu's threshold.
  for (int width : {3, 7}) {
    cv::Mat img(8 * 24001, width, CV_8UC3, cv::Scalar(200, 90, 40));
    img.rowRange(0, 8 * 24001 / 3).setTo(cv::Scalar(40, 60, 90));
    img.rowRange(8 * 24001 / 3, 8 * 24001 / 3 + 5000).setTo(cv::Scalar(120, 100, 80));
    for (bool parallel : {true, false}) {
      SegmentOptions o;
      o.parallel = parallel;
      expect_identical(img, o, "tall flat image of width " + std::to_string(width));  // histogram total included
    }
  }
}

TEST(FastPath, HalfFactorWithSaturatedOddLastColumns) {
  // 0.5,0.5,0.5 scaled to sum 128 rounded to 43+43+43 = 129; 255 * 129 overflows int16, the
  // scalar tail wrapped to -32641 and the histogram was written before its buffer. Its direction
  // is exactly 1,1,1.
  cv::RNG rng(139);
  for (int width : {19, 35, 51, 67}) {
    cv::Mat img(9, width, CV_8UC3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 200);
    img.colRange(width - 3, width).setTo(cv::Scalar::all(255));
    SegmentOptions o;
    o.factor = parse_factor("0.5,0.5,0.5");
    const SegmentResult fast = segment_fast(img, o);
    EXPECT_EQ(fast.fast_weights_rgb, (std::array<int, 3>{1, 1, 1}));
    EXPECT_EQ(histogram_total(fast.histogram), static_cast<double>(img.total()));
    // Saturated pixels have the largest index of the frame: 8-bit 255, above any Otsu threshold.
    EXPECT_EQ(cv::countNonZero(fast.mask.colRange(width - 3, width)), 3 * img.rows) << "width " << width;
    expect_within_rounding_bound(img, o, "0.5,0.5,0.5 at width " + std::to_string(width));
  }
}

TEST(FastPath, ExtremeAndNonFiniteWeights) {
  const cv::Mat img(5, 21, CV_8UC3, cv::Scalar(10, 200, 30));
  SegmentOptions o;
  o.factor = linear_factor(1e-310, 1e-310, -1e-310);  // all round to 0: must not become an all-zero factor
  EXPECT_EQ(segment_fast(img, o).fast_weights_rgb, (std::array<int, 3>{1, 1, -1}));
  o.factor = linear_factor(1e300, -1e300, 0.5);  // sum |w| overflows nothing
  EXPECT_EQ(segment_fast(img, o).fast_weights_rgb, (std::array<int, 3>{1, -1, 0}));
  o.factor = linear_factor(1.3, -2.7, 0.9);  // an exact direction is found
  EXPECT_EQ(segment_fast(img, o).fast_weights_rgb, (std::array<int, 3>{13, -27, 9}));
  o.factor = linear_factor(200, -100, 20);  // integers past sum 128: their direction
  EXPECT_EQ(segment_fast(img, o).fast_weights_rgb, (std::array<int, 3>{10, -5, 1}));
  o.factor = linear_factor(std::numeric_limits<double>::quiet_NaN(), 1, 1);
  EXPECT_THROW(segment_fast(img, o), Error);
  EXPECT_THROW(segment_reference(img, o), Error);
  o.factor = linear_factor(1, 1, 1, std::numeric_limits<double>::infinity());
  EXPECT_THROW(segment_fast(img, o), Error);
  EXPECT_THROW(parse_factor("nan,1,1"), Error);
  EXPECT_THROW(parse_factor("1,inf,1"), Error);
}

}  // namespace furrow::seg
