// Rigid transforms between sensor and target frames. A Pose named `a_from_b` maps points
// given in frame b into frame a: p_a = a_from_b * p_b = R * p_b + t. That is OpenCV's
// convention for solvePnP (camera_from_board = rvec, tvec) and stereoCalibrate
// (right_from_left = R, T with X_right = R * X_left + T).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace furrow::camera {

struct Pose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();  // metres

  Pose() = default;
  Pose(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {}

  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  // Composition: (a_from_b * b_from_c) = a_from_c.
  Pose operator*(const Pose& other) const {
    return {rotation * other.rotation, rotation * other.translation + translation};
  }
  Pose inverse() const { return {rotation.transpose(), -(rotation.transpose() * translation)}; }

  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = rotation;
    m.topRightCorner<3, 1>() = translation;
    return m;
  }
  static Pose from_matrix(const Eigen::Matrix4d& m) { return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()}; }

  // Rodrigues vector (axis * angle in radians), as OpenCV's rvec.
  Eigen::Vector3d rotation_vector() const {
    const Eigen::AngleAxisd aa(rotation);
    return aa.axis() * aa.angle();
  }
  static Pose from_rotation_vector(const Eigen::Vector3d& rvec, const Eigen::Vector3d& t) {
    const double angle = rvec.norm();
    const Eigen::Matrix3d r =
        angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, rvec / angle).toRotationMatrix();
    return {r, t};
  }

  // OpenCV views: 3x3 R, 3x1 T, 4x4 homogeneous (CV_64F).
  cv::Matx33d cv_rotation() const {
    cv::Matx33d r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = rotation(i, j);
    return r;
  }
  cv::Vec3d cv_translation() const { return {translation.x(), translation.y(), translation.z()}; }
  cv::Matx44d cv_matrix() const {
    cv::Matx44d m = cv::Matx44d::eye();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m(i, j) = rotation(i, j);
      m(i, 3) = translation(i);
    }
    return m;
  }
  static Pose from_cv(const cv::Matx33d& r, const cv::Vec3d& t) {
    Pose p;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) p.rotation(i, j) = r(i, j);
      p.translation(i) = t[i];
    }
    return p;
  }

  // Angle of the relative rotation to `other`, in degrees; for comparing estimates with truth.
  double rotation_angle_deg_to(const Pose& other) const {
    return Eigen::AngleAxisd(rotation.transpose() * other.rotation).angle() * 180.0 / 3.14159265358979323846;
  }
};

}  // namespace furrow::camera
