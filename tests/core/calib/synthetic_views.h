// Synthetic calibration data for the solver tests: board corners projected through a known
// camera or stereo pair (the shared templated model) from random tilted poses, plus Gaussian
// pixel noise. Corners only, no images, so 50-seed statistics stay fast.
#pragma once
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "core/board/chessboard.h"
#include "core/calib/mono.h"
#include "core/calib/stereo.h"
#include "core/camera/camera_model.h"

namespace furrow::test {

inline camera::Intrinsics truth_pinhole() {
  camera::Intrinsics in;
  in.model = camera::Model::Pinhole;
  in.width = 640;
  in.height = 480;
  in.fx = 600;
  in.fy = 603;
  in.cx = 322.5;
  in.cy = 241.5;
  in.dist = {-0.21, 0.06, 0.0012, -0.0007, 0.0};
  return in;
}

struct SyntheticPose {
  cv::Vec3d rvec, tvec;  // camera_from_board
};

// Projects with the shared model; false when a corner is behind the camera or outside (margin).
inline bool project_view(const camera::Intrinsics& in, const board::Chessboard& b, const SyntheticPose& pose,
                         std::vector<cv::Point2f>& pixels, double margin = 8) {
  pixels = calib::project_board(in, b.object_points(), pose.rvec, pose.tvec);
  for (const cv::Point2f& p : pixels)
    if (!(p.x > margin && p.y > margin && p.x < in.width - margin && p.y < in.height - margin)) return false;
  return true;
}

// A random pose: board centre 0.3-0.65 m ahead, tilted 30-100 % of max_tilt_deg about a random
// in-plane axis, rolled a little, corners inside the image; the centre lands anywhere in the
// middle `spread` fraction of the image.
inline SyntheticPose random_pose(std::mt19937_64& rng, const camera::Intrinsics& in, const board::Chessboard& b,
                                 double max_tilt_deg, double spread = 0.7) {
  std::uniform_real_distribution<double> u(0, 1);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    const double tilt = max_tilt_deg * (0.3 + 0.7 * u(rng)) * M_PI / 180;
    const double axis_angle = 2 * M_PI * u(rng);
    const double roll = (u(rng) - 0.5) * 0.6;
    cv::Matx33d Rt, Rr;
    cv::Rodrigues(cv::Vec3d(std::cos(axis_angle) * tilt, std::sin(axis_angle) * tilt, 0), Rt);
    cv::Rodrigues(cv::Vec3d(0, 0, roll), Rr);
    const cv::Matx33d R = Rt * Rr;
    const double z = 0.3 + 0.35 * u(rng);
    const cv::Vec3d centre((u(rng) - 0.5) * spread * z * in.width / in.fx, (u(rng) - 0.5) * spread * z * in.height / in.fy, z);
    const cv::Vec3d board_centre((b.cols - 1) * b.square_size_m / 2, (b.rows - 1) * b.square_size_m / 2, 0);
    SyntheticPose pose;
    cv::Rodrigues(R, pose.rvec);
    pose.tvec = centre - R * board_centre;
    std::vector<cv::Point2f> px;
    if (project_view(in, b, pose, px)) return pose;
  }
  return {};
}

inline std::vector<calib::View> synthetic_views(const camera::Intrinsics& in, const board::Chessboard& b, int count,
                                                double noise_px, unsigned seed, double max_tilt_deg = 45,
                                                std::vector<SyntheticPose>* poses = nullptr, double spread = 0.7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  std::vector<calib::View> views;
  for (int i = 0; i < count; ++i) {
    const SyntheticPose pose = random_pose(rng, in, b, max_tilt_deg, spread);
    if (poses) poses->push_back(pose);
    calib::View v;
    v.name = "synthetic" + std::to_string(i);
    project_view(in, b, pose, v.image_points);
    for (cv::Point2f& p : v.image_points) p += cv::Point2f(static_cast<float>(noise(rng)), static_cast<float>(noise(rng)));
    views.push_back(v);
  }
  return views;
}

// The right camera of the synthetic pair: another resolution (800x600) and lens.
inline camera::Intrinsics truth_right_pinhole() {
  camera::Intrinsics in;
  in.width = 800;
  in.height = 600;
  in.fx = 720;
  in.fy = 719;
  in.cx = 405;
  in.cy = 296;
  in.dist = {-0.15, 0.03, -0.0008, 0.0005, 0};
  return in;
}

struct SyntheticStereo {
  std::vector<calib::StereoView> pairs;
  cv::Matx33d R;  // right_from_left: X_right = R X_left + T
  cv::Vec3d T;
};

// `count` pairs of board views seen whole by both cameras, with Gaussian noise per coordinate.
inline SyntheticStereo synthetic_stereo(const camera::Intrinsics& L, const camera::Intrinsics& R, const board::Chessboard& b,
                                        unsigned seed, int count, double noise_px, double max_tilt_deg = 40) {
  SyntheticStereo s;
  cv::Rodrigues(cv::Vec3d(0.01, -0.03, 0.005), s.R);
  s.T = cv::Vec3d(-0.12, 0.003, 0.002);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  while (static_cast<int>(s.pairs.size()) < count) {
    const SyntheticPose pl = random_pose(rng, L, b, max_tilt_deg);
    cv::Matx33d Rl;
    cv::Rodrigues(pl.rvec, Rl);
    SyntheticPose pr;
    cv::Rodrigues(s.R * Rl, pr.rvec);
    pr.tvec = s.R * pl.tvec + s.T;
    calib::StereoView v;
    if (!project_view(L, b, pl, v.left_points) || !project_view(R, b, pr, v.right_points)) continue;
    for (auto* pts : {&v.left_points, &v.right_points})
      for (cv::Point2f& p : *pts) p += cv::Point2f(static_cast<float>(noise(rng)), static_cast<float>(noise(rng)));
    v.left_name = "left" + std::to_string(s.pairs.size());
    v.right_name = "right" + std::to_string(s.pairs.size());
    s.pairs.push_back(v);
  }
  return s;
}

}  // namespace furrow::test
