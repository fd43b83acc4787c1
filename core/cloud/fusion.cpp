// Obstacle/detection pairing; see fusion.h. Greedy by overlap: the best remaining pair first,
// which is what a technician expects when two stones sit in one detection box.
#include "core/cloud/fusion.h"

#include <algorithm>
#include <cmath>

#include "core/cloud/projection.h"

namespace furrow::cloud {
namespace {

double iou(const FusedObstacle& o, const io::Detection& d) {
  const double w = std::min(o.right, d.right()) - std::max(o.left, d.left());
  const double h = std::min(o.bottom, d.bottom()) - std::max(o.top, d.top());
  if (w <= 0 || h <= 0) return 0;
  const double inter = w * h;
  const double uni = (o.right - o.left) * (o.bottom - o.top) + d.width_px * d.height_px - inter;
  return uni > 0 ? inter / uni : 0;
}

}  // namespace

std::vector<FusedObstacle> fuse_obstacles(const PointCloud& cloud, const std::vector<Cluster>& clusters,
                                          const camera::Intrinsics& intrinsics, const camera::Pose& camera_from_lidar,
                                          const std::vector<io::Detection>& detections, const FusionOptions& options) {
  std::vector<FusedObstacle> out;
  const double w = intrinsics.width, h = intrinsics.height;
  for (size_t c = 0; c < clusters.size(); ++c) {
    FusedObstacle f;
    f.cluster = c;
    f.centroid_robot = options.robot_from_lidar * clusters[c].centroid;
    f.distance_m = std::hypot(f.centroid_robot.x(), f.centroid_robot.y());
    f.bearing_deg = std::atan2(f.centroid_robot.y(), f.centroid_robot.x()) * 180.0 / 3.14159265358979323846;
    std::vector<float> xyz;
    xyz.reserve(3 * clusters[c].indices.size());
    for (uint32_t i : clusters[c].indices) {
      const LidarPoint& p = cloud.points[i];
      xyz.insert(xyz.end(), {p.x, p.y, p.z});
    }
    const size_t n = clusters[c].indices.size();
    std::vector<float> uv(2 * n);
    std::vector<uint8_t> valid(n);
    ProjectionOptions po;
    po.threads = 1;  // obstacles are small; threads would cost more than they save
    project_points(xyz.data(), n, intrinsics, camera_from_lidar, uv.data(), valid.data(), po);
    double l = w, t = h, r = 0, b = 0;
    for (size_t i = 0; i < n; ++i) {
      if (!valid[i]) continue;
      const double u = uv[2 * i], v = uv[2 * i + 1];
      if (u < 0 || u >= w || v < 0 || v >= h) continue;
      f.in_image = true;
      l = std::min(l, u), t = std::min(t, v), r = std::max(r, u), b = std::max(b, v);
    }
    if (f.in_image) f.left = l, f.top = t, f.right = std::max(r, l + 1), f.bottom = std::max(b, t + 1);
    out.push_back(f);
  }
  // Greedy pairing by overlap.
  std::vector<bool> used(detections.size(), false);
  while (true) {
    double best = options.min_iou;
    int bo = -1, bd = -1;
    for (size_t o = 0; o < out.size(); ++o) {
      if (!out[o].in_image || out[o].detection >= 0) continue;
      for (size_t d = 0; d < detections.size(); ++d) {
        if (used[d]) continue;
        const double v = iou(out[o], detections[d]);
        if (v >= best) best = v, bo = static_cast<int>(o), bd = static_cast<int>(d);
      }
    }
    if (bo < 0) break;
    out[static_cast<size_t>(bo)].detection = bd;
    out[static_cast<size_t>(bo)].iou = best;
    used[static_cast<size_t>(bd)] = true;
  }
  return out;
}

}  // namespace furrow::cloud
