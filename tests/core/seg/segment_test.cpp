// Segmentation pipelines: hand-computed masks, Otsu against OpenCV, fast path against reference.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "core/seg/segment.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::seg {
namespace {

cv::Mat two_colour_image(const cv::Vec3b& a, const cv::Vec3b& b) {
  cv::Mat img(4, 8, CV_8UC3, cv::Scalar(a[0], a[1], a[2]));
  img(cv::Rect(0, 0, 3, 4)).setTo(cv::Scalar(b[0], b[1], b[2]));
  return img;
}

double identical_share(const cv::Mat& a, const cv::Mat& b) {
  return 1.0 - static_cast<double>(cv::countNonZero(a != b)) / static_cast<double>(a.total());
}

}  // namespace

TEST(Segment, FixedClampHandComputed) {
  // BGR (100, 50, 20): 4*100 - 3*20 - 2*50 = 240. BGR (10, 10, 10): -10 -> clamps to 0.
  const cv::Mat img = two_colour_image({10, 10, 10}, {100, 50, 20});
  SegmentOptions o;
  o.range = RangeMode::Clamp;
  o.threshold = parse_threshold("fixed:200");
  for (const SegmentResult& r : {segment_reference(img, o), segment_fast(img, o)}) {
    EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(0, 0, 3, 4))), 12);
    EXPECT_EQ(cv::countNonZero(r.mask(cv::Rect(3, 0, 5, 4))), 0);
    EXPECT_EQ(r.threshold, 200);
  }
  o.threshold = parse_threshold("fixed:240");  // class is strictly above the threshold
  EXPECT_EQ(cv::countNonZero(segment_fast(img, o).mask), 0);
}

