// Features panel (see features_panel.h). Threading: the job works on copies of the settings and
// paths and hands back an immutable Computed; the draw loop only filters and draws it.
#include "app/panels/features_panel.h"

#include "core/dataset/formats.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/shell/demo_stereo_field.h"
#include "core/calib/stereo.h"
#include "core/io/calibration_file.h"
#include "core/synth/stereo_field.h"
#include "core/util/error.h"
#include "widgets/image_view.h"
#include "widgets/param_edit.h"
#include "widgets/plots.h"

namespace furrow::app {

namespace {

constexpr ImU32 kInlierColour = IM_COL32(60, 220, 90, 255);
constexpr ImU32 kOutlierColour = IM_COL32(235, 70, 60, 255);
constexpr ImU32 kSelectedColour = IM_COL32(255, 210, 40, 255);
constexpr const char* kDetectors[] = {"surf", "sift", "orb", "akaze"};
constexpr const char* kModes[] = {"adaptive", "fixed", "magsac"};
// "auto": rectified when the geometry is known (calibration or synthetic), else fundamental.
constexpr const char* kModels[] = {"auto", "homography", "fundamental", "rectified"};

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

cv::Mat to_grey(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

cv::Mat read_image(const std::filesystem::path& p) { return dataset::read_image_gray(p, "image"); }

// The dataset's truth depth of pair `index` (meta "truth_depth": one 16-bit PNG per left image,
// "truth_depth_per_m" units per metre, 0 = unknown) as CV_32F metres with NaN where unknown;
// empty when the dataset has none. Throws naming the file when it is unusable.
cv::Mat read_truth_depth(const std::filesystem::path& file, double per_m, cv::Size size) {
  const cv::Mat raw = dataset::read_image_unchanged(file, "truth depth");
  require(raw.type() == CV_16UC1, "truth depth " + file.string() + ": expected a 16-bit single-channel PNG");
  require(raw.size() == size, "truth depth " + file.string() + ": its size differs from the left image's");
  require(std::isfinite(per_m) && per_m > 0, "truth depth " + file.string() + ": truth_depth_per_m must be > 0");
  cv::Mat z(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const uint16_t v = raw.at<uint16_t>(y, x);
      z.at<float>(y, x) = v == 0 ? NAN : float(v / per_m);
    }
  return z;
}

// A stereo dataset whose meta names a calibration result of the workspace (the demo's field
// scene): the Features panel opens it first, as it can show depth there.
std::optional<size_t> calibrated_stereo_dataset(const io::Workspace& w) {
  for (size_t i = 0; i < w.datasets.size(); ++i) {
    const io::Dataset& d = w.datasets[i];
    if (d.kind != io::DatasetKind::StereoPairs || !d.meta.contains(kCalibrationKey) || !d.meta[kCalibrationKey].is_string())
      continue;
    const std::string name = d.meta[kCalibrationKey].get<std::string>();
    for (const io::ResultItem& r : w.results)
      if (r.kind == io::ResultKind::StereoCalibration && r.name == name) return i;
  }
  return std::nullopt;
}

}  // namespace

FeaturesPanel::FeaturesPanel()
    : view_(std::make_unique<widgets::ImageView>()),
      patch_left_(std::make_unique<widgets::ImageView>(widgets::ImageViewOptions{false, false})),
      patch_right_(std::make_unique<widgets::ImageView>(widgets::ImageViewOptions{false, false})) {}

FeaturesPanel::~FeaturesPanel() = default;

bool FeaturesPanel::can_open(const io::Workspace&, const io::Dataset& d) const {
  return d.kind == io::DatasetKind::StereoPairs;
}

void FeaturesPanel::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  dataset_ = dataset_index;
  synthetic_ = false;
  current_ = 0;
  dirty_ = true;
}

void FeaturesPanel::use_synthetic_scene(AppContext& context) {
  generation_ = context.workspace_generation;
  dataset_.reset();
  synthetic_ = true;
  dirty_ = true;
}

void FeaturesPanel::step(AppContext& context, int delta) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const size_t n = context.workspace.datasets[*dataset_].files.size();
  if (n == 0) return;
  current_ = size_t((long(current_) + delta + long(n)) % long(n));
  dirty_ = true;
}

