// The Camera-LiDAR overlay; see camera_lidar_overlay.h.
#include "app/panels/camera_lidar_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

#include <Eigen/Geometry>

#include "core/cloud/filters.h"
#include "widgets/plots.h"

namespace furrow::app {

namespace fs = std::filesystem;

camera::Pose apply_nudge(const camera::Pose& camera_from_lidar, const ExtrinsicNudge& n) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(n.yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(n.pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(n.roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const camera::Pose lidar_from_nudged(r, Eigen::Vector3d(n.x_cm, n.y_cm, n.z_cm) * 0.01);
  return camera_from_lidar * lidar_from_nudged;
}

ImU32 class_colour(int point_class, float alpha) {
  const int a = std::clamp(static_cast<int>(std::lround(alpha * 255)), 0, 255);
  switch (point_class) {
    case cloud::kGround: return IM_COL32(150, 120, 80, a);     // brown
    case cloud::kObstacle: return IM_COL32(240, 70, 60, a);    // red
    case cloud::kAbove: return IM_COL32(90, 200, 90, a);       // green: leaves, stems above the band
    case cloud::kNoise: return IM_COL32(160, 160, 160, a);     // grey
    case kBoardClass: return IM_COL32(60, 170, 255, a);        // blue
    default: return IM_COL32(110, 110, 110, a);
  }
}

const char* class_name(int point_class) {
  switch (point_class) {
    case cloud::kGround: return "ground";
    case cloud::kObstacle: return "obstacle";
    case cloud::kAbove: return "above band";
    case cloud::kNoise: return "noise";
    case kBoardClass: return "board";
    default: return "dropped";
  }
}

size_t add_projected_points(widgets::OverlayLayer& layer, const cloud::ProjectionResult& projected,
                            const cloud::PointCloud& cloud, const std::vector<uint8_t>& point_class,
                            const PointStyle& style) {
  layer.points.reserve(layer.points.size() + projected.points.size());
  const double span = std::max(1e-6, style.far_m - style.near_m);
  const int a = std::clamp(static_cast<int>(std::lround(style.alpha * 255)), 0, 255);
  for (const cloud::ProjectedPoint& p : projected.points) {
    const cloud::LidarPoint& lp = cloud.points[p.index];
    ImU32 c = 0;
    switch (style.colouring) {
      case PointColouring::Depth: c = widgets::colour_scale(std::clamp((p.depth_m - style.near_m) / span, 0.0, 1.0)); break;
      case PointColouring::Intensity: c = widgets::colour_scale(std::clamp(lp.intensity / 255.0, 0.0, 1.0)); break;
      case PointColouring::Ring: c = widgets::colour_scale(std::clamp(lp.ring / 15.0, 0.0, 1.0)); break;
      case PointColouring::Class: c = class_colour(p.index < point_class.size() ? point_class[p.index] : 0, style.alpha); break;
    }
    c = (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(a) << IM_COL32_A_SHIFT);
    layer.add_point({p.u, p.v}, style.size_px, c);
  }
  return projected.points.size();
}

void add_detections(widgets::OverlayLayer& boxes, const std::vector<io::Detection>& detections) {
  constexpr ImU32 kBox = IM_COL32(255, 210, 40, 255);
  for (const io::Detection& d : detections) {
    const float l = static_cast<float>(d.left()), t = static_cast<float>(d.top());
    const float r = static_cast<float>(d.right()), b = static_cast<float>(d.bottom());
    boxes.add_polyline({{l, t}, {r, t}, {r, b}, {l, b}}, kBox, 2.0f, true);
    char text[48];
    std::snprintf(text, sizeof text, "class %d  %.2f", d.class_id, d.confidence);
    boxes.add_label({l, std::max(0.0f, t - 18)}, text, kBox);
  }
}

std::string obstacle_label(const cloud::FusedObstacle& o) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f m  %+.0f deg", o.distance_m, o.bearing_deg);
  return text;
}

void add_obstacles(widgets::OverlayLayer& layer, const std::vector<cloud::FusedObstacle>& obstacles) {
  constexpr ImU32 kPaired = IM_COL32(90, 230, 120, 255), kAlone = IM_COL32(255, 90, 80, 255);
  for (const cloud::FusedObstacle& o : obstacles) {
    if (!o.in_image) continue;
    const ImU32 c = o.detection >= 0 ? kPaired : kAlone;
    const float l = static_cast<float>(o.left), t = static_cast<float>(o.top);
    const float r = static_cast<float>(o.right), b = static_cast<float>(o.bottom);
    layer.add_polyline({{l, t}, {r, t}, {r, b}, {l, b}}, c, 1.5f, true);
    layer.add_label({l, b + 2}, obstacle_label(o), c);
  }
}

fs::path find_detection_file(const fs::path& image) {
  std::error_code ec;
  const std::string name = image.stem().string() + ".txt";
  if (fs::path p = image.parent_path() / name; fs::is_regular_file(p, ec)) return p;
  if (fs::path p = image.parent_path().parent_path() / "labels" / name; fs::is_regular_file(p, ec)) return p;
  return {};
}

}  // namespace furrow::app
