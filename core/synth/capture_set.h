// Simulated calibration capture sets, mono and stereo, written as a technician's capture folder
// would be (view_NNN.png, or left_NNN.png + right_NNN.png) plus truth.yaml with the exact
// answer under the key names of the calibration exports, so truth and result compare key by key.
// Same options and seed give the same bytes.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/synth/chessboard.h"
#include "core/synth/imaging.h"
#include "core/synth/view_planner.h"
#include "core/util/progress.h"

namespace furrow::synth {

// A 720p USB camera with a ~70 degree wide-angle lens, as on many field robots.
camera::Intrinsics default_camera();
// The second camera of a 12 cm stereo pair (ZED-class), slightly different from default_camera().
camera::Intrinsics default_right_camera();
// The same camera at another resolution, same horizontal field of view (focal lengths and
// principal point scale with the width; the principal point keeps its offset from the centre).
camera::Intrinsics resized(const camera::Intrinsics& camera, int width, int height);
// The same camera with an equidistant fisheye lens (k1..k4) and a wider view (fx x 0.6).
camera::Intrinsics as_fisheye(const camera::Intrinsics& pinhole);
// right_from_left of that pair: X_right = R * X_left + T, T = (-0.12, ...) m.
camera::Pose default_right_from_left();

struct MonoSetOptions {
  camera::Intrinsics camera = default_camera();  // the simulated camera (truth)
  Chessboard board;                              // 9x6 inner corners, 25 mm squares (OpenCV's sample board)
  ImagingOptions imaging;                        // blur, noise, gamma, vignetting, exposure
  ViewPlanOptions plan;                          // how many views, where the board goes, bad captures
  std::uint64_t seed = 1;                        // everything random derives from it
};

struct StereoSetOptions {
  camera::Intrinsics left = default_camera();         // reference camera (truth: M1 D1)
  camera::Intrinsics right = default_right_camera();  // may have another resolution (truth: M2 D2)
  camera::Pose right_from_left = default_right_from_left();  // truth: R T
  Chessboard board;
  ImagingOptions imaging;
  ViewPlanOptions plan;
  std::uint64_t seed = 1;
};

// One simulated capture of one camera, with its truth.
struct CameraShot {
  std::string file;                              // file name inside the output folder
  cv::Mat image;                                 // 8-bit grey; empty after it was written
  std::optional<camera::Pose> camera_from_board; // empty when the capture missed the board
  std::vector<cv::Point2d> corners;              // exact corner pixels (OpenCV order), empty without board
  int corners_inside = 0;                        // how many of them lie inside the image
};

struct SimulatedView {
  int index = 0;
  CaptureKind kind = CaptureKind::Good;
  double exposure = 1.0;
  double motion_blur_px = 0;
  std::vector<CameraShot> shots;  // one per camera: mono {view}, stereo {left, right}
};

struct SetReport {
  std::filesystem::path folder;
  std::filesystem::path truth_file;
  int views = 0;           // captures written (good + bad)
  int images = 0;          // image files written
  double render_ms = 0;    // total time spent rendering
  double write_ms = 0;     // PNG encoding and writing
  double total_ms = 0;
  std::string summary() const;  // one line for the CLI
};

// Renders every view and hands it to `sink` (images in memory), in order; for tests and callers
// that keep images in memory. Reports progress per view and honours cancellation.
void generate_mono_views(const MonoSetOptions& options, const Progress& progress,
                         const std::function<void(SimulatedView&&)>& sink);
void generate_stereo_views(const StereoSetOptions& options, const Progress& progress,
                           const std::function<void(SimulatedView&&)>& sink);

// Writes view_NNN.png and truth.yaml (keys: image_width image_height board_width board_height
// square_size camera_matrix distortion_coefficients, then per-view poses and corners) into `out`.
SetReport write_mono_set(const MonoSetOptions& options, const std::filesystem::path& out, const Progress& progress);
// Writes left_NNN.png, right_NNN.png and truth.yaml (M1 D1 M2 D2 R T, image sizes, board keys,
// per-view left_from_board and corners) into `out`.
SetReport write_stereo_set(const StereoSetOptions& options, const std::filesystem::path& out, const Progress& progress);

// Helpers shared with the other truth writers (cv::FileStorage, so OpenCV reads them back).
void write_intrinsics(cv::FileStorage& fs, const camera::Intrinsics& camera, const std::string& matrix_key,
                      const std::string& distortion_key);
void write_board(cv::FileStorage& fs, const Chessboard& board);
cv::Mat corners_mat(const std::vector<cv::Point2d>& corners);  // N x 2 CV_64F
void write_png(const std::filesystem::path& path, const cv::Mat& image);  // atomic, deterministic bytes

}  // namespace furrow::synth
