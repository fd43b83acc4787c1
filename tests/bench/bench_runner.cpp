#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "tests/bench/bench_suite.h"

namespace furrow::bench {
namespace {

// Collects Google Benchmark's runs instead of printing them, so we can print ratios.
class CollectingReporter : public benchmark::BenchmarkReporter {
 public:
  bool ReportContext(const Context&) override { return true; }
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.iterations <= 0) continue;
      times_s_[run.run_name.function_name] = run.real_accumulated_time / static_cast<double>(run.iterations);
      iterations_[run.run_name.function_name] = run.iterations;
    }
  }
  double seconds(const std::string& name) const {
    auto it = times_s_.find(name);
    return it == times_s_.end() ? 0.0 : it->second;
  }
  long long iterations(const std::string& name) const {
    auto it = iterations_.find(name);
    return it == iterations_.end() ? 0 : it->second;
  }

 private:
  std::map<std::string, double> times_s_;
  std::map<std::string, long long> iterations_;
};

std::vector<Measured> run_one(const Suite& suite, const RunOptions& options) {
  const std::vector<Case> cases = suite.make_cases();
  benchmark::ClearRegisteredBenchmarks();
  for (const Case& c : cases) {
    benchmark::RegisterBenchmark((suite.name + "/" + c.name).c_str(), [body = c.body](benchmark::State& st) { body(st); })
        ->UseRealTime()
        ->MinTime(options.min_time_s);
  }
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::ClearRegisteredBenchmarks();
  std::vector<Measured> measured;
  for (const Case& c : cases) {
    const std::string full = suite.name + "/" + c.name;
    measured.push_back({c.name, c.reference, reporter.seconds(full) * 1e3, reporter.iterations(full)});
  }
  return measured;
}

}  // namespace

double speedup_over_reference(const std::vector<Measured>& measured, const std::string& case_name) {
  double ref = 0, mine = 0;
  for (const Measured& m : measured) {
    if (m.reference && ref == 0) ref = m.ms_per_iteration;
    if (m.name == case_name) mine = m.ms_per_iteration;
  }
  return (ref > 0 && mine > 0) ? ref / mine : 0.0;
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

  for (const Suite* suite : chosen) {
    out << "== " << suite->name << ": " << suite->description << "\n";
    const std::vector<Measured> measured = run_one(*suite, options);
    out << std::left << std::setw(36) << "case" << std::right << std::setw(14) << "ms/iter" << std::setw(12)
        << "iters" << std::setw(16) << "vs reference" << "\n";
    for (const Measured& m : measured) {
      std::ostringstream ratio;
      if (m.reference)
        ratio << "reference";
      else
        ratio << std::fixed << std::setprecision(2) << speedup_over_reference(measured, m.name) << "x";
      out << std::left << std::setw(36) << m.name << std::right << std::setw(14) << std::fixed << std::setprecision(3)
          << m.ms_per_iteration << std::setw(12) << m.iterations << std::setw(16) << ratio.str() << "\n";
    }
    if (suite->summary)
      for (const std::string& line : suite->summary(measured)) out << line << "\n";
    out.flush();
  }
  return 0;
}

}  // namespace furrow::bench