void FeaturesPanel::start_job(AppContext& context) {
  dirty_ = false;
  error_.clear();
  std::filesystem::path left_path, right_path, truth_path;
  double truth_per_m = 0;
  std::string preferred_calibration;
  std::string title = "Features: synthetic field";
  if (!synthetic_) {
    if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
    const io::Dataset& d = context.workspace.datasets[*dataset_];
    if (current_ >= d.files.size() || current_ >= d.right_files.size()) {
      error_ = "dataset " + d.name + " has no right image for pair " + std::to_string(current_ + 1);
      return;
    }
    left_path = context.workspace.resolve(d.files[current_]);
    right_path = context.workspace.resolve(d.right_files[current_]);
    title = "Features: " + left_path.filename().string();
    if (d.meta.contains(kCalibrationKey) && d.meta[kCalibrationKey].is_string())
      preferred_calibration = d.meta[kCalibrationKey].get<std::string>();
    if (d.meta.contains(kTruthDepthKey) && d.meta[kTruthDepthKey].is_array() && current_ < d.meta[kTruthDepthKey].size() &&
        d.meta[kTruthDepthKey][current_].is_string()) {
      truth_path = context.workspace.resolve(d.meta[kTruthDepthKey][current_].get<std::string>());
      truth_per_m = d.meta.value(kTruthDepthScaleKey, 0.0);
    }
  }
  // Stereo calibrations of the workspace, as files (read in the job).
  std::vector<std::pair<std::string, std::filesystem::path>> calibrations;
  for (const io::ResultItem& r : context.workspace.results)
    if (r.kind == io::ResultKind::StereoCalibration) calibrations.emplace_back(r.name, context.workspace.resolve(r.file));
  // The calibration the dataset names goes first.
  std::stable_partition(calibrations.begin(), calibrations.end(),
                        [&](const auto& c) { return !preferred_calibration.empty() && c.first == preferred_calibration; });
  const MatchSettings s = settings_;
  const bool synthetic = synthetic_;
  const int generation = context.workspace_generation;
  std::weak_ptr<int> alive = alive_;
  job_ = context.jobs.submit(title, [=, this, &context](const Progress& p) {
    auto out = std::make_shared<Computed>();
    cv::Mat left, right, truth_depth;
    features::RectifiedGeometry g;
    if (synthetic) {
      p.report(0.05, "rendering the field scene");
      const synth::StereoField f = synth::make_stereo_field({});
      left = f.left;
      right = f.right;
      truth_depth = f.depth_m;
      g.focal_px = f.focal_px;
      g.baseline_m = f.baseline_m;
      g.cx_left_px = g.cx_right_px = f.principal_px.x;
      g.cy_px = f.principal_px.y;
      out->metric = true;
      out->geometry_source = "synthetic field (exact depth)";
    } else {
      p.report(0.05, "reading images");
      left = read_image(left_path);
      right = read_image(right_path);
      if (!truth_path.empty()) truth_depth = read_truth_depth(truth_path, truth_per_m, left.size());
      for (const auto& [name, file] : calibrations) {
        try {
          const io::CalibrationRecord rec = io::read_calibration(file);
          if (!rec.stereo || rec.cam0.intrinsics.width != left.cols || rec.cam0.intrinsics.height != left.rows) continue;
          const features::StereoRig rig = features::stereo_rig_from_record(rec);
          const features::RectifiedPair rp = features::rectify_pair(rig, left, right);
          left = rp.left;
          right = rp.right;
          g = features::rectified_geometry(rig.rectification);
          out->metric = true;
          out->geometry_source = "calibration " + name;
          if (!truth_depth.empty()) {
            // The truth is depth along the left camera's z axis at its pixels: carried into the
            // rectified image by the same map. Only a rectification that does not rotate the
            // left camera keeps z (and so the truth) unchanged.
            if (cv::norm(cv::Mat(rig.rectification.R1), cv::Mat(cv::Matx33d::eye()), cv::NORM_INF) < 1e-9) {
              calib::StereoResult s;
              s.left_intrinsics = rig.left;
              s.right_intrinsics = rig.right;
              s.rectification = rig.rectification;
              const calib::RectificationMaps maps = calib::rectification_maps(s);
              cv::Mat remapped;
              cv::remap(truth_depth, remapped, maps.left_x, maps.left_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(NAN));
              truth_depth = remapped;
              out->geometry_source += ", truth depth " + truth_path.filename().string();
            } else {
              truth_depth.release();
              out->geometry_source += " (its rectification rotates the left camera: truth depth not comparable)";
            }
          }
          break;
        } catch (const Error&) {
          continue;  // a calibration of another rig or an unreadable file: try the next
        }
      }
      if (!out->metric) {
        // No calibration: disparities in pixels only (f and b are placeholders, depth hidden).
        g.focal_px = left.cols;
        g.baseline_m = 1;
        g.cx_left_px = g.cx_right_px = 0.5 * left.cols;
        g.cy_px = 0.5 * left.rows;
        out->geometry_source = "none (no stereo calibration of this size in the workspace: no depth)";
        truth_depth.release();  // no triangulated depth to compare
      }
    }
    p.check();
    p.report(0.2, "detecting and matching");
    features::StereoMatchOptions o;
    o.detector.kind = features::DetectorKind(s.detector);
    o.detector.threshold = s.threshold;
    o.detector.max_features = s.max_features;
    o.match.ratio = s.ratio;
    o.match.laplacian_gating = o.detector.kind == features::DetectorKind::Surf;
    o.ransac.mode = features::RansacMode(s.mode);
    o.ransac.confidence = s.confidence;
    o.ransac.fixed_iterations = s.fixed_iterations;
    o.ransac.row_tolerance_px = s.threshold_px;
    o.ransac.threshold_px = s.threshold_px;
    o.ransac.trace = true;
    if (!out->metric) o.min_depth_m = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const features::RansacModel model = s.model == 0 ? (out->metric ? features::RansacModel::Rectified : features::RansacModel::Fundamental)
                                                     : features::RansacModel(s.model - 1);
    out->model = features::to_string(model);
    features::StereoMatchOptions first = o;  // MAGSAC has no rectified model: the first pass only triangulates
    if (model != features::RansacModel::Rectified) first.ransac.mode = features::RansacMode::Adaptive;
    out->result = features::match_rectified(left, right, g, first);
    if (model != features::RansacModel::Rectified && out->result.matches.size() >= 2) {
      // Re-run RANSAC with the chosen model on the same matches (the rectified run above is replaced).
      std::vector<cv::Point2d> lp, rp;
      for (const auto& m : out->result.matches) lp.push_back(m.left), rp.push_back(m.right);
      o.ransac.model = model;
      out->result.ransac = features::ransac(lp, rp, o.ransac);
      out->result.ransac_ms = out->result.ransac.ms;
      out->result.inlier_count = 0;
      for (size_t i = 0; i < out->result.matches.size(); ++i) {
        out->result.matches[i].inlier = out->result.ransac.success && out->result.ransac.inliers[i];
        out->result.inlier_count += out->result.matches[i].inlier;
      }
    }
    out->total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    for (const auto& m : out->result.matches) {
      if (!m.inlier || !std::isfinite(m.depth_m)) continue;
      out->depths_m.push_back(m.depth_m);
      if (!truth_depth.empty()) {
        const int x = int(std::lround(m.left.x)), y = int(std::lround(m.left.y));
        const double z = truth_depth.at<float>(std::clamp(y, 0, truth_depth.rows - 1), std::clamp(x, 0, truth_depth.cols - 1));
        if (std::isfinite(z)) out->depth_errors_pct.push_back(100.0 * std::abs(m.depth_m - z) / z);
      }
    }
    p.report(0.95, "composing the view");
    cv::Mat lb, rb;
    cv::cvtColor(to_grey(left), lb, cv::COLOR_GRAY2BGR);
    cv::cvtColor(to_grey(right), rb, cv::COLOR_GRAY2BGR);
    if (rb.rows != lb.rows) cv::copyMakeBorder(rb, rb, 0, std::max(0, lb.rows - rb.rows), 0, 0, cv::BORDER_CONSTANT);
    if (lb.rows < rb.rows) cv::copyMakeBorder(lb, lb, 0, rb.rows - lb.rows, 0, 0, cv::BORDER_CONSTANT);
    if (rb.rows > lb.rows) rb = rb.rowRange(0, lb.rows);
    cv::hconcat(lb, rb, out->composite);
    out->left_width = lb.cols;
    return JobRunner::UiContinuation([this, out, alive, generation, &context] {
      if (alive.expired()) return;
      job_ = -1;
      if (generation != context.workspace_generation) return;
      computed_ = out;
      selected_ = -1;
      view_->set_image(out->composite);
      rebuild_overlay();
      context.log.info("features: " + std::to_string(out->result.matches.size()) + " matches, " +
                       std::to_string(out->result.inlier_count) + " inliers, " + fmt("%.1f", out->total_ms) + " ms");
    });
  });
}

