// Stereo solver: synthetic pair with different resolutions and known right_from_left, the real
// opencv-doc pairs, rectification and depth from disparity.
#include "core/calib/stereo.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <tuple>

#include "core/board/detect.h"
#include "tests/core/calib/synthetic_views.h"

namespace furrow {
namespace {

const board::Chessboard kBoard{9, 6, 0.04};

camera::Intrinsics right_truth() { return test::truth_right_pinhole(); }

using test::SyntheticStereo;

SyntheticStereo make_stereo(unsigned seed, int count, double noise_px) {
  return test::synthetic_stereo(test::truth_pinhole(), right_truth(), kBoard, seed, count, noise_px);
}

TEST(StereoCalibration, SyntheticPairWithDifferentResolutionsRecoversRightFromLeft) {
  const SyntheticStereo s = make_stereo(7, 20, 0.2);
  const calib::StereoResult r = calib::calibrate_stereo(kBoard, {640, 480}, {800, 600}, s.pairs);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.pairs_used, 20);
  cv::Vec3d dr;
  cv::Rodrigues(r.R * s.R.t(), dr);
  std::cout << "rotation error " << cv::norm(dr) * 180 / M_PI << " deg, sigma " << cv::norm(r.rotation_sigma_rad) * 180 / M_PI
            << " deg; baseline " << r.baseline_m << " +- " << r.baseline_sigma_m << "\n";
  EXPECT_LT(cv::norm(dr), 4 * cv::norm(r.rotation_sigma_rad));
  EXPECT_LT(cv::norm(dr) * 180 / M_PI, 0.1);
  EXPECT_NEAR(r.baseline_m, cv::norm(s.T), 0.002 * cv::norm(s.T));
  EXPECT_NEAR(r.T[0], s.T[0], 1e-3);
  EXPECT_NEAR(r.right_intrinsics.fx, 720, 0.72);
  EXPECT_NEAR(r.left_intrinsics.fx, 600, 0.6);
  EXPECT_GT(r.baseline_sigma_m, 0);
  EXPECT_LT(r.rectification.vertical_error_px, 0.5);  // two 0.2 px noisy corners: ~0.3 px expected
  // Epipolar constraint with the reported F on noise-free projections of a new point.
  const cv::Vec3d X(0.05, -0.02, 0.8);
  const cv::Vec3d xl = calib::camera_matrix_of(test::truth_pinhole()) * (X * (1.0 / X[2]));
  const cv::Vec3d Xr = s.R * X + s.T;
  const cv::Vec3d xr = calib::camera_matrix_of(right_truth()) * (Xr * (1.0 / Xr[2]));
  const cv::Vec3d line = r.F * xl;  // epipolar line in the right image
  EXPECT_LT(std::abs(xr.dot(line)) / std::hypot(line[0], line[1]), 1.0);  // px from the line (distortion ignored)
}

TEST(StereoCalibration, ReversedCornerOrderInOneCameraIsRepaired) {
  SyntheticStereo s = make_stereo(8, 12, 0.2);
  std::reverse(s.pairs[4].right_points.begin(), s.pairs[4].right_points.end());
  const calib::StereoResult r = calib::calibrate_stereo(kBoard, {640, 480}, {800, 600}, s.pairs);
  EXPECT_EQ(r.pairs_used, 12);
  EXPECT_NEAR(r.baseline_m, cv::norm(s.T), 0.003 * cv::norm(s.T));
}

TEST(StereoCalibration, DepthFromDisparityMatchesTheRectifiedGeometry) {
  EXPECT_DOUBLE_EQ(calib::depth_from_disparity(10.0, 500.0, 0.1), 5.0);
  EXPECT_TRUE(std::isinf(calib::depth_from_disparity(0.0, 500.0, 0.1)));
  const SyntheticStereo s = make_stereo(9, 12, 0.1);
  const calib::StereoResult r = calib::calibrate_stereo(kBoard, {640, 480}, {800, 600}, s.pairs);
  const calib::Rectification& rect = r.rectification;
  const cv::Vec3d X_left(0.1, 0.05, 1.7);
  const cv::Vec3d X = rect.R1 * X_left;  // rectified-left frame
  const cv::Vec4d Xh(X[0], X[1], X[2], 1);
  const cv::Vec3d a = rect.P1 * Xh, b = rect.P2 * Xh;
  const double d = a[0] / a[2] - b[0] / b[2];
  EXPECT_NEAR(calib::depth_from_disparity(rect, d), X[2], 1e-9 * X[2] + 1e-9);
  EXPECT_NEAR(a[1] / a[2], b[1] / b[2], 1e-9);
  const calib::RectificationMaps maps = calib::rectification_maps(r);
  EXPECT_EQ(maps.right_x.size(), cv::Size(640, 480));
}

// Rectified pixel of a ray in a camera's frame: P's 3x3 part after the rectifying rotation.
cv::Point2d rectified(const cv::Matx33d& Rrect, const cv::Matx34d& P, const Eigen::Vector3d& ray) {
  const cv::Matx33d P3(P(0, 0), P(0, 1), P(0, 2), P(1, 0), P(1, 1), P(1, 2), P(2, 0), P(2, 1), P(2, 2));
  const cv::Vec3d p = P3 * (Rrect * cv::Vec3d(ray.x(), ray.y(), ray.z()));
  return {p[0] / p[2], p[1] / p[2]};
}

std::vector<cv::Point2d> border_pixels(int width, int height) {
  std::vector<cv::Point2d> px;
  for (int x = 0; x < width; x += 10) px.insert(px.end(), {{double(x), 0.0}, {double(x), height - 1.0}});
  for (int y = 0; y < height; y += 10) px.insert(px.end(), {{0.0, double(y)}, {width - 1.0, double(y)}});
  px.push_back({width - 1.0, height - 1.0});
  return px;
}

// 640x480 left, 800x600 right. With alpha 1 every pixel of each camera's own image must land in
// the rectified image (OpenCV's definition); taking the right outline at the left size lost
// the right camera's outer 160 x 120 px.
TEST(StereoRectification, DifferentResolutionsKeepEachCamerasWholeImageAtAlphaOne) {
  const camera::Intrinsics L = test::truth_pinhole(), R = right_truth();
  const SyntheticStereo s = make_stereo(1, 3, 0.0);
  const calib::Rectification rect = calib::rectify_stereo(L, R, s.R, s.T, 1.0);
  EXPECT_EQ(rect.size, cv::Size(640, 480));
  double worst_outside = 0;
  for (const auto& [camera, Rr, P] : {std::tuple{L, rect.R1, rect.P1}, std::tuple{R, rect.R2, rect.P2}})
    for (const cv::Point2d& px : border_pixels(camera.width, camera.height)) {
      const cv::Point2d q = rectified(Rr, P, camera::unproject(camera, {px.x, px.y}));
      worst_outside = std::max({worst_outside, -q.x, -q.y, q.x - (rect.size.width - 1), q.y - (rect.size.height - 1)});
    }
  // OpenCV samples the outline on a 9x9 grid, so a curved edge may bulge slightly between samples.
  EXPECT_LT(worst_outside, 2.0) << "a source pixel lands " << worst_outside << " px outside the rectified image";
  // alpha 0: the valid rectangles are the whole rectified image.
  const calib::Rectification tight = calib::rectify_stereo(L, R, s.R, s.T, 0.0);
  EXPECT_GT(tight.P1(0, 0), rect.P1(0, 0));
}

// Epipolar lines are rows in both rectified images, over each camera's own full extent.
TEST(StereoRectification, DifferentResolutionsGiveHorizontalEpipolarLinesInBothImages) {
  const camera::Intrinsics L = test::truth_pinhole(), R = right_truth();
  const SyntheticStereo s = make_stereo(1, 3, 0.0);
  for (double alpha : {0.0, 1.0}) {
    const calib::Rectification rect = calib::rectify_stereo(L, R, s.R, s.T, alpha);
    EXPECT_DOUBLE_EQ(rect.P1(1, 1), rect.P2(1, 1));
    double worst = 0;
    for (int from_right = 0; from_right < 2; ++from_right) {
      const camera::Intrinsics& cam = from_right ? R : L;
      for (int y = 0; y < cam.height; y += 40)
        for (int x = 0; x < cam.width; x += 40) {
          const Eigen::Vector3d ray = camera::unproject(cam, {double(x), double(y)});
          const cv::Vec3d X = cv::Vec3d(ray.x(), ray.y(), ray.z()) * 1.7;  // a point 1.7 m deep in that camera
          const cv::Vec3d Xl = from_right ? s.R.t() * (X - s.T) : X, Xr = from_right ? X : s.R * X + s.T;
          const cv::Point2d a = rectified(rect.R1, rect.P1, {Xl[0], Xl[1], Xl[2]});
          const cv::Point2d b = rectified(rect.R2, rect.P2, {Xr[0], Xr[1], Xr[2]});
          worst = std::max(worst, std::abs(a.y - b.y));
        }
    }
    EXPECT_LT(worst, 1e-6) << "alpha " << alpha;
  }
}

// Fisheye: rectify_alpha is cv::fisheye::stereoRectify's balance. OpenCV documents balance as
// setting the new focal length between the largest (0: only valid pixels) and the smallest (1).
TEST(StereoRectification, FisheyeBalanceSetsTheNewFocalLength) {
  camera::Intrinsics L;
  L.model = camera::Model::Fisheye;
  L.width = 640, L.height = 480, L.fx = 300, L.fy = 301, L.cx = 318, L.cy = 243;
  L.dist = {0.05, -0.01, 0.002, -0.0005, 0};
  camera::Intrinsics R = L;
  R.fx = 305, R.fy = 304, R.cx = 322, R.cy = 238;
  const SyntheticStereo s = make_stereo(1, 3, 0.0);
  const calib::Rectification b0 = calib::rectify_stereo(L, R, s.R, s.T, 0.0);
  const calib::Rectification b1 = calib::rectify_stereo(L, R, s.R, s.T, 1.0);
  const calib::Rectification half = calib::rectify_stereo(L, R, s.R, s.T, 0.5);
  EXPECT_GT(b0.P1(0, 0), 1.05 * b1.P1(0, 0));
  EXPECT_GT(half.P1(0, 0), b1.P1(0, 0));
  EXPECT_LT(half.P1(0, 0), b0.P1(0, 0));
  // Same sizes: exactly OpenCV's own result for that balance.
  cv::Mat R1, R2, P1, P2, Q;
  cv::fisheye::stereoRectify(calib::camera_matrix_of(L), calib::distortion_of(L), calib::camera_matrix_of(R),
                             calib::distortion_of(R), {640, 480}, s.R, s.T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY,
                             {640, 480}, 1.0, 1.0);
  EXPECT_NEAR(b1.P1(0, 0), P1.at<double>(0, 0), 1e-9);
  EXPECT_NEAR(b1.P2(0, 3), P2.at<double>(0, 3), 1e-9);
}

TEST(StereoCalibration, OpenCvSamplePairsGiveThePublishedBaseline) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  if (!std::filesystem::exists(dir + "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  std::vector<std::string> lf, rf;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char l[16], rr[16];
    std::snprintf(l, sizeof l, "left%02d.jpg", i);
    std::snprintf(rr, sizeof rr, "right%02d.jpg", i);
    lf.push_back(dir + l);
    rf.push_back(dir + rr);
  }
  const board::Chessboard b{9, 6, 0.025};
  const board::DetectionSet dl = board::detect_chessboard_files(lf, b), dr = board::detect_chessboard_files(rf, b);
  std::vector<calib::StereoView> pairs;
  for (size_t i = 0; i < lf.size(); ++i)
    if (dl.images[i].found() && dr.images[i].found())
      pairs.push_back({lf[i], rf[i], dl.images[i].corners, dr.images[i].corners});
  EXPECT_EQ(pairs.size(), 13u);
  const calib::StereoResult r = calib::calibrate_stereo(b, dl.image_size, dr.image_size, pairs);
  EXPECT_NEAR(r.baseline_m, 0.0836, 0.01 * 0.0836);
  EXPECT_LT(r.rotation_deg, 1.0);
  std::cout << "opencv stereo: baseline " << r.baseline_m << " +- " << r.baseline_sigma_m << " m rotation " << r.rotation_deg
            << " deg rms " << r.pixel_rms << " px vertical " << r.rectification.vertical_error_px << " px, " << r.pairs_used
            << " pairs, " << r.total_ms << " ms\n";
}

}  // namespace
}  // namespace furrow
