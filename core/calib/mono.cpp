// Mono calibration: OpenCV init, Ceres joint refinement, covariance, rejection, warnings.
#include "core/calib/mono.h"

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

struct State {
  double intr[4] = {0, 0, 0, 0};
  double dist[5] = {0, 0, 0, 0, 0};
  std::vector<Pose> poses;  // one per input view (valid for used views)
};

Pose pose_from_cv(const cv::Mat& rvec, const cv::Mat& tvec) {
  Pose p{};
  for (int i = 0; i < 3; ++i) {
    p[static_cast<size_t>(i)] = rvec.at<double>(i);
    p[static_cast<size_t>(3 + i)] = tvec.at<double>(i);
  }
  return p;
}

camera::Intrinsics intrinsics_of(const State& s, camera::Model model, cv::Size size) {
  camera::Intrinsics in;
  in.model = model;
  in.width = size.width;
  in.height = size.height;
  in.fx = s.intr[0];
  in.fy = s.intr[1];
  in.cx = s.intr[2];
  in.cy = s.intr[3];
  for (size_t i = 0; i < 5; ++i) in.dist[i] = s.dist[i];
  if (model == camera::Model::Fisheye) in.dist[4] = 0;
  return in;
}

// Fast start (OpenCV's closed-form homography init + PnP, no distortion); the Ceres refinement
// does the rest. `full_opencv` instead runs cv::calibrateCamera / cv::fisheye::calibrate, the
// fallback when the fast start converges badly (strong distortion).
void initialise(const board::Chessboard& board, cv::Size size, const std::vector<View>& views,
                const std::vector<int>& used, const MonoOptions& options, bool full_opencv, State& s) {
  std::vector<std::vector<cv::Point3f>> object(used.size(), board.object_points());
  std::vector<std::vector<cv::Point2f>> image;
  for (int i : used) image.push_back(views[static_cast<size_t>(i)].image_points);
  std::vector<cv::Mat> rvecs, tvecs;
  for (double& d : s.dist) d = 0;
  if (!full_opencv) {
    const cv::Mat K = cv::initCameraMatrix2D(object, image, size, 0.0);
    s.intr[0] = K.at<double>(0, 0), s.intr[1] = K.at<double>(1, 1), s.intr[2] = K.at<double>(0, 2),
    s.intr[3] = K.at<double>(1, 2);
    for (size_t k = 0; k < used.size(); ++k) {
      cv::Mat rvec, tvec;
      cv::solvePnP(object[k], image[k], K, cv::noArray(), rvec, tvec);
      s.poses[static_cast<size_t>(used[k])] = pose_from_cv(rvec, tvec);
    }
    return;
  }
  bool done = false;
  if (options.model == camera::Model::Fisheye) {
    try {
      cv::Matx33d K;
      cv::Vec4d D;
      cv::fisheye::calibrate(object, image, size, K, D, rvecs, tvecs,
                             cv::fisheye::CALIB_RECOMPUTE_EXTRINSIC | cv::fisheye::CALIB_FIX_SKEW,
                             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-10));
      s.intr[0] = K(0, 0), s.intr[1] = K(1, 1), s.intr[2] = K(0, 2), s.intr[3] = K(1, 2);
      for (int i = 0; i < 4; ++i) s.dist[i] = D[i];
      done = std::isfinite(s.intr[0]) && s.intr[0] > 0;
    } catch (const cv::Exception&) {
      done = false;  // ill-conditioned for OpenCV's fisheye init: start from pinhole
    }
  }
  if (!done) {
    cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D;
    int flags = 0;
    if (options.model == camera::Model::Fisheye)
      flags = cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST;
    else if (!options.estimate_k3)
      flags = cv::CALIB_FIX_K3;
    rvecs.clear();
    tvecs.clear();
    cv::calibrateCamera(object, image, size, K, D, rvecs, tvecs, flags);
    s.intr[0] = K.at<double>(0, 0), s.intr[1] = K.at<double>(1, 1), s.intr[2] = K.at<double>(0, 2),
    s.intr[3] = K.at<double>(1, 2);
    for (int i = 0; i < 5; ++i) s.dist[i] = options.model == camera::Model::Fisheye ? 0.0 : D.at<double>(i);
  }
  for (size_t k = 0; k < used.size(); ++k) s.poses[static_cast<size_t>(used[k])] = pose_from_cv(rvecs[k], tvecs[k]);
}

struct SolveOutcome {
  ceres::Solver::Summary summary;
  Uncertainty uncertainty;  // of fx fy cx cy and the free distortion coefficients
};

