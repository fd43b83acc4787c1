// The Camera-LiDAR panel's overlay, apart from any GL: the 6-DoF nudge applied to
// camera_from_lidar, the projected LiDAR points as coloured image-view points (depth, intensity,
// ring or class), the YOLO boxes and the fused LiDAR obstacles with distance and bearing, and
// where a frame's detection file is. Plain functions so the tests check them directly.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/cloud/fusion.h"
#include "core/cloud/projection.h"
#include "widgets/image_view.h"

namespace furrow::app {

// A hand correction of camera_from_lidar in the LiDAR frame (x forward, y left, z up): the
// LiDAR turned by roll (about x), pitch (about y), yaw (about z), then moved by x, y, z.
struct ExtrinsicNudge {
  double roll_deg = 0, pitch_deg = 0, yaw_deg = 0;
  double x_cm = 0, y_cm = 0, z_cm = 0;
  bool is_zero() const { return roll_deg == 0 && pitch_deg == 0 && yaw_deg == 0 && x_cm == 0 && y_cm == 0 && z_cm == 0; }
};
// camera_from_lidar * lidar_from_nudged: a point p of the nudged LiDAR frame maps to
// camera_from_lidar * (R_z(yaw) R_y(pitch) R_x(roll) p + t).
camera::Pose apply_nudge(const camera::Pose& camera_from_lidar, const ExtrinsicNudge& nudge);

enum class PointColouring { Depth, Intensity, Ring, Class };
inline constexpr const char* kPointColourings[] = {"depth", "intensity", "ring", "class"};

struct PointStyle {
  PointColouring colouring = PointColouring::Depth;
  float alpha = 0.85f;         // 0..1
  float size_px = 2.0f;        // disc radius, screen pixels
  double near_m = 1.0, far_m = 20.0;  // depth colour scale
};

// Class colours (ground, obstacle, above the band, noise, board) and their names for the legend.
ImU32 class_colour(int point_class, float alpha);
inline constexpr int kBoardClass = 5;  // beyond core/cloud's PointClass: on the calibration board
const char* class_name(int point_class);

// One filled disc per projected point. `point_class` (per cloud point, may be empty) is used by
// the class colouring. Returns the number of points added.
size_t add_projected_points(widgets::OverlayLayer& layer, const cloud::ProjectionResult& projected,
                            const cloud::PointCloud& cloud, const std::vector<uint8_t>& point_class,
                            const PointStyle& style);

// YOLO boxes (class and confidence) into `boxes`, and each fused obstacle that reaches the image
// as a box labelled "4.2 m  +12 deg" (horizontal distance, bearing positive to the left).
void add_detections(widgets::OverlayLayer& boxes, const std::vector<io::Detection>& detections);
void add_obstacles(widgets::OverlayLayer& layer, const std::vector<cloud::FusedObstacle>& obstacles);
std::string obstacle_label(const cloud::FusedObstacle& obstacle);

// The YOLO file of an image: <stem>.txt beside it, else in a "labels" folder beside the image
// folder (images/007.png <-> labels/007.txt). Empty when there is none.
std::filesystem::path find_detection_file(const std::filesystem::path& image);

}  // namespace furrow::app