TEST(Segment, MinMaxNormaliseHandComputed) {
  // Three colours: index 240, 40 and -10 -> min-max to 255, (50/250)*255 = 51, 0.
  cv::Mat img(1, 3, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {100, 50, 20};
  img.at<cv::Vec3b>(0, 1) = {40, 30, 20};  // 160 - 60 - 60 = 40
  img.at<cv::Vec3b>(0, 2) = {10, 10, 10};
  SegmentOptions o;
  o.threshold = parse_threshold("fixed:50");
  o.want_index_image = true;
  const SegmentResult fast = segment_fast(img, o), ref = segment_reference(img, o);
  for (const SegmentResult* r : {&fast, &ref}) {
    EXPECT_EQ(r->index_image.at<uint8_t>(0, 0), 255);
    EXPECT_EQ(r->index_image.at<uint8_t>(0, 1), 51);
    EXPECT_EQ(r->index_image.at<uint8_t>(0, 2), 0);
    EXPECT_EQ(r->mask.at<uint8_t>(0, 1), 255);  // 51 > 50
    EXPECT_EQ(r->mask.at<uint8_t>(0, 2), 0);
    EXPECT_DOUBLE_EQ(r->index_min, -10);
    EXPECT_DOUBLE_EQ(r->index_max, 240);
  }
}

TEST(Segment, GreenRuleHandComputed) {
  cv::Mat img(1, 4, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {10, 50, 20};  // G > R, G > B
  img.at<cv::Vec3b>(0, 1) = {60, 50, 20};  // B > G
  img.at<cv::Vec3b>(0, 2) = {10, 50, 50};  // G == R: not greater
  img.at<cv::Vec3b>(0, 3) = {49, 50, 49};
  SegmentOptions o;
  o.factor = parse_factor("G>R and G>B");
  for (const SegmentResult& r : {segment_reference(img, o), segment_fast(img, o)}) {
    EXPECT_EQ(r.mask.at<uint8_t>(0, 0), 255);
    EXPECT_EQ(r.mask.at<uint8_t>(0, 1), 0);
    EXPECT_EQ(r.mask.at<uint8_t>(0, 2), 0);
    EXPECT_EQ(r.mask.at<uint8_t>(0, 3), 255);
  }
}

TEST(Segment, OtsuMatchesOpenCv) {
  cv::Mat grey(64, 64, CV_8U);
  cv::RNG rng(3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      grey.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(x < 20 ? rng.gaussian(12) + 60 : rng.gaussian(20) + 170);
  std::array<double, 256> h{};
  for (int i = 0; i < grey.rows * grey.cols; ++i) h[grey.data[i]] += 1;
  cv::Mat dummy;
  const int cv_t = static_cast<int>(cv::threshold(grey, dummy, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU));
  EXPECT_EQ(otsu_threshold(h), cv_t);
  // Two spikes: every threshold between them has the same variance; the first one wins.
  std::array<double, 256> spikes{};
  spikes[10] = 50;
  spikes[200] = 50;
  EXPECT_EQ(otsu_threshold(spikes), 10);
}

TEST(Segment, FastEqualsReferenceOnNoise) {
  cv::Mat img(97, 131, CV_8UC3);
  cv::randu(img, 0, 256);
  for (const char* spec : {"4B-3R-2G", "2G-R-B", "R-G", "7,-3,1"}) {
    SegmentOptions o;
    o.factor = parse_factor(spec);
    const SegmentResult a = segment_reference(img, o), b = segment_fast(img, o);
    EXPECT_EQ(a.threshold, b.threshold) << spec;
    EXPECT_EQ(identical_share(a.mask, b.mask), 1.0) << spec;  // integer weights: bit-identical
  }
}

TEST(Segment, FastEqualsReferenceOnAisle) {
  synth::AisleOptions a;
  a.camera.width = 320;
  a.camera.height = 180;
  const cv::Mat img = synth::render_aisle(a, {0.05, 3.0, 1.0}, 11).image_bgr;
  SegmentOptions o;
  const SegmentResult ref = segment_reference(img, o), fast = segment_fast(img, o);
  EXPECT_EQ(ref.threshold, fast.threshold);
  EXPECT_EQ(identical_share(ref.mask, fast.mask), 1.0);
  // The fast path counts the class from its histogram; it must match the mask.
  EXPECT_DOUBLE_EQ(fast.class_fraction, cv::countNonZero(fast.mask) / static_cast<double>(fast.mask.total()));
  // A sampled histogram keeps the exact range, so the mask stays (almost) the same.
  o.histogram_row_step = 2;
  EXPECT_GE(identical_share(ref.mask, segment_fast(img, o).mask), 0.99);
  for (int i = 0; i < 256; ++i) ASSERT_DOUBLE_EQ(ref.histogram[i], fast.histogram[i]) << "bin " << i;
}

TEST(Segment, StatisticalFilterKeepsDenseAndDropsIsolated) {
  cv::Mat bin = cv::Mat::zeros(10, 10, CV_8U);
  bin(cv::Rect(2, 2, 4, 4)).setTo(255);
  bin.at<uint8_t>(8, 8) = 255;  // isolated
  const double global = 17.0 / 100.0;
  const cv::Mat out = statistical_filter(bin, 3, 3, 1.0);
  // Brute force: count white pixels in each 3x3 window (edges replicated).
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          n += bin.at<uint8_t>(std::clamp(y + dy, 0, 9), std::clamp(x + dx, 0, 9)) != 0;
      EXPECT_EQ(out.at<uint8_t>(y, x) != 0, n / 9.0 > global) << x << "," << y;
    }
  EXPECT_EQ(out.at<uint8_t>(8, 8), 0);  // 1/9 < 0.17
  EXPECT_EQ(out.at<uint8_t>(2, 2), 255);
}

TEST(Segment, ThresholdSpecs) {
  EXPECT_EQ(parse_threshold("otsu").kind, ThresholdKind::Otsu);
  const ThresholdSpec l = parse_threshold("local:15x9");
  EXPECT_EQ(l.kind, ThresholdKind::Local);
  EXPECT_EQ(l.window_cols, 15);
  EXPECT_EQ(l.window_rows, 9);
  EXPECT_DOUBLE_EQ(parse_threshold("local:5x5:1.5").local_gain, 1.5);
  EXPECT_EQ(parse_threshold("fixed:17").fixed_value, 17);
  EXPECT_THROW(parse_threshold("fixed:300"), Error);
  EXPECT_THROW(parse_threshold("local:15"), Error);
  EXPECT_THROW(parse_threshold("median"), Error);
  EXPECT_THROW(segment_fast(cv::Mat(4, 4, CV_8U), SegmentOptions{}), Error);
}

}  // namespace furrow::seg
