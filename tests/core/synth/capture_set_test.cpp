// Capture sets as written to disk: same seed gives the same bytes, truth.yaml carries the
// calibration-export keys OpenCV reads back, bad captures are bad in the way they claim, and a
// stereo set calibrates back to its right_from_left with OpenCV's own stereoCalibrate.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/cloud/pcd_io.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_board_scene.h"

namespace furrow::synth {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(FURROW_TEST_OUTPUT_DIR) / "synth" / name;
  fs::remove_all(d);
  return d;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_same_files(const fs::path& a, const fs::path& b) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    ++n;
    const fs::path other = b / e.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(bytes_of(e.path()) == bytes_of(other)) << e.path().filename() << " differs";
  }
  EXPECT_GT(n, 1);
}

MonoSetOptions small_mono(std::uint64_t seed) {
  MonoSetOptions o;
  o.camera = resized(default_camera(), 320, 180);
  o.board.square_size_m = 0.05;
  o.plan.min_square_px = 6;  // 320 px wide: squares are small
  o.plan.views = 3;
  o.plan.motion_blur_views = 1;
  o.plan.partly_outside_views = 1;
  o.plan.no_board_views = 1;
  o.seed = seed;
  return o;
}

TEST(CaptureSet, MonoSameSeedSameBytesAndTruthKeys) {
  const fs::path a = fresh_dir("mono_a"), b = fresh_dir("mono_b"), c = fresh_dir("mono_c");
  const SetReport r = write_mono_set(small_mono(5), a, Progress());
  write_mono_set(small_mono(5), b, Progress());
  write_mono_set(small_mono(6), c, Progress());
  EXPECT_EQ(r.views, 6);
  EXPECT_EQ(r.images, 6);
  expect_same_files(a, b);
  EXPECT_FALSE(bytes_of(a / "view_000.png") == bytes_of(c / "view_000.png"));

  cv::FileStorage f((a / "truth.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  EXPECT_EQ(static_cast<int>(f["image_width"]), 320);
  EXPECT_EQ(static_cast<int>(f["image_height"]), 180);
  EXPECT_EQ(static_cast<int>(f["board_width"]), 9);
  EXPECT_EQ(static_cast<int>(f["board_height"]), 6);
  EXPECT_DOUBLE_EQ(static_cast<double>(f["square_size"]), 0.05);
  cv::Mat k, d;
  f["camera_matrix"] >> k;
  f["distortion_coefficients"] >> d;
  const camera::Intrinsics cam = small_mono(5).camera;
  EXPECT_DOUBLE_EQ(k.at<double>(0, 0), cam.fx);
  EXPECT_DOUBLE_EQ(k.at<double>(1, 2), cam.cy);
  EXPECT_EQ(d.total(), 5u);
  const cv::FileNode views = f["views"];
  ASSERT_EQ(views.size(), 6u);
  EXPECT_EQ(static_cast<std::string>(views[3]["kind"]), "motion_blur");
  EXPECT_EQ(static_cast<std::string>(views[4]["kind"]), "partly_outside");
  EXPECT_EQ(static_cast<std::string>(views[5]["kind"]), "no_board");
  // The stored pose reproduces the stored corners (independent projection by OpenCV).
  cv::Mat pose, corners;
  views[0]["camera_from_board"] >> pose;
  views[0]["camera_corners"] >> corners;
  std::vector<cv::Point3d> obj;
  for (const Eigen::Vector3d& p : Chessboard{9, 6, 0.05}.corners()) obj.emplace_back(p.x(), p.y(), p.z());
  cv::Mat rvec;
  cv::Rodrigues(pose(cv::Rect(0, 0, 3, 3)), rvec);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(obj, rvec, pose(cv::Rect(3, 0, 1, 3)).clone(), k, d, projected);
  for (size_t i = 0; i < projected.size(); ++i) {
    EXPECT_NEAR(projected[i].x, corners.at<double>(static_cast<int>(i), 0), 1e-6);
    EXPECT_NEAR(projected[i].y, corners.at<double>(static_cast<int>(i), 1), 1e-6);
  }
}

TEST(CaptureSet, BadCapturesAreBad) {
  MonoSetOptions o = small_mono(8);
  o.camera = resized(default_camera(), 640, 360);
  o.plan.views = 1;
  o.imaging.noise_sigma = 0;
  std::vector<SimulatedView> views;
  generate_mono_views(o, Progress(), [&](SimulatedView&& v) { views.push_back(std::move(v)); });
  ASSERT_EQ(views.size(), 4u);
  auto sharpness = [](const cv::Mat& img) {
    cv::Mat lap;
    cv::Laplacian(img, lap, CV_64F);
    cv::Scalar mean, sd;
    cv::meanStdDev(lap, mean, sd);
    return sd[0];
  };
  auto found = [&](const cv::Mat& img) {
    std::vector<cv::Point2f> c;
    return cv::findChessboardCorners(img, cv::Size(9, 6), c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_FAST_CHECK);
  };
  EXPECT_TRUE(found(views[0].shots[0].image));
  EXPECT_EQ(views[1].kind, CaptureKind::MotionBlur);
  EXPECT_GE(views[1].motion_blur_px, 12);
  EXPECT_LT(sharpness(views[1].shots[0].image), 0.6 * sharpness(views[0].shots[0].image));
  const CameraShot& partial = views[2].shots[0];
  EXPECT_GT(partial.corners_inside, 0);
  EXPECT_LT(partial.corners_inside, 54);
  EXPECT_FALSE(found(partial.image));
  EXPECT_FALSE(views[3].shots[0].camera_from_board.has_value());
  EXPECT_TRUE(views[3].shots[0].corners.empty());
  EXPECT_FALSE(found(views[3].shots[0].image));
}

TEST(CaptureSet, StereoSetCalibratesBackToRightFromLeft) {
  StereoSetOptions o;
  o.left = resized(default_camera(), 640, 360);
  o.right = resized(default_right_camera(), 800, 450);  // resolutions may differ
  o.board.square_size_m = 0.04;
  o.plan.min_square_px = 12;  // 640 px wide; the test refines with a 5x5 window
  o.plan.views = 8;
  o.seed = 21;
  const fs::path dir = fresh_dir("stereo");
  write_stereo_set(o, dir, Progress());
  cv::FileStorage f((dir / "truth.yaml").string(), cv::FileStorage::READ);
  cv::Mat m1, d1, m2, d2, r, t;
  f["M1"] >> m1;
  f["D1"] >> d1;
  f["M2"] >> m2;
  f["D2"] >> d2;
  f["R"] >> r;
  f["T"] >> t;
  ASSERT_FALSE(m1.empty() || d2.empty() || r.empty() || t.empty());
  EXPECT_EQ(static_cast<int>(f["right_image_width"]), 800);
  std::vector<cv::Point3f> board;
  for (const Eigen::Vector3d& p : o.board.corners())
    board.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> left, right;
  const cv::FileNode views = f["views"];
  for (const cv::FileNode& v : views) {
    std::vector<cv::Point2f> cl, cr;
    const cv::Mat il = cv::imread((dir / static_cast<std::string>(v["left_file"])).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat ir = cv::imread((dir / static_cast<std::string>(v["right_file"])).string(), cv::IMREAD_GRAYSCALE);
    EXPECT_EQ(ir.cols, 800);
    if (!cv::findChessboardCorners(il, cv::Size(9, 6), cl) || !cv::findChessboardCorners(ir, cv::Size(9, 6), cr)) continue;
    const cv::TermCriteria term(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4);
    cv::cornerSubPix(il, cl, cv::Size(5, 5), cv::Size(-1, -1), term);
    cv::cornerSubPix(ir, cr, cv::Size(5, 5), cv::Size(-1, -1), term);
    obj.push_back(board);
    left.push_back(cl);
    right.push_back(cr);
  }
  ASSERT_GE(obj.size(), 7u);
  // Intrinsics fixed at the truth: this checks the extrinsic convention X_right = R X_left + T.
  cv::Mat r_est, t_est, e, fm;
  cv::stereoCalibrate(obj, left, right, m1, d1, m2, d2, cv::Size(640, 360), r_est, t_est, e, fm, cv::CALIB_FIX_INTRINSIC);
  EXPECT_NEAR(cv::norm(t_est) / cv::norm(t), 1.0, 0.005);
  cv::Mat dr;
  cv::Rodrigues(r_est * r.t(), dr);
  EXPECT_LT(cv::norm(dr) * 180 / CV_PI, 0.1);
  EXPECT_LT(cv::norm(t_est - t), 0.002);
}

TEST(CaptureSet, LidarSetSameSeedSameBytesAndReadableClouds) {
  LidarCalSceneOptions o;
  o.camera = resized(default_camera(), 320, 180);
  o.poses = 1;
  o.field = true;
  o.field_stones = 5;
  o.field_stems = 8;
  o.seed = 4;
  const fs::path a = fresh_dir("lidar_a"), b = fresh_dir("lidar_b");
  write_lidar_cal_set(o, a);
  write_lidar_cal_set(o, b);
  expect_same_files(a, b);
  const cloud::PointCloud c = cloud::read_pcd(a / "cloud_000.pcd");
  EXPECT_GT(c.size(), 1000u);
  cv::FileStorage f((a / "truth.yaml").string(), cv::FileStorage::READ);
  cv::Mat cam_from_lidar;
  f["camera_from_lidar"] >> cam_from_lidar;
  ASSERT_EQ(cam_from_lidar.rows, 4);
  EXPECT_NEAR(cam_from_lidar.at<double>(2, 0), o.camera_from_lidar.rotation(2, 0), 1e-12);
  EXPECT_GE(static_cast<int>(f["poses"][0]["board_rings"]), 3);
}

}  // namespace
}  // namespace furrow::synth