bool FeaturesPanel::passes(const features::StereoMatch& m) const {
  if (!computed_) return false;
  if (filters_.inliers_only && !m.inlier) return false;
  if (m.distance > filters_.max_distance) return false;
  const auto& kp = computed_->result.left_features.keypoints[size_t(m.left_keypoint)];
  return kp.response >= filters_.min_response && kp.size >= filters_.min_size_px && kp.size <= filters_.max_size_px;
}

void FeaturesPanel::rebuild_overlay() {
  widgets::OverlayLayer& lines = view_->layer("matches");
  lines.clear();
  widgets::OverlayLayer& sel = view_->layer("selected");
  sel.clear();
  drawn_inliers_ = drawn_outliers_ = 0;
  if (!computed_) return;
  const float dx = float(computed_->left_width);
  const auto& ms = computed_->result.matches;
  // Outliers first so inliers are drawn on top.
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& m : ms) {
      if (m.inlier != (pass == 1) || !passes(m)) continue;
      lines.add_segment(cv::Point2f(m.left), cv::Point2f(float(m.right.x) + dx, float(m.right.y)),
                        m.inlier ? kInlierColour : kOutlierColour, 1.2f);
      (m.inlier ? drawn_inliers_ : drawn_outliers_)++;
    }
  if (selected_ >= 0 && size_t(selected_) < ms.size()) {
    const auto& m = ms[size_t(selected_)];
    const cv::Point2f a(m.left), b(float(m.right.x) + dx, float(m.right.y));
    sel.add_segment(a, b, kSelectedColour, 3.0f);
    sel.add_point(a, 6, kSelectedColour).points.back().filled = false;
    sel.add_point(b, 6, kSelectedColour).points.back().filled = false;
  }
}