SolveOutcome refine(const board::Chessboard& board, cv::Size image_size, const std::vector<View>& views,
                    const std::vector<int>& used, const MonoOptions& options, State& s) {
  const std::vector<cv::Point3f> object = board.object_points();
  ceres::Problem problem;
  for (int i : used) {
    const View& v = views[static_cast<size_t>(i)];
    for (size_t k = 0; k < object.size(); ++k) {
      ceres::LossFunction* loss = options.robust_loss_px > 0 ? new ceres::HuberLoss(options.robust_loss_px) : nullptr;
      problem.AddResidualBlock(CornerResidual::create(options.model, v.image_points[k], object[k]), loss, s.intr, s.dist,
                               s.poses[static_cast<size_t>(i)].data());
    }
  }
  detail::set_distortion_manifold(problem, s.dist, options.model, options.estimate_k3);
  SolveOutcome out;
  ceres::Solve(detail::solver_options(options.max_iterations), &problem, &out.summary);
  std::vector<double*> poses;
  for (int i : used) poses.push_back(s.poses[static_cast<size_t>(i)].data());
  const std::vector<double> effect = corner_effect(intrinsics_of(s, options.model, image_size), options.estimate_k3);
  out.uncertainty = estimate_uncertainty(problem,
                                         {{s.intr, {"fx", "fy", "cx", "cy"}, {effect.begin(), effect.begin() + 4}},
                                          {s.dist, detail::distortion_names(options.model, options.estimate_k3),
                                           {effect.begin() + 4, effect.end()}}},
                                         poses);
  return out;
}

void fill_view(const board::Chessboard& board, const camera::Intrinsics& in, const View& v, const Pose& pose, ViewResult& r) {
  r.name = v.name;
  r.rvec_camera_from_board = cv::Vec3d(pose[0], pose[1], pose[2]);
  r.t_camera_from_board_m = cv::Vec3d(pose[3], pose[4], pose[5]);
  r.tilt_deg = detail::tilt_deg(pose);
  r.projected = project_board(in, board.object_points(), r.rvec_camera_from_board, r.t_camera_from_board_m);
  r.residuals.resize(r.projected.size());
  double sum2 = 0;
  r.max_error_px = 0;
  for (size_t k = 0; k < r.projected.size(); ++k) {
    r.residuals[k] = v.image_points[k] - r.projected[k];
    const double e2 = r.residuals[k].dot(r.residuals[k]);
    sum2 += e2;
    r.max_error_px = std::max(r.max_error_px, std::sqrt(e2));
  }
  r.pixel_rms = std::sqrt(sum2 / static_cast<double>(std::max<size_t>(1, r.projected.size())));
}

}  // namespace

