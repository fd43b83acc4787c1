// Camera-LiDAR solver (see lidar_solver.h). Rotations are refined as small rotation vectors
// applied on the left of a reference rotation that is updated after each solve, so the 1-sigma
// of the rotation is that of a small rotation in the camera frame, free of the rotation-vector
// singularities a LiDAR mounted upside down would hit.
#include "core/calib/lidar_solver.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::calib {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  return a < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct CornerCost {
  Eigen::Vector3d rx;   // R0 * X
  Eigen::Vector2d obs;
  double inv_sigma;
  camera::Model model;
  template <typename T>
  bool operator()(const T* rot, const T* t, const T* intr, T* res) const {
    const T p[3] = {T(rx.x()), T(rx.y()), T(rx.z())};
    T q[3];
    ceres::AngleAxisRotatePoint(rot, p, q);
    for (int k = 0; k < 3; ++k) q[k] += t[k];
    T px[2];
    if (!camera::project_point(model, intr, intr + 4, q, px)) return false;
    res[0] = (px[0] - T(obs.x())) * T(inv_sigma);
    res[1] = (px[1] - T(obs.y())) * T(inv_sigma);
    return true;
  }
};

// One pose's on-board returns against its board's plane, in range: each measured range (less
// the range offset) against where its beam, whose direction is exact, meets the plane. The noise
// is in the range alone, so this is a plain regression. Distances to the plane put the noisy
// point into the regressor instead: orthogonal ones weight each point by the beam-normal cosine
// squared, which depends on the plane being solved and tilted boards away from their beams, and
// even divided by a fixed cosine they biased the depth by about half its 1-sigma (boards 1.5-3 m
// away, 2 cm noise). The plane enters through m = R_e^T n (the board normal in the R0e-rotated
// LiDAR frame) and g = n . (t_b - t_e) (the LiDAR's distance to it), the same for every return
// of the pose, so they and their derivatives are computed once with jets and each return adds a
// dot product and a division: the range of return j along its beam u_j is g / (m . u_j). As fast
// as the 7-residual moment form of the plane distance it replaced (60 seeds, both targets, with
// their scenes: 4.9 s against 4.6 s); one auto-differentiated block per return took 13.3 s.
// A beam within 6 degrees of grazing the board meets its plane too far off for a small tilt:
// left out of the problem and of the noise estimate alike.
bool grazing(const Eigen::Vector3d& normal, const Eigen::Vector3d& beam) { return std::abs(normal.dot(beam)) < 0.1; }

class PoseRangeCost final : public ceres::CostFunction {
 public:
  PoseRangeCost(std::vector<Eigen::Vector3d> beams, std::vector<double> ranges, const Eigen::Vector3d& n0, double inv_sigma)
      : beams_(std::move(beams)), ranges_(std::move(ranges)), n0_(n0), inv_sigma_(inv_sigma) {
    set_num_residuals(static_cast<int>(beams_.size()));
    *mutable_parameter_block_sizes() = {3, 3, 3, 3, 1};  // erot, et, brot, bt, range offset
  }

  bool Evaluate(double const* const* x, double* res, double** jac) const override {
    using J = ceres::Jet<double, 12>;
    J erot[3], et[3], brot[3], bt[3];
    for (int k = 0; k < 3; ++k) {
      erot[k] = J(x[0][k], k), et[k] = J(x[1][k], 3 + k), brot[k] = J(x[2][k], 6 + k), bt[k] = J(x[3][k], 9 + k);
    }
    const J z[3] = {J(n0_.x()), J(n0_.y()), J(n0_.z())};
    J n[3], m[3];
    ceres::AngleAxisRotatePoint(brot, z, n);
    const J back[3] = {-erot[0], -erot[1], -erot[2]};
    ceres::AngleAxisRotatePoint(back, n, m);
    const J g = n[0] * (bt[0] - et[0]) + n[1] * (bt[1] - et[1]) + n[2] * (bt[2] - et[2]);
    const double off = x[4][0];
    for (size_t j = 0; j < beams_.size(); ++j) {
      const Eigen::Vector3d& u = beams_[j];
      const J along = m[0] * u.x() + m[1] * u.y() + m[2] * u.z();
      if (std::abs(along.a) < 1e-3) return false;  // a step turned the plane onto the beam: Ceres shortens it
      const J range = g / along;
      res[j] = (ranges_[j] - off - range.a) * inv_sigma_;
      if (!jac) continue;
      for (size_t b = 0; b < 4; ++b)
        if (jac[b])
          for (size_t k = 0; k < 3; ++k) jac[b][3 * j + k] = -range.v[static_cast<Eigen::Index>(3 * b + k)] * inv_sigma_;
      if (jac[4]) jac[4][j] = -inv_sigma_;
    }
    return true;
  }

