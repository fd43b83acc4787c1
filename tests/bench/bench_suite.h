// The benchmark harness behind `furrow bench`: each suite times its cases with Google Benchmark
// in one run and prints them as a table beside a reference case, so speed is always a ratio
// measured on the same machine at the same moment, never an absolute number taken on faith.
// Like with like: every case states its thread count (OpenCV's pool is set to it before the
// case runs), a case is compared with the reference at the same thread count, and each time is
// the median of several repetitions, printed with their min and max.
#pragma once
#include <benchmark/benchmark.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::bench {

struct Case {
  std::string name;        // shown in the table, e.g. "opencv_pipeline"
  bool reference = false;  // a baseline the other cases are compared against
  std::function<void(benchmark::State&)> body;
  // Threads the case may use: the runner calls cv::setNumThreads(threads) before it, and a case
  // with a setting of its own (e.g. SegmentOptions::parallel) must match it. 0 = all threads
  // (all_threads()), which is also what a case that says nothing gets.
  int threads = 0;
  // The reference this case is compared with; empty: the first reference case at the same
  // thread count.
  std::string compare_to;
};

struct Measured {
  std::string name;
  bool reference = false;
  double ms_per_iteration = 0;  // median over the repetitions
  long long iterations = 0;     // per repetition (of the last one)
  int threads = 0;              // resolved: 1 .. all_threads()
  double ms_min = 0, ms_max = 0;  // spread of the per-repetition times
  int repetitions = 0;
  std::string compare_to;
};

struct Suite {
  std::string name;         // `furrow bench NAME`
  std::string description;  // one line for `furrow bench --list`
  // Builds the inputs once (outside the timed region) and returns cases that capture them.
  std::function<std::vector<Case>()> make_cases;
  // Optional lines printed after the table; the last one is what scripts read
  // (e.g. "speedup=7.9 identical=100.00%").
  std::function<std::vector<std::string>(const std::vector<Measured>&)> summary;
};

// The one place suites are listed (bench_registry.cpp).
std::vector<Suite> all_suites();

struct RunOptions {
  double min_time_s = 0.2;  // Google Benchmark's minimum time per repetition of a case
  int repetitions = 5;      // repetitions per case; the table shows their median, min and max
};

// Runs the suites whose names are in `names` (all when empty); prints tables to `out`.
// Returns 0, or 1 when a name matches no suite. OpenCV's thread count is restored afterwards.
int run_suites(const std::vector<std::string>& names, const RunOptions& options, std::ostream& out);

// The "all threads" count: cv::getNumberOfCPUs() (at least 1).
int all_threads();
// 1 and all_threads(), or just 1 on a one-core machine: the thread counts suites run cases at.
std::vector<int> thread_counts();

// The measured case `name` at `threads` (0 = any thread count), or nullptr.
const Measured* find_case(const std::vector<Measured>& measured, const std::string& name, int threads = 0);

// Ratio reference_time / case_time (how many times faster than its reference the case is), both
// medians at the case's thread count; 0 when either is missing. `threads` 0: the first case of
// that name.
double speedup_over_reference(const std::vector<Measured>& measured, const std::string& case_name, int threads = 0);

// "median ms [min..max]" of a case, for summary lines.
std::string time_with_spread(const Measured& m);

}  // namespace furrow::bench
