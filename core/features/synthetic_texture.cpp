// Textured test images: blobs at many scales give every detector something to find at every
// octave; the noise layer keeps descriptors distinctive.
#include "core/features/synthetic_texture.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace furrow::features {

cv::Mat make_textured_image(cv::Size size, uint64_t seed) {
  require(size.width >= 16 && size.height >= 16, "textured image: size must be at least 16x16");
  cv::RNG rng(seed);
  cv::Mat noise(size, CV_32F), acc(size, CV_32F, cv::Scalar(128));
  rng.fill(noise, cv::RNG::NORMAL, 0, 40);
  cv::GaussianBlur(noise, noise, cv::Size(), 2.5);
  acc += noise;
  const double area = static_cast<double>(size.area());
  const int blobs = static_cast<int>(area / 700.0);
  for (int b = 0; b < blobs; ++b) {
    const double sigma = 1.5 * std::exp(rng.uniform(0.0, std::log(14.0 / 1.5)));
    const double cx = rng.uniform(0.0, static_cast<double>(size.width));
    const double cy = rng.uniform(0.0, static_cast<double>(size.height));
    const double amp = (rng.uniform(0, 2) ? 1.0 : -1.0) * rng.uniform(40.0, 110.0);
    const double ex = rng.uniform(0.35, 1.0);  // elongated along a random axis, so orientation is defined
    const double axis = rng.uniform(0.0, CV_PI);
    const double ca = std::cos(axis), sa = std::sin(axis);
    const int r = static_cast<int>(std::ceil(3 * sigma / ex));
    const int x0 = std::max(0, static_cast<int>(cx) - r), x1 = std::min(size.width - 1, static_cast<int>(cx) + r);
    const int y0 = std::max(0, static_cast<int>(cy) - r), y1 = std::min(size.height - 1, static_cast<int>(cy) + r);
    const double inv = 1.0 / (2 * sigma * sigma);
    for (int y = y0; y <= y1; ++y) {
      float* row = acc.ptr<float>(y);
      for (int x = x0; x <= x1; ++x) {
        const double u = x - cx, v = y - cy;
        const double dx = (u * ca + v * sa) * ex, dy = -u * sa + v * ca;
        row[x] += static_cast<float>(amp * std::exp(-(dx * dx + dy * dy) * inv));
      }
    }
  }
  cv::Mat out;
  acc.convertTo(out, CV_8U);
  return out;
}

HomographyPair make_homography_pair(const cv::Mat& first, const HomographyPairOptions& o) {
  require(!first.empty() && first.type() == CV_8UC1, "homography pair: expected an 8-bit grey image");
  require(o.scale > 0 && std::isfinite(o.scale), "homography pair: scale must be > 0");
  const double cx = (first.cols - 1) / 2.0, cy = (first.rows - 1) / 2.0;
  const double a = o.rotation_deg * CV_PI / 180.0;
  const cv::Matx33d to_origin(1, 0, -cx, 0, 1, -cy, 0, 0, 1), back(1, 0, cx, 0, 1, cy, 0, 0, 1);
  const cv::Matx33d rs(o.scale * std::cos(a), -o.scale * std::sin(a), 0, o.scale * std::sin(a), o.scale * std::cos(a),
                       0, o.perspective, 0.5 * o.perspective, 1);
  HomographyPair pair;
  pair.first = first;
  pair.second_from_first = back * rs * to_origin;
  cv::warpPerspective(first, pair.second, cv::Mat(pair.second_from_first), first.size(), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(128));
  if (o.blur_sigma_px > 0) cv::GaussianBlur(pair.second, pair.second, cv::Size(), o.blur_sigma_px);
  if (o.noise_sigma > 0) {
    cv::RNG rng(o.seed);
    cv::Mat n(first.size(), CV_32F), f;
    rng.fill(n, cv::RNG::NORMAL, 0, o.noise_sigma);
    pair.second.convertTo(f, CV_32F);
    f += n;
    f.convertTo(pair.second, CV_8U);
  }
  return pair;
}

}  // namespace furrow::features
