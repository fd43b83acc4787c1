// Chessboard detection: real samples, a rendered board with known corners, time bounds and reasons.
#include "core/board/detect.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

#include <ctime>

namespace furrow {
namespace {

namespace fs = std::filesystem;
const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

// CPU time of this thread: the bound we control even when the shared 2-core box is loaded
// (wall time is printed beside it).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(FURROW_TEST_OUTPUT_DIR) / ("board-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A board of (cols+1)x(rows+1) squares, `px` pixels each, top-left inner corner at `origin`
// (pixel centres), drawn at 8x and downsampled so edges are antialiased.
cv::Mat render_board(cv::Size image, int cols, int rows, int px, cv::Point2d origin, std::vector<cv::Point2f>* corners) {
  const int k = 8;
  cv::Mat big(image.height * k, image.width * k, CV_8U, cv::Scalar(200));
  for (int r = -1; r < rows; ++r)
    for (int c = -1; c < cols; ++c) {
      if ((r + c) % 2 == 0) continue;
      const double x0 = (origin.x + 0.5 + c * px) * k, y0 = (origin.y + 0.5 + r * px) * k;
      cv::rectangle(big, cv::Rect(cv::Point(static_cast<int>(x0), static_cast<int>(y0)), cv::Size(px * k, px * k)), cv::Scalar(30), cv::FILLED);
    }
  cv::Mat img;
  cv::resize(big, img, image, 0, 0, cv::INTER_AREA);
  if (corners) {
    corners->clear();
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) corners->emplace_back(static_cast<float>(origin.x + c * px), static_cast<float>(origin.y + r * px));
  }
  return img;
}

TEST(ChessboardParse, ParsesColsByRowsAndRejectsNonsense) {
  const board::Chessboard b = board::parse_chessboard("9x6", 0.025);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_EQ(b.object_points().size(), 54u);
  EXPECT_FLOAT_EQ(b.object_points()[10].x, 0.025f);  // row 1, col 1
  EXPECT_FLOAT_EQ(b.object_points()[10].y, 0.025f);
  EXPECT_THROW(board::parse_chessboard("9by6", 0.025), Error);
  EXPECT_THROW(board::parse_chessboard("1x6", 0.025), Error);
  EXPECT_THROW(board::parse_chessboard("9x6", -1), Error);
}

TEST(ChessboardDetect, RenderedBoardCornersAreSubpixelAccurate) {
  std::vector<cv::Point2f> truth;
  const cv::Mat img = render_board({640, 480}, 9, 6, 40, {101.25, 83.5}, &truth);
  board::DetectOptions o;
  o.subpix_half_window_px = 0;
  const board::ImageDetection d = board::detect_chessboard(img, {9, 6, 0.025}, o);
  ASSERT_TRUE(d.found()) << d.reason;
  // OpenCV may start the grid at any end: match each detected corner to its nearest true one.
  double worst = 0;
  for (const cv::Point2f& p : d.corners) {
    double nearest = 1e9;
    for (const cv::Point2f& t : truth) nearest = std::min(nearest, cv::norm(p - t));
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 0.1);
}

TEST(ChessboardDetect, FindsAllThirteenOpenCvLeftSamplesFast) {
  if (!fs::exists(kData + "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  double worst_ms = 0;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[32];
    std::snprintf(name, sizeof name, "left%02d.jpg", i);
    const cv::Mat img = cv::imread(kData + name, cv::IMREAD_GRAYSCALE);
    board::DetectOptions o;
    o.subpix_half_window_px = 11;  // the sample's window, to compare corner by corner
    const double cpu0 = thread_cpu_ms();
    const board::ImageDetection d = board::detect_chessboard(img, {9, 6, 0.025}, o);
    worst_ms = std::max(worst_ms, thread_cpu_ms() - cpu0);
    EXPECT_TRUE(d.found()) << name << ": " << d.reason;
    // Same corners as OpenCV's own pipeline with the sample's settings (independent reference).
    std::vector<cv::Point2f> ref;
    ASSERT_TRUE(cv::findChessboardCorners(img, {9, 6}, ref, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE));
    cv::cornerSubPix(img, ref, {11, 11}, {-1, -1}, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
    for (size_t k = 0; k < ref.size(); ++k) EXPECT_LT(cv::norm(ref[k] - d.corners[k]), 0.05) << name << " corner " << k;
  }
  // A regression guard, not a speed claim (that is `furrow bench calibration`, a ratio in one run):
  // ~20-30 ms measured; an unbounded detector takes seconds.
  EXPECT_LT(worst_ms, 500.0) << "CPU ms of the slowest image";
  std::cout << "slowest 640x480 image: " << worst_ms << " CPU ms\n";
}

TEST(ChessboardDetect, NoBoardIn1080pNoiseIsNotFoundQuickly) {
  cv::Mat noise(1080, 1920, CV_8U);
  cv::randu(noise, 0, 256);
  const Stopwatch watch;
  const double cpu0 = thread_cpu_ms();
  const board::ImageDetection d = board::detect_chessboard(noise, {9, 6, 0.025});
  const double cpu_ms = thread_cpu_ms() - cpu0;
  EXPECT_EQ(d.status, board::DetectionStatus::NotFound) << d.reason;
  // OpenCV's classic detector alone needs minutes here (PLATFORM.md: 411 s). The bound guards
  // against that regression; the 150 ms figure is checked by the no-board acceptance check.
  EXPECT_LT(cpu_ms, 1000.0);
  std::cout << "1080p noise: " << cpu_ms << " CPU ms, " << watch.elapsed_ms() << " ms wall\n";
  EXPECT_FALSE(d.reason.empty());
}

TEST(ChessboardDetect, SquaresCountedInsteadOfInnerCornersIsExplained) {
  if (!fs::exists(kData + "left01.jpg")) GTEST_SKIP() << "opencv-doc is not installed";
  const cv::Mat img = cv::imread(kData + "left01.jpg");
  const board::ImageDetection d = board::detect_chessboard(img, {10, 7, 0.025});
  EXPECT_EQ(d.status, board::DetectionStatus::WrongSize);
  EXPECT_NE(d.reason.find("found 9x6 inner corners, expected 10x7"), std::string::npos) << d.reason;
}

TEST(ChessboardDetect, OneRowTooManyIsExplained) {
  const cv::Mat img = render_board({640, 480}, 9, 6, 40, {101.25, 83.5}, nullptr);
  const board::ImageDetection d = board::detect_chessboard(img, {9, 7, 0.025});
  EXPECT_EQ(d.status, board::DetectionStatus::WrongSize);
  EXPECT_NE(d.reason.find("found 9x6 inner corners, expected 9x7"), std::string::npos) << d.reason;
}

TEST(ChessboardDetect, BlurredBoardIsReportedAsBlurred) {
  const cv::Mat sharp = render_board({640, 480}, 9, 6, 40, {101.25, 83.5}, nullptr);
  cv::Mat blurred;
  cv::GaussianBlur(sharp, blurred, {0, 0}, 6.0);
  const board::ImageDetection d = board::detect_chessboard(blurred, {9, 6, 0.025});
  EXPECT_EQ(d.status, board::DetectionStatus::TooBlurred) << d.reason;
  std::cout << "blurred: " << d.reason << "\n";
  const board::ImageDetection s = board::detect_chessboard(sharp, {9, 6, 0.025});
  EXPECT_TRUE(s.found());
  EXPECT_LT(s.edge_width_px, d.edge_width_px + 1e-9);
}

TEST(ChessboardDetect, BoardCutByTheImageEdgeIsPartlyOutside) {
  const cv::Mat img = render_board({640, 480}, 9, 6, 50, {-60, 83.5}, nullptr);  // two columns cut off
  const board::ImageDetection d = board::detect_chessboard(img, {9, 6, 0.025});
  EXPECT_FALSE(d.found());
  EXPECT_TRUE(d.status == board::DetectionStatus::PartlyOutside || d.status == board::DetectionStatus::WrongSize) << d.reason;
}

TEST(ChessboardDetect, SetRejectsMixedSizesAndUnreadableFiles) {
  const fs::path dir = out_dir("mixed");
  cv::imwrite((dir / "a.png").string(), render_board({640, 480}, 9, 6, 40, {101.25, 83.5}, nullptr));
  cv::imwrite((dir / "b.png").string(), render_board({800, 600}, 9, 6, 40, {101.25, 83.5}, nullptr));
  try {
    board::detect_chessboard_files({(dir / "a.png").string(), (dir / "b.png").string()}, {9, 6, 0.025});
    FAIL() << "mixed sizes accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("b.png"), std::string::npos) << e.what();
  }
  { std::ofstream((dir / "c.png").string()) << "not an image"; }
  try {
    board::detect_chessboard_files({(dir / "a.png").string(), (dir / "c.png").string()}, {9, 6, 0.025});
    FAIL() << "garbage accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.png"), std::string::npos) << e.what();
  }
}

TEST(ChessboardDetect, SetReportsProgressAndCanBeCancelled) {
  const fs::path dir = out_dir("progress");
  std::vector<std::string> files;
  for (int i = 0; i < 4; ++i) {
    files.push_back((dir / ("v" + std::to_string(i) + ".png")).string());
    cv::imwrite(files.back(), render_board({640, 480}, 9, 6, 40, {101.25 + i * 10, 83.5}, nullptr));
  }
  double last = 0;
  const board::DetectionSet set =
      board::detect_chessboard_files(files, {9, 6, 0.025}, {}, Progress([&](double f, const std::string&) { last = f; }));
  EXPECT_EQ(set.found_count, 4);
  EXPECT_DOUBLE_EQ(last, 1.0);
  std::atomic<bool> cancel{true};
  EXPECT_THROW(board::detect_chessboard_files(files, {9, 6, 0.025}, {}, Progress({}, &cancel)), Cancelled);
}

}  // namespace
}  // namespace furrow
