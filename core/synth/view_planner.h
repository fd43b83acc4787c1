// Where the board goes in each capture of a simulated calibration session: board centres spread
// over a grid of the image, tilts up to about 45 degrees, a range of distances, small in-plane
// rolls, as a careful technician would hold it; plus "bad" captures on request (motion blur, board
// partly outside the image, no board at all). Deterministic from a seed (std::mt19937_64).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/synth/chessboard.h"

namespace furrow::synth {

enum class CaptureKind { Good, MotionBlur, PartlyOutside, NoBoard };
std::string to_string(CaptureKind kind);  // "good" | "motion_blur" | "partly_outside" | "no_board"

struct ViewPlanOptions {
  int views = 20;                  // good captures
  int motion_blur_views = 0;       // extra captures with the board moving during exposure
  int partly_outside_views = 0;    // extra captures with part of the board outside the image
  int no_board_views = 0;          // extra captures that missed the board
  int grid_cols = 4;               // board centres cycle over a grid_cols x grid_rows grid of the image
  int grid_rows = 3;
  double max_tilt_deg = 45;        // largest out-of-plane tilt of the board
  double max_roll_deg = 15;        // largest in-plane rotation (beyond ~45 the detector's corner order flips)
  double max_view_angle_deg = 65;  // largest angle between the board normal and the line of sight
  double min_fill = 0.30;          // paper width as a fraction of the image width, nearest ...
  double max_fill = 0.65;          // ... and farthest
  double edge_margin_px = 10;      // the paper stays this far inside every image
  double min_square_px = 24;       // every square edge at least this long in every image, so a
                                   // corner refinement window of 11 (23 px, OpenCV's usual) sees one corner
  double exposure_jitter = 0.15;   // per-capture exposure factor in [1 - j, 1 + j] (auto-exposure drift)
  double min_motion_blur_px = 12;  // streak length range of motion-blurred captures
  double max_motion_blur_px = 35;

  void validate() const;  // throws furrow::Error with the offending field
};

// One camera of the rig the board must be visible in: its intrinsics and where it sits
// relative to the rig's reference camera (identity for the reference itself).
struct RigCamera {
  camera::Intrinsics intrinsics;
  camera::Pose camera_from_reference;
};

struct PlannedView {
  CaptureKind kind = CaptureKind::Good;
  std::optional<camera::Pose> reference_from_board;  // empty for NoBoard
  double exposure = 1.0;                             // factor on the imaging exposure
  double motion_blur_px = 0;                         // streak length, MotionBlur only
  double motion_blur_angle_deg = 0;
};

// Good views first, then the bad ones in the order motion blur, partly outside, no board.
// Throws furrow::Error when the board cannot fit the cameras (e.g. far too big for the fill range).
std::vector<PlannedView> plan_views(const ViewPlanOptions& options, const Chessboard& board,
                                    const std::vector<RigCamera>& cameras, std::uint64_t seed);

}  // namespace furrow::synth