void FeaturesPanel::select_near(const cv::Point2d& pt) {
  if (!computed_) return;
  const double dx = computed_->left_width;
  const bool on_right = pt.x >= dx;
  double best = 15.0 * 15.0 / std::max(0.05, view_->scale() * view_->scale());  // 15 screen px
  int chosen = -1;
  const auto& ms = computed_->result.matches;
  for (size_t i = 0; i < ms.size(); ++i) {
    if (!passes(ms[i])) continue;
    const cv::Point2d q = on_right ? cv::Point2d(ms[i].right.x + dx, ms[i].right.y) : ms[i].left;
    const double d2 = (q.x - pt.x) * (q.x - pt.x) + (q.y - pt.y) * (q.y - pt.y);
    if (d2 < best) best = d2, chosen = int(i);
  }
  selected_ = chosen;
  if (chosen >= 0) {
    const auto& m = ms[size_t(chosen)];
    const int half = 16;
    auto patch = [&](cv::Point2d c) {
      cv::Mat out(2 * half + 1, 2 * half + 1, CV_8UC3, cv::Scalar(0, 0, 0));
      const cv::Rect want(int(std::lround(c.x)) - half, int(std::lround(c.y)) - half, 2 * half + 1, 2 * half + 1);
      const cv::Rect have = want & cv::Rect(0, 0, computed_->composite.cols, computed_->composite.rows);
      if (have.area() > 0) computed_->composite(have).copyTo(out(have - want.tl()));
      cv::Mat big;
      cv::resize(out, big, cv::Size(), 4, 4, cv::INTER_NEAREST);
      return big;
    };
    patch_left_->set_image(patch(m.left));
    patch_right_->set_image(patch(cv::Point2d(m.right.x + dx, m.right.y)));
  }
  rebuild_overlay();
}