 private:
  std::vector<Eigen::Vector3d> beams_;  // R0e * p / |p|
  std::vector<double> ranges_;          // |p|, measured
  Eigen::Vector3d n0_;                  // R0_board * e_z
  double inv_sigma_;
};

// A ring's end point on the board against the board edge it leaves through: the last return
// lies on average half a column spacing inside the edge (uniform over one spacing). The point is
// taken where its ray (the beam's direction, which the LiDAR knows exactly) meets the board's
// plane, not at its measured range: on a board turned 35 degrees the range noise (2 cm) moves the
// return along the board by 1.1 cm, three times the column quantisation, and the plane itself is
// pinned by every on-board point.
struct EdgeCost {
  Eigen::Vector3d u;          // R0e * p / |p|: the beam's direction
  Eigen::Matrix3d r0t;        // R0_board^T
  int axis;                   // 0: a side edge x = +-W/2, 1: y = +-H/2
  double sign, half, expected, inv_sigma;
  template <typename T>
  bool operator()(const T* erot, const T* et, const T* brot, const T* bt, T* res) const {
    const T uu[3] = {T(u.x()), T(u.y()), T(u.z())};
    T dc[3];
    ceres::AngleAxisRotatePoint(erot, uu, dc);  // beam direction, camera frame
    const T o[3] = {et[0] - bt[0], et[1] - bt[1], et[2] - bt[2]};  // LiDAR origin from the board's, camera frame
    const T nb[3] = {-brot[0], -brot[1], -brot[2]};
    T ow[3], dw[3];
    ceres::AngleAxisRotatePoint(nb, o, ow);
    ceres::AngleAxisRotatePoint(nb, dc, dw);
    auto board = [&](const T* v, int k) { return T(r0t(k, 0)) * v[0] + T(r0t(k, 1)) * v[1] + T(r0t(k, 2)) * v[2]; };
    const T lambda = -board(ow, 2) / board(dw, 2);  // along the beam to the plane z = 0
    const T c = board(ow, axis) + lambda * board(dw, axis);
    res[0] = (T(half) - T(sign) * c - T(expected)) * T(inv_sigma);
    return true;
  }
};

struct PriorCost {
  std::vector<double> value, inv_sigma;  // 9 each; inv_sigma 0 where unknown (held fixed by the manifold)
  template <typename T>
  bool operator()(const T* x, T* res) const {
    for (int k = 0; k < 9; ++k) res[k] = (x[k] - T(value[static_cast<size_t>(k)])) * T(inv_sigma[static_cast<size_t>(k)]);
    return true;
  }
};

// The LiDAR's range offset is its bias (measured - true range): the true point is nearer by it.
Eigen::Vector3d corrected(const Eigen::Vector3d& p, double offset) { return p * (1 - offset / p.norm()); }

struct State {
  Eigen::Matrix3d ext_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d ext_t = Eigen::Vector3d::Zero();
  double offset = 0;
  std::vector<camera::Pose> boards;  // camera_from_board per used pose
  std::array<double, 9> intr{};
};

struct Noise {
  double px = 0.3;
  std::vector<double> plane;  // per used pose
  double edge = 0.01;         // ring end points against the board edges, metres
};

struct EdgeObs {
  size_t pose;
  Eigen::Vector3d p;          // LiDAR frame
  int axis;
  double sign, half, expected;
};

// Where a ray from o along d (board frame) meets the board's plane z = 0.
Eigen::Vector3d on_board_plane(const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return o + (-o.z() / d.z()) * d; }

