// `furrow bench [SUITE...] [--list] [--min-time S] [--repetitions N]`: runs the benchmark suites
// of tests/bench (each case at its stated thread count, median of N repetitions with min/max).
#include <iostream>

#include "app/cli/command.h"
#include "tests/bench/bench_suite.h"

namespace furrow::app {

void add_bench_command(CLI::App& root, CommandContext& context) {
  auto* cmd = root.add_subcommand("bench", "Run benchmarks, each timed against a reference in the same run");
  auto names = std::make_shared<std::vector<std::string>>();
  auto list = std::make_shared<bool>(false);
  auto options = std::make_shared<bench::RunOptions>();
  cmd->add_option("suites", *names, "Suites to run (all when none is given)");
  cmd->add_flag("--list", *list, "List the suites and exit");
  cmd->add_option("--min-time", options->min_time_s, "Minimum seconds per repetition of a case")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--repetitions", options->repetitions, "Repetitions per case; the median and min/max are shown")
      ->check(CLI::Range(1, 1000));
  // Suite names may equal other commands (`furrow bench features`); CLI11 would switch to the
  // sibling command, so once `bench` is parsing its siblings are disabled.
  cmd->preparse_callback([&root, cmd](size_t) {
    for (CLI::App* sub : root.get_subcommands([](CLI::App*) { return true; }))
      if (sub != cmd) sub->disabled();
  });
  cmd->callback([&context, names, list, options] {
    if (*list) {
      for (const bench::Suite& s : bench::all_suites()) std::cout << s.name << "  " << s.description << "\n";
      context.exit_code = 0;
      return;
    }
    context.exit_code = bench::run_suites(*names, *options, std::cout);
  });
}

}  // namespace furrow::app
