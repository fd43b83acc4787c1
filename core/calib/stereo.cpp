// Stereo calibration: mono per camera, consensus right_from_left, joint Ceres refinement,
// covariance, E/F, rectification and the disparity-to-depth relation.
#include "core/calib/stereo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "core/calib/reprojection.h"
#include "core/calib/solver_detail.h"
#include "core/calib/uncertainty.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::calib {
namespace {

using detail::Pose;

using detail::decimals;

cv::Matx33d rot(const cv::Vec3d& rvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  return R;
}

double angle_deg(const cv::Matx33d& a, const cv::Matx33d& b) {
  cv::Vec3d r;
  cv::Rodrigues(a * b.t(), r);
  return cv::norm(r) * 180.0 / M_PI;
}

struct Relative {
  cv::Matx33d R;
  cv::Vec3d t;
};

Relative relative(const Pose& left, const Pose& right) {
  const cv::Matx33d Rl = detail::rotation_of(left), Rr = detail::rotation_of(right);
  const cv::Vec3d tl(left[3], left[4], left[5]), tr(right[3], right[4], right[5]);
  Relative rel;
  rel.R = Rr * Rl.t();
  rel.t = tr - rel.R * tl;
  return rel;
}

Pose pose_of(const ViewResult& v) {
  return {v.rvec_camera_from_board[0], v.rvec_camera_from_board[1], v.rvec_camera_from_board[2],
          v.t_camera_from_board_m[0],  v.t_camera_from_board_m[1],  v.t_camera_from_board_m[2]};
}

void to_arrays(const camera::Intrinsics& in, double* intr, double* dist) {
  intr[0] = in.fx, intr[1] = in.fy, intr[2] = in.cx, intr[3] = in.cy;
  for (size_t i = 0; i < 5; ++i) dist[i] = in.dist[i];
}

void from_arrays(const double* intr, const double* dist, camera::Intrinsics& in) {
  in.fx = intr[0], in.fy = intr[1], in.cx = intr[2], in.cy = intr[3];
  for (size_t i = 0; i < 5; ++i) in.dist[i] = dist[i];
}

double rms_of(const std::vector<cv::Point2f>& r) {
  double s = 0;
  for (const cv::Point2f& p : r) s += p.dot(p);
  return r.empty() ? 0 : std::sqrt(s / static_cast<double>(r.size()));
}

}  // namespace

double depth_from_disparity(double disparity_px, double focal_px, double baseline_m) {
  if (!(disparity_px > 0)) return std::numeric_limits<double>::infinity();
  return focal_px * baseline_m / disparity_px;
}

double depth_from_disparity(const Rectification& r, double disparity_px) {
  const double f = r.P1(0, 0);
  const double b = f != 0 ? -r.P2(0, 3) / r.P2(0, 0) : 0;
  return depth_from_disparity(disparity_px, f, std::abs(b));
}

