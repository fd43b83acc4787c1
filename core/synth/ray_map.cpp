// Builds the ray map in parallel over rows; each pixel is independent, so the result does not
// depend on the thread count.
#include "core/synth/ray_map.h"

#include <Eigen/LU>
#include <opencv2/core/utility.hpp>

#include "core/util/error.h"

namespace furrow::synth {

RayMap::RayMap(const camera::Intrinsics& in) : intrinsics_(in) {
  require(in.width > 0 && in.height > 0 && in.fx > 0 && in.fy > 0,
          "camera needs a positive image size and focal length to render");
  const size_t n = static_cast<size_t>(in.width) * static_cast<size_t>(in.height);
  xy_.assign(2 * n, 0.0);
  jac_.assign(4 * n, 0.0f);
  valid_.assign(n, 0);
  const double f[4] = {in.fx, in.fy, in.cx, in.cy};
  cv::parallel_for_(cv::Range(0, in.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      for (int u = 0; u < in.width; ++u) {
        const auto ray = camera::try_unproject(in, {u, v});
        if (!ray) continue;
        const size_t i = index(u, v);
        valid_[i] = 1;
        xy_[2 * i] = ray->x();
        xy_[2 * i + 1] = ray->y();
        // Jacobian of the forward projection by central differences, inverted: d ray / d pixel.
        const double h = 1e-6;
        Eigen::Matrix2d jp;
        for (int c = 0; c < 2; ++c) {
          double p_plus[3] = {ray->x(), ray->y(), 1}, p_minus[3] = {ray->x(), ray->y(), 1};
          p_plus[c] += h;
          p_minus[c] -= h;
          double a[2] = {0, 0}, b[2] = {0, 0};
          camera::project_point(in.model, f, in.dist.data(), p_plus, a);
          camera::project_point(in.model, f, in.dist.data(), p_minus, b);
          jp(0, c) = (a[0] - b[0]) / (2 * h);
          jp(1, c) = (a[1] - b[1]) / (2 * h);
        }
        const Eigen::Matrix2d j = jp.inverse();
        jac_[4 * i] = static_cast<float>(j(0, 0));
        jac_[4 * i + 1] = static_cast<float>(j(0, 1));
        jac_[4 * i + 2] = static_cast<float>(j(1, 0));
        jac_[4 * i + 3] = static_cast<float>(j(1, 1));
      }
    }
  });
}

}  // namespace furrow::synth
