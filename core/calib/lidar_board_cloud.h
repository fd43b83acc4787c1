// Finds the calibration board in a spinning-LiDAR cloud without hand cropping: each ring is
// split into runs at range jumps, runs of neighbouring rings that touch are grouped, each group
// gets a plane fit, and a rectangle of the target's known size is fitted to its points and to
// the ring end points (the board's side edges). The group of the right size with the most
// rings wins. Per cloud it reports rings on the board, plane RMS, size error and, for a refused
// cloud, why.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calib/lidar_target.h"
#include "core/cloud/filters.h"
#include "core/cloud/point_cloud.h"

namespace furrow::calib {

struct LidarBoardOptions {
  std::optional<cloud::Box> roi;     // hint: only points inside (cloud::parse_box, the CLI's --roi)
  int min_rings = 3;                 // refuse below
  int warn_rings = 7;                // warn below
  double jump_m = 0.2;               // range jump that ends a run on one ring (x5 the point spacing when larger)
  int min_run_points = 5;            // runs with fewer points, or shorter than min_run_length_m,
  double min_run_length_m = 0.1;     // are poles, stand legs, stems
  double max_column_gap = 3.0;       // runs with a mean azimuth gap above this many columns are stem rows, fences
  double size_tolerance_m = 0.05;    // allowed |measured - entered| beyond the quantisation of rings and columns
  double max_plane_rms_m = 0.06;     // a flatter board than this is expected (VLP-16: 2-3 cm range noise)
};

// One ring's crossing of the board: its on-board points in azimuth order.
struct RingChord {
  int ring = 0;
  Eigen::Vector3d first, last;       // end points (LiDAR frame): just inside the side edges
  double spacing_m = 0;              // mean distance between neighbouring columns along the chord (from its runs' ends)
  double azimuth_step_deg = 0;       // the ring's azimuth step, one column (0: unknown)
  int points = 0;
};

struct LidarBoardDetection {
  bool found = false;
  std::string reason;                // why refused (empty when found)
  std::vector<std::string> warnings;
  std::vector<Eigen::Vector3d> points;   // on-board points, LiDAR frame
  std::vector<uint32_t> point_indices;   // points[k] is input cloud point point_indices[k] (class colouring)
  std::vector<RingChord> chords;         // one per ring on the board, ascending ring
  int rings = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, towards the LiDAR
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the on-board points
  double plane_rms_m = 0;
  double ring_spacing_m = 0;         // distance between neighbouring rings on the board
  double measured_width_m = 0, measured_height_m = 0;  // from the cloud, quantisation corrected
  double width_error_mm = 0, height_error_mm = 0;      // measured - entered
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // centre of the fitted rectangle of known size
  std::array<Eigen::Vector3d, 4> outline;              // its corners (LiDAR frame), order around
  int candidates = 0;                // planar groups of 3+ rings considered
};

// Where a ring leaves a rectangle |x| <= half.x(), |y| <= half.y(): from q (in its frame, just
// inside) going on along dir (unit), the side hit first. Empty when the ring runs along that side
// (|dir| across it under 0.5) or leaves within 5 cm of a corner, where the other side could be
// the one crossed. Shared by the detector's outline and the solver's edge terms.
struct BoardExit {
  int axis = 0;      // 0: a side x = +-half.x(), 1: y = +-half.y()
  double sign = 1;   // which of the two
};
std::optional<BoardExit> board_exit(const Eigen::Vector2d& q, const Eigen::Vector2d& dir, const Eigen::Vector2d& half);

LidarBoardDetection detect_lidar_board(const cloud::PointCloud& cloud, const LidarTarget& target,
                                       const LidarBoardOptions& options = {});

// Least-squares plane through points: unit normal (sign arbitrary) and centroid; RMS distance.
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double rms_m = 0;
};
PlaneFit fit_plane_least_squares(const std::vector<Eigen::Vector3d>& points);

}  // namespace furrow::calib
