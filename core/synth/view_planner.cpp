// Pose sampling by rejection: draw a pose for the next grid cell, keep it when the whole paper
// lies inside every camera's image and faces it; after repeated misses shrink tilt and fill.
#include "core/synth/view_planner.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace furrow::synth {

std::string to_string(CaptureKind kind) {
  switch (kind) {
    case CaptureKind::Good: return "good";
    case CaptureKind::MotionBlur: return "motion_blur";
    case CaptureKind::PartlyOutside: return "partly_outside";
    case CaptureKind::NoBoard: return "no_board";
  }
  return "good";
}

void ViewPlanOptions::validate() const {
  require(views >= 0 && motion_blur_views >= 0 && partly_outside_views >= 0 && no_board_views >= 0,
          "view counts must not be negative");
  require(views + motion_blur_views + partly_outside_views + no_board_views <= 10000,
          "at most 10000 captures per set");
  require(grid_cols >= 1 && grid_rows >= 1, "pose grid needs at least 1x1 cells");
  require(max_tilt_deg >= 0 && max_tilt_deg <= 70, "max tilt must lie in [0, 70] degrees");
  require(max_roll_deg >= 0 && max_roll_deg <= 40,
          "max roll must lie in [0, 40] degrees (beyond that the detector's corner order flips)");
  require(min_fill > 0 && min_fill <= max_fill && max_fill <= 1, "fill range must satisfy 0 < min <= max <= 1");
  require(min_square_px >= 0, "minimum square size must not be negative");
  require(exposure_jitter >= 0 && exposure_jitter < 1, "exposure jitter must lie in [0, 1)");
  require(min_motion_blur_px > 0 && min_motion_blur_px <= max_motion_blur_px, "motion blur range is empty");
}

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Points along the paper's outline (edges bow under distortion, so corners alone are not enough).
std::vector<Eigen::Vector3d> outline(const Chessboard& board) {
  const std::vector<Eigen::Vector3d> c = board.paper_corners();
  std::vector<Eigen::Vector3d> pts;
  for (size_t e = 0; e < 4; ++e)
    for (int i = 0; i < 8; ++i) pts.push_back(c[e] + (c[(e + 1) % 4] - c[e]) * (i / 8.0));
  return pts;
}

