// LiDAR-to-image projection of 1M points with distortion: Furrow's float kernel against
// cv::projectPoints on the same points, pose and camera, at one thread and at every hardware
// thread on both sides (OpenCV's call is single-threaded, so at N threads it is given N chunks
// on N threads, as an application would). The floor case only reads the same bytes.
// Last line: "speedup=X" (at N threads).
#include <cstring>
#include <memory>
#include <random>
#include <thread>

#include <opencv2/calib3d.hpp>

#include "core/cloud/projection.h"
#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

struct ProjectionState {
  std::vector<float> xyz;
  std::vector<float> uv;
  std::vector<uint8_t> valid;
  cv::Mat points;  // the same xyz as N x 1 CV_32FC3
  camera::Intrinsics camera;
  camera::Pose camera_from_lidar;
  int threads = 1;
};

constexpr size_t kPoints = 1'000'000;

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void opencv_project(const ProjectionState& s, int threads) {
  const cv::Mat rvec = cv::Mat(cv::Vec3d(s.camera_from_lidar.rotation_vector().data()));
  const cv::Mat tvec = cv::Mat(s.camera_from_lidar.cv_translation());
  const cv::Mat k(s.camera.camera_matrix()), d = s.camera.distortion_coefficients();
  auto run = [&](int begin, int end) {
    cv::Mat out;
    cv::projectPoints(s.points.rowRange(begin, end), rvec, tvec, k, d, out);
    benchmark::DoNotOptimize(out.data);
  };
  const int n = s.points.rows;
  if (threads <= 1) return run(0, n);
  std::vector<std::thread> pool;
  const int step = (n + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run, std::min(n, t * step), std::min(n, (t + 1) * step));
  run(0, std::min(n, step));
  for (std::thread& t : pool) t.join();
}

}  // namespace

Suite projection_suite() {
  auto state = std::make_shared<ProjectionState>();
  Suite s;
  s.name = "projection";
  s.description = "1M LiDAR points into a distorted 1280x720 pinhole camera: float kernel vs cv::projectPoints, same threads";
  s.make_cases = [state] {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> x(0.5f, 30), y(-15, 15), z(-2, 4);
    state->xyz.resize(3 * kPoints);
    for (size_t i = 0; i < kPoints; ++i) state->xyz[3 * i] = x(rng), state->xyz[3 * i + 1] = y(rng), state->xyz[3 * i + 2] = z(rng);
    state->uv.assign(2 * kPoints, 0);
    state->valid.assign(kPoints, 0);
    state->points = cv::Mat(static_cast<int>(kPoints), 1, CV_32FC3, state->xyz.data());
    camera::Intrinsics& k = state->camera;
    k.width = 1280, k.height = 720, k.fx = 900, k.fy = 900, k.cx = 640, k.cy = 360;
    k.dist = {-0.28, 0.09, 0.001, -0.0008, -0.01};
    Eigen::Matrix3d r;
    r << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // LiDAR x forward, z up -> camera z forward, y down
    state->camera_from_lidar = camera::Pose(r, {0.0, 0.1, -0.05});
    state->threads = hardware_threads();
    const int n = state->threads;
    auto furrow_case = [state](int threads) {
      return [state, threads](benchmark::State& st) {
        cloud::ProjectionOptions o;
        o.threads = threads;
        for (auto _ : st) {
          cloud::project_points(state->xyz.data(), kPoints, state->camera, state->camera_from_lidar, state->uv.data(),
                                state->valid.data(), o);
          benchmark::DoNotOptimize(state->uv.data());
        }
      };
    };
    std::vector<Case> cases;
    cases.push_back({"opencv_projectPoints_1thread", true, [state](benchmark::State& st) {
                       for (auto _ : st) opencv_project(*state, 1);
                     }});
    cases.push_back({"furrow_1thread", false, furrow_case(1)});
    cases.push_back({"opencv_projectPoints_" + std::to_string(n) + "threads", false, [state, n](benchmark::State& st) {
                       for (auto _ : st) opencv_project(*state, n);
                     }});
    cases.push_back({"furrow_" + std::to_string(n) + "threads", false, furrow_case(n)});
    cases.push_back({"floor_read_xyz_1thread", false, [state](benchmark::State& st) {
                       // Integer words with independent lanes: the loop is bound by memory, not by
                       // the latency of a float add chain.
                       const auto* bytes = reinterpret_cast<const unsigned char*>(state->xyz.data());
                       const size_t n = state->xyz.size() * sizeof(float) / sizeof(uint64_t);
                       for (auto _ : st) {
                         uint64_t sum = 0;
                         for (size_t i = 0; i < n; ++i) {
                           uint64_t w;
                           std::memcpy(&w, bytes + 8 * i, 8);  // no aliasing games; compiles to a load
                           sum += w;
                         }
                         benchmark::DoNotOptimize(sum);
                       }
                     }});
    return cases;
  };
  s.summary = [state](const std::vector<Measured>& m) {
    auto ms = [&](const std::string& name) {
      for (const Measured& x : m)
        if (x.name == name) return x.ms_per_iteration;
      return 0.0;
    };
    const std::string n = std::to_string(state->threads);
    const double one = ms("furrow_1thread") > 0 ? ms("opencv_projectPoints_1thread") / ms("furrow_1thread") : 0;
    const double all = ms("furrow_" + n + "threads") > 0
                           ? ms("opencv_projectPoints_" + n + "threads") / ms("furrow_" + n + "threads")
                           : 0;
    const double floor = ms("floor_read_xyz_1thread") > 0 ? ms("furrow_1thread") / ms("floor_read_xyz_1thread") : 0;
    auto f = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.2f", v);
      return std::string(b);
    };
    return std::vector<std::string>{"threads=" + n + " (both sides)", "speedup_1thread=" + f(one),
                                    "floor_multiple=" + f(floor), "speedup=" + f(all)};
  };
  return s;
}

}  // namespace furrow::bench
