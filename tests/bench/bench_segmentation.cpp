// Segmentation fast path against the straightforward OpenCV pipeline (float convert,
// cv::transform, cv::normalize MINMAX, Otsu cv::threshold) on 1080p renders of the poultry
// aisle, plus the whole aisle pipeline (frame to navigation line on the floor).
// Last line: "speedup=X identical=Y%".
#include <memory>

#include <opencv2/imgproc.hpp>

#include "core/seg/navline.h"
#include "core/seg/segment.h"
#include "core/synth/farm_scene.h"
#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

struct SegBenchState {
  std::vector<cv::Mat> frames;
  double identical_percent = 0;
  seg::GroundCamera camera;
};

// The naive pipeline the issue names, with nothing else in the timed region.
cv::Mat opencv_pipeline(const cv::Mat& bgr) {
  cv::Mat f, index, u8, mask;
  bgr.convertTo(f, CV_32F);
  cv::transform(f, index, cv::Matx13f(4, -2, -3));  // 4B - 2G - 3R in BGR order
  cv::normalize(index, u8, 0, 255, cv::NORM_MINMAX, CV_8U);
  cv::threshold(u8, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  return mask;
}

}  // namespace

Suite segmentation_suite() {
  auto state = std::make_shared<SegBenchState>();
  Suite s;
  s.name = "segmentation";
  s.description = "4B-3R-2G + min-max + Otsu on 1080p aisle frames: fused fast path vs float OpenCV pipeline";
  s.make_cases = [state] {
    synth::AisleOptions aisle;
    aisle.camera.width = 1920;
    aisle.camera.height = 1080;
    aisle.supersample = 1;
    state->frames.clear();
    const synth::FarmPose poses[2] = {{0.10, 0.0, 0.7}, {-0.05, 6.0, 1.9}};
    for (const synth::FarmPose& p : poses) state->frames.push_back(synth::render_aisle(aisle, p, 7).image_bgr);
    state->camera.camera_matrix = aisle.camera.camera_matrix();
    state->camera.height_m = aisle.camera.height_m;
    state->camera.tilt_deg = aisle.camera.tilt_deg;
    seg::SegmentOptions options;  // 4B-3R-2G, minmax, otsu
    long long same = 0, total = 0;
    for (const cv::Mat& f : state->frames) {
      const cv::Mat a = opencv_pipeline(f), b = seg::segment_fast(f, options).mask;
      same += static_cast<long long>(a.total()) - cv::countNonZero(a != b);
      total += static_cast<long long>(a.total());
    }
    state->identical_percent = 100.0 * static_cast<double>(same) / static_cast<double>(total);

    std::vector<Case> cases;
    cases.push_back({"opencv_pipeline", true, [state](benchmark::State& st) {
                       size_t i = 0;
                       for (auto _ : st) benchmark::DoNotOptimize(opencv_pipeline(state->frames[i++ % 2]).data);
                     }});
    cases.push_back({"fast_path", false, [state](benchmark::State& st) {
                       seg::SegmentOptions o;
                       size_t i = 0;
                       for (auto _ : st) benchmark::DoNotOptimize(seg::segment_fast(state->frames[i++ % 2], o).mask.data);
                     }});
    cases.push_back({"fast_path_one_thread", false, [state](benchmark::State& st) {
                       seg::SegmentOptions o;
                       o.parallel = false;
                       size_t i = 0;
                       for (auto _ : st) benchmark::DoNotOptimize(seg::segment_fast(state->frames[i++ % 2], o).mask.data);
                     }});
    cases.push_back({"aisle_pipeline_fast", false, [state](benchmark::State& st) {
                       seg::SegmentOptions o;
                       seg::NavOptions nav;
                       size_t i = 0;
                       for (auto _ : st) {
                         const cv::Mat& f = state->frames[i++ % 2];
                         const seg::NavLineResult line = seg::fit_navigation_line(seg::segment_fast(f, o).mask, nav);
                         benchmark::DoNotOptimize(seg::line_to_ground(line.line, state->camera, f.rows).lateral_m);
                       }
                     }});
    cases.push_back({"aisle_pipeline_opencv", false, [state](benchmark::State& st) {
                       // The naive whole pipeline: float segmentation, full-size contours, triangle.
                       size_t i = 0;
                       for (auto _ : st) {
                         const cv::Mat mask = opencv_pipeline(state->frames[i++ % 2]);
                         std::vector<std::vector<cv::Point>> contours;
                         cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
                         size_t best = 0;
                         for (size_t k = 1; k < contours.size(); ++k)
                           if (cv::contourArea(contours[k]) > cv::contourArea(contours[best])) best = k;
                         std::vector<cv::Point2f> tri;
                         if (!contours.empty()) {
                           std::vector<cv::Point> hull;
                           cv::convexHull(contours[best], hull);
                           cv::minEnclosingTriangle(hull, tri);
                         }
                         benchmark::DoNotOptimize(tri.data());
                       }
                     }});
    return cases;
  };
  s.summary = [state](const std::vector<Measured>& m) {
    double aisle_ms = 0;
    for (const Measured& x : m)
      if (x.name == "aisle_pipeline_fast") aisle_ms = x.ms_per_iteration;
    const double speedup = speedup_over_reference(m, "fast_path");
    return std::vector<std::string>{
        cv::format("frames: %d renders of the aisle at 1920x1080; masks compared pixel by pixel", static_cast<int>(state->frames.size())),
        cv::format("aisle_ms_per_1080p_frame=%.3f (target <= 3; the paper: 20.3 ms on an i7-5500U)", aisle_ms),
        cv::format("speedup=%.2f identical=%.3f%%", speedup, state->identical_percent)};
  };
  return s;
}

}  // namespace furrow::bench