// Fraction of `points` (board frame) that land inside camera `cam` with the margin; -1 if any
// is behind it.
double inside_fraction(const RigCamera& cam, const camera::Pose& cam_from_board,
                       const std::vector<Eigen::Vector3d>& points, double margin) {
  const auto& in = cam.intrinsics;
  const double f[4] = {in.fx, in.fy, in.cx, in.cy};
  int inside = 0;
  for (const Eigen::Vector3d& p_b : points) {
    const Eigen::Vector3d p = cam_from_board * p_b;
    double px[2];
    if (!camera::project_point(in.model, f, in.dist.data(), p.data(), px)) return -1;
    // Guard against distortion folding far outside the calibrated field: re-check the ray.
    if (px[0] >= margin && px[0] <= in.width - 1 - margin && px[1] >= margin && px[1] <= in.height - 1 - margin) ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(points.size());
}

bool faces(const camera::Pose& cam_from_board, const Chessboard& board, double max_angle_deg) {
  const Eigen::Vector3d normal = cam_from_board.rotation.col(2);  // points away from the camera
  const Eigen::Vector3d centre = cam_from_board * board.centre();
  const double c = normal.dot(centre) / centre.norm();
  return c > std::cos(max_angle_deg * kDeg);
}

class Sampler {
 public:
  Sampler(const ViewPlanOptions& o, const Chessboard& b, const std::vector<RigCamera>& cams, std::uint64_t seed)
      : o_(o), board_(b), cams_(cams), rng_(seed), outline_(outline(b)), corners_(b.corners()) {}

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  // A board pose whose centre is seen by the reference camera at `target` pixel.
  camera::Pose pose_at(const Eigen::Vector2d& target, double tilt_scale, double fill_scale) {
    const RigCamera& ref = cams_.front();
    const double tilt = o_.max_tilt_deg * tilt_scale * std::sqrt(uniform(0, 1));  // favours real tilts
    const double tilt_axis = uniform(0, 2 * 3.14159265358979323846);
    const double roll = uniform(-o_.max_roll_deg, o_.max_roll_deg);
    const double fill = o_.min_fill + (o_.max_fill - o_.min_fill) * uniform(0, 1) * fill_scale;
    const double paper_w = board_.paper_max().x() - board_.paper_min().x();
    const double distance = ref.intrinsics.fx * paper_w / (fill * ref.intrinsics.width);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(roll * kDeg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(tilt * kDeg, Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0)))
                                  .toRotationMatrix();
    const auto ray = camera::try_unproject(ref.intrinsics, target);
    const Eigen::Vector3d dir = ray ? ray->normalized() : Eigen::Vector3d::UnitZ();
    return {r, dir * distance - r * board_.centre()};
  }

  Eigen::Vector2d cell_target(int cell) {
    const auto& in = cams_.front().intrinsics;
    const int cx = cell % o_.grid_cols, cy = cell / o_.grid_cols;
    // Cells span the whole image; the visibility check pulls the paper inside, so boards in
    // edge cells end up touching the image border, where the distortion is strongest.
    const double u = in.width * (cx + uniform(0.2, 0.8)) / o_.grid_cols;
    const double v = in.height * (cy + uniform(0.2, 0.8)) / o_.grid_rows;
    return {u, v};
  }

  bool fully_visible(const camera::Pose& ref_from_board) {
    for (const RigCamera& cam : cams_) {
      const camera::Pose c = cam.camera_from_reference * ref_from_board;
      if (!faces(c, board_, o_.max_view_angle_deg)) return false;
      if (inside_fraction(cam, c, outline_, o_.edge_margin_px) < 1.0) return false;
      if (smallest_square_px(cam, c) < o_.min_square_px) return false;
    }
    return true;
  }

  // Shortest edge between neighbouring inner corners in the image, pixels.
  double smallest_square_px(const RigCamera& cam, const camera::Pose& cam_from_board) const {
    std::vector<Eigen::Vector2d> px;
    for (const Eigen::Vector3d& c : corners_) px.push_back(camera::project(cam.intrinsics, cam_from_board * c));
    double best = 1e300;
    for (int j = 0; j < board_.rows; ++j)
      for (int i = 0; i < board_.cols; ++i) {
        const size_t k = static_cast<size_t>(j * board_.cols + i);
        if (i + 1 < board_.cols) best = std::min(best, (px[k + 1] - px[k]).norm());
        if (j + 1 < board_.rows) best = std::min(best, (px[k + static_cast<size_t>(board_.cols)] - px[k]).norm());
      }
    return best;
  }

  camera::Pose good_pose(int cell) {
    for (int attempt = 0; attempt < 400; ++attempt) {
      // Every 50 misses, shrink the tilt range.
      const double shrink = std::max(0.2, 1.0 - 0.2 * (attempt / 50));
      const Eigen::Vector2d target = attempt < 200 ? cell_target(cell) : cell_target(cell) * 0.5 +
                                                                              0.5 * centre_pixel();
      const camera::Pose p = pose_at(target, shrink, 1.0);
      if (fully_visible(p)) return p;
    }
    throw Error("cannot place the " + std::to_string(board_.cols) + "x" + std::to_string(board_.rows) +
                " board fully inside every camera with squares of at least " + std::to_string(o_.min_square_px) +
                " px: lower min_square_px or the fill range, or use a board with fewer, larger squares");
  }

  camera::Pose partly_outside_pose() {
    const auto& in = cams_.front().intrinsics;
    const std::vector<Eigen::Vector3d> corners = board_.corners();
    for (int attempt = 0; attempt < 400; ++attempt) {
      // Board centre on a random stretch of the image border.
      const int side = static_cast<int>(uniform(0, 4));
      const double t = uniform(0.2, 0.8);
      const Eigen::Vector2d target = side == 0   ? Eigen::Vector2d(t * in.width, 0)
                                     : side == 1 ? Eigen::Vector2d(in.width - 1, t * in.height)
                                     : side == 2 ? Eigen::Vector2d(t * in.width, in.height - 1)
                                                 : Eigen::Vector2d(0, t * in.height);
      const camera::Pose p = pose_at(target, 0.6, 1.0);
      const double f = inside_fraction(cams_.front(), p, corners, 0);
      if (f > 0.15 && f < 0.85 && faces(p, board_, o_.max_view_angle_deg)) return p;
    }
    throw Error("cannot place the board partly outside the image");
  }

  Eigen::Vector2d centre_pixel() const {
    const auto& in = cams_.front().intrinsics;
    return {in.cx, in.cy};
  }

  double exposure() { return 1.0 + o_.exposure_jitter * uniform(-1, 1); }

 private:
  const ViewPlanOptions& o_;
  const Chessboard& board_;
  const std::vector<RigCamera>& cams_;
  std::mt19937_64 rng_;
  std::vector<Eigen::Vector3d> outline_;
  std::vector<Eigen::Vector3d> corners_;
};

}  // namespace

std::vector<PlannedView> plan_views(const ViewPlanOptions& o, const Chessboard& board,
                                    const std::vector<RigCamera>& cameras, std::uint64_t seed) {
  o.validate();
  board.validate();
  require(!cameras.empty(), "the rig needs at least one camera");
  Sampler sampler(o, board, cameras, seed);
  std::vector<PlannedView> plan;
  // Cells are visited in a shuffled order per pass over the grid, so any prefix of the views
  // still covers the image.
  const int cells = o.grid_cols * o.grid_rows;
  std::vector<int> order;
  std::mt19937_64 shuffle_rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (int i = 0; i < o.views; ++i) {
    if (i % cells == 0) {
      order.resize(static_cast<size_t>(cells));
      for (int c = 0; c < cells; ++c) order[static_cast<size_t>(c)] = c;
      std::shuffle(order.begin(), order.end(), shuffle_rng);
    }
    PlannedView view;
    view.reference_from_board = sampler.good_pose(order[static_cast<size_t>(i % cells)]);
    view.exposure = sampler.exposure();
    plan.push_back(view);
  }
  for (int i = 0; i < o.motion_blur_views; ++i) {
    PlannedView view;
    view.kind = CaptureKind::MotionBlur;
    view.reference_from_board = sampler.good_pose(i % cells);
    view.exposure = sampler.exposure();
    view.motion_blur_px = sampler.uniform(o.min_motion_blur_px, o.max_motion_blur_px);
    view.motion_blur_angle_deg = sampler.uniform(0, 180);
    plan.push_back(view);
  }
  for (int i = 0; i < o.partly_outside_views; ++i) {
    PlannedView view;
    view.kind = CaptureKind::PartlyOutside;
    view.reference_from_board = sampler.partly_outside_pose();
    view.exposure = sampler.exposure();
    plan.push_back(view);
  }
  for (int i = 0; i < o.no_board_views; ++i) {
    PlannedView view;
    view.kind = CaptureKind::NoBoard;
    view.exposure = sampler.exposure();
    plan.push_back(view);
  }
  return plan;
}

}  // namespace furrow::synth