// Which edge each ring end point leaves the board through, under the current state: the
// rectangle side hit first going on along the ring (board_exit). End points leaving near a corner,
// or along an edge, are left out.
std::vector<EdgeObs> edge_observations(const std::vector<const LidarCalPoseInput*>& used, const State& s, double w, double h) {
  std::vector<EdgeObs> out;
  for (size_t i = 0; i < used.size(); ++i) {
    const camera::Pose board_from_lidar = s.boards[i].inverse() * camera::Pose(s.ext_r, s.ext_t);
    for (const RingChord& ch : used[i]->lidar.chords) {
      const Eigen::Vector3d f = board_from_lidar * ch.first, l = board_from_lidar * ch.last;
      Eigen::Vector2d d = (l - f).head<2>();
      if (d.norm() < 0.1) continue;
      d.normalize();
      for (int end = 0; end < 2; ++end) {
        const Eigen::Vector3d q = end ? l : f;
        const Eigen::Vector2d dir = end ? d : Eigen::Vector2d(-d);
        const std::optional<BoardExit> ex = board_exit(q.head<2>(), dir, {w / 2, h / 2});
        if (!ex) continue;
        const int axis = ex->axis;
        const double sign = ex->sign;
        // A beam grazing the board (over 78 degrees from its normal) meets the plane too far
        // from where a small tilt of the plane would put it.
        const Eigen::Vector3d p = end ? ch.last : ch.first;
        const Eigen::Vector3d beam = board_from_lidar.rotation * p.normalized();
        if (std::abs(beam.z()) < 0.2) continue;
        // The edge lies between this return and where the ring's next column would have met the
        // board's plane, on average half way. That local step, not the chord's mean spacing: on
        // a board turned 35 degrees the far edge's columns are wider apart than the near edge's,
        // and the mean moved every board towards its far edge, a 0.4 mm bias in depth that was as
        // large as its 1-sigma.
        double expected = 0.5 * ch.spacing_m * std::abs(dir(axis));
        if (ch.azimuth_step_deg > 0) {
          const double step = (end ? 1 : -1) * ch.azimuth_step_deg / kDeg;
          const Eigen::Vector3d next = board_from_lidar.rotation * (Eigen::AngleAxisd(step, Eigen::Vector3d::UnitZ()) * p.normalized());
          if (std::abs(next.z()) >= 0.2) {
            const Eigen::Vector3d& o = board_from_lidar.translation;
            expected = 0.5 * std::abs((on_board_plane(o, next) - on_board_plane(o, beam))(axis));
          }
        }
        out.push_back({i, p, axis, sign, axis == 0 ? w / 2 : h / 2, expected});
      }
    }
  }
  return out;
}

// As EdgeCost: where the end point's beam meets the board's plane.
double edge_residual(const EdgeObs& e, const State& s) {
  const camera::Pose board_from_lidar = s.boards[e.pose].inverse() * camera::Pose(s.ext_r, s.ext_t);
  const Eigen::Vector3d q = on_board_plane(board_from_lidar.translation, board_from_lidar.rotation * e.p.normalized());
  return e.half - e.sign * q(e.axis) - e.expected;
}

std::array<double, 9> pack(const camera::Intrinsics& in) {
  return {in.fx, in.fy, in.cx, in.cy, in.dist[0], in.dist[1], in.dist[2], in.dist[3], in.dist[4]};
}
camera::Intrinsics unpack(camera::Intrinsics in, const std::array<double, 9>& v) {
  in.fx = v[0], in.fy = v[1], in.cx = v[2], in.cy = v[3];
  for (size_t k = 0; k < 5; ++k) in.dist[k] = v[k + 4];
  return in;
}

// Raw (unwhitened) range errors of the current state to each pose's plane (as PoseRangeCost:
// measured range less offset against the range to the plane along the beam).
std::vector<std::vector<double>> range_residuals(const std::vector<const LidarCalPoseInput*>& used, const State& s) {
  std::vector<std::vector<double>> plane(used.size());
  for (size_t i = 0; i < used.size(); ++i) {
    const Eigen::Vector3d n = s.boards[i].rotation.col(2);
    for (const Eigen::Vector3d& p : used[i]->lidar.points) {
      const Eigen::Vector3d u = s.ext_r * p.normalized();
      if (grazing(n, u)) continue;  // as in build(): not in the problem
      plane[i].push_back(p.norm() - s.offset - n.dot(s.boards[i].translation - s.ext_t) / n.dot(u));
    }
  }
  return plane;
}

