#include "core/seg/sequence.h"

#include <cmath>
#include <limits>
#include <map>

#include <opencv2/imgproc.hpp>

#include "core/seg/live.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {

namespace fs = std::filesystem;

FloorCameraModel floor_camera_for(const fs::path& calib_file, cv::Size frame_size) {
  FloorCameraModel m;
  m.size = frame_size;
  if (!calib_file.empty()) {
    try {
      const GroundCamera g = read_ground_camera(calib_file.string(), 0.45, 8.0);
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

ScaledFrameAnalysis analyse_scaled_frame(const cv::Mat& frame, const cv::Mat& truth, const SequenceOptions& o,
                                         const std::optional<FloorCameraModel>& camera) {
  require(!frame.empty() && frame.type() == CV_8UC3, "segmentation needs a BGR colour frame");
  Stopwatch total;
  ScaledFrameAnalysis a;
  if (o.max_width_px > 0 && frame.cols > o.max_width_px) {
    a.scale = static_cast<double>(o.max_width_px) / frame.cols;
    cv::resize(frame, a.image, cv::Size(), a.scale, a.scale, cv::INTER_AREA);
  } else {
    a.image = frame;
  }
  FrameAnalysisOptions fo;
  fo.segment = o.segment;
  fo.nav = o.nav;
  const bool rows = o.navigation == Navigation::Rows;
  fo.methods = rows ? std::vector<NavMethod>{} : o.methods;
  if (camera) {
    GroundCamera ground;
    ground.camera_matrix = camera->camera_matrix;
    if (a.image.size() != camera->size) {  // intrinsics follow the reduced image
      const double sx = static_cast<double>(a.image.cols) / std::max(1, camera->size.width);
      const double sy = static_cast<double>(a.image.rows) / std::max(1, camera->size.height);
      ground.camera_matrix(0, 0) *= sx, ground.camera_matrix(1, 1) *= sy;
      ground.camera_matrix(0, 2) = sx * (ground.camera_matrix(0, 2) + 0.5) - 0.5;
      ground.camera_matrix(1, 2) = sy * (ground.camera_matrix(1, 2) + 0.5) - 0.5;
    }
    ground.distortion = camera->distortion;
    ground.height_m = o.camera_height_m;
    ground.tilt_deg = o.tilt_deg;
    fo.camera = ground;
  }
  cv::Mat t = truth;
  if (!t.empty() && t.size() != a.image.size()) cv::resize(truth, t, a.image.size(), 0, 0, cv::INTER_NEAREST);
  // core/seg/live.h: the one per-frame call.
  FrameAnalysis r = analyze_frame(a.image, fo, t);
  a.segment = std::move(r.segmentation);
  for (size_t k = 0; k < r.lines.size(); ++k) {
    MethodLine ml;
    ml.method = k < o.methods.size() ? o.methods[k] : r.lines[k].method;
    ml.line = std::move(r.lines[k]);
    if (k < r.ground.size()) ml.ground = r.ground[k];
    else ml.ground.valid = false, ml.ground.reason = "no camera model: give a calibration file";
    if (!ml.line.found) ml.ground.valid = false, ml.ground.reason = ml.line.reason;
    a.nav_ms += ml.line.total_ms;
    a.lines.push_back(std::move(ml));
  }
  if (r.metrics) {
    a.metrics = *r.metrics;
    a.has_truth = true;
  }
  if (rows && fo.camera) {
    a.rows = detect_rows(a.segment.mask, *fo.camera, o.rows);
    a.nav_ms += a.rows->total_ms;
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

std::string to_string(Navigation navigation) { return navigation == Navigation::Rows ? "rows" : "aisle"; }

std::optional<SceneSetup> read_scene_setup(const fs::path& truth_file) {
  if (truth_file.empty()) return std::nullopt;
  try {
    cv::FileStorage f(truth_file.string(), cv::FileStorage::READ);
    if (!f.isOpened() || !f["scene"].isString()) return std::nullopt;
    SceneSetup s;
    s.scene = static_cast<std::string>(f["scene"]);
    const auto number = [&](const char* key) { return f[key].isReal() || f[key].isInt(); };
    const bool has_height = number("camera_height_m"), has_tilt = number("tilt_deg");
    s.camera_height_m = has_height ? static_cast<double>(f["camera_height_m"]) : 0.0;
    s.tilt_deg = has_tilt ? static_cast<double>(f["tilt_deg"]) : 0.0;
    // A pose needs both numbers, and one that cannot be a camera over the floor is no pose: keep
    // the viewer's own (pose_rejected says the file had one).
    if (!has_height || !has_tilt || !std::isfinite(s.camera_height_m) || s.camera_height_m <= 0 ||
        !std::isfinite(s.tilt_deg) || std::abs(s.tilt_deg) >= 89) {
      s.pose_rejected = !f["camera_height_m"].empty() || !f["tilt_deg"].empty();
      s.camera_height_m = s.tilt_deg = 0;
    }
    if (number("curvature_per_m")) {
      const double k = static_cast<double>(f["curvature_per_m"]);
      if (std::isfinite(k) && std::abs(k) < 1) s.curvature_per_m = k;
    }
    return s;
  } catch (const cv::Exception&) {
    return std::nullopt;  // not a synth truth file
  }
}

SequenceResult analyse_sequence(dataset::Capture& capture, const fs::path& calib_file, const SequenceOptions& options,
                                int max_frames, const Progress& progress) {
  require(capture.kind() != dataset::CaptureKind::Camera,
          "stability needs a folder of images or a video (a live camera has no fixed sequence)");
  SequenceResult r;
  const bool rows = options.navigation == Navigation::Rows;
  if (rows) {
    r.series.emplace_back();
    r.series.back().rows = true;
  } else {
    for (NavMethod m : options.methods) r.series.emplace_back().method = m;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, TruePose> truth;
  for (const TruePose& p : read_true_poses(calib_file)) truth[p.stem] = p;
  bool all_truth = !truth.empty();

  const std::optional<std::int64_t> size = capture.size();
  std::int64_t total = size ? *size : 0;  // 0: read until the stream ends
  if (max_frames > 0 && (total <= 0 || total > max_frames)) total = max_frames;
  std::optional<FloorCameraModel> camera;
  double ms = 0;
  for (std::int64_t i = 0; total <= 0 || i < total; ++i) {
    progress.check();
    dataset::Frame f;
    if (size) {
      f = capture.read(i);
    } else {
      try {  // a stream without a frame count: its end is the first frame that does not come
        f = capture.read(i);
      } catch (const Error&) {
        if (i == 0) throw;
        break;
      }
    }
    if ((options.assume_camera || !calib_file.empty()) && (!camera || camera->size != f.image.size())) {
      camera = floor_camera_for(calib_file, f.image.size());
      r.camera_source = camera->source;
    }
    Stopwatch watch;
    const ScaledFrameAnalysis a = analyse_scaled_frame(f.image, f.truth, options, camera);
    ms += watch.elapsed_ms();
    r.frame.push_back(static_cast<double>(i));
    r.name.push_back(f.name);
    for (size_t k = 0; k < a.lines.size(); ++k) {
      const MethodLine& ml = a.lines[k];
      const bool ok = ml.ground.valid;
      SequenceSeries& s = r.series[k];
      s.lateral_m.push_back(ok ? ml.ground.lateral_m : nan);
      s.heading_deg.push_back(ok ? ml.ground.heading_deg : nan);
      s.ms.push_back(a.segment.total_ms + ml.line.total_ms);
      s.found.push_back(ml.line.found ? 1 : 0);
      s.reason.push_back(ok ? std::string() : (ml.line.found ? ml.ground.reason : ml.line.reason));
    }
    if (rows) {
      SequenceSeries& s = r.series.front();
      const bool ok = a.rows && a.rows->found;
      s.lateral_m.push_back(ok ? a.rows->ground.lateral_m : nan);
      s.heading_deg.push_back(ok ? a.rows->ground.heading_deg : nan);
      s.ms.push_back(a.segment.total_ms + (a.rows ? a.rows->total_ms : 0.0));
      s.found.push_back(ok ? 1 : 0);
      s.reason.push_back(ok ? std::string() : a.rows ? a.rows->reason : "no camera model: give a calibration file");
    }
    r.iou.push_back(a.has_truth ? a.metrics.iou : nan);
    auto t = truth.find(f.name);
    if (t == truth.end()) all_truth = false;
    r.true_lateral_m.push_back(t == truth.end() ? nan : t->second.lateral_m);
    r.true_heading_deg.push_back(t == truth.end() ? nan : t->second.heading_deg);
    ++r.frames;
    progress.report(total > 0 ? static_cast<double>(i + 1) / static_cast<double>(total) : 0.5, "frame " + std::to_string(i + 1));
  }
  require(r.frames > 0, "no frames read from " + capture.describe());
  if (!all_truth) r.true_lateral_m.clear(), r.true_heading_deg.clear();
  r.ms_per_frame = ms / r.frames;
  return r;
}

StabilityStats stability_stats(const SequenceSeries& s) {
  StabilityStats st;
  st.frames = static_cast<int>(s.lateral_m.size());
  double sum_ms = 0;
  for (size_t i = 0; i < s.lateral_m.size(); ++i) {
    if (i < s.found.size() && s.found[i]) ++st.found;
    if (i < s.ms.size()) sum_ms += s.ms[i];
    if (!std::isfinite(s.lateral_m[i]) || !std::isfinite(s.heading_deg[i])) continue;
    ++st.on_floor;
    st.lateral_mean_m += s.lateral_m[i];
    st.heading_mean_deg += s.heading_deg[i];
  }
  st.ms_per_frame = st.frames > 0 ? sum_ms / st.frames : 0;
  if (st.on_floor == 0) return st;
  st.lateral_mean_m /= st.on_floor;
  st.heading_mean_deg /= st.on_floor;
  double vl = 0, vh = 0;
  for (size_t i = 0; i < s.lateral_m.size(); ++i) {
    if (!std::isfinite(s.lateral_m[i]) || !std::isfinite(s.heading_deg[i])) continue;
    vl += (s.lateral_m[i] - st.lateral_mean_m) * (s.lateral_m[i] - st.lateral_mean_m);
    vh += (s.heading_deg[i] - st.heading_mean_deg) * (s.heading_deg[i] - st.heading_mean_deg);
  }
  st.lateral_std_m = std::sqrt(vl / st.on_floor);
  st.heading_std_deg = std::sqrt(vh / st.on_floor);
  return st;
}

}  // namespace furrow::seg
