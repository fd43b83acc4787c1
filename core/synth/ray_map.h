// Per-pixel rays of one camera, computed once and reused for every view it renders: the exact
// unprojected ray of each pixel centre plus its derivative with respect to the pixel position,
// so supersamples inside a pixel get their ray by a first-order step (error ~1e-4 px for
// realistic lenses, far below the 1e-2 px a corner detector resolves).
#pragma once
#include <vector>

#include <Eigen/Core>

#include "core/camera/camera_model.h"

namespace furrow::synth {

class RayMap {
 public:
  explicit RayMap(const camera::Intrinsics& intrinsics);

  const camera::Intrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }
  // False for pixels that see no forward ray (outside a fisheye's image circle).
  bool valid(int u, int v) const { return valid_[index(u, v)] != 0; }
  // Normalised ray (x, y) with z = 1 of the pixel centre (u, v).
  Eigen::Vector2d ray(int u, int v) const {
    const size_t i = index(u, v);
    return {xy_[2 * i], xy_[2 * i + 1]};
  }
  // d(x, y) / d(u, v) at the pixel centre, row-major 2x2.
  Eigen::Matrix2d jacobian(int u, int v) const {
    const size_t i = index(u, v);
    Eigen::Matrix2d j;
    j << jac_[4 * i], jac_[4 * i + 1], jac_[4 * i + 2], jac_[4 * i + 3];
    return j;
  }

 private:
  size_t index(int u, int v) const { return static_cast<size_t>(v) * static_cast<size_t>(width()) + static_cast<size_t>(u); }
  camera::Intrinsics intrinsics_;
  std::vector<double> xy_;
  std::vector<float> jac_;
  std::vector<unsigned char> valid_;
};

}  // namespace furrow::synth
