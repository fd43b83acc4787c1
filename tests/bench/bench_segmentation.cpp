// Segmentation fast path against the straightforward OpenCV pipeline (float convert,
// cv::transform, cv::normalize MINMAX, Otsu cv::threshold) on 1080p renders of the poultry
// aisle, plus the whole aisle pipeline (frame to navigation line on the floor) and a floor case:
// one plain pass over the same BGR bytes (summing them), the least any pipeline reading the
// frame must cost. fast_path picks the AVX2 row kernels where the CPU has them, fast_path_portable
// never does. Every case runs at 1 thread and at all threads; ratios compare equal
// thread counts. Last line: "speedup=X identical=Y%" (X: all threads each).
#include <atomic>
#include <memory>

#include <opencv2/core/hal/intrin.hpp>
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

// Sum of `n` bytes: 16 a step into 16-bit lanes, widened before they can overflow.
uint64_t sum_bytes(const uint8_t* p, int n) {
  uint64_t total = 0;
  int x = 0;
#if CV_SIMD128
  while (x + 16 <= n) {
    cv::v_uint16x8 acc = cv::v_setzero_u16();
    const int end = std::min(n - 15, x + 16 * 128);  // 128 steps add at most 128 * 510 = 65280 a lane
    for (; x < end; x += 16) {
      cv::v_uint16x8 a, b;
      cv::v_expand(cv::v_load(p + x), a, b);
      acc = cv::v_add_wrap(acc, cv::v_add_wrap(a, b));
    }
    cv::v_uint32x4 lo, hi;
    cv::v_expand(acc, lo, hi);
    total += cv::v_reduce_sum(lo + hi);
  }
#endif
  for (; x < n; ++x) total += p[x];
  return total;
}

// The floor: one read of every byte of the frame, rows split over the pool like the fast path.
uint64_t floor_pass(const cv::Mat& bgr, bool parallel) {
  const int row_bytes = bgr.cols * 3;
  if (!parallel) {
    uint64_t s = 0;
    for (int y = 0; y < bgr.rows; ++y) s += sum_bytes(bgr.ptr<uint8_t>(y), row_bytes);
    return s;
  }
  std::atomic<uint64_t> total{0};
  cv::parallel_for_(cv::Range(0, bgr.rows), [&](const cv::Range& r) {
    uint64_t s = 0;
    for (int y = r.start; y < r.end; ++y) s += sum_bytes(bgr.ptr<uint8_t>(y), row_bytes);
    total += s;
  }, 8);
  return total.load();
}

std::string ratio_line(const std::vector<Measured>& m, const std::string& name, const std::string& reference, int threads) {
  const Measured* a = find_case(m, name, threads);
  const Measured* r = find_case(m, reference, threads);
  if (!a || !r || a->ms_per_iteration <= 0 || r->ms_per_iteration <= 0) return "(not measured)";
  // The range pairs the extremes: slowest reference over fastest case and the other way round.
  return cv::format("(%s %s vs %s %s, %d thread%s each; range %.2f..%.2f)", name.c_str(), time_with_spread(*a).c_str(),
                    reference.c_str(), time_with_spread(*r).c_str(), threads, threads == 1 ? "" : "s",
                    r->ms_min / a->ms_max, r->ms_max / a->ms_min);
}

}  // namespace

