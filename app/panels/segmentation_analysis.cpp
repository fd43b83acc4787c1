#include "app/panels/segmentation_analysis.h"

#include <cmath>
#include <limits>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/seg/live.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::app {

namespace fs = std::filesystem;

CameraModel camera_model_for(const fs::path& calib_file, cv::Size frame_size) {
  CameraModel m;
  m.size = frame_size;
  if (!calib_file.empty()) {
    try {
      const seg::GroundCamera g = seg::read_ground_camera(calib_file.string(), 0.45, 8.0);
      m.camera_matrix = g.camera_matrix;
      m.distortion = g.distortion;
      m.assumed = false;
      m.source = calib_file.filename().string();
      // A calibration made at another resolution: scale the intrinsics to this frame.
      cv::FileStorage fsr(calib_file.string(), cv::FileStorage::READ);
      const int w = fsr["image_width"].empty() ? 0 : static_cast<int>(fsr["image_width"]);
      if (w > 0 && w != frame_size.width) {
        const double s = static_cast<double>(frame_size.width) / w;
        m.camera_matrix(0, 0) *= s, m.camera_matrix(1, 1) *= s;
        m.camera_matrix(0, 2) = s * (m.camera_matrix(0, 2) + 0.5) - 0.5;
        m.camera_matrix(1, 2) = s * (m.camera_matrix(1, 2) + 0.5) - 0.5;
      }
      return m;
    } catch (const std::exception& e) {
      m.source = std::string("assumed 78 deg diagonal FOV (") + e.what() + ")";
    }
  }
  synth::FarmCamera cam;
  cam.width = frame_size.width;
  cam.height = frame_size.height;
  m.camera_matrix = cam.camera_matrix();
  if (m.source.empty()) m.source = "assumed 78 deg diagonal FOV";
  return m;
}

FrameAnalysis analyse_frame(const cv::Mat& frame, const cv::Mat& truth, const SegAnalysisOptions& o,
                            const CameraModel& camera) {
  require(!frame.empty() && frame.type() == CV_8UC3, "segmentation needs a BGR colour frame");
  Stopwatch total;
  FrameAnalysis a;
  if (o.max_width_px > 0 && frame.cols > o.max_width_px) {
    a.scale = static_cast<double>(o.max_width_px) / frame.cols;
    cv::resize(frame, a.image, cv::Size(), a.scale, a.scale, cv::INTER_AREA);
  } else {
    a.image = frame;
  }
  seg::GroundCamera ground;
  ground.camera_matrix = camera.camera_matrix;
  if (a.image.size() != camera.size) {  // intrinsics follow the reduced image
    const double sx = static_cast<double>(a.image.cols) / std::max(1, camera.size.width);
    const double sy = static_cast<double>(a.image.rows) / std::max(1, camera.size.height);
    ground.camera_matrix(0, 0) *= sx, ground.camera_matrix(1, 1) *= sy;
    ground.camera_matrix(0, 2) = sx * (ground.camera_matrix(0, 2) + 0.5) - 0.5;
    ground.camera_matrix(1, 2) = sy * (ground.camera_matrix(1, 2) + 0.5) - 0.5;
  }
  ground.distortion = camera.distortion;
  ground.height_m = o.camera_height_m;
  ground.tilt_deg = o.tilt_deg;
  cv::Mat t = truth;
  if (!t.empty() && t.size() != a.image.size()) cv::resize(truth, t, a.image.size(), 0, 0, cv::INTER_NEAREST);
  // core/seg/live.h: the one per-frame call shared with the CLI's numbers.
  seg::FrameAnalysisOptions fo;
  fo.segment = o.segment;
  fo.nav = o.nav;
  fo.methods = o.methods;
  fo.camera = ground;
  seg::FrameAnalysis r = seg::analyze_frame(a.image, fo, t);
  a.segment = std::move(r.segmentation);
  for (size_t k = 0; k < r.lines.size(); ++k) {
    MethodLine ml;
    ml.method = k < o.methods.size() ? o.methods[k] : r.lines[k].method;
    ml.line = std::move(r.lines[k]);
    if (k < r.ground.size()) ml.ground = r.ground[k];
    if (!ml.line.found) ml.ground.valid = false, ml.ground.reason = ml.line.reason;
    a.nav_ms += ml.line.total_ms;
    a.lines.push_back(std::move(ml));
  }
  if (r.metrics) {
    a.metrics = *r.metrics;
    a.has_truth = true;
  }
  a.total_ms = total.elapsed_ms();
  return a;
}

