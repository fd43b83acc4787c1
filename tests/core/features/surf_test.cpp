// SURF on images with known truth: Gaussian blobs of known centre and sigma, a rotated texture
// (orientation and descriptor follow the rotation), a brightness change (descriptor unchanged).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/features/integral_image.h"
#include "core/features/surf.h"
#include "core/features/synthetic_texture.h"
#include "core/util/error.h"

namespace furrow::features {
namespace {

cv::Mat blob_image(cv::Size size, const std::vector<cv::Vec4d>& blobs) {  // x, y, sigma, amplitude
  cv::Mat f(size, CV_32F, cv::Scalar(128));
  for (const cv::Vec4d& b : blobs)
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const double dx = x - b[0], dy = y - b[1];
        f.at<float>(y, x) += static_cast<float>(b[3] * std::exp(-(dx * dx + dy * dy) / (2 * b[2] * b[2])));
      }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

double angle_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}

TEST(Surf, IntegralImageBoxSumsAre64Bit) {
  cv::Mat white(300, 300, CV_8U, cv::Scalar(255));
  const IntegralImage ii(white);
  EXPECT_EQ(ii.box(0, 0, 300, 300), 300LL * 300 * 255);
  EXPECT_EQ(ii.box(10, 20, 3, 4), 12LL * 255);
  EXPECT_THROW(IntegralImage(cv::Mat(4, 4, CV_32F)), Error);
}

TEST(Surf, FilterSidesAsPublished) {
  const int expected[4][4] = {{9, 15, 21, 27}, {15, 27, 39, 51}, {27, 51, 75, 99}, {51, 99, 147, 195}};
  for (int o = 0; o < 4; ++o)
    for (int l = 0; l < 4; ++l) EXPECT_EQ(surf_filter_side(o, l), expected[o][l]) << o << "," << l;
}

// A Gaussian blob of sigma s maximises the scale-normalised Hessian determinant at scale s. The
// paper maps side 9 to sigma 1.2 (side 7.5 s), but the box filters' own peak is lower: with lobes
// of height side/3 the continuous box response on a blob peaks at side 5.05 s, and pixel
// discretisation lifts that a little; so the side must lie in [5 s, 6.5 s] and be the same
// multiple of s for every blob (scale covariance).
TEST(Surf, FindsGaussianBlobsAtTheirPositionAndScale) {
  const std::vector<cv::Vec4d> blobs = {{60.3, 70.6, 3.0, -90}, {170.0, 80.4, 5.0, 90}, {120.7, 180.2, 8.0, -90}};
  const cv::Mat img = blob_image({260, 260}, blobs);
  SurfOptions o;
  o.parallel = false;
  const FeatureSet f = surf_detect_and_describe(img, o);
  std::vector<double> side_over_sigma;
  for (const cv::Vec4d& b : blobs) {
    const Keypoint* k = nullptr;  // the strongest keypoint near the blob
    for (const Keypoint& c : f.keypoints)
      if (std::hypot(c.x - b[0], c.y - b[1]) < 0.35 * b[2] && (!k || c.response > k->response)) k = &c;
    ASSERT_NE(k, nullptr) << "no keypoint within 0.35 sigma of the blob of sigma " << b[2];
    EXPECT_LT(std::hypot(k->x - b[0], k->y - b[1]), 0.1 * b[2]) << "blob sigma " << b[2];
    EXPECT_GE(k->size, 5.0 * b[2]) << "blob sigma " << b[2];
    EXPECT_LE(k->size, 6.5 * b[2]) << "blob sigma " << b[2];
    side_over_sigma.push_back(k->size / b[2]);
    // Dark blob: intensity minimum, positive trace.
    EXPECT_EQ(k->laplacian, b[3] < 0 ? 1 : -1) << "blob sigma " << b[2];
  }
  const auto [lo, hi] = std::minmax_element(side_over_sigma.begin(), side_over_sigma.end());
  EXPECT_LT(*hi / *lo, 1.12);
}

// The published layout searches from side 15 (sigma ~2.7 px); the side-3 layer adds side 9.
TEST(Surf, FinestLayerFindsSmallBlobs) {
  const cv::Mat img = blob_image({120, 120}, {{60.4, 59.7, 1.8, -90}});
  SurfOptions published, fine;
  published.finest_layer = false;
  fine.finest_layer = true;
  auto near_blob = [](const FeatureSet& f) {
    int n = 0;
    for (const Keypoint& k : f.keypoints) n += std::hypot(k.x - 60.4, k.y - 59.7) < 0.5;
    return n;
  };
  EXPECT_EQ(near_blob(surf_detect_and_describe(img, published)), 0);
  const FeatureSet f = surf_detect_and_describe(img, fine);
  ASSERT_EQ(near_blob(f), 1);
  for (const Keypoint& k : f.keypoints)
    if (std::hypot(k.x - 60.4, k.y - 59.7) < 0.5) {
      EXPECT_GE(k.size, 5.0 * 1.8);
      EXPECT_LE(k.size, 6.5 * 1.8);
    }
}

TEST(Surf, MaskRestrictsDetectionAndStrongestN) {
  const cv::Mat img = make_textured_image({320, 240}, 5);
  SurfOptions o;
  o.hessian_threshold = 100;  // enough keypoints for the counts below (the default 400 gives 83)
  const FeatureSet all = surf_detect_and_describe(img, o);
  ASSERT_GT(all.keypoints.size(), 100u);
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  mask(cv::Rect(0, 0, 160, 240)).setTo(255);
  o.mask = mask;
  const FeatureSet left = surf_detect_and_describe(img, o);
  ASSERT_GT(left.keypoints.size(), 20u);
  for (const Keypoint& k : left.keypoints) EXPECT_LT(std::lround(k.x), 160);
  SurfOptions top = o;
  top.mask = cv::Mat();
  top.max_features = 50;
  const FeatureSet best = surf_detect_and_describe(img, top);
  ASSERT_EQ(best.keypoints.size(), 50u);
  std::vector<float> responses;
  for (const Keypoint& k : all.keypoints) responses.push_back(k.response);
  std::sort(responses.rbegin(), responses.rend());
  EXPECT_GE(best.keypoints.back().response, responses[60]);  // the weakest kept beats the 61st of all
  EXPECT_EQ(best.descriptors.rows, 50);
  EXPECT_EQ(best.descriptors.cols, 64);
  SurfOptions ext;
  ext.extended = true;
  EXPECT_EQ(surf_detect_and_describe(img, ext).descriptors.cols, 128);
  SurfOptions bad;
  bad.mask = cv::Mat(10, 10, CV_8U);
  EXPECT_THROW(surf_detect_and_describe(img, bad), Error);
  EXPECT_THROW(surf_detect_and_describe(cv::Mat(20, 20, CV_8U, cv::Scalar(0)), SurfOptions{}), Error);
}

TEST(Surf, ThreadedAndSingleThreadedAgree) {
  const cv::Mat img = make_textured_image({320, 240}, 9);
  SurfOptions a, b;
  b.parallel = false;
  const FeatureSet fa = surf_detect_and_describe(img, a), fb = surf_detect_and_describe(img, b);
  ASSERT_EQ(fa.keypoints.size(), fb.keypoints.size());
  for (size_t i = 0; i < fa.keypoints.size(); ++i) {
    EXPECT_EQ(fa.keypoints[i].x, fb.keypoints[i].x);
    EXPECT_EQ(fa.keypoints[i].angle_deg, fb.keypoints[i].angle_deg);
  }
  EXPECT_EQ(cv::norm(fa.descriptors, fb.descriptors, cv::NORM_INF), 0.0);
}

struct Pair {
  const Keypoint* a;
  const Keypoint* b;
  int ia, ib;
};

// Keypoints of `a` and `b` at the same place (through the 2x3 map) and size.
std::vector<Pair> corresponding(const FeatureSet& a, const FeatureSet& b, const cv::Matx23d& b_from_a, double scale) {
  std::vector<Pair> out;
  for (size_t i = 0; i < a.keypoints.size(); ++i) {
    const Keypoint& k = a.keypoints[i];
    const cv::Vec2d p = b_from_a * cv::Vec3d(k.x, k.y, 1);
    for (size_t j = 0; j < b.keypoints.size(); ++j) {
      const Keypoint& m = b.keypoints[j];
      if (std::hypot(m.x - p[0], m.y - p[1]) < 1.0 && std::abs(m.size / (k.size * scale) - 1) < 0.1) {
        out.push_back({&k, &m, static_cast<int>(i), static_cast<int>(j)});
        break;
      }
    }
  }
  return out;
}

struct RotationBounds {
  double median_deg, p80_deg, nearest_true;
};

void check_rotation(const SurfOptions& o, const RotationBounds& bound, const char* label) {
  const cv::Mat img = make_textured_image({400, 400}, 11);
  const double alpha = 37.0;  // anticlockwise on screen
  const cv::Matx23d M(cv::getRotationMatrix2D({199.5f, 199.5f}, alpha, 1.0));
  cv::Mat rot;
  cv::warpAffine(img, rot, cv::Mat(M), img.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  const FeatureSet a = surf_detect_and_describe(img, o), b = surf_detect_and_describe(rot, o);
  const std::vector<Pair> pairs = corresponding(a, b, M, 1.0);
  ASSERT_GT(pairs.size(), 80u) << label;
  std::vector<double> errors;
  int nearest_is_true = 0;
  for (const Pair& p : pairs) {
    // Image axes have y down, so an anticlockwise rotation by alpha turns every direction by -alpha.
    errors.push_back(std::abs(angle_diff_deg(p.b->angle_deg, p.a->angle_deg - alpha)));
    const double d_true = cv::norm(a.descriptors.row(p.ia), b.descriptors.row(p.ib));
    double d_other = 1e9;
    for (int j = 0; j < b.descriptors.rows; ++j)
      if (j != p.ib) d_other = std::min(d_other, cv::norm(a.descriptors.row(p.ia), b.descriptors.row(j)));
    nearest_is_true += d_true < d_other;
  }
  std::sort(errors.begin(), errors.end());
  const double share = static_cast<double>(nearest_is_true) / pairs.size();
  std::printf("%s: pairs %zu orientation error median %.2f p80 %.2f degrees, nearest neighbour true %.3f\n", label,
              pairs.size(), errors[errors.size() / 2], errors[errors.size() * 8 / 10], share);
  // A wrong sign or a missing rotation would put the median near 37 or 74 degrees.
  EXPECT_LT(errors[errors.size() / 2], bound.median_deg) << label << ": median orientation error, degrees";
  EXPECT_LT(errors[errors.size() * 8 / 10], bound.p80_deg) << label << ": 80th percentile orientation error, degrees";
  EXPECT_GT(share, bound.nearest_true) << label << ": descriptor nearest neighbour is the true one";
}

TEST(Surf, OrientationAndDescriptorFollowARotation) {
  // The paper's layout at threshold 100, measured: median 5.1 degrees, 80th percentile 13.6,
  // nearest neighbour true for 86 %.
  SurfOptions published;
  published.hessian_threshold = 100;
  published.finest_layer = false;
  check_rotation(published, {7.0, 18.0, 0.78}, "published t100");
  // The defaults (side-3 layer, threshold 400), measured: median 6.2, 80th percentile 18.7, 84 %:
  // the side-9 keypoints' orientation window (radius 6s = 7.2 px) is coarser, so the tail is wider.
  check_rotation(SurfOptions{}, {7.5, 21.0, 0.78}, "default");
}

TEST(Surf, DescriptorIgnoresBrightnessAndContrast) {
  const cv::Mat img = make_textured_image({320, 240}, 13);
  cv::Mat darker;
  img.convertTo(darker, CV_8U, 0.7, 30);  // contrast 0.7, offset +30
  SurfOptions o;
  o.hessian_threshold = 20;
  const FeatureSet a = surf_detect_and_describe(img, o), b = surf_detect_and_describe(darker, o);
  const std::vector<Pair> pairs = corresponding(a, b, cv::Matx23d(1, 0, 0, 0, 1, 0), 1.0);
  ASSERT_GT(pairs.size(), 200u);
  std::vector<double> d;
  for (const Pair& p : pairs) d.push_back(cv::norm(a.descriptors.row(p.ia), b.descriptors.row(p.ib)));
  std::sort(d.begin(), d.end());
  // Unit descriptors of unrelated keypoints lie about 1 apart; rounding to 8 bits moves them by far less.
  EXPECT_LT(d[d.size() / 2], 0.05);
  EXPECT_LT(d[d.size() * 9 / 10], 0.15);
  // Responses scale with contrast squared (0.49).
  EXPECT_NEAR(pairs[0].b->response / pairs[0].a->response, 0.49, 0.05);
}

}  // namespace
}  // namespace furrow::features
