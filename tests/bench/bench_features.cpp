// SURF (Furrow's) against OpenCV SIFT, detect + describe on the same synthetic textured image at
// 640x480 and 1920x1080, both at 1 thread and both at all threads (cv::setNumThreads governs
// both: SURF runs its rows and keypoints through cv::parallel_for_). Each case records every
// run; the summary takes the median of at least 5 per case.
// Last line: "speedup_640=X speedup_1080=Y", SIFT time / SURF time, the lower of the two thread settings.
#include <algorithm>
#include <map>
#include <memory>

#include <opencv2/core/utility.hpp>

#include "core/features/detector.h"
#include "core/features/synthetic_texture.h"
#include "core/util/timing.h"
#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

struct FeatureBenchState {
  cv::Mat image[2];  // 640x480, 1920x1080
  std::map<std::string, std::vector<double>> samples_ms;
  std::map<std::string, size_t> keypoints;
  int all_threads = 1;
};

struct Config {
  std::string name;
  features::DetectorKind kind;
  int image;    // 0: 640, 1: 1080
  int threads;  // for cv::setNumThreads
};

double run_once(FeatureBenchState& s, const Config& c) {
  features::DetectorOptions o;
  o.kind = c.kind;
  const int previous = cv::getNumThreads();
  cv::setNumThreads(c.threads);
  Stopwatch watch;
  const features::FeatureSet f = features::detect_features(s.image[c.image], o);
  const double ms = watch.elapsed_ms();
  cv::setNumThreads(previous);
  benchmark::DoNotOptimize(f.descriptors.data);
  s.keypoints[c.name] = f.keypoints.size();
  return ms;
}

std::vector<int> thread_counts(int all_threads) {
  return all_threads > 1 ? std::vector<int>{1, all_threads} : std::vector<int>{1};
}

std::vector<Config> configs(int all_threads) {
  std::vector<Config> out;
  for (const int threads : thread_counts(all_threads))
    for (const int img : {0, 1})
      for (const features::DetectorKind k : {features::DetectorKind::Sift, features::DetectorKind::Surf})
        out.push_back({(k == features::DetectorKind::Sift ? "sift_" : "surf_") + std::string(img ? "1080" : "640") + "_" +
                           (threads == 1 ? std::string("1t") : std::to_string(threads) + "t"),
                       k, img, threads});
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

Suite features_suite() {
  auto state = std::make_shared<FeatureBenchState>();
  Suite s;
  s.name = "features";
  s.description = "SURF vs OpenCV SIFT detect+describe, 640x480 and 1920x1080, same thread count (1 and all)";
  s.make_cases = [state] {
    state->image[0] = features::make_textured_image({640, 480}, 3);
    state->image[1] = features::make_textured_image({1920, 1080}, 3);
    state->all_threads = std::max(1, cv::getNumberOfCPUs());
    state->samples_ms.clear();
    std::vector<Case> cases;
    for (const Config& c : configs(state->all_threads))
      cases.push_back({c.name, c.name == "sift_640_1t", [state, c](benchmark::State& st) {
                         for (auto _ : st) state->samples_ms[c.name].push_back(run_once(*state, c));
                       }});
    return cases;
  };
  s.summary = [state](const std::vector<Measured>&) {
    std::vector<std::string> lines;
    lines.push_back(cv::format("image: synthetic texture (seed 3); SURF 64 values, threshold 400, initial step 2, side-3 layer; "
                               "SIFT OpenCV defaults; threads 1 and %d (cv::setNumThreads, both detectors)",
                               state->all_threads));
    std::map<std::string, double> med;
    for (const Config& c : configs(state->all_threads)) {
      std::vector<double>& v = state->samples_ms[c.name];
      while (v.size() < 5) v.push_back(run_once(*state, c));
      med[c.name] = median(v);
    }
    double worst[2] = {1e300, 1e300};
    for (const int threads : thread_counts(state->all_threads)) {
      const std::string t = threads == 1 ? "1t" : std::to_string(threads) + "t";
      for (const int img : {0, 1}) {
        const std::string size = img ? "1080" : "640";
        const double sift = med["sift_" + size + "_" + t], surf = med["surf_" + size + "_" + t];
        const double speedup = surf > 0 ? sift / surf : 0.0;
        worst[img] = std::min(worst[img], speedup);
        lines.push_back(cv::format("%s %s: sift %.1f ms (%zu kp, %zu reps) surf %.1f ms (%zu kp, %zu reps) median speedup %.2f",
                                   size.c_str(), t.c_str(), sift, state->keypoints["sift_" + size + "_" + t],
                                   state->samples_ms["sift_" + size + "_" + t].size(), surf,
                                   state->keypoints["surf_" + size + "_" + t],
                                   state->samples_ms["surf_" + size + "_" + t].size(), speedup));
      }
    }
    lines.push_back(cv::format("speedup_640=%.2f speedup_1080=%.2f", worst[0], worst[1]));
    return lines;
  };
  return s;
}

}  // namespace furrow::bench
