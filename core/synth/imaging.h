// The camera's imaging chain after the scene: exposure, vignetting, optical and motion blur,
// sensor noise and gamma, applied to a linear radiance image to give the 8-bit picture a
// real camera would save. Kept apart from the geometry so every renderer shares it.
#pragma once
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"

namespace furrow::synth {

struct ImagingOptions {
  int supersampling = 8;            // S: S x S samples per pixel where an edge crosses it (1 = none)
  double exposure = 1.0;            // multiplier on scene radiance (0.5 = one stop under)
  double vignetting = 0.25;         // relative light loss at the image corner (0 = none), quadratic fall-off
  double blur_sigma_px = 0.7;       // Gaussian optical blur (lens + focus), pixels; 0 = sharp
  double motion_blur_px = 0.0;      // length of a straight motion streak, pixels; 0 = none
  double motion_blur_angle_deg = 0; // streak direction in the image, degrees from +x towards +y
  double noise_sigma = 1.5;         // sensor noise, grey levels of 255, Gaussian, added in linear light
  double gamma = 2.2;               // encoding gamma: value = 255 * radiance^(1/gamma)

  // Throws furrow::Error for values no camera has (negative blur, gamma <= 0, ...).
  void validate() const;
  // The same chain with no blur, noise, vignetting or gamma: for exact-truth tests.
  static ImagingOptions ideal();
};

// Applies the chain to a CV_32F linear radiance image (0 = black, 1 = white paper at exposure 1).
// Noise comes from one std::mt19937_64 per image row, seeded from `noise_seed` and the row, so
// the output bytes depend only on the inputs, not on the thread count.
cv::Mat finish_image(const cv::Mat& radiance, const camera::Intrinsics& camera, const ImagingOptions& options,
                     std::uint64_t noise_seed);

// A smooth, textured backdrop behind the target (a wall or bench), a function of the ray
// direction so it stays put between views. Deterministic from its seed.
class Backdrop {
 public:
  explicit Backdrop(std::uint64_t seed);
  // The same backdrop seen by another camera of the rig: rays are rotated into the reference
  // camera before lookup (the backdrop is far, so only rotation matters).
  Backdrop seen_from(const Eigen::Matrix3d& reference_from_camera) const;
  // Linear radiance for the normalised ray (x, y, 1).
  double radiance(double x, double y) const;
  // The backdrop as one camera sees it, per pixel centre (CV_32F); computed once per camera.
  cv::Mat render(const class RayMap& rays) const;

 private:
  Eigen::Matrix3d reference_from_camera_ = Eigen::Matrix3d::Identity();
  bool rotated_ = false;
  struct Wave {
    double kx, ky, phase, amplitude;
  };
  double base_ = 0.3;
  Wave waves_[6];
};

}  // namespace furrow::synth
