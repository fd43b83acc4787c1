// Calibration speed against OpenCV's own functions on the same 13 opencv-doc left images, in the
// same run: detection (findChessboardCorners + cornerSubPix, the sample's settings) and the solve
// (cv::calibrateCamera vs Furrow's init + Ceres refinement + covariance + residuals).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/board/detect.h"
#include "core/calib/mono.h"
#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

struct CalibrationInputs {
  board::Chessboard board{9, 6, 0.025};
  std::vector<cv::Mat> images;
  std::vector<calib::View> views;
  std::vector<std::vector<cv::Point2f>> corners;
  cv::Size size;
};

std::shared_ptr<CalibrationInputs> load() {
  auto in = std::make_shared<CalibrationInputs>();
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char name[96];
    std::snprintf(name, sizeof name, "/usr/share/doc/opencv-doc/examples/data/left%02d.jpg", i);
    cv::Mat img = cv::imread(name, cv::IMREAD_GRAYSCALE);
    if (img.empty()) continue;
    in->images.push_back(img);
    in->size = img.size();
    const board::ImageDetection d = board::detect_chessboard(img, in->board);
    if (d.found()) {
      in->views.push_back({name, d.corners});
      in->corners.push_back(d.corners);
    }
  }
  return in;
}

}  // namespace

Suite calibration_suite() {
  Suite s;
  s.name = "calibration";
  s.description = "chessboard detection and mono solve on the 13 opencv-doc left images vs OpenCV's own functions";
  s.make_cases = [] {
    auto in = load();
    std::vector<Case> cases;
    if (in->images.empty()) return cases;  // opencv-doc missing: nothing to time
    // Each case at 1 thread and at all threads (OpenCV's pool; Furrow's Ceres solve is
    // single-threaded by design, so it only gains where it calls OpenCV).
    for (const int threads : thread_counts()) {
      cases.push_back({"opencv_detect_13", true, [in](benchmark::State& st) {
                         for (auto _ : st)
                           for (const cv::Mat& img : in->images) {
                             std::vector<cv::Point2f> c;
                             if (cv::findChessboardCorners(img, in->board.pattern_size(), c,
                                                           cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE |
                                                               cv::CALIB_CB_FAST_CHECK))
                               cv::cornerSubPix(img, c, {11, 11}, {-1, -1},
                                                cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
                             benchmark::DoNotOptimize(c.data());
                           }
                       }, threads});
      cases.push_back({"furrow_detect_13", false, [in](benchmark::State& st) {
                         for (auto _ : st)
                           for (const cv::Mat& img : in->images)
                             benchmark::DoNotOptimize(board::detect_chessboard(img, in->board).corners.data());
                       }, threads, "opencv_detect_13"});
      cases.push_back({"opencv_calibrateCamera", true, [in](benchmark::State& st) {
                         const std::vector<std::vector<cv::Point3f>> object(in->corners.size(), in->board.object_points());
                         for (auto _ : st) {
                           cv::Mat K, D;
                           std::vector<cv::Mat> r, t;
                           benchmark::DoNotOptimize(cv::calibrateCamera(object, in->corners, in->size, K, D, r, t));
                         }
                       }, threads});
      cases.push_back({"furrow_calibrate_mono", false, [in](benchmark::State& st) {
                         for (auto _ : st)
                           benchmark::DoNotOptimize(calib::calibrate_mono(in->board, in->size, in->views).pixel_rms);
                       }, threads, "opencv_calibrateCamera"});
    }
    return cases;
  };
  s.summary = [](const std::vector<Measured>& m) {
    std::vector<std::string> lines;
    for (const int threads : thread_counts()) {
      const auto ms = [&](const char* name) {
        const Measured* x = find_case(m, name, threads);
        return x ? x->ms_per_iteration : 0.0;
      };
      lines.push_back(cv::format("%d thread%s: per image opencv detect %.2f ms, furrow detect %.2f ms; "
                                 "detect_speedup=%.2fx solve_speedup=%.2fx",
                                 threads, threads == 1 ? "" : "s", ms("opencv_detect_13") / 13, ms("furrow_detect_13") / 13,
                                 speedup_over_reference(m, "furrow_detect_13", threads),
                                 speedup_over_reference(m, "furrow_calibrate_mono", threads)));
    }
    const int all = thread_counts().back();
    lines.push_back(cv::format("detect_speedup=%.2fx solve_speedup=%.2fx (%d threads each; furrow solve includes "
                               "covariance, residuals and coverage)",
                               speedup_over_reference(m, "furrow_detect_13", all),
                               speedup_over_reference(m, "furrow_calibrate_mono", all), all));
    return lines;
  };
  return s;
}

}  // namespace furrow::bench
