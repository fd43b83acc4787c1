// Float projection kernels; see projection.h. The loops are written branch-free over plain
// arrays so GCC vectorises them (4 lanes with SSE2); threads take contiguous chunks.
#include "core/cloud/projection.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/util/error.h"

namespace furrow::cloud {
namespace {

struct Kernel {
  float r[9], t[3];
  float fx, fy, cx, cy;
  float k1, k2, p1, p2, k3;  // fisheye: k1..k4 in k1 k2 p1 p2 (as Intrinsics::dist)
  float min_depth, max_r2;
  bool fisheye;
};

Kernel make_kernel(const camera::Intrinsics& in, const camera::Pose& pose, const ProjectionOptions& o) {
  Kernel k{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) k.r[3 * i + j] = static_cast<float>(pose.rotation(i, j));
    k.t[i] = static_cast<float>(pose.translation(i));
  }
  k.fx = float(in.fx), k.fy = float(in.fy), k.cx = float(in.cx), k.cy = float(in.cy);
  k.k1 = float(in.dist[0]), k.k2 = float(in.dist[1]), k.p1 = float(in.dist[2]), k.p2 = float(in.dist[3]);
  k.k3 = float(in.dist[4]);
  k.min_depth = float(o.min_depth_m);
  k.max_r2 = float(o.max_normalized_radius * o.max_normalized_radius);
  k.fisheye = in.model == camera::Model::Fisheye;
  return k;
}

void pinhole_range(const Kernel& k, const float* xyz, size_t begin, size_t end, float* uv, uint8_t* valid) {
  for (size_t i = begin; i < end; ++i) {
    const float X = xyz[3 * i], Y = xyz[3 * i + 1], Z = xyz[3 * i + 2];
    const float xc = k.r[0] * X + k.r[1] * Y + k.r[2] * Z + k.t[0];
    const float yc = k.r[3] * X + k.r[4] * Y + k.r[5] * Z + k.t[1];
    const float zc = k.r[6] * X + k.r[7] * Y + k.r[8] * Z + k.t[2];
    const bool front = zc > k.min_depth;
    const float iz = 1.0f / (front ? zc : 1.0f);
    const float x = xc * iz, y = yc * iz;
    const float r2 = x * x + y * y;
    const float radial = 1.0f + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));  // eq. 13 (with k3)
    const float xd = x * radial + 2.0f * k.p1 * x * y + k.p2 * (r2 + 2.0f * x * x);  // eq. 14
    const float yd = y * radial + k.p1 * (r2 + 2.0f * y * y) + 2.0f * k.p2 * x * y;
    uv[2 * i] = k.fx * xd + k.cx;
    uv[2 * i + 1] = k.fy * yd + k.cy;
    valid[i] = static_cast<uint8_t>(front & (r2 <= k.max_r2));
  }
}

void fisheye_range(const Kernel& k, const float* xyz, size_t begin, size_t end, float* uv, uint8_t* valid) {
  for (size_t i = begin; i < end; ++i) {
    const float X = xyz[3 * i], Y = xyz[3 * i + 1], Z = xyz[3 * i + 2];
    const float xc = k.r[0] * X + k.r[1] * Y + k.r[2] * Z + k.t[0];
    const float yc = k.r[3] * X + k.r[4] * Y + k.r[5] * Z + k.t[1];
    const float zc = k.r[6] * X + k.r[7] * Y + k.r[8] * Z + k.t[2];
    const bool front = zc > k.min_depth;
    const float iz = 1.0f / (front ? zc : 1.0f);
    const float x = xc * iz, y = yc * iz;
    const float r = std::sqrt(x * x + y * y);
    const float theta = std::atan(r);
    const float t2 = theta * theta;
    const float theta_d = theta * (1.0f + t2 * (k.k1 + t2 * (k.k2 + t2 * (k.p1 + t2 * k.p2))));
    const float scale = r > 1e-9f ? theta_d / r : 1.0f;
    uv[2 * i] = k.fx * x * scale + k.cx;
    uv[2 * i + 1] = k.fy * y * scale + k.cy;
    valid[i] = static_cast<uint8_t>(front);
  }
}

}  // namespace

void project_points(const float* xyz, size_t n, const camera::Intrinsics& intrinsics,
                    const camera::Pose& camera_from_lidar, float* uv, uint8_t* valid, const ProjectionOptions& o) {
  require(intrinsics.fx > 0 && intrinsics.fy > 0, "projection needs positive focal lengths");
  require(o.min_depth_m >= 0 && o.max_normalized_radius > 0, "projection options out of range");
  const Kernel k = make_kernel(intrinsics, camera_from_lidar, o);
  auto run = k.fisheye ? fisheye_range : pinhole_range;
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::clamp(o.threads > 0 ? o.threads : hw, 1, 64);
  constexpr size_t kMinChunk = 16384;  // below this a thread costs more than it saves
  const size_t chunks = std::min<size_t>(static_cast<size_t>(threads), std::max<size_t>(1, n / kMinChunk));
  if (chunks <= 1) {
    run(k, xyz, 0, n, uv, valid);
    return;
  }
  std::vector<std::thread> pool;
  const size_t step = (n + chunks - 1) / chunks;
  for (size_t c = 1; c < chunks; ++c) {
    const size_t b = c * step, e = std::min(n, b + step);
    if (b < e) pool.emplace_back([&, b, e] { run(k, xyz, b, e, uv, valid); });
  }
  run(k, xyz, 0, std::min(n, step), uv, valid);
  for (std::thread& t : pool) t.join();
}

ProjectionResult project_cloud(const PointCloud& cloud, const camera::Intrinsics& intrinsics,
                               const camera::Pose& camera_from_lidar, const ProjectionOptions& o) {
  require(intrinsics.width > 0 && intrinsics.height > 0, "projection needs the image size in the intrinsics");
  const size_t n = cloud.size();
  std::vector<float> xyz(3 * n), uv(2 * n);
  std::vector<uint8_t> valid(n);
  for (size_t i = 0; i < n; ++i) {
    xyz[3 * i] = cloud.points[i].x, xyz[3 * i + 1] = cloud.points[i].y, xyz[3 * i + 2] = cloud.points[i].z;
  }
  project_points(xyz.data(), n, intrinsics, camera_from_lidar, uv.data(), valid.data(), o);
  ProjectionResult r;
  const float w = static_cast<float>(intrinsics.width) - 0.5f, h = static_cast<float>(intrinsics.height) - 0.5f;
  for (size_t i = 0; i < n; ++i) {
    if (!valid[i]) {
      ++r.behind;
      continue;
    }
    const float u = uv[2 * i], v = uv[2 * i + 1];
    if (!(u >= -0.5f && u < w && v >= -0.5f && v < h)) {
      ++r.outside;
      continue;
    }
    const camera::Pose& p = camera_from_lidar;
    const float depth = static_cast<float>(p.rotation(2, 0) * cloud.points[i].x + p.rotation(2, 1) * cloud.points[i].y +
                                           p.rotation(2, 2) * cloud.points[i].z + p.translation.z());
    r.points.push_back({u, v, depth, static_cast<uint32_t>(i)});
  }
  return r;
}

}  // namespace furrow::cloud