void FeaturesPanel::draw_controls(AppContext& context) {
  bool changed = false;
  widgets::param_section("Source");
  if (dataset_ && *dataset_ < context.workspace.datasets.size()) {
    const io::Dataset& d = context.workspace.datasets[*dataset_];
    ImGui::TextWrapped("%s, pair %zu / %zu", d.name.c_str(), current_ + 1, d.files.size());
    if (ImGui::SmallButton(ICON_STEP_BACKWARD)) step(context, -1);
    ImGui::SameLine();
    if (ImGui::SmallButton(ICON_STEP_FORWARD)) step(context, +1);
    ImGui::SameLine();
  } else {
    ImGui::TextWrapped("synthetic field scene (rows + obstacle, exact depth)");
  }
  if (!synthetic_ && ImGui::SmallButton("synthetic")) use_synthetic_scene(context);
  if (synthetic_ && !dataset_) {
    if (ImGui::SmallButton("first stereo dataset") && !open_first_dataset(context)) synthetic_ = true;
  }
  widgets::param_section("Detector");
  changed |= widgets::combo("detector", settings_.detector, kDetectors, "Feature detector; SURF is Furrow's own, the others OpenCV's");
  bool default_threshold = std::isnan(settings_.threshold);
  if (widgets::checkbox("default threshold", default_threshold, "Use the detector's own default threshold")) {
    settings_.threshold = default_threshold ? NAN : (settings_.detector == 0 ? 400.0 : settings_.detector == 1 ? 0.04
                                                     : settings_.detector == 2 ? 20.0 : 0.001);
    changed = true;
  }
  if (!default_threshold)
    changed |= widgets::input("threshold", settings_.threshold,
                              "Detector threshold in its own units: SURF Hessian (400), SIFT contrast (0.04), ORB FAST (20), AKAZE (0.001)",
                              0, "%.4g", 0, 1e6);
  changed |= widgets::slider("max features", settings_.max_features, 0, 5000, "Keep the strongest N per image (0 = all)");
  changed |= widgets::slider("ratio", settings_.ratio, 0.5, 1.0, "Lowe's ratio test (1 = off)", "%.2f");
  widgets::param_section("RANSAC");
  changed |= widgets::combo("mode", settings_.mode, kModes, "Adaptive: eq. 22 iteration count; fixed: N samples; magsac: OpenCV USAC");
  changed |= widgets::combo("model", settings_.model, kModels, "auto: rectified with a calibration (or the synthetic scene), else fundamental. Rectified: |y_l - y_r| <= threshold, positive disparity");
  changed |= widgets::slider("threshold px", settings_.threshold_px, 0.25, 10.0, "Inlier threshold in pixels (rectified: row tolerance)", "%.2f");
  changed |= widgets::slider("confidence", settings_.confidence, 0.5, 0.9999, "p of eq. 21", "%.4f");
  if (settings_.mode == 1) changed |= widgets::input("iterations", settings_.fixed_iterations, "Samples in fixed mode", 100, 1, 1000000);
  if (changed) dirty_ = true;
  widgets::param_section("Filters (display)");
  bool f = false;
  f |= widgets::input("max distance", filters_.max_distance, "Hide matches with a larger descriptor distance", 0, "%.3g", 0, 1e9);
  f |= widgets::input("min response", filters_.min_response, "Hide matches whose left keypoint is weaker", 0, "%.3g", 0, 1e12);
  f |= widgets::input("min size px", filters_.min_size_px, "Hide matches whose left keypoint is smaller", 0, "%.3g", 0, 1e6);
  f |= widgets::input("max size px", filters_.max_size_px, "Hide matches whose left keypoint is larger", 0, "%.3g", 0, 1e9);
  f |= widgets::checkbox("inliers only", filters_.inliers_only, "Hide the outliers");
  if (f) rebuild_overlay();
}

