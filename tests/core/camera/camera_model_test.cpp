// Camera model: project/unproject round trip over the whole image, agreement with OpenCV's
// own projectPoints and fisheye::projectPoints (an independent implementation), conversions.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/util/error.h"

namespace furrow::camera {
namespace {

// A 720p USB camera with a fairly strong wide-angle lens.
Intrinsics pinhole_camera() {
  Intrinsics in;
  in.model = Model::Pinhole;
  in.width = 1280;
  in.height = 720;
  in.fx = 915.3;
  in.fy = 914.1;
  in.cx = 642.7;
  in.cy = 357.9;
  in.dist = {-0.21, 0.12, 0.0008, -0.0005, -0.03};
  return in;
}

// A fisheye at 1024x768 whose image corners see about 80 degrees off axis (OpenCV equidistant).
Intrinsics fisheye_camera() {
  Intrinsics in;
  in.model = Model::Fisheye;
  in.width = 1024;
  in.height = 768;
  in.fx = 450.2;
  in.fy = 449.8;
  in.cx = 515.1;
  in.cy = 381.6;
  in.dist = {-0.013, 0.021, -0.012, 0.0021, 0.0};
  return in;
}

void expect_round_trip(const Intrinsics& in) {
  double worst = 0;
  for (double v = 0; v <= in.height - 1; v += (in.height - 1) / 40.0) {
    for (double u = 0; u <= in.width - 1; u += (in.width - 1) / 60.0) {
      const Eigen::Vector3d ray = unproject(in, {u, v});
      ASSERT_DOUBLE_EQ(ray.z(), 1.0);
      const Eigen::Vector2d back = project(in, ray * 2.7);  // any depth along the ray
      worst = std::max(worst, (back - Eigen::Vector2d(u, v)).norm());
    }
  }
  EXPECT_LT(worst, 1e-9) << to_string(in.model) << " worst round-trip error " << worst << " px";
}

TEST(CameraModel, PinholeRoundTripOverImage) { expect_round_trip(pinhole_camera()); }
TEST(CameraModel, FisheyeRoundTripOverImage) { expect_round_trip(fisheye_camera()); }

std::vector<cv::Point3d> sample_points(const Intrinsics& in, double max_angle_deg) {
  std::vector<cv::Point3d> pts;
  const double max_t = std::tan(max_angle_deg * CV_PI / 180.0);
  for (int i = -6; i <= 6; ++i)
    for (int j = -4; j <= 4; ++j) pts.emplace_back(max_t * i / 6.0 * 1.5, max_t * j / 4.0 * 1.5, 1.5);
  (void)in;
  return pts;
}

TEST(CameraModel, PinholeMatchesOpenCvProjectPoints) {
  const Intrinsics in = pinhole_camera();
  const auto pts = sample_points(in, 35);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(in.camera_matrix()),
                    in.distortion_coefficients(), expected);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = project(in, {pts[i].x, pts[i].y, pts[i].z});
    EXPECT_NEAR(p.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(p.y(), expected[i].y, 1e-9);
  }
}

TEST(CameraModel, FisheyeMatchesOpenCvFisheyeProjectPoints) {
  const Intrinsics in = fisheye_camera();
  const auto pts = sample_points(in, 70);
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(pts, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), in.camera_matrix(),
                             in.distortion_coefficients());
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector2d p = project(in, {pts[i].x, pts[i].y, pts[i].z});
    EXPECT_NEAR(p.x(), expected[i].x, 1e-7);
    EXPECT_NEAR(p.y(), expected[i].y, 1e-7);
  }
}

TEST(CameraModel, UnprojectAgreesWithOpenCvUndistortPoints) {
  const Intrinsics in = pinhole_camera();
  std::vector<cv::Point2d> pixels = {{10, 10}, {1270, 15}, {640, 360}, {300, 700}, {1200, 650}};
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(pixels, undistorted, cv::Mat(in.camera_matrix()), in.distortion_coefficients(), cv::noArray(),
                      cv::noArray(), cv::TermCriteria(cv::TermCriteria::COUNT, 200, 0));
  for (size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector3d ray = unproject(in, {pixels[i].x, pixels[i].y});
    EXPECT_NEAR(ray.x(), undistorted[i].x, 1e-6);
    EXPECT_NEAR(ray.y(), undistorted[i].y, 1e-6);
  }
}

TEST(CameraModel, FisheyePixelBeyondHemisphereThrows) {
  Intrinsics in = fisheye_camera();
  in.fx = in.fy = 200;  // image corners now lie beyond 90 degrees off axis
  EXPECT_THROW(unproject(in, {0, 0}), Error);
}

TEST(CameraModel, ProjectBehindCameraThrows) {
  EXPECT_THROW(project(pinhole_camera(), {0.1, 0.2, -1.0}), Error);
  EXPECT_THROW(project(pinhole_camera(), {0.1, 0.2, 0.0}), Error);
}

TEST(CameraModel, NamesAndOpenCvConversions) {
  EXPECT_EQ(model_from_string(to_string(Model::Pinhole)), Model::Pinhole);
  EXPECT_EQ(model_from_string(to_string(Model::Fisheye)), Model::Fisheye);
  EXPECT_THROW(model_from_string("omnidir"), Error);

  const Intrinsics in = pinhole_camera();
  const cv::Mat d = in.distortion_coefficients();
  EXPECT_EQ(d.cols, 5);
  EXPECT_EQ(fisheye_camera().distortion_coefficients().cols, 4);
  const Intrinsics back = Intrinsics::from_opencv(Model::Pinhole, in.width, in.height, in.camera_matrix(), d);
  EXPECT_EQ(back.fx, in.fx);
  EXPECT_EQ(back.cy, in.cy);
  EXPECT_EQ(back.dist, in.dist);
  cv::Mat d8 = cv::Mat::zeros(1, 8, CV_64F);
  d8.at<double>(0, 5) = 0.1;  // rational-model term the pinhole model cannot hold
  EXPECT_THROW(Intrinsics::from_opencv(Model::Pinhole, 640, 480, in.camera_matrix(), d8), Error);
  EXPECT_THROW(Intrinsics::from_opencv(Model::Fisheye, 640, 480, in.camera_matrix(), d), Error);
}

TEST(Pose, ComposeInvertAndRodrigues) {
  const Pose a = Pose::from_rotation_vector({0.1, -0.4, 0.25}, {0.3, -0.2, 1.5});
  const Pose b = Pose::from_rotation_vector({-0.7, 0.05, 0.3}, {-0.1, 0.0, 0.4});
  const Eigen::Vector3d p(0.2, 0.5, -0.3);
  EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-12);
  EXPECT_LT((a.inverse() * (a * p) - p).norm(), 1e-12);
  // Against OpenCV's Rodrigues.
  cv::Matx33d r;
  cv::Rodrigues(cv::Vec3d(0.1, -0.4, 0.25), r);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.rotation(i, j), r(i, j), 1e-12);
  EXPECT_LT((a.rotation_vector() - Eigen::Vector3d(0.1, -0.4, 0.25)).norm(), 1e-12);
  EXPECT_NEAR(a.rotation_angle_deg_to(a), 0.0, 1e-6);
}

}  // namespace
}  // namespace furrow::camera
