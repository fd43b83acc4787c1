// Scene rendering: pass 1 casts one ray per pixel centre and labels what it hit; pass 2
// supersamples pixels whose label differs from a neighbour's (edges of objects and squares).
#include "core/synth/scene_image.h"

#include <cmath>

#include <opencv2/core/utility.hpp>

namespace furrow::synth {

namespace {

// Cheap deterministic value noise on a 2 cm lattice: soil grain, stone speckle.
double grain(const Eigen::Vector3d& p) {
  auto h = [](long long x, long long y) {
    std::uint64_t k = static_cast<std::uint64_t>(x) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(y) * 0xc2b2ae3d27d4eb4fULL;
    k ^= k >> 29;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 32;
    return static_cast<double>(k & 0xffff) / 65535.0;
  };
  const double gx = (p.x() + p.z()) / 0.02, gy = (p.y() + p.z()) / 0.02;
  const long long x0 = static_cast<long long>(std::floor(gx)), y0 = static_cast<long long>(std::floor(gy));
  const double fx = gx - x0, fy = gy - y0;
  const double a = h(x0, y0), b = h(x0 + 1, y0), c = h(x0, y0 + 1), d = h(x0 + 1, y0 + 1);
  return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
}

const Eigen::Vector3d kSun = Eigen::Vector3d(-0.4, 0.3, 0.87).normalized();  // world frame, from the ground up

cv::Vec3f shade(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int* label) {
  const auto hit = scene.cast(origin, dir, 1e-6, 500.0);
  if (!hit) {
    *label = -1;
    // Sky: brighter and paler towards the horizon.
    const double up = std::max(0.0, dir.z());
    return cv::Vec3f(static_cast<float>(0.95 - 0.25 * up), static_cast<float>(0.85 - 0.2 * up),
                     static_cast<float>(0.75 - 0.3 * up));
  }
  *label = hit->primitive * 4096 + hit->region + 2;
  const Primitive& prim = scene.primitives[static_cast<size_t>(hit->primitive)];
  double albedo_scale = 1.0;
  if (prim.surface.texture > 0) albedo_scale = 1.0 + prim.surface.texture * (2.0 * grain(hit->point) - 1.0);
  const double lambert = std::max(0.0, hit->normal.dot(kSun));
  const double light = 0.35 + 0.85 * lambert;
  return hit->colour * static_cast<float>(albedo_scale * light);
}

}  // namespace

cv::Mat render_scene_image(const Scene& scene, const RayMap& rays, const camera::Pose& world_from_camera,
                           const ImagingOptions& imaging, std::uint64_t noise_seed) {
  imaging.validate();
  const int w = rays.width(), h = rays.height();
  cv::Mat radiance(h, w, CV_32FC3, cv::Scalar::all(0));
  cv::Mat labels(h, w, CV_32S, cv::Scalar(-2));
  const Eigen::Vector3d origin = world_from_camera.translation;
  const Eigen::Matrix3d& r = world_from_camera.rotation;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
    for (int v = range.start; v < range.end; ++v) {
      for (int u = 0; u < w; ++u) {
        if (!rays.valid(u, v)) continue;
        const Eigen::Vector2d ray = rays.ray(u, v);
        int label = 0;
        radiance.at<cv::Vec3f>(v, u) = shade(scene, origin, (r * Eigen::Vector3d(ray.x(), ray.y(), 1)).normalized(), &label);
        labels.at<int>(v, u) = label;
      }
    }
  });
  const int s = std::max(1, std::min(4, imaging.supersampling));
  if (s > 1) {
    cv::Mat refined = radiance.clone();
    cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& range) {
      for (int v = range.start; v < range.end; ++v) {
        for (int u = 0; u < w; ++u) {
          if (!rays.valid(u, v)) continue;
          const int l = labels.at<int>(v, u);
          const bool edge = (u > 0 && labels.at<int>(v, u - 1) != l) || (u + 1 < w && labels.at<int>(v, u + 1) != l) ||
                            (v > 0 && labels.at<int>(v - 1, u) != l) || (v + 1 < h && labels.at<int>(v + 1, u) != l);
          if (!edge) continue;
          const Eigen::Vector2d ray = rays.ray(u, v);
          const Eigen::Matrix2d j = rays.jacobian(u, v);
          cv::Vec3f sum(0, 0, 0);
          for (int b = 0; b < s; ++b)
            for (int a = 0; a < s; ++a) {
              const Eigen::Vector2d q = ray + j * Eigen::Vector2d((a + 0.5) / s - 0.5, (b + 0.5) / s - 0.5);
              int label = 0;
              sum += shade(scene, origin, (r * Eigen::Vector3d(q.x(), q.y(), 1)).normalized(), &label);
            }
          refined.at<cv::Vec3f>(v, u) = sum / static_cast<float>(s * s);
        }
      }
    });
    radiance = refined;
  }
  std::vector<cv::Mat> channels;
  cv::split(radiance, channels);
  for (size_t c = 0; c < channels.size(); ++c)
    channels[c] = finish_image(channels[c], rays.intrinsics(), imaging, noise_seed * 3 + c);
  cv::Mat out;
  cv::merge(channels, out);
  return out;
}

}  // namespace furrow::synth
