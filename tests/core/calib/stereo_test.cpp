// Stereo solver: synthetic pair with different resolutions and known right_from_left, the real
// opencv-doc pairs, rectification and depth from disparity.
#include "core/calib/stereo.h"

#include <gtest/gtest.h>

#include <filesystem>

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
