// A field scene for ray casting, shared by the simulated LiDAR and the simulated camera:
// ground plane, a chessboard (rectangle of known size, optionally on a stand), boxes (stones,
// clods), cylinders (maize stems, stand legs) and planes (walls, cages). World frame: z up,
// ground at z = 0. Each primitive carries its LiDAR reflectivity and camera colour.
#pragma once
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/camera/pose.h"
#include "core/synth/chessboard.h"

namespace furrow::synth {

struct Surface {
  std::string label;                // "ground", "board", "stone", "stem", "wall", ...
  double reflectivity = 0.3;        // LiDAR diffuse reflectivity 0..1 (intensity = 100 x this, VLP-16 scale)
  cv::Vec3f colour{0.3f, 0.3f, 0.3f};  // linear BGR albedo for the camera
  double texture = 0.0;             // amplitude of a procedural albedo texture (soil grain), 0..1
};

// Infinite plane through `point` with unit `normal` (ground, distant walls).
struct Plane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};
// Finite rectangle: the local x-y plane of `world_from_local`, |x| <= half_x, |y| <= half_y (cage panels).
struct Rectangle {
  camera::Pose world_from_local;
  double half_x = 0.5, half_y = 0.5;
};
// The chessboard's paper at `world_from_board` (board frame as in chessboard.h); the printed
// pattern sets reflectivity and colour.
struct BoardPrimitive {
  Chessboard board;
  camera::Pose world_from_board;
};
// Oriented box with half extents along its local axes (stones, clods).
struct Box {
  camera::Pose world_from_local;
  Eigen::Vector3d half_extents{0.05, 0.05, 0.05};
};
// Finite solid cylinder from `base` along unit `axis` for `length` (stems, stand legs).
struct Cylinder {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius = 0.01;
  double length = 1.0;
};

using Shape = std::variant<Plane, Rectangle, BoardPrimitive, Box, Cylinder>;

struct Primitive {
  Shape shape;
  Surface surface;
  // Bounding sphere for a quick reject, set by Scene::add (radius < 0: unbounded plane).
  Eigen::Vector3d bound_centre = Eigen::Vector3d::Zero();
  double bound_radius = -1;
};

struct Hit {
  double t = 0;                     // distance along the (unit) ray, metres
  int primitive = -1;               // index into Scene::primitives
  Eigen::Vector3d point;            // world frame
  Eigen::Vector3d normal;           // unit, facing the ray origin
  double reflectivity = 0;          // at the hit point (board squares differ)
  cv::Vec3f colour;                 // albedo at the hit point
  int region = 0;                   // board region label at the hit (chessboard.h), 0 elsewhere
};

struct Scene {
  std::vector<Primitive> primitives;

  int add(Shape shape, Surface surface);  // returns the index; add primitives only through it
  // Nearest hit along origin + t * direction (direction unit) with t in (t_min, t_max).
  std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                          double t_max) const;
  // Distance from `p` to primitive `index`'s surface, metres (for tests: points lie on it).
  double distance_to(int index, const Eigen::Vector3d& p) const;
};

// A chessboard on a simple stand: the board plus two legs (cylinders) under its lower edge.
// Returns the board's primitive index.
int add_board_on_stand(Scene& scene, const Chessboard& board, const camera::Pose& world_from_board, bool stand = true);

}  // namespace furrow::synth