void FeaturesPanel::draw_details(float width) {
  if (!computed_) {
    ImGui::TextDisabled(busy() ? "matching..." : "no result yet");
    return;
  }
  const Computed& c = *computed_;
  const auto& r = c.result;
  ImGui::Text("%zu / %zu keypoints, %zu matches", r.left_features.keypoints.size(), r.right_features.keypoints.size(), r.matches.size());
  ImGui::TextColored(ImVec4(0.25f, 0.86f, 0.35f, 1), "%d inliers", r.inlier_count);
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(0.92f, 0.27f, 0.24f, 1), "%zu outliers", r.matches.size() - size_t(r.inlier_count));
  ImGui::Text("shown: %d in, %d out", drawn_inliers_, drawn_outliers_);
  ImGui::TextDisabled("model: %s", c.model.c_str());
  ImGui::PushTextWrapPos(0);
  ImGui::TextDisabled("geometry: %s", c.geometry_source.c_str());
  ImGui::PopTextWrapPos();
  widgets::param_section("Timings (ms)");
  ImGui::Text("detect %.1f  match %.1f  ransac %.2f  3-D %.2f", r.detect_ms, r.match_ms, r.ransac_ms, r.triangulate_ms);
  ImGui::Text("iterations %d, predicted %lld", r.ransac.iterations, r.ransac.predicted_iterations);
  // The clicked match comes before the plots, so its patches are in view without scrolling.
  if (selected_ >= 0 && size_t(selected_) < r.matches.size()) {
    const auto& m = r.matches[size_t(selected_)];
    widgets::param_section("Selected match");
    ImGui::Text("distance %.4g  %s", double(m.distance), m.inlier ? "inlier" : "outlier");
    ImGui::Text("disparity %.2f px, dy %.2f px", m.disparity_px, m.left.y - m.right.y);
    if (c.metric && std::isfinite(m.depth_m)) ImGui::Text("depth %.2f m", m.depth_m);
    const float s = std::min(130.0f, 0.5f * (width - ImGui::GetStyle().ItemSpacing.x));
    patch_left_->draw("##pl", ImVec2(s, s));
    ImGui::SameLine();
    patch_right_->draw("##pr", ImVec2(s, s));
  } else {
    ImGui::TextDisabled("click a match to see its patches");
  }
  const float plot_h = 130;
  if (!r.ransac.trace.empty()) {
    widgets::PlotSeries best;
    best.name = "best inliers";
    for (size_t k = 0; k < r.ransac.trace.size(); ++k) {
      best.x.push_back(double(k + 1));
      best.y.push_back(r.ransac.trace[k].best_inliers);
    }
    widgets::LinePlotOptions lo;
    lo.title = "RANSAC: best model's inliers";
    lo.x_label = "iteration";
    lo.marker_x = double(r.ransac.predicted_iterations);  // eq. 22 at the final ratio
    // Room past both the last sample and the prediction, so the marker is never on the frame.
    lo.x_min = 0;
    lo.x_max = 1.08 * double(std::max<long long>(static_cast<long long>(r.ransac.trace.size()), r.ransac.predicted_iterations)) + 1;
    const widgets::PlotSeries series[] = {best};
    widgets::line_plot("##trace", series, ImVec2(width, plot_h), lo);
    ImGui::TextDisabled("vertical line: eq. 22 prediction (%lld)", r.ransac.predicted_iterations);
  }
  if (c.metric && !c.depths_m.empty()) {
    std::vector<widgets::PlotSeries> cdfs;
    widgets::LinePlotOptions lo;
    if (!c.depth_errors_pct.empty()) {
      // Relative error: far ground points near the horizon have metre-sized errors that say
      // nothing about the matching; the x range stops at the 98th percentile for the same reason.
      cdfs.push_back(widgets::cdf_series("|Z - Z_true| / Z_true", c.depth_errors_pct));
      lo.title = "depth error CDF";
      lo.x_label = "%";
      const features::ErrorCdf e = features::error_cdf(c.depth_errors_pct);
      lo.x_min = 0;
      lo.x_max = std::max(1e-3, e.quantile(0.98));
      widgets::cdf_plot("##depthcdf", cdfs, ImVec2(width, plot_h), lo);
      ImGui::Text("median %.2f %%, p90 %.2f %% (%zu inliers)", e.median, e.p90, e.sorted.size());
    } else {
      cdfs.push_back(widgets::cdf_series("depth", c.depths_m));
      lo.title = "inlier depth CDF";
      lo.x_label = "m";
      widgets::cdf_plot("##depthcdf", cdfs, ImVec2(width, plot_h), lo);
    }
  }
}

void FeaturesPanel::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) {
    generation_ = context.workspace_generation;
    dataset_.reset();
    synthetic_ = false;
    computed_.reset();
    view_->clear_image();
    view_->clear_layers();
    dirty_ = true;
  }
  if (!dataset_ && !synthetic_) {
    if (const std::optional<size_t> calibrated = calibrated_stereo_dataset(context.workspace))
      open_dataset(context, *calibrated);
    else if (!open_first_dataset(context))
      synthetic_ = true;
  }
  // A failed job leaves no continuation: pick up its message here.
  if (job_ >= 0)
    for (const JobInfo& j : context.jobs.snapshot())
      if (j.id == job_ && (j.state == JobState::Failed || j.state == JobState::Cancelled)) {
        error_ = j.error.empty() ? "cancelled" : j.error;
        job_ = -1;
      }
  if (dirty_ && job_ < 0) start_job(context);

  const float left_w = 290, right_w = 330;
  ImGui::BeginChild("##controls", ImVec2(left_w, 0), true);
  draw_controls(context);
  ImGui::EndChild();
  ImGui::SameLine();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::BeginChild("##pair", ImVec2(std::max(100.0f, avail.x - right_w - ImGui::GetStyle().ItemSpacing.x), 0), false);
  if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s %s", ICON_WARNING, error_.c_str());
  if (busy()) ImGui::TextDisabled("computing...");
  const widgets::ImageViewEvents ev = view_->draw("##features", ImVec2(0, 0));
  if (ev.clicked) select_near(ev.click_image);
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("##details", ImVec2(0, 0), true);
  draw_details(ImGui::GetContentRegionAvail().x);
  ImGui::EndChild();
}

}  // namespace furrow::app
