// Mono solver against synthetic corners with known truth, and against OpenCV's real samples.
#include "core/calib/mono.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/board/detect.h"
#include "core/calib/uncertainty.h"
#include "tests/core/calib/synthetic_views.h"

namespace furrow {
namespace {

const board::Chessboard kBoard{9, 6, 0.04};  // 0.32 x 0.2 m: fills a good part of the image

TEST(MonoCalibration, TwentySyntheticViewsRecoverTruth) {
  const camera::Intrinsics truth = test::truth_pinhole();
  const auto views = test::synthetic_views(truth, kBoard, 20, 0.2, 11);
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.views_used, 20);
  EXPECT_NEAR(r.intrinsics.fx, truth.fx, 1e-3 * truth.fx);
  EXPECT_NEAR(r.intrinsics.fy, truth.fy, 1e-3 * truth.fy);
  EXPECT_NEAR(r.intrinsics.cx, truth.cx, 0.5);
  EXPECT_NEAR(r.intrinsics.cy, truth.cy, 0.5);
  std::cout << "init " << r.init_ms << " ms solve " << r.solve_ms << " ms iters " << r.iterations << " total " << r.total_ms << "\n";
  std::cout << "synthetic: fx " << r.intrinsics.fx << " +- " << r.intrinsics_sigma.fx << " cx " << r.intrinsics.cx << " +- "
            << r.intrinsics_sigma.cx << " cy " << r.intrinsics.cy << " +- " << r.intrinsics_sigma.cy << "\n";
  EXPECT_NEAR(r.intrinsics.dist[0], truth.dist[0], 0.01);
  // 0.2 px per axis: the residual length RMS is about 0.2 * sqrt(2), a bit less for the fitted dof.
  EXPECT_NEAR(r.pixel_rms, 0.2 * std::sqrt(2.0), 0.03);
  EXPECT_GT(r.intrinsics_sigma.fx, 0);
  EXPECT_TRUE(r.rejected_views.empty());
  int corners = 0;
  for (int y = 0; y < r.coverage.counts.rows; ++y)
    for (int x = 0; x < r.coverage.counts.cols; ++x) corners += r.coverage.counts.at<int>(y, x);
  EXPECT_EQ(corners, 20 * kBoard.corner_count());
  ASSERT_EQ(r.views[3].residuals.size(), static_cast<size_t>(kBoard.corner_count()));
}

// Coverage of every sigma over 50 seeds: tests/core/calib/uncertainty_test.cpp.

TEST(MonoCalibration, RejectsACorruptedViewAndReportsTheThreshold) {
  const camera::Intrinsics truth = test::truth_pinhole();
  auto views = test::synthetic_views(truth, kBoard, 15, 0.2, 21);
  std::mt19937 rng(5);
  std::normal_distribution<float> big(0, 4.f);
  for (cv::Point2f& p : views[6].image_points) p += cv::Point2f(big(rng), big(rng));
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views);
  ASSERT_EQ(r.rejected_views.size(), 1u);
  EXPECT_EQ(r.rejected_views[0], 6);
  EXPECT_FALSE(r.views[6].used);
  EXPECT_NE(r.views[6].exclusion.find("rejected"), std::string::npos);
  EXPECT_GT(r.views[6].pixel_rms, r.rejection_threshold_px);
  EXPECT_EQ(r.views_used, 14);
  EXPECT_NEAR(r.intrinsics.fx, truth.fx, 2e-3 * truth.fx);
}

TEST(MonoCalibration, MaskLeavesViewsOutButStillScoresThem) {
  const camera::Intrinsics truth = test::truth_pinhole();
  const auto views = test::synthetic_views(truth, kBoard, 12, 0.2, 31);
  calib::MonoOptions o;
  o.view_mask.assign(views.size(), true);
  o.view_mask[0] = false;
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views, o);
  EXPECT_EQ(r.views_used, 11);
  EXPECT_FALSE(r.views[0].used);
  EXPECT_EQ(r.views[0].exclusion, "excluded by hand");
  EXPECT_LT(r.views[0].pixel_rms, 1.0);  // a good view fits the model it did not help build
  EXPECT_EQ(r.views[0].residuals.size(), static_cast<size_t>(kBoard.corner_count()));
}

TEST(MonoCalibration, WarnsWhenAllBoardsAreFrontoParallel) {
  const camera::Intrinsics truth = test::truth_pinhole();
  const auto views = test::synthetic_views(truth, kBoard, 12, 0.2, 41, /*max_tilt_deg=*/4);
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("fronto-parallel") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_GT(r.intrinsics_sigma.fx, 5 * calib::calibrate_mono(kBoard, {640, 480}, test::synthetic_views(truth, kBoard, 12, 0.2, 41)).intrinsics_sigma.fx);
  bool tilt_suggested = false;
  for (const std::string& s : r.coverage.suggestions) tilt_suggested = tilt_suggested || s.find("tilt") != std::string::npos;
  EXPECT_TRUE(tilt_suggested);
}