Noise estimate_noise(const camera::Intrinsics& in, const std::vector<const LidarCalPoseInput*>& used, const State& s, double w, double h) {
  const std::vector<std::vector<double>> pl = range_residuals(used, s);
  Noise n;
  // Pixels: from each pose's camera-only fit (its PnP pose), whose residuals have 2 x corners - 6
  // degrees of freedom (exactly for a pinhole camera; a fisheye's PnP runs on undistorted points,
  // so there this reads the noise slightly high). The joint fit's residuals are larger, since the LiDAR
  // holds the board poses too: with a plain board's 4 corners (2 degrees of freedom a pose) that
  // read the pixel noise, and with it the sigma, about 1.3 times too large.
  double sum = 0;
  size_t corners = 0;
  for (const LidarCalPoseInput* p : used) {
    const BoardInImage& b = p->image;
    for (size_t k = 0; k < b.object_points.size(); ++k)
      sum += (camera::project(in, b.camera_from_board * b.object_points[k]) - b.image_points[k]).squaredNorm();
    corners += b.object_points.size();
  }
  const double dof = 2.0 * static_cast<double>(corners) - 6.0 * static_cast<double>(used.size());
  n.px = std::max(0.02, std::sqrt(sum / std::max(1.0, dof)));
  for (const auto& r : pl) {
    double ss = 0;
    for (double v : r) ss += v * v;
    n.plane.push_back(std::max(0.002, std::sqrt(ss / std::max(1.0, static_cast<double>(r.size()) - 3.0))));
  }
  // Robust: the edges of boards at a corner or a stray return would dominate a plain RMS.
  std::vector<double> abs_e;
  for (const EdgeObs& e : edge_observations(used, s, w, h)) abs_e.push_back(std::abs(edge_residual(e, s)));
  if (abs_e.size() >= 8) {
    std::nth_element(abs_e.begin(), abs_e.begin() + static_cast<std::ptrdiff_t>(abs_e.size() / 2), abs_e.end());
    n.edge = std::max(0.002, 1.4826 * abs_e[abs_e.size() / 2]);
  }
  return n;
}

struct Built {
  std::unique_ptr<ceres::Problem> problem;
  double erot[3] = {0, 0, 0}, et[3] = {0, 0, 0}, off[1] = {0};
  std::vector<std::array<double, 3>> brot, bt;
  std::array<double, 9> intr{};
  bool intr_free = false;
};

void build(Built& bp, const camera::Intrinsics& in, const camera::Intrinsics& sig, const std::vector<const LidarCalPoseInput*>& used,
           const State& s, const Noise& noise, const LidarCalOptions& o, double w, double h) {
  ceres::Problem::Options po;
  bp.problem = std::make_unique<ceres::Problem>(po);
  ceres::Problem& P = *bp.problem;
  for (int k = 0; k < 3; ++k) bp.et[k] = s.ext_t(k);
  bp.off[0] = s.offset;
  bp.intr = s.intr;
  bp.brot.assign(used.size(), {0, 0, 0});
  bp.bt.resize(used.size());
  for (size_t i = 0; i < used.size(); ++i)
    for (int k = 0; k < 3; ++k) bp.bt[i][static_cast<size_t>(k)] = s.boards[i].translation(k);
  for (size_t i = 0; i < used.size(); ++i) {
    const BoardInImage& b = used[i]->image;
    for (size_t k = 0; k < b.object_points.size(); ++k) {
      auto* c = new ceres::AutoDiffCostFunction<CornerCost, 2, 3, 3, 9>(
          new CornerCost{s.boards[i].rotation * b.object_points[k], b.image_points[k], 1.0 / noise.px, in.model});
      P.AddResidualBlock(c, new ceres::HuberLoss(o.huber_k), bp.brot[i].data(), bp.bt[i].data(), bp.intr.data());
    }
    std::vector<Eigen::Vector3d> beams;
    std::vector<double> ranges;
    for (const Eigen::Vector3d& p : used[i]->lidar.points) {
      const Eigen::Vector3d u = s.ext_r * p.normalized();
      if (grazing(s.boards[i].rotation.col(2), u)) continue;
      beams.push_back(u);
      ranges.push_back(p.norm());
    }
    require(!beams.empty(), "camera-LiDAR calibration: every LiDAR return of " + used[i]->name +
                                " grazes its board (within 6 degrees): turn the board towards the LiDAR");
    P.AddResidualBlock(new PoseRangeCost(std::move(beams), std::move(ranges), s.boards[i].rotation.col(2), 1.0 / noise.plane[i]),
                       nullptr, bp.erot, bp.et, bp.brot[i].data(), bp.bt[i].data(), bp.off);
  }
  for (const EdgeObs& e : edge_observations(used, s, w, h)) {
    auto* c = new ceres::AutoDiffCostFunction<EdgeCost, 1, 3, 3, 3, 3>(new EdgeCost{
        s.ext_r * e.p.normalized(), s.boards[e.pose].rotation.transpose(), e.axis, e.sign, e.half, e.expected, 1.0 / noise.edge});
    P.AddResidualBlock(c, new ceres::HuberLoss(o.huber_k), bp.erot, bp.et, bp.brot[e.pose].data(), bp.bt[e.pose].data());
  }
  if (!o.estimate_range_offset) P.SetParameterBlockConstant(bp.off);
  // Intrinsics: free only in the fields with a known 1-sigma, each held near its value by a prior.
  const std::array<double, 9> sv = pack(sig);
  std::vector<int> fixed;
  PriorCost prior;
  prior.value.assign(s.intr.begin(), s.intr.end());
  for (int k = 0; k < 9; ++k) {
    const double v = sv[static_cast<size_t>(k)];
    const bool known = std::isfinite(v) && v > 0 && !(in.model == camera::Model::Fisheye && k == 8);
    prior.inv_sigma.push_back(known ? 1.0 / v : 0.0);
    if (!known) fixed.push_back(k);
  }
  bp.intr_free = fixed.size() < 9;
  if (!bp.intr_free) {
    P.SetParameterBlockConstant(bp.intr.data());
  } else {
    P.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 9, 9>(new PriorCost(prior)), nullptr, bp.intr.data());
    if (!fixed.empty()) P.SetManifold(bp.intr.data(), new ceres::SubsetManifold(9, fixed));
  }
}

