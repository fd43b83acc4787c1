// Chessboard detection with a time bound and a reason for every image: the classic OpenCV
// detector runs only after a cheap pre-check on a downscaled copy says a board is there
// (OpenCV's detector alone can take minutes on a board-less 1080p capture), and corners are
// then refined at full resolution with cornerSubPix.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/board/chessboard.h"
#include "core/util/progress.h"

namespace furrow::board {

enum class DetectionStatus {
  Found,          // all inner corners found and refined
  NotFound,       // no board of the expected size in the image
  WrongSize,      // a board of another size was found (reason says which: swapped rows/cols, squares counted)
  PartlyOutside,  // a board-like pattern is visible but corners are missing or touch the image edge
  TooBlurred,     // the board (or the image) is too blurred for reliable corners
};
std::string to_string(DetectionStatus status);  // "found", "not found", ...

struct DetectOptions {
  // Detection runs on a copy whose longer side is at most this many pixels; corners are refined
  // at full resolution. Bounds the time on large captures.
  int detect_max_side_px = 800;
  // Half window of cornerSubPix in full-resolution pixels; 0 (default) picks it per image as
  // subpix_window_fraction of the smallest corner spacing, clamped to 3..11 (11 is OpenCV's
  // calibration sample). A window reaching past the neighbouring corners biases the corner:
  // the sample's fixed 11 does that on small boards (opencv-doc left02, rendered 720p sets).
  int subpix_half_window_px = 0;
  // 0.5: the window ends at the neighbouring corners. Smaller fits the opencv-doc set even better
  // (RMS 0.18 px at 0.35) but moves its fx 0.5 % away from OpenCV's published value; see docs/calibration.md.
  double subpix_window_fraction = 0.5;
  // A refined corner closer than this to the image border makes the view "partly outside".
  double border_margin_px = 2.0;
  // Average chessboard edge width (cv::estimateChessboardSharpness, pixels at full resolution)
  // above which a found board is "too blurred".
  double max_edge_width_px = 4.5;  // sharp rendered 720p views: <= 3.4 px; a 12-35 px motion streak: 5.3 px
  // Variance of the Laplacian of the downscaled image below which a board-less image is
  // reported as "too blurred" rather than "not found".
  double min_laplacian_variance = 3.0;
  // When the expected size is not found, try neighbouring sizes (swapped, squares counted,
  // one row/column off) to say what the technician should change. Costs ~5 ms per candidate.
  bool diagnose_wrong_size = true;
  // Worker threads for a set of images (the machine has 2 cores).
  int threads = 2;
};

// The outcome for one image, enough for a panel row and overlay.
struct ImageDetection {
  std::string source;                 // file name or caller's label
  cv::Size image_size;                // full-resolution size
  DetectionStatus status = DetectionStatus::NotFound;
  std::string reason;                 // one line for the technician; empty when found
  std::vector<cv::Point2f> corners;   // refined corners in full-resolution pixels, board order (row-major)
  double edge_width_px = 0;           // board sharpness (smaller is sharper); 0 when not found
  double detect_ms = 0;               // wall time for this image, reading excluded
  bool found() const { return status == DetectionStatus::Found; }
};

struct DetectionSet {
  std::vector<ImageDetection> images;  // in input order
  cv::Size image_size;                 // the one size all images share
  int found_count = 0;
  double total_ms = 0;   // wall time for the whole set, reading included
  double max_image_ms = 0;  // slowest single image (detection only)
};

// Detects `board` in one image (gray or BGR, 8-bit). Never throws for a board-less image.
ImageDetection detect_chessboard(const cv::Mat& image, const Chessboard& board, const DetectOptions& options = {});

// Reads and detects every file, in parallel over options.threads workers, reporting progress.
// Throws furrow::Error naming the file when one cannot be read as an image, or when the
// images do not all share one size.
DetectionSet detect_chessboard_files(const std::vector<std::string>& paths, const Chessboard& board,
                                     const DetectOptions& options = {}, const Progress& progress = {});

}  // namespace furrow::board
