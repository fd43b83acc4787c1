// What the Segmentation panel computes for one frame (core/seg/live.h's analyze_frame on the
// frame, reduced for the preview when wide, with the camera model scaled to match) and over a
// sequence (stability of lateral deviation and heading per method). Plain functions on plain
// data, so the live path on the UI thread, the sequence job and the tests share one code path.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "app/panels/segmentation_source.h"
#include "core/seg/metrics.h"
#include "core/seg/navline.h"
#include "core/seg/segment.h"
#include "core/util/progress.h"

namespace furrow::app {

struct SegAnalysisOptions {
  seg::SegmentOptions segment;                 // factor, range, threshold, morphology
  std::vector<seg::NavMethod> methods{seg::NavMethod::Triangle};  // navigation lines to fit
  seg::NavOptions nav;                         // region/Hough settings (method is set per entry)
  double camera_height_m = 0.45;               // optical centre above the floor
  double tilt_deg = 8.0;                       // optical axis below the horizontal
  int max_width_px = 1920;                     // wider frames are reduced (INTER_AREA) first
};

struct MethodLine {
  seg::NavMethod method = seg::NavMethod::Triangle;
  seg::NavLineResult line;    // image pixels of the analysed image
  seg::GroundLine ground;     // valid when a camera model is known and the line reaches the floor
};

struct FrameAnalysis {
  cv::Mat image;                 // the analysed image (the frame, reduced when wider than max_width_px)
  double scale = 1.0;            // analysed image pixels per frame pixel
  seg::SegmentResult segment;    // mask, histogram, threshold, stage timings
  std::vector<MethodLine> lines; // one per requested method, in order
  bool has_truth = false;
  seg::Metrics metrics;          // against the ground truth (reduced like the image)
  double nav_ms = 0;             // all line fits
  double total_ms = 0;           // everything above
};

// Camera intrinsics for the floor conversion: the truth/calibration file when given, else a
// pinhole with the simulator's 78 degree diagonal field of view (flagged by `assumed`).
struct CameraModel {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  // for frames of `size`
  cv::Mat distortion;
  cv::Size size;
  bool assumed = true;
  std::string source;  // file it came from, or "assumed 78 deg diagonal FOV"
};
CameraModel camera_model_for(const std::filesystem::path& calib_file, cv::Size frame_size);

// frame: CV_8UC3 BGR; truth: class mask (255 = class) of the frame's size, or empty.
FrameAnalysis analyse_frame(const cv::Mat& frame, const cv::Mat& truth, const SegAnalysisOptions& options,
                            const CameraModel& camera);

// Per-frame lateral deviation and heading per method over a whole source (NaN where no line).
struct SequenceSeries {
  seg::NavMethod method = seg::NavMethod::Triangle;
  std::vector<double> lateral_m, heading_deg;
};
struct SequenceResult {
  std::vector<double> frame;                   // frame numbers
  std::vector<SequenceSeries> series;          // one per method
  std::vector<double> true_lateral_m, true_heading_deg;  // from truth.yaml when it lists every frame
  std::vector<double> iou;                     // per frame, when masks exist (NaN otherwise)
  int frames = 0;
  double ms_per_frame = 0;
};
// Reads every frame of `spec` (images or video) on the calling thread; reports progress and
// honours cancellation. max_frames <= 0: all.
SequenceResult analyse_sequence(const SegSourceSpec& spec, const SegAnalysisOptions& options, int max_frames,
                                const Progress& progress);

// True poses listed in a synth truth.yaml (images[i].lateral_offset_m / heading_deg), by file stem.
struct TruePose {
  std::string stem;
  double lateral_m = 0, heading_deg = 0;
  bool has_line = false;
  cv::Vec4d nav_line_px;  // the true centre line in pixels: floor points 1 m and 5 m ahead (x1, y1, x2, y2)
};
std::vector<TruePose> read_true_poses(const std::filesystem::path& truth_file);

}  // namespace furrow::app
