// Time-bounded chessboard detection: pre-check, classic detector on a downscaled copy, full-res
// cornerSubPix, then per-image reasons (wrong size, partly outside, blurred, not found).
#include "core/board/detect.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::board {
namespace {

constexpr int kDetectFlags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK;
constexpr int kDiagnoseMaxSidePx = 640;  // wrong-size candidates are tried on a smaller copy: they only need a yes/no

cv::Mat to_gray(const cv::Mat& image) {
  require(!image.empty(), "empty image");
  cv::Mat gray;
  if (image.channels() == 3)
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
  else
    gray = image;
  if (gray.depth() != CV_8U) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(gray, &lo, &hi);
    gray.convertTo(gray, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
  }
  return gray;
}

cv::Mat downscaled(const cv::Mat& gray, int max_side, double& scale) {
  const int side = std::max(gray.cols, gray.rows);
  scale = side > max_side ? static_cast<double>(max_side) / side : 1.0;
  if (scale >= 1.0) return gray;
  cv::Mat small;
  cv::resize(gray, small, cv::Size(), scale, scale, cv::INTER_AREA);
  return small;
}

// Detector only after the cheap pre-check: the pre-check is what bounds the time on clutter.
bool find_bounded(const cv::Mat& gray, cv::Size pattern, std::vector<cv::Point2f>& corners, bool& plausible) {
  plausible = cv::checkChessboard(gray, pattern);
  return plausible && cv::findChessboardCorners(gray, pattern, corners, kDetectFlags);
}

// Tries sizes a technician plausibly meant instead; largest first, since a smaller grid can be
// found inside a larger board.
bool diagnose_wrong_size(const cv::Mat& gray, const Chessboard& board, ImageDetection& d) {
  double scale = 1;
  const cv::Mat small = downscaled(gray, kDiagnoseMaxSidePx, scale);
  const int c = board.cols, r = board.rows;
  std::vector<cv::Size> candidates = {{r, c},         {c - 1, r - 1}, {c + 1, r + 1}, {c - 1, r},
                                      {c, r - 1},     {c + 1, r},     {c, r + 1}};
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](cv::Size a, cv::Size b) { return a.area() > b.area(); });
  std::vector<cv::Size> tried;
  for (const cv::Size s : candidates) {
    if (s.width < 2 || s.height < 2 || s == board.pattern_size()) continue;
    if (std::find(tried.begin(), tried.end(), s) != tried.end()) continue;
    tried.push_back(s);
    std::vector<cv::Point2f> corners;
    bool plausible = false;
    if (!find_bounded(small, s, corners, plausible)) continue;
    const std::string found = std::to_string(s.width) + "x" + std::to_string(s.height);
    d.status = DetectionStatus::WrongSize;
    d.reason = "found " + found + " inner corners, expected " + board.size_text();
    if (s.width == r && s.height == c)
      d.reason += ": swap rows and columns?";
    else if (s.width == c - 1 && s.height == r - 1)
      d.reason += ": count inner corners (squares minus one), i.e. --board " + found + "?";
    else
      d.reason += ": is --board " + found + " meant?";
    return true;
  }
  return false;
}

void explain_not_found(const cv::Mat& gray, const cv::Mat& small, bool plausible, const Chessboard& board,
                       const DetectOptions& options, ImageDetection& d) {
  // Only worth the candidates when the pre-check saw a chessboard-like pattern: keeps clutter fast.
  if (options.diagnose_wrong_size && plausible && diagnose_wrong_size(gray, board, d)) return;
  if (plausible) {
    d.status = DetectionStatus::PartlyOutside;
    d.reason = "a chessboard-like pattern is visible but not all " + board.size_text() +
               " inner corners were found: board partly outside the image or occluded?";
    return;
  }
  cv::Mat lap;
  cv::Laplacian(small, lap, CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  const double variance = stddev[0] * stddev[0];
  if (variance < options.min_laplacian_variance) {
    d.status = DetectionStatus::TooBlurred;
    d.reason = "image too blurred or flat to find corners (Laplacian variance " + std::to_string(variance).substr(0, 5) +
               " < " + std::to_string(options.min_laplacian_variance).substr(0, 5) + ")";
    return;
  }
  d.status = DetectionStatus::NotFound;
  d.reason = "no " + board.size_text() + " chessboard found";
}

int subpix_half_window(const std::vector<cv::Point2f>& corners, const Chessboard& board, const DetectOptions& options) {
  if (options.subpix_half_window_px > 0) return options.subpix_half_window_px;
  double spacing = 1e9;
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c) {
      const cv::Point2f p = corners[static_cast<size_t>(r * board.cols + c)];
      if (c + 1 < board.cols) spacing = std::min(spacing, cv::norm(p - corners[static_cast<size_t>(r * board.cols + c + 1)]));
      if (r + 1 < board.rows) spacing = std::min(spacing, cv::norm(p - corners[static_cast<size_t>((r + 1) * board.cols + c)]));
    }
  return std::clamp(static_cast<int>(std::floor(options.subpix_window_fraction * spacing)), 3, 11);
}

}  // namespace