TEST(MonoCalibration, FisheyeRecoversTruth) {
  camera::Intrinsics truth;
  truth.model = camera::Model::Fisheye;
  truth.width = 640;
  truth.height = 480;
  truth.fx = 300;
  truth.fy = 301;
  truth.cx = 318;
  truth.cy = 243;
  truth.dist = {0.05, -0.01, 0.002, -0.0005, 0};
  const auto views = test::synthetic_views(truth, kBoard, 20, 0.2, 51);
  calib::MonoOptions o;
  o.model = camera::Model::Fisheye;
  const calib::MonoResult r = calib::calibrate_mono(kBoard, {640, 480}, views, o);
  ASSERT_TRUE(r.success);
  std::cout << "fisheye: fx " << r.intrinsics.fx << " +- " << r.intrinsics_sigma.fx << " k1 " << r.intrinsics.dist[0] << " +- "
            << r.intrinsics_sigma.dist[0] << "\n";
  EXPECT_NEAR(r.intrinsics.fx, truth.fx, 2e-3 * truth.fx);
  EXPECT_NEAR(r.intrinsics.cx, truth.cx, 1.0);
  EXPECT_NEAR(r.intrinsics.dist[0], truth.dist[0], 0.01);
  EXPECT_LT(r.pixel_rms, 0.35);
}

std::vector<std::string> opencv_left_images() {
  std::vector<std::string> files;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[128];
    std::snprintf(name, sizeof name, "/usr/share/doc/opencv-doc/examples/data/left%02d.jpg", i);
    files.push_back(name);
  }
  return files;
}

TEST(MonoCalibration, OpenCvLeftSamplesMatchPublishedResult) {
  const auto files = opencv_left_images();
  if (!std::filesystem::exists(files[0])) GTEST_SKIP() << "opencv-doc is not installed";
  const board::Chessboard b{9, 6, 0.025};
  const board::DetectionSet d = board::detect_chessboard_files(files, b);
  ASSERT_EQ(d.found_count, 13);
  const calib::MonoResult r = calib::calibrate_mono(b, d.image_size, calib::views_from_detections(d));
  EXPECT_EQ(r.views_used, 13);
  EXPECT_LE(r.pixel_rms, 0.41);
  EXPECT_NEAR(r.intrinsics.fx, 535.92, 0.005 * 535.92);  // OpenCV's left_intrinsics.yml
  ASSERT_GE(r.worst_view, 0);
  EXPECT_NE(r.views[static_cast<size_t>(r.worst_view)].name.find("left02"), std::string::npos);
  std::cout << "opencv left: worst " << r.views[static_cast<size_t>(r.worst_view)].pixel_rms << " px, rms " << r.pixel_rms << " fx " << r.intrinsics.fx << " +- " << r.intrinsics_sigma.fx
            << " solve " << r.total_ms << " ms\n";
  const std::vector<double> effect = calib::corner_effect(r.intrinsics, true);
  for (size_t i = 0; i < r.parameters.size(); ++i) {
    const calib::Parameter& p = r.parameters[i];
    std::cout << "  " << p.name << " " << p.value << " +- " << p.sigma << " (sigma inflation " << p.sigma_inflation
              << ", 1-sigma moves the image corner by " << 100 * p.sigma * effect[i] << " % of the diagonal)\n";
  }
  for (const std::string& w : r.warnings) std::cout << "  warning: " << w << "\n";
}

// The sample's fixed 23x23 cornerSubPix window reaches past left02's neighbouring corners; a
// window of 35 % of the spacing fits every view far better (and moves fx, see docs/calibration.md).
TEST(MonoCalibration, SpacingSizedSubpixWindowFitsTheOpenCvSamplesBetter) {
  const auto files = opencv_left_images();
  if (!std::filesystem::exists(files[0])) GTEST_SKIP() << "opencv-doc is not installed";
  const board::Chessboard b{9, 6, 0.025};
  board::DetectOptions o;
  o.subpix_half_window_px = 0;
  o.subpix_window_fraction = 0.35;
  const board::DetectionSet d = board::detect_chessboard_files(files, b, o);
  ASSERT_EQ(d.found_count, 13);
  const calib::MonoResult r = calib::calibrate_mono(b, d.image_size, calib::views_from_detections(d));
  EXPECT_LT(r.pixel_rms, 0.2);
  EXPECT_LT(r.views[1].pixel_rms, 0.5);  // left02
  std::cout << "auto window: rms " << r.pixel_rms << " fx " << r.intrinsics.fx << " +- " << r.intrinsics_sigma.fx << " cx "
            << r.intrinsics.cx << " cy " << r.intrinsics.cy << " left02 " << r.views[1].pixel_rms << " worst "
            << r.views[static_cast<size_t>(r.worst_view)].name << "\n";
}

}  // namespace
}  // namespace furrow
