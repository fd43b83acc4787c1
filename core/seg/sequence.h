// Segmentation and navigation lines over a frame as the panel shows it (the frame reduced when
// wide, the camera model scaled to match) and over a whole capture (lateral deviation and
// heading per method, their stability statistics, IoU where masks exist). The navigation line
// comes from one road region (the aisle methods of navline.h) or from crop rows (rows.h). The Segmentation
// panel, `furrow navline` and the tests call these, so they compute the same numbers.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/dataset/capture.h"
#include "core/seg/metrics.h"
#include "core/seg/navline.h"
#include "core/seg/rows.h"
#include "core/seg/segment.h"
#include "core/util/progress.h"

namespace furrow::seg {

// Where the navigation line comes from: one road region between two boundaries (a poultry-house
// aisle), or the crop rows either side of the camera (maize, vegetables).
enum class Navigation { Aisle, Rows };
std::string to_string(Navigation navigation);  // "aisle" | "rows"

struct SequenceOptions {
  SegmentOptions segment;                      // factor, range, threshold, morphology
  Navigation navigation = Navigation::Aisle;   // Rows: detect_rows() instead of the methods below
  RowOptions rows;                             // Navigation::Rows: row search and navigation mode
  std::vector<NavMethod> methods{NavMethod::Triangle};  // navigation lines to fit
  NavOptions nav;                              // region/Hough settings (method is set per entry)
  double camera_height_m = 0.45;               // optical centre above the floor
  double tilt_deg = 8.0;                       // optical axis below the horizontal
  int max_width_px = 1920;                     // wider frames are reduced (INTER_AREA) first; <= 0: never
  // Without a calibration file: true assumes the simulator's camera (the panel shows floor
  // numbers for any video); false gives no floor numbers (the CLI without --calib).
  bool assume_camera = true;
};

struct MethodLine {
  NavMethod method = NavMethod::Triangle;
  NavLineResult line;    // image pixels of the analysed image
  GroundLine ground;     // valid when a camera model is known and the line reaches the floor
};

struct ScaledFrameAnalysis {
  cv::Mat image;                 // the analysed image (the frame, reduced when wider than max_width_px)
  double scale = 1.0;            // analysed image pixels per frame pixel
  SegmentResult segment;         // mask, histogram, threshold, stage timings
  std::vector<MethodLine> lines; // Navigation::Aisle: one per requested method, in order
  std::optional<RowsResult> rows;  // Navigation::Rows: rows and their navigation line (image pixels
                                   // of the analysed image); empty without a camera model
  bool has_truth = false;
  Metrics metrics;               // against the ground truth (reduced like the image)
  double nav_ms = 0;             // all line fits
  double total_ms = 0;           // everything above
};

// Camera intrinsics for the floor conversion: the truth/calibration file when given, else a
// pinhole with the simulator's 78 degree diagonal field of view (flagged by `assumed`).
struct FloorCameraModel {
  cv::Matx33d camera_matrix = cv::Matx33d::eye();  // for frames of `size`
  cv::Mat distortion;
  cv::Size size;
  bool assumed = true;
  std::string source;  // file it came from, or "assumed 78 deg diagonal FOV"
};
FloorCameraModel floor_camera_for(const std::filesystem::path& calib_file, cv::Size frame_size);

// frame: CV_8UC3 BGR; truth: class mask (255 = class) of the frame's size, or empty.
// camera: nullopt gives no floor numbers.
ScaledFrameAnalysis analyse_scaled_frame(const cv::Mat& frame, const cv::Mat& truth, const SequenceOptions& options,
                                         const std::optional<FloorCameraModel>& camera);

// Per-frame lateral deviation and heading per method over a whole capture (NaN where no line).
struct SequenceSeries {
  NavMethod method = NavMethod::Triangle;  // Navigation::Aisle
  bool rows = false;                       // the crop-row navigation line (method unused)
  std::vector<double> lateral_m, heading_deg;
  std::vector<double> ms;            // segmentation + this line's fit, per frame
  std::vector<int> found;            // 1 where a line was fitted
  std::vector<std::string> reason;   // why there is no line or no floor value; empty when there is
};
struct SequenceResult {
  std::vector<double> frame;                   // frame numbers
  std::vector<std::string> name;               // frame names (file stem, "frame N")
  std::vector<SequenceSeries> series;          // one per method
  std::vector<double> true_lateral_m, true_heading_deg;  // from truth.yaml when it lists every frame
  std::vector<double> iou;                     // per frame, when masks exist (NaN otherwise)
  int frames = 0;
  double ms_per_frame = 0;
  std::string camera_source;                   // where the floor camera came from ("" = none)
};
// Reads every frame of `capture` on the calling thread (a camera is refused: it has no fixed
// sequence); `calib_file` is the camera/truth file (may be empty). Reports progress, honours
// cancellation. max_frames <= 0: all.
SequenceResult analyse_sequence(dataset::Capture& capture, const std::filesystem::path& calib_file,
                                const SequenceOptions& options, int max_frames, const Progress& progress);

// Stability of one method's series: the numbers `furrow navline` prints and the panel shows.
struct StabilityStats {
  int frames = 0;          // frames analysed
  int found = 0;           // frames with a line
  int on_floor = 0;        // frames with a floor value (the statistics below are over these)
  double lateral_mean_m = 0, lateral_std_m = 0;      // population standard deviation
  double heading_mean_deg = 0, heading_std_deg = 0;
  double ms_per_frame = 0;
};
StabilityStats stability_stats(const SequenceSeries& series);

// True poses listed in a synth truth.yaml (images[i].lateral_offset_m / heading_deg), by file stem.
struct TruePose {
  std::string stem;
  double lateral_m = 0, heading_deg = 0;
  bool has_line = false;
  cv::Vec4d nav_line_px;  // the true centre line in pixels: floor points 1 m and 5 m ahead (x1, y1, x2, y2)
};
std::vector<TruePose> read_true_poses(const std::filesystem::path& truth_file);

// The scene a synth truth.yaml describes ("aisle", "rows", "beds") and its camera pose on the
// floor; nullopt for any other file (a calibration, nothing). Lets a viewer pick the navigation.
struct SceneSetup {
  std::string scene;
  double camera_height_m = 0, tilt_deg = 0;  // 0, 0: no usable pose in the file
  bool pose_rejected = false;                 // the file gave a pose, but not a usable one
  double curvature_per_m = 0;                 // the rows bend (synth --curvature-per-m); 0 straight or unreadable
  Navigation navigation() const { return scene == "rows" || scene == "beds" ? Navigation::Rows : Navigation::Aisle; }
};
std::optional<SceneSetup> read_scene_setup(const std::filesystem::path& truth_file);

}  // namespace furrow::seg
