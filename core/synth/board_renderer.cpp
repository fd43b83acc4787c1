// Chessboard ray casting. The board plane maps to the normalised image plane by the homography
// H = [r1 r2 t]; a ray (x, y, 1) hits board point (u, v) with (u, v, 1) ~ H^-1 (x, y, 1).
#include "core/synth/board_renderer.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <opencv2/core/utility.hpp>

#include "core/util/error.h"

namespace furrow::synth {

namespace {

struct PlaneHit {
  bool hit;
  double u, v;
};

inline PlaneHit intersect(const Eigen::Matrix3d& h_inv, double x, double y) {
  const Eigen::Vector3d b = h_inv * Eigen::Vector3d(x, y, 1.0);
  if (!(b.z() > 0)) return {false, 0, 0};  // the plane lies behind the camera along this ray
  return {true, b.x() / b.z(), b.y() / b.z()};
}

// True when the axis-aligned box [u0,u1]x[v0,v1] overlaps [a, b].
inline bool overlaps(double u0, double u1, double v0, double v1, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return u1 >= a.x() && u0 <= b.x() && v1 >= a.y() && v0 <= b.y();
}

}  // namespace

cv::Mat render_board_radiance(const RayMap& rays, const Chessboard& board,
                              const std::optional<camera::Pose>& camera_from_board, const cv::Mat& backdrop,
                              int supersampling) {
  board.validate();
  require(backdrop.type() == CV_32F && backdrop.rows == rays.height() && backdrop.cols == rays.width(),
          "backdrop image must be CV_32F at the camera's resolution");
  const int w = rays.width(), h = rays.height();
  cv::Mat out(h, w, CV_32F, cv::Scalar(0));
  Eigen::Matrix3d h_inv = Eigen::Matrix3d::Zero();
  bool facing = false;
  if (camera_from_board) {
    Eigen::Matrix3d hom;
    hom.col(0) = camera_from_board->rotation.col(0);
    hom.col(1) = camera_from_board->rotation.col(1);
    hom.col(2) = camera_from_board->translation;
    // The printed face is the board's -z side; seen from behind the camera gets the backdrop.
    const Eigen::Vector3d camera_in_board = camera_from_board->inverse().translation;
    facing = camera_in_board.z() < 0 && std::abs(hom.determinant()) > 1e-12;
    if (facing) h_inv = hom.inverse();
  }
  const Eigen::Vector2d squares_min(-board.square_size_m, -board.square_size_m);
  const Eigen::Vector2d squares_max(board.cols * board.square_size_m, board.rows * board.square_size_m);
  const Eigen::Vector2d paper_min = board.paper_min(), paper_max = board.paper_max();
  const int s = std::max(1, supersampling);

  // Radiance along one normalised ray; off the board the (smooth) backdrop of its pixel.
  auto sample = [&](double x, double y, float behind) -> double {
    if (facing) {
      const PlaneHit hit = intersect(h_inv, x, y);
      if (hit.hit) {
        const double r = board.reflectance(hit.u, hit.v);
        if (r >= 0) return r;
      }
    }
    return behind;
  };

  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      float* row = out.ptr<float>(v);
      const float* back = backdrop.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        if (!rays.valid(u, v)) continue;  // outside a fisheye's image circle: black
        const Eigen::Vector2d ray = rays.ray(u, v);
        bool uniform = true;
        if (facing && s > 1) {
          // The pixel's footprint on the board from the chain rule (board point / ray / pixel);
          // if all of it lies in one square, in the margin alone or off the paper, one sample is
          // exact. Enlarged by 10 % so second-order effects cannot hide an edge.
          const Eigen::Vector3d b = h_inv * Eigen::Vector3d(ray.x(), ray.y(), 1.0);
          if (!(b.z() > 0)) {
            uniform = true;  // the plane is behind this ray: backdrop
          } else {
            const double cu = b.x() / b.z(), cv_ = b.y() / b.z();
            Eigen::Matrix2d jb;
            jb << (h_inv(0, 0) - cu * h_inv(2, 0)) / b.z(), (h_inv(0, 1) - cu * h_inv(2, 1)) / b.z(),
                (h_inv(1, 0) - cv_ * h_inv(2, 0)) / b.z(), (h_inv(1, 1) - cv_ * h_inv(2, 1)) / b.z();
            const Eigen::Matrix2d j = jb * rays.jacobian(u, v);
            const double hu = 0.55 * (std::abs(j(0, 0)) + std::abs(j(0, 1)));
            const double hv = 0.55 * (std::abs(j(1, 0)) + std::abs(j(1, 1)));
            const double u0 = cu - hu, u1 = cu + hu, v0 = cv_ - hv, v1 = cv_ + hv;
            const int r00 = board.region(u0, v0);
            if (hu > board.square_size_m / 4 || hv > board.square_size_m / 4) {
              uniform = false;  // grazing view: a pixel spans a large part of a square
            } else if (r00 != board.region(u1, v0) || r00 != board.region(u0, v1) || r00 != board.region(u1, v1)) {
              uniform = false;
            } else if (r00 == -1) {
              uniform = !overlaps(u0, u1, v0, v1, squares_min, squares_max);
            } else if (r00 == -2) {
              uniform = !overlaps(u0, u1, v0, v1, paper_min, paper_max);
            }
          }
        }
        if (uniform) {
          row[u] = static_cast<float>(sample(ray.x(), ray.y(), back[u]));
          continue;
        }
        const Eigen::Matrix2d jr = rays.jacobian(u, v);
        double sum = 0;
        for (int j = 0; j < s; ++j) {
          const double dy = (j + 0.5) / s - 0.5;
          for (int i = 0; i < s; ++i) {
            const double dx = (i + 0.5) / s - 0.5;
            const Eigen::Vector2d r = ray + jr * Eigen::Vector2d(dx, dy);
            sum += sample(r.x(), r.y(), back[u]);
          }
        }
        row[u] = static_cast<float>(sum / (s * s));
      }
    }
  });
  return out;
}

cv::Mat render_board_image(const RayMap& rays, const Chessboard& board,
                           const std::optional<camera::Pose>& camera_from_board, const cv::Mat& backdrop,
                           const ImagingOptions& imaging, std::uint64_t noise_seed) {
  imaging.validate();
  const cv::Mat radiance = render_board_radiance(rays, board, camera_from_board, backdrop, imaging.supersampling);
  return finish_image(radiance, rays.intrinsics(), imaging, noise_seed);
}

std::vector<cv::Point2d> project_corners(const camera::Intrinsics& camera, const Chessboard& board,
                                         const camera::Pose& camera_from_board) {
  std::vector<cv::Point2d> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double f[4] = {camera.fx, camera.fy, camera.cx, camera.cy};
  for (const Eigen::Vector3d& c : board.corners()) {
    const Eigen::Vector3d p = camera_from_board * c;
    double px[2];
    if (camera::project_point(camera.model, f, camera.dist.data(), p.data(), px))
      out.emplace_back(px[0], px[1]);
    else
      out.emplace_back(nan, nan);
  }
  return out;
}

}  // namespace furrow::synth