Suite segmentation_suite() {
  auto state = std::make_shared<SegBenchState>();
  Suite s;
  s.name = "segmentation";
  s.description =
      "4B-3R-2G + min-max + Otsu on 1080p aisle frames: fused fast path vs float OpenCV pipeline vs a plain read of the "
      "frame, at 1 thread and all threads";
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
    for (const int threads : thread_counts()) {
      const bool parallel = threads > 1;  // Furrow's own setting, matching cv::setNumThreads(threads)
      cases.push_back({"opencv_pipeline", true, [state](benchmark::State& st) {
                         size_t i = 0;
                         for (auto _ : st) benchmark::DoNotOptimize(opencv_pipeline(state->frames[i++ % 2]).data);
                       }, threads});
      cases.push_back({"fast_path", false, [state, parallel](benchmark::State& st) {
                         seg::SegmentOptions o;
                         o.parallel = parallel;
                         size_t i = 0;
                         for (auto _ : st) benchmark::DoNotOptimize(seg::segment_fast(state->frames[i++ % 2], o).mask.data);
                       }, threads});
      cases.push_back({"fast_path_portable", false, [state, parallel](benchmark::State& st) {
                         seg::SegmentOptions o;  // the baseline SSE2/NEON kernels, as on a CPU without AVX2
                         o.parallel = parallel;
                         o.allow_avx2 = false;
                         size_t i = 0;
                         for (auto _ : st) benchmark::DoNotOptimize(seg::segment_fast(state->frames[i++ % 2], o).mask.data);
                       }, threads});
      cases.push_back({"floor_sum_bgr", false, [state, parallel](benchmark::State& st) {
                         size_t i = 0;
                         for (auto _ : st) benchmark::DoNotOptimize(floor_pass(state->frames[i++ % 2], parallel));
                       }, threads});
      cases.push_back({"aisle_pipeline_fast", false, [state, parallel](benchmark::State& st) {
                         seg::SegmentOptions o;
                         o.parallel = parallel;
                         seg::NavOptions nav;
                         size_t i = 0;
                         for (auto _ : st) {
                           const cv::Mat& f = state->frames[i++ % 2];
                           const seg::NavLineResult line = seg::fit_navigation_line(seg::segment_fast(f, o).mask, nav);
                           benchmark::DoNotOptimize(seg::line_to_ground(line.line, state->camera, f.rows).lateral_m);
                         }
                       }, threads});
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
                       }, threads});
    }
    return cases;
  };
  s.summary = [state](const std::vector<Measured>& m) {
    const int all = thread_counts().back();
    const auto ms = [&m](const char* name, int threads) {
      const Measured* x = find_case(m, name, threads);
      return x ? x->ms_per_iteration : 0.0;
    };
    const auto floor_multiple = [&](int threads) {
      const double floor_ms = ms("floor_sum_bgr", threads);
      return floor_ms > 0 ? ms("fast_path", threads) / floor_ms : 0.0;
    };
    const std::string kernels =
        state->frames.empty() ? std::string("none") : seg::segment_fast(state->frames[0], seg::SegmentOptions{}).kernels;
    const double frame_bytes = state->frames.empty() ? 0.0 : static_cast<double>(state->frames[0].total() * 3);
    const double floor_all = ms("floor_sum_bgr", all);
    return std::vector<std::string>{
        cv::format("frames: %d renders of the aisle at 1920x1080; masks compared pixel by pixel",
                   static_cast<int>(state->frames.size())),
        cv::format("aisle_ms_per_1080p_frame=%.3f (%d threads; 1 thread: %.3f; target <= 3; the paper: 20.3 ms on an "
                   "i7-5500U)",
                   ms("aisle_pipeline_fast", all), all, ms("aisle_pipeline_fast", 1)),
        cv::format("floor: one read of the %.1f MB frame takes %.3f ms at %d threads (%.1f GB/s), %.3f ms at 1 thread",
                   frame_bytes / 1e6, floor_all, all, floor_all > 0 ? frame_bytes / floor_all / 1e6 : 0.0,
                   ms("floor_sum_bgr", 1)),
        cv::format("kernels=%s; portable_speedup_1thread=%.2f portable_speedup_all_threads=%.2f (fast_path_portable: the "
                   "baseline kernels a CPU without AVX2 runs, vs opencv_pipeline)",
                   kernels.c_str(), speedup_over_reference(m, "fast_path_portable", 1),
                   speedup_over_reference(m, "fast_path_portable", all)),
        cv::format("speedup_1thread=%.2f %s", speedup_over_reference(m, "fast_path", 1),
                   ratio_line(m, "fast_path", "opencv_pipeline", 1).c_str()),
        cv::format("speedup_all_threads=%.2f %s", speedup_over_reference(m, "fast_path", all),
                   ratio_line(m, "fast_path", "opencv_pipeline", all).c_str()),
        cv::format("floor_multiple=%.2f (fast_path / floor_sum_bgr at %d threads; at 1 thread: %.2f)",
                   floor_multiple(all), all, floor_multiple(1)),
        cv::format("speedup=%.2f identical=%.3f%%", speedup_over_reference(m, "fast_path", all), state->identical_percent)};
  };
  return s;
}

}  // namespace furrow::bench