void fold(const Built& bp, State& s) {
  s.ext_r = exp_so3({bp.erot[0], bp.erot[1], bp.erot[2]}) * s.ext_r;
  s.ext_t = {bp.et[0], bp.et[1], bp.et[2]};
  s.offset = bp.off[0];
  s.intr = bp.intr;
  for (size_t i = 0; i < s.boards.size(); ++i) {
    s.boards[i].rotation = exp_so3({bp.brot[i][0], bp.brot[i][1], bp.brot[i][2]}) * s.boards[i].rotation;
    s.boards[i].translation = {bp.bt[i][0], bp.bt[i][1], bp.bt[i][2]};
  }
}

void solve(Built& bp) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, bp.problem.get(), &sum);
}

// Closed-form start: rotation by Kabsch on the board normals (camera vs LiDAR) and on the
// offsets of the board centres from their mean; translation by least squares on the plane
// equations, with the centres as a weak tie for the directions the planes leave open.
void closed_form(const std::vector<const LidarCalPoseInput*>& used, State& s) {
  const size_t n = used.size();
  Eigen::Vector3d mc = Eigen::Vector3d::Zero(), ml = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) mc += s.boards[i].translation, ml += used[i]->lidar.centre;
  mc /= static_cast<double>(n), ml /= static_cast<double>(n);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d nc = s.boards[i].rotation.col(2);
    if (nc.dot(s.boards[i].translation) > 0) nc = -nc;  // towards the camera, as the LiDAR normal points to the LiDAR
    H += used[i]->lidar.normal * nc.transpose();
    H += 0.3 * (used[i]->lidar.centre - ml) * (s.boards[i].translation - mc).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  s.ext_r = svd.matrixV() * D * svd.matrixU().transpose();
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d nc = s.boards[i].rotation.col(2);
    const double w = 1.0 / (0.01 * 0.01), wc = 1.0 / (0.15 * 0.15);
    const double rhs = nc.dot(s.boards[i].translation - s.ext_r * used[i]->lidar.centroid);
    A += w * nc * nc.transpose();
    b += w * nc * rhs;
    A += wc * Eigen::Matrix3d::Identity();
    b += wc * (s.boards[i].translation - s.ext_r * used[i]->lidar.centre);
  }
  s.ext_t = A.ldlt().solve(b);
}