StereoResult calibrate_stereo(const board::Chessboard& board, cv::Size left_size, cv::Size right_size,
                              const std::vector<StereoView>& pairs, const StereoOptions& options, const Progress& progress) {
  const Stopwatch total;
  require(pairs.size() >= 3, "only " + std::to_string(pairs.size()) + " stereo pairs with the board in both images: need at least 3");
  StereoResult result;
  std::vector<View> left_views, right_views;
  for (const StereoView& p : pairs) {
    left_views.push_back({p.left_name, p.left_points});
    right_views.push_back({p.right_name, p.right_points});
  }
  progress.report(0.0, "left camera");
  result.left = calibrate_mono(board, left_size, left_views, options.mono, progress.sub(0.0, 0.3));
  progress.report(0.3, "right camera");
  result.right = calibrate_mono(board, right_size, right_views, options.mono, progress.sub(0.3, 0.6));
  progress.check();

  const std::vector<cv::Point3f> object = board.object_points();
  const size_t n = pairs.size();
  result.pairs.resize(n);
  std::vector<std::vector<cv::Point2f>> right_points(n);
  std::vector<int> candidates;
  std::vector<Relative> rel(n);
  for (size_t i = 0; i < n; ++i) {
    StereoPairResult& pr = result.pairs[i];
    pr.left_name = pairs[i].left_name;
    pr.right_name = pairs[i].right_name;
    right_points[i] = pairs[i].right_points;
    const ViewResult& l = result.left.views[i];
    const ViewResult& r = result.right.views[i];
    if (!l.used || !r.used) {
      pr.exclusion = !l.used ? "left view: " + l.exclusion : "right view: " + r.exclusion;
      continue;
    }
    rel[i] = relative(pose_of(l), pose_of(r));
    candidates.push_back(static_cast<int>(i));
  }
  require(candidates.size() >= 3, "only " + std::to_string(candidates.size()) + " pairs usable in both cameras: need at least 3");

  // Consensus: the pair whose right_from_left agrees with the most others.
  int best = candidates.front(), best_votes = -1;
  for (int i : candidates) {
    int votes = 0;
    for (int j : candidates)
      if (angle_deg(rel[static_cast<size_t>(i)].R, rel[static_cast<size_t>(j)].R) < options.max_pair_disagreement_deg) ++votes;
    if (votes > best_votes) best_votes = votes, best = i;
  }
  const cv::Matx33d R0 = rel[static_cast<size_t>(best)].R;
  std::vector<int> used;
  std::vector<Pose> left_poses(n);
  for (int i : candidates) {
    const size_t k = static_cast<size_t>(i);
    left_poses[k] = pose_of(result.left.views[k]);
    if (angle_deg(rel[k].R, R0) >= options.max_pair_disagreement_deg) {
      std::vector<cv::Point2f> reversed(right_points[k].rbegin(), right_points[k].rend());
      const Relative flipped = relative(left_poses[k], detail::fit_pose(result.right.intrinsics, object, reversed));
      if (angle_deg(flipped.R, R0) < options.max_pair_disagreement_deg) {
        right_points[k] = reversed;
        rel[k] = flipped;
      } else {
        result.pairs[k].exclusion = "its right_from_left disagrees with the others by " + decimals(angle_deg(rel[k].R, R0), 1) +
                                    " deg: board moved between the two exposures?";
        continue;
      }
    }
    used.push_back(i);
  }
  require(used.size() >= 3, "only " + std::to_string(used.size()) + " consistent stereo pairs: need at least 3");
  std::vector<double> tx, ty, tz;
  for (int i : used) {
    tx.push_back(rel[static_cast<size_t>(i)].t[0]);
    ty.push_back(rel[static_cast<size_t>(i)].t[1]);
    tz.push_back(rel[static_cast<size_t>(i)].t[2]);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  cv::Vec3d r0;
  cv::Rodrigues(R0, r0);
  Pose right_from_left{r0[0], r0[1], r0[2], median(tx), median(ty), median(tz)};

  // Joint refinement.
  progress.report(0.6, "joint refinement (Ceres)");
  camera::Intrinsics li = result.left.intrinsics, ri = result.right.intrinsics;
  double lintr[4], ldist[5], rintr[4], rdist[5];
  to_arrays(li, lintr, ldist);
  to_arrays(ri, rintr, rdist);
  ceres::Problem problem;
  const camera::Model model = options.mono.model;
  for (int i : used) {
    const size_t k = static_cast<size_t>(i);
    for (size_t c = 0; c < object.size(); ++c) {
      ceres::LossFunction* l1 = options.mono.robust_loss_px > 0 ? new ceres::HuberLoss(options.mono.robust_loss_px) : nullptr;
      ceres::LossFunction* l2 = options.mono.robust_loss_px > 0 ? new ceres::HuberLoss(options.mono.robust_loss_px) : nullptr;
      problem.AddResidualBlock(CornerResidual::create(model, pairs[k].left_points[c], object[c]), l1, lintr, ldist,
                               left_poses[k].data());
      problem.AddResidualBlock(StereoCornerResidual::create(model, right_points[k][c], object[c]), l2, rintr, rdist,
                               left_poses[k].data(), right_from_left.data());
    }
  }
  detail::set_distortion_manifold(problem, ldist, model, options.mono.estimate_k3);
  detail::set_distortion_manifold(problem, rdist, model, options.mono.estimate_k3);
  if (!options.refine_jointly)
    for (double* b : {lintr, ldist, rintr, rdist}) problem.SetParameterBlockConstant(b);
  ceres::Solver::Summary summary;
  ceres::Solve(detail::solver_options(options.mono.max_iterations), &problem, &summary);
  progress.check();
  from_arrays(lintr, ldist, li);
  from_arrays(rintr, rdist, ri);
  result.left_intrinsics = li;
  result.right_intrinsics = ri;

  // Uncertainty: the same policy as the mono solver (core/calib/uncertainty.h), left poses marginalised.
  {
    const std::vector<std::string> dist_names = detail::distortion_names(model, options.mono.estimate_k3);
    auto named = [](const std::string& camera, std::vector<std::string> names) {
      for (std::string& n : names) n = camera + " " + n;
      return names;
    };
    std::vector<ReportedBlock> reported;
    const std::vector<double> le = corner_effect(li, options.mono.estimate_k3), re = corner_effect(ri, options.mono.estimate_k3);
    if (options.refine_jointly)
      reported = {{lintr, named("left", {"fx", "fy", "cx", "cy"}), {le.begin(), le.begin() + 4}},
                  {ldist, named("left", dist_names), {le.begin() + 4, le.end()}},
                  {rintr, named("right", {"fx", "fy", "cx", "cy"}), {re.begin(), re.begin() + 4}},
                  {rdist, named("right", dist_names), {re.begin() + 4, re.end()}}};
    reported.push_back({right_from_left.data(), {"rotation x", "rotation y", "rotation z", "T x", "T y", "T z"}});
    std::vector<double*> poses;
    for (int i : used) poses.push_back(left_poses[static_cast<size_t>(i)].data());
    const Uncertainty u = estimate_uncertainty(problem, reported, poses);
    result.unobservable = u.unobservable;
    result.uncertainty_method = u.method;
    auto fill = [&](const std::string& camera, const camera::Intrinsics& value, const camera::Intrinsics& mono_sigma,
                    camera::Intrinsics& sigma) {
      sigma = value;
      if (!options.refine_jointly) {
        sigma = mono_sigma;  // intrinsics held at the mono solution: their sigma is the mono one
        return;
      }
      sigma.fx = u.sigma_of(camera + " fx"), sigma.fy = u.sigma_of(camera + " fy");
      sigma.cx = u.sigma_of(camera + " cx"), sigma.cy = u.sigma_of(camera + " cy");
      const std::vector<int> fixed = detail::fixed_distortion_indices(model, options.mono.estimate_k3);
      for (size_t i = 0, f = 0; i < 5; ++i)
        sigma.dist[i] = std::find(fixed.begin(), fixed.end(), static_cast<int>(i)) != fixed.end()
                            ? 0.0
                            : u.sigma_of(camera + " " + dist_names[f++]);
    };
    fill("left", li, result.left.intrinsics_sigma, result.left_sigma);
    fill("right", ri, result.right.intrinsics_sigma, result.right_sigma);
    // Rotation: the covariance of the angle-axis r, mapped to the small error rotation d with
    // R_estimated = exp([d]x) R_true (d in the right camera frame) by the left Jacobian of SO(3).
    const int o = static_cast<int>(u.names.size()) - 6;
    const cv::Vec3d r(right_from_left[0], right_from_left[1], right_from_left[2]);
    const double theta = cv::norm(r);
    const Eigen::Matrix3d K = (Eigen::Matrix3d() << 0, -r[2], r[1], r[2], 0, -r[0], -r[1], r[0], 0).finished();
    Eigen::Matrix3d Jl = Eigen::Matrix3d::Identity();
    if (theta > 1e-9) Jl += (1 - std::cos(theta)) / (theta * theta) * K + (theta - std::sin(theta)) / (theta * theta * theta) * K * K;
    const Eigen::Matrix3d Cd = Jl * u.covariance.block<3, 3>(o, o) * Jl.transpose();
    const Eigen::Matrix3d Ct = u.covariance.block<3, 3>(o + 3, o + 3);
    for (int i = 0; i < 3; ++i) {
      result.rotation_sigma_rad[i] = Cd(i, i) >= 0 ? std::sqrt(Cd(i, i)) : NAN;
      result.T_sigma_m[i] = Ct(i, i) >= 0 ? std::sqrt(Ct(i, i)) : NAN;
    }
    const Eigen::Vector3d t(right_from_left[3], right_from_left[4], right_from_left[5]);
    const Eigen::Vector3d dir = t / std::max(1e-12, t.norm());
    const double vb = dir.dot(Ct * dir);  // first order: d|T| = T^T dT / |T|
    result.baseline_sigma_m = vb >= 0 ? std::sqrt(vb) : NAN;
    if (!u.computed)
      result.warnings.push_back("stereo uncertainty could not be computed: the residuals or their derivatives are not finite");
    if (!u.unobservable.empty()) result.warnings.push_back(unobservable_warning(u.unobservable));
  }

  result.R = detail::rotation_of(right_from_left);
  result.T = cv::Vec3d(right_from_left[3], right_from_left[4], right_from_left[5]);
  result.baseline_m = cv::norm(result.T);
  cv::Vec3d rv(right_from_left[0], right_from_left[1], right_from_left[2]);
  result.rotation_deg = cv::norm(rv) * 180.0 / M_PI;
  const cv::Matx33d Tx(0, -result.T[2], result.T[1], result.T[2], 0, -result.T[0], -result.T[1], result.T[0], 0);
  result.E = Tx * result.R;
  const cv::Matx33d K1 = camera_matrix_of(li), K2 = camera_matrix_of(ri);
  result.F = K2.inv().t() * result.E * K1.inv();
  if (std::abs(result.F(2, 2)) > 1e-12) result.F *= 1.0 / result.F(2, 2);

  // Per-pair residuals.
  double sum2 = 0;
  int count = 0;
  for (int i : used) {
    const size_t k = static_cast<size_t>(i);
    StereoPairResult& pr = result.pairs[k];
    pr.used = true;
    const cv::Vec3d rl(left_poses[k][0], left_poses[k][1], left_poses[k][2]), tl(left_poses[k][3], left_poses[k][4], left_poses[k][5]);
    const std::vector<cv::Point2f> pl = project_board(li, object, rl, tl);
    const cv::Matx33d Rr = result.R * rot(rl);
    cv::Vec3d rr;
    cv::Rodrigues(Rr, rr);
    const std::vector<cv::Point2f> prj = project_board(ri, object, rr, result.R * tl + result.T);
    for (size_t c = 0; c < object.size(); ++c) {
      pr.left_residuals.push_back(pairs[k].left_points[c] - pl[c]);
      pr.right_residuals.push_back(right_points[k][c] - prj[c]);
    }
    pr.left_rms = rms_of(pr.left_residuals);
    pr.right_rms = rms_of(pr.right_residuals);
    pr.pixel_rms = std::sqrt(0.5 * (pr.left_rms * pr.left_rms + pr.right_rms * pr.right_rms));
    sum2 += (pr.left_rms * pr.left_rms + pr.right_rms * pr.right_rms) * static_cast<double>(object.size());
    count += 2 * static_cast<int>(object.size());
  }
  result.pairs_used = static_cast<int>(used.size());
  result.pixel_rms = std::sqrt(sum2 / std::max(1, count));

  // Rectification into the left camera's image size, each camera's outline at its own size.
  progress.report(0.9, "rectification");
  result.rectification = rectify_stereo(li, ri, result.R, result.T, options.rectify_alpha);
  Rectification& rect = result.rectification;
  const cv::Mat R1(rect.R1), R2(rect.R2), P1(rect.P1), P2(rect.P2);
  double dy2 = 0;
  int dyn = 0;
  for (int i : used) {
    const size_t k = static_cast<size_t>(i);
    std::vector<cv::Point2f> a, b;
    if (model == camera::Model::Fisheye) {
      cv::fisheye::undistortPoints(pairs[k].left_points, a, K1, distortion_of(li), R1, P1);
      cv::fisheye::undistortPoints(right_points[k], b, K2, distortion_of(ri), R2, P2);
    } else {
      cv::undistortPoints(pairs[k].left_points, a, K1, distortion_of(li), R1, P1);
      cv::undistortPoints(right_points[k], b, K2, distortion_of(ri), R2, P2);
    }
    for (size_t c = 0; c < a.size(); ++c, ++dyn) dy2 += (a[c].y - b[c].y) * (a[c].y - b[c].y);
  }
  rect.vertical_error_px = std::sqrt(dy2 / std::max(1, dyn));

  for (const std::string& w : result.left.warnings) result.warnings.push_back("left: " + w);
  for (const std::string& w : result.right.warnings) result.warnings.push_back("right: " + w);
  for (const StereoPairResult& p : result.pairs)
    if (!p.exclusion.empty()) result.warnings.push_back("pair '" + p.left_name + "' not used: " + p.exclusion);
  if (std::isfinite(result.baseline_sigma_m) && result.baseline_sigma_m > 0.01 * result.baseline_m)
    result.warnings.push_back("baseline poorly determined: " + decimals(result.baseline_m * 1000, 2) + " +- " +
                              decimals(result.baseline_sigma_m * 1000, 2) + " mm; add pairs at several distances");
  if (rect.vertical_error_px > 1.0)
    result.warnings.push_back("rectified corners differ by " + decimals(rect.vertical_error_px, 2) +
                              " px vertically: the pair is not well calibrated");
  result.success = summary.IsSolutionUsable() && std::isfinite(result.pixel_rms);
  result.total_ms = total.elapsed_ms();
  progress.report(1.0, "done");
  return result;
}

Rectification rectify_stereo(const camera::Intrinsics& left, const camera::Intrinsics& right, const cv::Matx33d& R,
                             const cv::Vec3d& T, double alpha) {
  require(left.width > 0 && left.height > 0 && right.width > 0 && right.height > 0,
          "stereo rectification needs both image sizes (left " + std::to_string(left.width) + "x" + std::to_string(left.height) +
              ", right " + std::to_string(right.width) + "x" + std::to_string(right.height) + ")");
  require(left.model == right.model, "stereo rectification needs both cameras in the same model");
  Rectification rect;
  const cv::Size size(left.width, left.height);
  rect.size = size;
  // OpenCV's rectifiers take one image size for both cameras and use it for each camera's
  // outline (which pixels must stay inside, alpha / balance). Resampling the right camera onto
  // the left pixel grid (K2 scaled by the size ratio; distortion acts on normalised coordinates,
  // so it is unchanged) gives OpenCV the right camera's own outline. R1 R2 P1 P2 live in the
  // rectified frame and do not depend on a camera's pixel grid, so the maps use the true K2.
  const double sx = static_cast<double>(left.width) / right.width, sy = static_cast<double>(left.height) / right.height;
  const cv::Matx33d K1 = camera_matrix_of(left);
  const cv::Matx33d K2 = cv::Matx33d(sx, 0, 0, 0, sy, 0, 0, 0, 1) * camera_matrix_of(right);
  cv::Mat R1, R2, P1, P2, Q;
  if (left.model == camera::Model::Fisheye) {
    // balance 0 keeps only valid pixels (largest focal length), 1 keeps the whole image (smallest).
    const double balance = alpha < 0 ? 0.0 : std::min(alpha, 1.0);
    cv::fisheye::stereoRectify(K1, distortion_of(left), K2, distortion_of(right), size, R, T, R1, R2, P1, P2, Q,
                               cv::CALIB_ZERO_DISPARITY, size, balance, 1.0);
    rect.valid_left = rect.valid_right = cv::Rect(cv::Point(0, 0), size);
  } else {
    cv::stereoRectify(K1, distortion_of(left), K2, distortion_of(right), size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                      alpha, size, &rect.valid_left, &rect.valid_right);
  }
  rect.R1 = cv::Matx33d(R1);
  rect.R2 = cv::Matx33d(R2);
  rect.P1 = cv::Matx34d(P1);
  rect.P2 = cv::Matx34d(P2);
  rect.Q = cv::Matx44d(Q);
  return rect;
}

RectificationMaps rectification_maps(const StereoResult& s) {
  RectificationMaps m;
  const Rectification& r = s.rectification;
  const cv::Matx33d K1 = camera_matrix_of(s.left_intrinsics), K2 = camera_matrix_of(s.right_intrinsics);
  if (s.left_intrinsics.model == camera::Model::Fisheye) {
    cv::fisheye::initUndistortRectifyMap(K1, distortion_of(s.left_intrinsics), r.R1, r.P1, r.size, CV_32FC1, m.left_x, m.left_y);
    cv::fisheye::initUndistortRectifyMap(K2, distortion_of(s.right_intrinsics), r.R2, r.P2, r.size, CV_32FC1, m.right_x, m.right_y);
  } else {
    cv::initUndistortRectifyMap(K1, distortion_of(s.left_intrinsics), r.R1, r.P1, r.size, CV_32FC1, m.left_x, m.left_y);
    cv::initUndistortRectifyMap(K2, distortion_of(s.right_intrinsics), r.R2, r.P2, r.size, CV_32FC1, m.right_x, m.right_y);
  }
  return m;
}

}  // namespace furrow::calib
