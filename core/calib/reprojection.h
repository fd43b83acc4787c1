// Ceres residuals shared by the mono and stereo solvers: a board corner projected through a
// pose (angle-axis + translation) and the shared templated camera model.
#pragma once
#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"

namespace furrow::calib {

// Residual (pixels) of one corner: parameter blocks [fx fy cx cy], [5 distortion], [rvec tvec] camera_from_board.
struct CornerResidual {
  CornerResidual(camera::Model model, cv::Point2f observed, cv::Point3f board_point)
      : model(model), u(observed.x), v(observed.y), X(board_point.x), Y(board_point.y), Z(board_point.z) {}

  template <typename T>
  bool operator()(const T* fxfycxcy, const T* dist, const T* pose, T* residual) const {
    const T p[3] = {T(X), T(Y), T(Z)};
    T pc[3];
    ceres::AngleAxisRotatePoint(pose, p, pc);
    pc[0] += pose[3];
    pc[1] += pose[4];
    pc[2] += pose[5];
    T pixel[2];
    if (!camera::project_point(model, fxfycxcy, dist, pc, pixel)) return false;
    residual[0] = pixel[0] - T(u);
    residual[1] = pixel[1] - T(v);
    return true;
  }

  static ceres::CostFunction* create(camera::Model model, cv::Point2f observed, cv::Point3f board_point) {
    return new ceres::AutoDiffCostFunction<CornerResidual, 2, 4, 5, 6>(new CornerResidual(model, observed, board_point));
  }

  camera::Model model;
  double u, v, X, Y, Z;
};

// Residual of a corner seen by the right camera of a pair: blocks [right fx fy cx cy],
// [right distortion], [left camera_from_board], [right_from_left].
struct StereoCornerResidual {
  StereoCornerResidual(camera::Model model, cv::Point2f observed, cv::Point3f board_point)
      : model(model), u(observed.x), v(observed.y), X(board_point.x), Y(board_point.y), Z(board_point.z) {}

  template <typename T>
  bool operator()(const T* fxfycxcy, const T* dist, const T* left_from_board, const T* right_from_left, T* residual) const {
    const T p[3] = {T(X), T(Y), T(Z)};
    T pl[3], pr[3];
    ceres::AngleAxisRotatePoint(left_from_board, p, pl);
    for (int i = 0; i < 3; ++i) pl[i] += left_from_board[3 + i];
    ceres::AngleAxisRotatePoint(right_from_left, pl, pr);
    for (int i = 0; i < 3; ++i) pr[i] += right_from_left[3 + i];
    T pixel[2];
    if (!camera::project_point(model, fxfycxcy, dist, pr, pixel)) return false;
    residual[0] = pixel[0] - T(u);
    residual[1] = pixel[1] - T(v);
    return true;
  }

  static ceres::CostFunction* create(camera::Model model, cv::Point2f observed, cv::Point3f board_point) {
    return new ceres::AutoDiffCostFunction<StereoCornerResidual, 2, 4, 5, 6, 6>(
        new StereoCornerResidual(model, observed, board_point));
  }

  camera::Model model;
  double u, v, X, Y, Z;
};

}  // namespace furrow::calib
