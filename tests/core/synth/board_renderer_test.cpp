// Chessboard renderer against OpenCV's detector: zero-noise renders give corners that
// findChessboardCorners + cornerSubPix locate within 0.1 px RMS of the exact projections, in the
// same order; calibrating such views recovers the focal length within 0.1 %.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/synth/board_renderer.h"
#include "core/synth/capture_set.h"
#include "core/util/timing.h"

namespace furrow::synth {
namespace {

struct Detection {
  bool found = false;
  std::vector<cv::Point2f> corners;
};

Detection detect(const cv::Mat& image, const Chessboard& board) {
  Detection d;
  d.found = cv::findChessboardCorners(image, cv::Size(board.cols, board.rows), d.corners,
                                      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (d.found)
    cv::cornerSubPix(image, d.corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return d;
}

double rms(const std::vector<cv::Point2f>& found, const std::vector<cv::Point2d>& truth) {
  double sum = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double dx = found[i].x - truth[i].x, dy = found[i].y - truth[i].y;
    sum += dx * dx + dy * dy;
  }
  return std::sqrt(sum / static_cast<double>(truth.size()));
}

TEST(BoardRenderer, FrontalBoardMatchesDetectorOrderAndPosition) {
  const camera::Intrinsics cam = default_camera();
  const Chessboard board;
  const RayMap rays(cam);
  // Board upright, 0.5 m ahead, a little off-centre so the corner order is not symmetric.
  const camera::Pose cam_from_board(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.08, -0.05, 0.5));
  ImagingOptions imaging;  // a real lens's blur, vignetting and gamma; no noise
  imaging.noise_sigma = 0;
  const cv::Mat image = render_board_image(rays, board, cam_from_board, Backdrop(7).render(rays), imaging, 1);
  const auto truth = project_corners(cam, board, cam_from_board);
  const Detection d = detect(image, board);
  ASSERT_TRUE(d.found);
  // The first corner is the top-left one, as the truth says (not the 180-degree flipped order).
  EXPECT_LT(std::hypot(d.corners.front().x - truth.front().x, d.corners.front().y - truth.front().y), 0.5);
  EXPECT_LT(rms(d.corners, truth), 0.1);
}

TEST(BoardRenderer, NoBoardRendersBackdropOnly) {
  const camera::Intrinsics cam = default_camera();
  const RayMap rays(cam);
  const cv::Mat image = render_board_image(rays, Chessboard(), std::nullopt, Backdrop(3).render(rays), ImagingOptions::ideal(), 1);
  std::vector<cv::Point2f> corners;
  EXPECT_FALSE(cv::findChessboardCorners(image, cv::Size(9, 6), corners, cv::CALIB_CB_FAST_CHECK));
  double lo, hi;
  cv::minMaxLoc(image, &lo, &hi);
  EXPECT_LT(hi - lo, 200);  // smooth backdrop, no black/white paper
}

TEST(BoardRenderer, AntiAliasedEdgeHasAreaWeightedGrey) {
  // A board edge exactly through a pixel centre column gives that column the mean of black
  // and white (independent check of the supersampling).
  camera::Intrinsics cam;
  cam.width = 64;
  cam.height = 48;
  cam.fx = cam.fy = 100;
  cam.cx = 31.5;
  cam.cy = 23.5;
  const RayMap rays(cam);
  Chessboard board;
  board.cols = 3;
  board.rows = 2;
  board.square_size_m = 0.2;
  // Inner corner 0 lands on pixel (20, 23.5) at depth 1 m: u = 31.5 + 100 * x.
  const camera::Pose pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.115, 0.0, 1.0));
  const cv::Mat radiance = render_board_radiance(rays, board, pose, Backdrop(1).render(rays), 8);
  // Column 20 is split in half by the vertical edge x = 0 of the board; row 10 lies in the
  // squares above the first inner corner (row j = 0: black at i = 0, white at i = 1).
  const float mid = radiance.at<float>(10, 20);
  EXPECT_NEAR(mid, (board.black_reflectance + board.white_reflectance) / 2, 0.01);
  EXPECT_NEAR(radiance.at<float>(10, 18), board.black_reflectance, 1e-6);
  EXPECT_NEAR(radiance.at<float>(10, 22), board.white_reflectance, 1e-6);
}

TEST(BoardRenderer, ZeroNoiseViewsDetectWithinTenthPixelAndCalibrateFx) {
  MonoSetOptions o;
  o.imaging.noise_sigma = 0;  // everything else as a real camera: lens blur, vignetting, gamma
  o.plan.views = 16;
  o.seed = 11;
  std::vector<SimulatedView> views;
  generate_mono_views(o, Progress(), [&](SimulatedView&& v) { views.push_back(std::move(v)); });
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<cv::Point3f> board_points;
  for (const Eigen::Vector3d& c : o.board.corners())
    board_points.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.f);
  double sq_sum = 0;
  int n = 0, found = 0;
  Stopwatch watch;
  for (const SimulatedView& v : views) {
    const CameraShot& s = v.shots.front();
    const Detection d = detect(s.image, o.board);
    if (!d.found) continue;
    ++found;
    const double r = rms(d.corners, s.corners);
    EXPECT_LT(r, 0.1) << "view " << v.index;
    sq_sum += r * r * static_cast<double>(s.corners.size());
    n += static_cast<int>(s.corners.size());
    object.push_back(board_points);
    image_points.push_back(d.corners);
  }
  EXPECT_GE(found, 15);
  const double total_rms = std::sqrt(sq_sum / n);
  EXPECT_LT(total_rms, 0.1);
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  const double reproj = cv::calibrateCamera(object, image_points, cv::Size(o.camera.width, o.camera.height), K, D,
                                            rvecs, tvecs);
  const double fx_err = std::abs(K.at<double>(0, 0) - o.camera.fx) / o.camera.fx;
  const double fy_err = std::abs(K.at<double>(1, 1) - o.camera.fy) / o.camera.fy;
  EXPECT_LT(fx_err, 1e-3) << "fx " << K.at<double>(0, 0);
  EXPECT_LT(fy_err, 1e-3);
  EXPECT_LT(std::abs(K.at<double>(0, 2) - o.camera.cx), 1.0);
  EXPECT_LT(std::abs(K.at<double>(1, 2) - o.camera.cy), 1.0);
  std::printf("detector RMS vs truth %.4f px over %d views; calibrate reprojection %.4f px, fx err %.4f %%; %.0f ms\n",
              total_rms, found, reproj, fx_err * 100, watch.elapsed_ms());
}

}  // namespace
}  // namespace furrow::synth