struct Solution {
  State state;
  Noise noise;
  Eigen::Matrix<double, 7, 7> cov = Eigen::Matrix<double, 7, 7>::Zero();  // rot, t, offset
  std::vector<std::string> weak;  // unconstrained directions found in the information matrix
  bool intr_used = false;
};

// Marginal covariance of [ext rotation, ext translation, offset] from the whitened Jacobian.
void covariance(Built& bp, size_t poses, bool offset, Solution& sol) {
  std::vector<double*> blocks = {bp.erot, bp.et};
  if (offset) blocks.push_back(bp.off);
  const size_t ne = offset ? 7 : 6;
  if (bp.intr_free) blocks.push_back(bp.intr.data());
  for (size_t i = 0; i < poses; ++i) blocks.push_back(bp.brot[i].data()), blocks.push_back(bp.bt[i].data());
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  eo.apply_loss_function = true;
  ceres::CRSMatrix crs;
  bp.problem->Evaluate(eo, nullptr, nullptr, nullptr, &crs);
  Eigen::SparseMatrix<double, Eigen::RowMajor> J(crs.num_rows, crs.num_cols);
  std::vector<Eigen::Triplet<double>> trip;
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[static_cast<size_t>(r)]; k < crs.rows[static_cast<size_t>(r) + 1]; ++k)
      trip.emplace_back(r, crs.cols[static_cast<size_t>(k)], crs.values[static_cast<size_t>(k)]);
  J.setFromTriplets(trip.begin(), trip.end());
  const Eigen::MatrixXd Hm = Eigen::MatrixXd(J.transpose() * J);
  const Eigen::Index e = static_cast<Eigen::Index>(ne), rest = Hm.rows() - e;
  const Eigen::MatrixXd Hee = Hm.topLeftCorner(e, e), Heb = Hm.topRightCorner(e, rest), Hbb = Hm.bottomRightCorner(rest, rest);
  const Eigen::MatrixXd S = Hee - Heb * Hbb.ldlt().solve(Heb.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  const double top = es.eigenvalues().maxCoeff();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(e, e);
  std::vector<bool> unconstrained(ne, false);
  for (Eigen::Index k = 0; k < e; ++k) {
    const double lam = es.eigenvalues()(k);
    const Eigen::VectorXd v = es.eigenvectors().col(k);
    if (lam <= top * 1e-9) {
      for (Eigen::Index j = 0; j < e; ++j)
        if (std::abs(v(j)) > 0.1) unconstrained[static_cast<size_t>(j)] = true;
      const bool rot = v.head(3).norm() > v.segment(3, 3).norm();
      const Eigen::Vector3d d = (rot ? v.head(3) : v.segment(3, 3)).normalized();
      char b[160];
      std::snprintf(b, sizeof b, "%s along [%.2f %.2f %.2f] (camera frame)", rot ? "rotation about" : "translation", d.x(), d.y(), d.z());
      sol.weak.push_back(b);
      continue;
    }
    C += v * v.transpose() / lam;
  }
  sol.cov.topLeftCorner(e, e) = C;
  for (size_t j = 0; j < ne; ++j)
    if (unconstrained[j]) sol.cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) = INFINITY;
}

Solution run(const camera::Intrinsics& in, const camera::Intrinsics& sig, const std::vector<const LidarCalPoseInput*>& used,
             const State& start, const LidarCalOptions& o, bool with_covariance, double w, double h) {
  Solution sol;
  sol.state = start;
  sol.noise = estimate_noise(in, used, sol.state, w, h);
  for (int pass = 0; pass < 2; ++pass) {
    Built bp;
    build(bp, in, sig, used, sol.state, sol.noise, o, w, h);
    solve(bp);
    fold(bp, sol.state);
    sol.noise = estimate_noise(in, used, sol.state, w, h);
  }
  if (with_covariance) {
    Built bp;
    build(bp, in, sig, used, sol.state, sol.noise, o, w, h);
    sol.intr_used = bp.intr_free;
    covariance(bp, used.size(), o.estimate_range_offset, sol);
  }
  return sol;
}

// RMS distance between two outlines, over the 8 ways to pair their corners.
double outline_rms_px(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double best = 1e300;
  for (int start = 0; start < 4; ++start)
    for (int step : {1, 3}) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += (a[static_cast<size_t>(k)] - b[static_cast<size_t>((start + k * step) % 4)]).squaredNorm();
      best = std::min(best, s);
    }
  return std::sqrt(best / 4);
}

}  // namespace

