// Runs the suites: registers each case with Google Benchmark (repetitions, real time), sets
// OpenCV's thread count per case, collects the per-repetition times and prints medians with
// their spread and ratios against the reference at the same thread count.
#include <algorithm>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include <opencv2/core.hpp>

#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

// Collects Google Benchmark's per-repetition runs instead of printing them.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  struct Runs {
    std::vector<double> seconds;  // per iteration, one entry per repetition
    long long iterations = 0;
  };
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred || run.iterations <= 0) continue;
      Runs& r = runs_[run.run_name.function_name];
      r.seconds.push_back(run.real_accumulated_time / static_cast<double>(run.iterations));
      r.iterations = run.iterations;
    }
  }
  const Runs* find(const std::string& name) const {
    auto it = runs_.find(name);
    return it == runs_.end() ? nullptr : &it->second;
  }

 private:
  std::map<std::string, Runs> runs_;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string full_name(const Suite& suite, const Case& c, int threads) {
  return suite.name + "/" + c.name + "/threads:" + std::to_string(threads);
}

std::vector<Measured> run_one(const Suite& suite, const RunOptions& options) {
  const std::vector<Case> cases = suite.make_cases();
  benchmark::ClearRegisteredBenchmarks();
  const int all = all_threads();
  for (const Case& c : cases) {
    const int threads = c.threads > 0 ? std::min(c.threads, all) : all;
    benchmark::RegisterBenchmark(full_name(suite, c, threads).c_str(),
                                 [body = c.body, threads](benchmark::State& st) {
                                   cv::setNumThreads(threads);  // outside the timed loop
                                   body(st);
                                 })
        ->UseRealTime()
        ->MinTime(options.min_time_s)
        ->Repetitions(std::max(1, options.repetitions));
  }
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::ClearRegisteredBenchmarks();
  std::vector<Measured> measured;
  for (const Case& c : cases) {
    Measured m;
    m.name = c.name;
    m.reference = c.reference;
    m.threads = c.threads > 0 ? std::min(c.threads, all) : all;
    m.compare_to = c.compare_to;
    if (const CollectingReporter::Runs* r = reporter.find(full_name(suite, c, m.threads))) {
      m.ms_per_iteration = median(r->seconds) * 1e3;
      m.ms_min = *std::min_element(r->seconds.begin(), r->seconds.end()) * 1e3;
      m.ms_max = *std::max_element(r->seconds.begin(), r->seconds.end()) * 1e3;
      m.repetitions = static_cast<int>(r->seconds.size());
      m.iterations = r->iterations;
    }
    measured.push_back(m);
  }
  return measured;
}

// The reference a measured case is compared with, or nullptr.
const Measured* reference_of(const std::vector<Measured>& measured, const Measured& m) {
  if (!m.compare_to.empty()) return find_case(measured, m.compare_to, m.threads);
  for (const Measured& r : measured)
    if (r.reference && r.threads == m.threads) return &r;
  return nullptr;
}

}  // namespace

int all_threads() { return std::max(1, cv::getNumberOfCPUs()); }

std::vector<int> thread_counts() {
  const int all = all_threads();
  return all > 1 ? std::vector<int>{1, all} : std::vector<int>{1};
}

const Measured* find_case(const std::vector<Measured>& measured, const std::string& name, int threads) {
  for (const Measured& m : measured)
    if (m.name == name && (threads == 0 || m.threads == threads)) return &m;
  return nullptr;
}

double speedup_over_reference(const std::vector<Measured>& measured, const std::string& case_name, int threads) {
  const Measured* mine = find_case(measured, case_name, threads);
  if (!mine) return 0.0;
  const Measured* ref = reference_of(measured, *mine);
  return (ref && ref->ms_per_iteration > 0 && mine->ms_per_iteration > 0) ? ref->ms_per_iteration / mine->ms_per_iteration
                                                                            : 0.0;
}

std::string time_with_spread(const Measured& m) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << m.ms_per_iteration << " ms [" << m.ms_min << ".." << m.ms_max << "]";
  return s.str();
}

int run_suites(const std::vector<std::string>& names, const RunOptions& options, std::ostream& out) {
  const std::vector<Suite> suites = all_suites();
  std::vector<const Suite*> chosen;
  for (const std::string& n : names) {
    const Suite* found = nullptr;
    for (const Suite& s : suites)
      if (s.name == n) found = &s;
    if (!found) {
      out << "furrow bench: no suite named '" << n << "' (furrow bench --list shows them)\n";
      return 1;
    }
    chosen.push_back(found);
  }
  if (names.empty())
    for (const Suite& s : suites) chosen.push_back(&s);

  const int threads_before = cv::getNumThreads();
  for (const Suite* suite : chosen) {
    out << "== " << suite->name << ": " << suite->description << "\n";
    const std::vector<Measured> measured = run_one(*suite, options);
    cv::setNumThreads(threads_before);
    out << "times per iteration: median of " << std::max(1, options.repetitions)
        << " repetitions [min..max]; threads = cv::setNumThreads for the case (all = " << all_threads() << ")\n";
    out << std::left << std::setw(30) << "case" << std::right << std::setw(8) << "threads" << std::setw(12)
        << "median ms" << std::setw(11) << "min ms" << std::setw(11) << "max ms" << std::setw(14) << "reps x iters"
        << "  vs reference (same threads)\n";
    for (const Measured& m : measured) {
      std::ostringstream ratio, reps;
      const Measured* ref = reference_of(measured, m);
      if (m.reference && m.compare_to.empty())
        ratio << "reference";
      else if (ref)
        ratio << std::fixed << std::setprecision(2) << speedup_over_reference(measured, m.name, m.threads) << "x vs "
              << ref->name;
      reps << m.repetitions << " x " << m.iterations;
      out << std::left << std::setw(30) << m.name << std::right << std::setw(8) << m.threads << std::setw(12)
          << std::fixed << std::setprecision(3) << m.ms_per_iteration << std::setw(11) << m.ms_min << std::setw(11)
          << m.ms_max << std::setw(14) << reps.str() << "  " << ratio.str() << "\n";
    }
    if (suite->summary)
      for (const std::string& line : suite->summary(measured)) out << line << "\n";
    out.flush();
  }
  return 0;
}

}  // namespace furrow::bench
