// Imaging chain: order follows the light: exposure and vignetting on the scene, then optics
// (blur), then the sensor (noise), then the encoder (gamma, 8-bit rounding).
#include "core/synth/imaging.h"

#include <cmath>
#include <random>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "core/synth/ray_map.h"
#include "core/util/error.h"

namespace furrow::synth {

void ImagingOptions::validate() const {
  require(supersampling >= 1 && supersampling <= 16, "supersampling must be between 1 and 16 samples per axis");
  require(exposure > 0, "exposure must be positive");
  require(vignetting >= 0 && vignetting < 1, "vignetting must lie in [0, 1)");
  require(blur_sigma_px >= 0 && blur_sigma_px <= 20, "optical blur sigma must lie in [0, 20] px");
  require(motion_blur_px >= 0 && motion_blur_px <= 200, "motion blur length must lie in [0, 200] px");
  require(noise_sigma >= 0, "noise sigma must not be negative");
  require(gamma > 0, "gamma must be positive");
}

ImagingOptions ImagingOptions::ideal() {
  ImagingOptions o;
  o.vignetting = 0;
  o.blur_sigma_px = 0;
  o.noise_sigma = 0;
  o.gamma = 1;
  return o;
}

cv::Mat finish_image(const cv::Mat& radiance, const camera::Intrinsics& cam, const ImagingOptions& o,
                     std::uint64_t noise_seed) {
  o.validate();
  CV_Assert(radiance.type() == CV_32F);
  cv::Mat img = radiance * o.exposure;
  if (o.vignetting > 0) {
    // Quadratic fall-off with distance from the principal point, `vignetting` lost at the
    // farthest image corner.
    const double dx = std::max(cam.cx, cam.width - 1 - cam.cx), dy = std::max(cam.cy, cam.height - 1 - cam.cy);
    const double r2_max = dx * dx + dy * dy;
    cv::parallel_for_(cv::Range(0, img.rows), [&](const cv::Range& rows) {
      for (int v = rows.start; v < rows.end; ++v) {
        float* row = img.ptr<float>(v);
        const double dv2 = (v - cam.cy) * (v - cam.cy);
        for (int u = 0; u < img.cols; ++u) {
          const double r2 = ((u - cam.cx) * (u - cam.cx) + dv2) / r2_max;
          row[u] = static_cast<float>(row[u] * (1.0 - o.vignetting * r2));
        }
      }
    });
  }
  if (o.blur_sigma_px > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), o.blur_sigma_px, o.blur_sigma_px, cv::BORDER_REFLECT);
  if (o.motion_blur_px > 0) {
    // A line kernel drawn with 8x subpixel precision, normalised to unit sum.
    const int half = static_cast<int>(std::ceil(o.motion_blur_px / 2)) + 1;
    cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const double a = o.motion_blur_angle_deg * CV_PI / 180.0;
    const int steps = std::max(2, static_cast<int>(o.motion_blur_px * 8));
    for (int i = 0; i <= steps; ++i) {
      const double s = (static_cast<double>(i) / steps - 0.5) * o.motion_blur_px;
      const double x = half + s * std::cos(a), y = half + s * std::sin(a);
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      const double fx = x - x0, fy = y - y0;
      kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
      kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
      kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
      kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
    }
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(img, img, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
  }
  cv::Mat out(img.size(), CV_8U);
  const double inv_gamma = 1.0 / o.gamma;
  // A lookup table over 16-bit linear levels keeps gamma cheap and exact to 1/65535.
  std::vector<unsigned char> lut(65536);
  for (int i = 0; i < 65536; ++i)
    lut[static_cast<size_t>(i)] = cv::saturate_cast<unsigned char>(255.0 * std::pow(i / 65535.0, inv_gamma));
  const double sigma = o.noise_sigma / 255.0;
  cv::parallel_for_(cv::Range(0, img.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* in = img.ptr<float>(v);
      if (sigma > 0) {
        std::mt19937_64 rng(noise_seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(v) * 0xd1b54a32d192ed03ULL);
        std::normal_distribution<double> normal(0.0, sigma);
        for (int u = 0; u < img.cols; ++u) in[u] = static_cast<float>(in[u] + normal(rng));
      }
      unsigned char* o8 = out.ptr<unsigned char>(v);
      for (int u = 0; u < img.cols; ++u) {
        const float x = std::min(1.0f, std::max(0.0f, in[u]));
        o8[u] = lut[static_cast<size_t>(x * 65535.0f + 0.5f)];
      }
    }
  });
  return out;
}

Backdrop::Backdrop(std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x6261636b64726f70ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  base_ = 0.22 + 0.15 * unit(rng);
  for (Wave& w : waves_) {
    const double angle = 2 * CV_PI * unit(rng);
    const double k = 2.0 + 10.0 * unit(rng);  // rad per unit of normalised image coordinate
    w = {k * std::cos(angle), k * std::sin(angle), 2 * CV_PI * unit(rng), 0.03 + 0.05 * unit(rng)};
  }
}

Backdrop Backdrop::seen_from(const Eigen::Matrix3d& reference_from_camera) const {
  Backdrop b = *this;
  b.reference_from_camera_ = reference_from_camera;
  b.rotated_ = !reference_from_camera.isIdentity(1e-15);
  return b;
}

cv::Mat Backdrop::render(const RayMap& rays) const {
  cv::Mat out(rays.height(), rays.width(), CV_32F, cv::Scalar(0));
  cv::parallel_for_(cv::Range(0, rays.height()), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* row = out.ptr<float>(v);
      for (int u = 0; u < rays.width(); ++u) {
        if (!rays.valid(u, v)) continue;
        const Eigen::Vector2d r = rays.ray(u, v);
        row[u] = static_cast<float>(radiance(r.x(), r.y()));
      }
    }
  });
  return out;
}

double Backdrop::radiance(double x, double y) const {
  if (rotated_) {
    const Eigen::Vector3d d = reference_from_camera_ * Eigen::Vector3d(x, y, 1.0);
    // Rays turned backwards see the same wall mirrored; it only has to be smooth and fixed.
    const double z = std::abs(d.z()) < 1e-6 ? 1e-6 : std::abs(d.z());
    x = d.x() / z;
    y = d.y() / z;
  }
  double r = base_;
  for (const Wave& w : waves_) r += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
  return std::max(0.02, r);
}

}  // namespace furrow::synth
