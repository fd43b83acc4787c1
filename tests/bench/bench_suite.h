// The benchmark harness behind `furrow bench`: each suite times its cases with Google Benchmark
// in one run and prints them as a table beside a reference case, so speed is always a ratio
// measured on the same machine at the same moment, never an absolute number taken on faith.
#pragma once
#include <benchmark/benchmark.h>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::bench {

struct Case {
  std::string name;        // shown in the table, e.g. "opencv_pipeline"
  bool reference = false;  // the baseline the other cases are compared against
  std::function<void(benchmark::State&)> body;
};

struct Measured {
  std::string name;
  bool reference = false;
  double ms_per_iteration = 0;
  long long iterations = 0;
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
  double min_time_s = 0.5;  // Google Benchmark's minimum time per case
};

// Runs the suites whose names are in `names` (all when empty); prints tables to `out`.
// Returns 0, or 1 when a name matches no suite.
int run_suites(const std::vector<std::string>& names, const RunOptions& options, std::ostream& out);

// Ratio reference_time / case_time (how many times faster than the reference the case is).
double speedup_over_reference(const std::vector<Measured>& measured, const std::string& case_name);

}  // namespace furrow::bench