cv::Matx33d camera_matrix_of(const camera::Intrinsics& in) {
  return cv::Matx33d(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
}

cv::Mat distortion_of(const camera::Intrinsics& in) {
  const int n = in.model == camera::Model::Fisheye ? 4 : 5;
  cv::Mat d(1, n, CV_64F);
  for (int i = 0; i < n; ++i) d.at<double>(i) = in.dist[static_cast<size_t>(i)];
  return d;
}

std::vector<cv::Point2f> project_board(const camera::Intrinsics& in, const std::vector<cv::Point3f>& object_points,
                                       const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  const double pose[6] = {rvec[0], rvec[1], rvec[2], tvec[0], tvec[1], tvec[2]};
  const double intr[4] = {in.fx, in.fy, in.cx, in.cy};
  std::vector<cv::Point2f> out;
  out.reserve(object_points.size());
  for (const cv::Point3f& X : object_points) {
    const double p[3] = {X.x, X.y, X.z};
    double pc[3], px[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    ceres::AngleAxisRotatePoint(pose, p, pc);
    for (int i = 0; i < 3; ++i) pc[i] += pose[3 + i];
    camera::project_point(in.model, intr, in.dist.data(), pc, px);
    out.emplace_back(static_cast<float>(px[0]), static_cast<float>(px[1]));
  }
  return out;
}

std::vector<View> views_from_detections(const board::DetectionSet& detections) {
  std::vector<View> views;
  for (const board::ImageDetection& d : detections.images)
    if (d.found()) views.push_back({d.source, d.corners});
  return views;
}

MonoResult calibrate_mono(const board::Chessboard& board, cv::Size image_size, const std::vector<View>& views,
                          const MonoOptions& options, const Progress& progress) {
  const Stopwatch total;
  require(image_size.width > 0 && image_size.height > 0, "image size is not set");
  require(options.view_mask.empty() || options.view_mask.size() == views.size(),
          "view mask has " + std::to_string(options.view_mask.size()) + " entries for " + std::to_string(views.size()) + " views");
  for (const View& v : views)
    require(static_cast<int>(v.image_points.size()) == board.corner_count(),
            "view '" + v.name + "' has " + std::to_string(v.image_points.size()) + " corners, the " + board.size_text() +
                " board has " + std::to_string(board.corner_count()));
  MonoResult result;
  result.views.resize(views.size());
  std::vector<int> used;
  for (size_t i = 0; i < views.size(); ++i) {
    result.views[i].name = views[i].name;
    if (options.view_mask.empty() || options.view_mask[i])
      used.push_back(static_cast<int>(i));
    else
      result.views[i].exclusion = "excluded by hand";
  }
  require(used.size() >= 3, "only " + std::to_string(used.size()) + " usable views: calibration needs at least 3 (10-20 recommended)");

  progress.report(0.0, "initialising (OpenCV)");
  State s;
  s.poses.resize(views.size());
  Stopwatch watch;
  initialise(board, image_size, views, used, options, /*full_opencv=*/false, s);
  result.init_ms = watch.elapsed_ms();
  progress.check();

  watch.restart();
  SolveOutcome outcome = refine(board, image_size, views, used, options, s);
  if (!outcome.summary.IsSolutionUsable() ||
      2.0 * outcome.summary.final_cost > 4.0 * 4.0 * outcome.summary.num_residuals) {  // RMS > ~4 px: bad start
    progress.report(0.05, "initialising (full OpenCV calibration)");
    State fallback;
    fallback.poses.resize(views.size());
    initialise(board, image_size, views, used, options, /*full_opencv=*/true, fallback);
    s = fallback;
    outcome = refine(board, image_size, views, used, options, s);
  }
  const int rounds = options.reject_outlier_views ? std::max(0, options.max_rejection_rounds) : 0;
  for (int round = 0;; ++round) {
    progress.report(0.1 + 0.8 * round / (rounds + 1.0), "refining (Ceres)");
    if (round > 0) outcome = refine(board, image_size, views, used, options, s);  // round 0 was solved above
    progress.check();
    const camera::Intrinsics in = intrinsics_of(s, options.model, image_size);
    std::vector<double> rms;
    for (int i : used) {
      fill_view(board, in, views[static_cast<size_t>(i)], s.poses[static_cast<size_t>(i)], result.views[static_cast<size_t>(i)]);
      rms.push_back(result.views[static_cast<size_t>(i)].pixel_rms);
    }
    double median = 0, mad = 0;
    detail::median_mad(rms, median, mad);
    const double mad_threshold = median + options.outlier_mad_k * mad;
    result.rejection_threshold_px = std::max(mad_threshold, options.min_rejection_px);
    for (int i : used) result.views[static_cast<size_t>(i)].flagged = result.views[static_cast<size_t>(i)].pixel_rms > mad_threshold;
    if (round >= rounds) break;
    std::vector<int> keep, drop;
    for (int i : used) (result.views[static_cast<size_t>(i)].pixel_rms > result.rejection_threshold_px ? drop : keep).push_back(i);
    if (drop.empty() || keep.size() < 3) break;
    for (int i : drop) {
      result.rejected_views.push_back(i);
      result.views[static_cast<size_t>(i)].exclusion = "rejected: " + decimals(result.views[static_cast<size_t>(i)].pixel_rms, 2) +
                                                       " px > threshold " + decimals(result.rejection_threshold_px, 2) + " px";
    }
    used = keep;
  }
  result.solve_ms = watch.elapsed_ms();
  result.iterations = static_cast<int>(outcome.summary.iterations.size());
  result.solver_summary = outcome.summary.BriefReport();
  progress.report(0.9, "residuals and uncertainty");

  result.intrinsics = intrinsics_of(s, options.model, image_size);
  const Uncertainty& u = outcome.uncertainty;
  camera::Intrinsics& sg = result.intrinsics_sigma;
  sg = result.intrinsics;
  sg.fx = u.sigma_of("fx"), sg.fy = u.sigma_of("fy"), sg.cx = u.sigma_of("cx"), sg.cy = u.sigma_of("cy");
  // The distortion block's tangent coordinates are its free entries in ascending order.
  const std::vector<int> fixed = detail::fixed_distortion_indices(options.model, options.estimate_k3);
  std::vector<size_t> free_index;
  for (size_t i = 0; i < 5; ++i)
    if (std::find(fixed.begin(), fixed.end(), static_cast<int>(i)) == fixed.end()) free_index.push_back(i);
  sg.dist.fill(0.0);
  for (size_t f = 0; f < free_index.size(); ++f) sg.dist[free_index[f]] = u.sigma.empty() ? NAN : u.sigma[4 + f];
  result.unobservable = u.unobservable;
  result.uncertainty_method = u.method;
  result.parameters.clear();
  const double values[4] = {result.intrinsics.fx, result.intrinsics.fy, result.intrinsics.cx, result.intrinsics.cy};
  for (size_t i = 0; i < u.names.size(); ++i) {
    const double value = i < 4 ? values[i] : result.intrinsics.dist[free_index[i - 4]];
    result.parameters.push_back({u.names[i], value, u.sigma[i], !u.is_unobservable(u.names[i]), u.sigma_inflation[i]});
  }

  // Views not in the final solve still get a pose and residuals under the final model, so a
  // panel can show how far off they are.
  for (size_t i = 0; i < views.size(); ++i) {
    if (std::find(used.begin(), used.end(), static_cast<int>(i)) != used.end()) continue;
    const std::string exclusion = result.views[i].exclusion;
    const Pose pose = detail::fit_pose(result.intrinsics, board.object_points(), views[i].image_points);
    fill_view(board, result.intrinsics, views[i], pose, result.views[i]);
    result.views[i].exclusion = exclusion;
  }
  double sum2 = 0;
  double worst = -1;
  std::vector<std::vector<cv::Point2f>> used_corners;
  std::vector<cv::Matx33d> rotations;
  double max_tilt = 0;
  for (int i : used) {
    ViewResult& v = result.views[static_cast<size_t>(i)];
    v.used = true;
    sum2 += v.pixel_rms * v.pixel_rms * static_cast<double>(v.residuals.size());
    result.corners_used += static_cast<int>(v.residuals.size());
    if (v.pixel_rms > worst) worst = v.pixel_rms, result.worst_view = i;
    used_corners.push_back(views[static_cast<size_t>(i)].image_points);
    rotations.push_back(detail::rotation_of(s.poses[static_cast<size_t>(i)]));
    max_tilt = std::max(max_tilt, v.tilt_deg);
  }
  result.views_used = static_cast<int>(used.size());
  result.pixel_rms = std::sqrt(sum2 / std::max(1, result.corners_used));
  result.coverage = compute_coverage(used_corners, image_size, rotations, options.coverage);

  // Warnings a technician can act on.
  auto& w = result.warnings;
  if (!u.computed) w.push_back("uncertainty could not be computed: the residuals or their derivatives are not finite at the solution");
  if (!u.unobservable.empty()) w.push_back(unobservable_warning(u.unobservable));
  if (max_tilt < 10.0)
    w.push_back("all boards are nearly fronto-parallel (largest tilt " + decimals(max_tilt, 1) +
                " deg): focal length and principal point are poorly determined; capture boards tilted 30-45 deg");
  if (u.computed) {
    if (sg.fx > 0.005 * result.intrinsics.fx || sg.fy > 0.005 * result.intrinsics.fy)
      w.push_back("focal length poorly determined: fx +- " + decimals(sg.fx, 2) + " px, fy +- " + decimals(sg.fy, 2) +
                  " px; add tilted views at several distances");
    if (sg.cx > 0.01 * image_size.width || sg.cy > 0.01 * image_size.height)
      w.push_back("principal point poorly determined: cx +- " + decimals(sg.cx, 2) + " px, cy +- " + decimals(sg.cy, 2) +
                  " px; add views tilted about both axes");
  }
  if (result.views_used < 8) w.push_back("only " + std::to_string(result.views_used) + " views used: 10-20 recommended");
  if (result.coverage.covered_fraction < 0.5)
    w.push_back("corners cover only " + decimals(100 * result.coverage.covered_fraction, 0) +
                " % of the image: distortion is extrapolated near the edges");
  for (int i : used) {
    const ViewResult& v = result.views[static_cast<size_t>(i)];
    if (v.flagged)
      w.push_back("view '" + v.name + "' has " + decimals(v.pixel_rms, 2) + " px RMS, far above the others: check its corners and focus");
  }
  for (int i : result.rejected_views)
    w.push_back("view '" + result.views[static_cast<size_t>(i)].name + "' " + result.views[static_cast<size_t>(i)].exclusion);
  result.success = std::isfinite(result.pixel_rms) && outcome.summary.IsSolutionUsable();
  result.total_ms = total.elapsed_ms();
  progress.report(1.0, "done");
  return result;
}

}  // namespace furrow::calib