LidarCalResult calibrate_camera_lidar(const camera::Intrinsics& in, const camera::Intrinsics& sig, const LidarTarget& target,
                                      const std::vector<LidarCalPoseInput>& poses, const LidarCalOptions& o) {
  const double w = target.width_m, h = target.height_m;
  Stopwatch clock;
  LidarCalResult r;
  std::vector<const LidarCalPoseInput*> used;
  std::vector<size_t> used_index;
  std::string refused;
  for (size_t i = 0; i < poses.size(); ++i) {
    const LidarCalPoseInput& p = poses[i];
    LidarPoseReport rep;
    rep.name = p.name;
    rep.rings = p.lidar.rings;
    rep.lidar_points = static_cast<int>(p.lidar.points.size());
    rep.plane_rms_mm = p.lidar.plane_rms_m * 1000;
    rep.width_error_mm = p.lidar.width_error_mm;
    rep.height_error_mm = p.lidar.height_error_mm;
    rep.warnings = p.lidar.warnings;
    if (!p.lidar.found) {
      rep.exclusion = "LiDAR: " + p.lidar.reason;
    } else if (p.image.object_points.size() < 4) {
      rep.exclusion = "image: " + (p.image_reason.empty() ? std::string("no board pose") : p.image_reason);
    } else {
      rep.used = true;
      used.push_back(&p);
      used_index.push_back(i);
    }
    if (!rep.used && refused.size() < 600) refused += "\n  " + p.name + ": " + rep.exclusion;
    r.poses.push_back(rep);
  }
  r.poses_used = static_cast<int>(used.size());
  require(r.poses_used >= o.min_poses, "the board was usable in only " + std::to_string(r.poses_used) + " of " +
                                           std::to_string(poses.size()) + " poses, need at least " + std::to_string(o.min_poses) + ":" + refused);
  State start;
  start.intr = pack(in);
  for (const LidarCalPoseInput* p : used) start.boards.push_back(p->image.camera_from_board);
  closed_form(used, start);
  r.initial_camera_from_lidar = {start.ext_r, start.ext_t};
  const Solution sol = run(in, sig, used, start, o, true, w, h);
  r.camera_from_lidar = {sol.state.ext_r, sol.state.ext_t};
  r.range_offset_m = sol.state.offset;
  r.range_offset_estimated = o.estimate_range_offset;
  r.intrinsics_uncertainty_used = sol.intr_used;
  r.covariance = sol.cov.topLeftCorner<6, 6>();
  for (int k = 0; k < 6; ++k) r.sigma(k) = std::sqrt(r.covariance(k, k));
  r.range_offset_sigma_m = o.estimate_range_offset ? std::sqrt(sol.cov(6, 6)) : 0;
  r.rotation_sigma_deg = std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) * kDeg;
  r.translation_sigma_m = std::sqrt(r.covariance.bottomRightCorner<3, 3>().trace());
  r.pixel_sigma_px = sol.noise.px;
  for (double v : sol.noise.plane) r.plane_sigma_m += v / static_cast<double>(sol.noise.plane.size());

  // Per-pose errors against the final solution.
  const camera::Intrinsics fin = unpack(in, sol.state.intr);
  for (size_t u = 0; u < used.size(); ++u) {
    LidarPoseReport& rep = r.poses[used_index[u]];
    const LidarCalPoseInput& p = *used[u];
    const camera::Pose& cb = sol.state.boards[u];
    double ss = 0;
    for (size_t k = 0; k < p.image.object_points.size(); ++k)
      ss += (camera::project(fin, cb * p.image.object_points[k]) - p.image.image_points[k]).squaredNorm();
    rep.image_rms_px = std::sqrt(ss / static_cast<double>(p.image.object_points.size()));
    const Eigen::Vector3d nc = cb.rotation.col(2), nl = r.camera_from_lidar.rotation * p.lidar.normal;
    rep.normal_angle_deg = std::acos(std::min(1.0, std::abs(nc.dot(nl)))) * kDeg;
    rep.centroid_distance_m = std::abs(nc.dot(r.camera_from_lidar * corrected(p.lidar.centroid, r.range_offset_m) - cb.translation));
    std::array<Eigen::Vector2d, 4> from_lidar, from_image;
    bool visible = true;
    for (size_t k = 0; k < 4; ++k) {
      const Eigen::Vector3d pl = r.camera_from_lidar * p.lidar.outline[k];
      visible = visible && pl.z() > 0;
      if (visible) from_lidar[k] = camera::project(fin, pl);
    }
    // The camera's outline: the target's outline corners through the board pose (the LiDAR's
    // rectangle may have its width along either edge, so both are tried).
    const double hw = (p.lidar.outline[1] - p.lidar.outline[0]).norm() / 2, hh = (p.lidar.outline[3] - p.lidar.outline[0]).norm() / 2;
    const std::array<Eigen::Vector3d, 4> ob = {Eigen::Vector3d(-hw, -hh, 0), Eigen::Vector3d(hw, -hh, 0), Eigen::Vector3d(hw, hh, 0), Eigen::Vector3d(-hw, hh, 0)};
    std::array<Eigen::Vector2d, 4> alt;
    for (size_t k = 0; k < 4; ++k) {
      from_image[k] = camera::project(fin, cb * ob[k]);
      alt[k] = camera::project(fin, cb * Eigen::Vector3d(ob[k].y(), ob[k].x(), 0));
    }
    rep.corner_reprojection_px = visible ? std::min(outline_rms_px(from_lidar, from_image), outline_rms_px(from_lidar, alt)) : INFINITY;
  }
  // Leave-one-out: how far the answer moves without each pose.
  if (o.leave_one_out && used.size() > static_cast<size_t>(o.min_poses)) {
    for (size_t u = 0; u < used.size(); ++u) {
      std::vector<const LidarCalPoseInput*> sub;
      State st = sol.state;
      st.boards.clear();
      for (size_t v = 0; v < used.size(); ++v)
        if (v != u) sub.push_back(used[v]), st.boards.push_back(sol.state.boards[v]);
      const Solution loo = run(in, sig, sub, st, o, false, w, h);
      const camera::Pose e(loo.state.ext_r, loo.state.ext_t);
      r.poses[used_index[u]].loo_rotation_deg = e.rotation_angle_deg_to(r.camera_from_lidar);
      r.poses[used_index[u]].loo_translation_m = (e.translation - r.camera_from_lidar.translation).norm();
    }
  }
  // Geometry warnings: the spread of the board normals, and what the information matrix says.
  Eigen::Matrix3d nn = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& v : [&] {
         std::vector<Eigen::Vector3d> ns;
         for (const camera::Pose& b : sol.state.boards) ns.push_back(b.rotation.col(2));
         return ns;
       }())
    nn += v * v.transpose();
  nn /= static_cast<double>(used.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(nn);
  const double spread_deg = std::asin(std::sqrt(std::max(0.0, es.eigenvalues()(1)))) * kDeg;
  const Eigen::Vector3d mean_normal = es.eigenvectors().col(2);
  if (spread_deg < o.min_normal_spread_deg) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "the boards are nearly parallel (normals within %.1f deg of [%.2f %.2f %.2f] in the camera frame): the "
                  "translation across the boards and the rotation about their normal are poorly constrained; turn and tilt the "
                  "board between poses",
                  spread_deg, mean_normal.x(), mean_normal.y(), mean_normal.z());
    r.warnings.push_back(b);
  }
  for (const std::string& w : sol.weak) r.warnings.push_back("unconstrained by these poses: " + w);
  int few = 0;
  for (const LidarPoseReport& p : r.poses)
    if (p.used && !p.warnings.empty()) ++few;
  if (few > 0) r.warnings.push_back(std::to_string(few) + " poses have fewer than 7 rings on the board: expect a larger sigma");
  // A LiDAR whose z axis points down in the camera (camera y is down) is mounted upside down.
  if ((r.camera_from_lidar.rotation * Eigen::Vector3d::UnitZ()).y() > 0.7)
    r.warnings.push_back("the LiDAR's z axis points down: it is mounted upside down (fine if intended; ring 0 is then the highest beam)");
  if (o.estimate_range_offset && std::abs(r.range_offset_m) > 3 * r.range_offset_sigma_m && std::abs(r.range_offset_m) > 0.01)
    r.warnings.push_back("the LiDAR ranges are off by " + fmt("%.3f", r.range_offset_m) + " m: check its calibration");
  r.solve_ms = clock.elapsed_ms();
  return r;
}

}  // namespace furrow::calib