std::string to_string(DetectionStatus status) {
  switch (status) {
    case DetectionStatus::Found: return "found";
    case DetectionStatus::NotFound: return "not found";
    case DetectionStatus::WrongSize: return "wrong size";
    case DetectionStatus::PartlyOutside: return "partly outside";
    case DetectionStatus::TooBlurred: return "too blurred";
  }
  return "unknown";
}

ImageDetection detect_chessboard(const cv::Mat& image, const Chessboard& board, const DetectOptions& options) {
  const Stopwatch watch;
  ImageDetection d;
  const cv::Mat gray = to_gray(image);
  d.image_size = gray.size();
  double scale = 1;
  const cv::Mat small = downscaled(gray, std::max(64, options.detect_max_side_px), scale);
  std::vector<cv::Point2f> corners;
  bool plausible = false;
  if (!find_bounded(small, board.pattern_size(), corners, plausible)) {
    explain_not_found(gray, small, plausible, board, options, d);
    d.detect_ms = watch.elapsed_ms();
    return d;
  }
  if (scale < 1)  // pixel centres: x_full = (x_small + 0.5) / scale - 0.5
    for (cv::Point2f& p : corners) p = cv::Point2f(static_cast<float>((p.x + 0.5) / scale - 0.5), static_cast<float>((p.y + 0.5) / scale - 0.5));
  int half = subpix_half_window(corners, board, options);
  half = std::min(half, (std::min(gray.cols, gray.rows) - 5) / 2);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001));
  d.corners = corners;
  const double m = options.border_margin_px;
  for (const cv::Point2f& p : corners) {
    if (p.x < m || p.y < m || p.x > gray.cols - 1 - m || p.y > gray.rows - 1 - m) {
      d.status = DetectionStatus::PartlyOutside;
      d.reason = "a corner lies within " + std::to_string(m).substr(0, 4) + " px of the image edge: move the board inwards";
      d.detect_ms = watch.elapsed_ms();
      return d;
    }
  }
  const cv::Scalar sharpness = cv::estimateChessboardSharpness(gray, board.pattern_size(), corners);
  d.edge_width_px = sharpness[0];
  if (d.edge_width_px > options.max_edge_width_px) {
    d.status = DetectionStatus::TooBlurred;
    d.reason = "board edges are " + std::to_string(d.edge_width_px).substr(0, 4) + " px wide (limit " +
               std::to_string(options.max_edge_width_px).substr(0, 4) + "): refocus or hold the board still";
  } else {
    d.status = DetectionStatus::Found;
  }
  d.detect_ms = watch.elapsed_ms();
  return d;
}

DetectionSet detect_chessboard_files(const std::vector<std::string>& paths, const Chessboard& board,
                                     const DetectOptions& options, const Progress& progress) {
  require(!paths.empty(), "no images given");
  const Stopwatch watch;
  DetectionSet set;
  set.images.resize(paths.size());
  std::vector<std::exception_ptr> errors(paths.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  size_t done = 0;
  auto work = [&] {
    for (size_t i = next++; i < paths.size() && !stop; i = next++) {
      try {
        progress.check();
        const cv::Mat image = cv::imread(paths[i], cv::IMREAD_GRAYSCALE);
        require(!image.empty(), "cannot read image '" + paths[i] + "': missing, unreadable or not an image");
        ImageDetection d = detect_chessboard(image, board, options);
        d.source = paths[i];
        set.images[i] = std::move(d);
      } catch (...) {
        errors[i] = std::current_exception();
        stop = true;
      }
      const std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      progress.report(static_cast<double>(done) / static_cast<double>(paths.size()), "detecting corners");
    }
  };
  const int threads = std::clamp(options.threads, 1, static_cast<int>(paths.size()));
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  set.image_size = set.images.front().image_size;
  for (const ImageDetection& d : set.images) {
    if (d.image_size != set.image_size)
      throw Error("image '" + d.source + "' is " + std::to_string(d.image_size.width) + "x" +
                  std::to_string(d.image_size.height) + " but '" + set.images.front().source + "' is " +
                  std::to_string(set.image_size.width) + "x" + std::to_string(set.image_size.height) +
                  ": all captures of one camera must have one size");
    if (d.found()) ++set.found_count;
    set.max_image_ms = std::max(set.max_image_ms, d.detect_ms);
  }
  set.total_ms = watch.elapsed_ms();
  return set;
}

}  // namespace furrow::board