std::vector<TruePose> read_true_poses(const fs::path& truth_file) {
  std::vector<TruePose> out;
  if (truth_file.empty()) return out;
  try {
    cv::FileStorage f(truth_file.string(), cv::FileStorage::READ);
    if (!f.isOpened()) return out;
    for (const cv::FileNode& n : f["images"]) {
      TruePose p;
      p.stem = fs::path(static_cast<std::string>(n["file"])).stem().string();
      p.lateral_m = static_cast<double>(n["lateral_offset_m"]);
      p.heading_deg = static_cast<double>(n["heading_deg"]);
      std::vector<double> line;
      if (!n["nav_line_px"].empty()) n["nav_line_px"] >> line;
      if (line.size() == 4) p.has_line = true, p.nav_line_px = cv::Vec4d(line[0], line[1], line[2], line[3]);
      out.push_back(p);
    }
  } catch (const cv::Exception&) {
    out.clear();  // not a synth truth file: no true poses to plot
  }
  return out;
}

SequenceResult analyse_sequence(const SegSourceSpec& spec, const SegAnalysisOptions& options, int max_frames,
                                const Progress& progress) {
  SequenceResult r;
  for (seg::NavMethod m : options.methods) r.series.push_back({m, {}, {}});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, TruePose> truth;
  for (const TruePose& p : read_true_poses(spec.truth)) truth[p.stem] = p;
  bool all_truth = !truth.empty();

  cv::VideoCapture video;
  int total = 0;
  if (spec.kind == SegSourceSpec::Kind::Images) {
    total = static_cast<int>(spec.images.size());
  } else if (spec.kind == SegSourceSpec::Kind::Video) {
    require(video.open(spec.video.string()), "cannot open video " + spec.video.string());
    total = static_cast<int>(video.get(cv::CAP_PROP_FRAME_COUNT));
  } else {
    throw Error("stability needs a folder of images or a video (a live camera has no fixed sequence)");
  }
  if (max_frames > 0 && (total <= 0 || total > max_frames)) total = max_frames;
  std::optional<CameraModel> camera;
  double ms = 0;
  for (int i = 0; total <= 0 || i < total; ++i) {
    progress.check();
    cv::Mat frame, mask;
    std::string stem;
    if (spec.kind == SegSourceSpec::Kind::Images) {
      const fs::path& p = spec.images[static_cast<size_t>(i)];
      stem = p.stem().string();
      frame = cv::imread(p.string(), cv::IMREAD_COLOR);
      require(!frame.empty(), "cannot read image " + p.string());
      if (!spec.masks[static_cast<size_t>(i)].empty()) {
        const cv::Mat raw = cv::imread(spec.masks[static_cast<size_t>(i)].string(), cv::IMREAD_GRAYSCALE);
        if (!raw.empty() && raw.size() == frame.size()) mask = seg::class_mask(raw, spec.mask_positive);
      }
    } else {
      if (!video.read(frame) || frame.empty()) break;
    }
    if (!camera || camera->size != frame.size()) camera = camera_model_for(spec.truth, frame.size());
    Stopwatch watch;
    const FrameAnalysis a = analyse_frame(frame, mask, options, *camera);
    ms += watch.elapsed_ms();
    r.frame.push_back(i);
    for (size_t k = 0; k < a.lines.size(); ++k) {
      const bool ok = a.lines[k].ground.valid;
      r.series[k].lateral_m.push_back(ok ? a.lines[k].ground.lateral_m : nan);
      r.series[k].heading_deg.push_back(ok ? a.lines[k].ground.heading_deg : nan);
    }
    r.iou.push_back(a.has_truth ? a.metrics.iou : nan);
    auto t = truth.find(stem);
    if (t == truth.end()) all_truth = false;
    r.true_lateral_m.push_back(t == truth.end() ? nan : t->second.lateral_m);
    r.true_heading_deg.push_back(t == truth.end() ? nan : t->second.heading_deg);
    ++r.frames;
    progress.report(total > 0 ? static_cast<double>(i + 1) / total : 0.5, "frame " + std::to_string(i + 1));
  }
  if (!all_truth) r.true_lateral_m.clear(), r.true_heading_deg.clear();
  r.ms_per_frame = r.frames > 0 ? ms / r.frames : 0;
  return r;
}

}  // namespace furrow::app
