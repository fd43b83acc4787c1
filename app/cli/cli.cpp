#include "app/cli/cli.h"

#include <cstdio>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "app/shell/workbench.h"
#include "core/util/error.h"

namespace furrow::app {

namespace {

// "furrow export" / "furrow segment eval": the subcommand chain that was running.
std::string command_line_of(const CLI::App& root) {
  std::string out = "furrow";
  for (const CLI::App* app = &root;;) {
    const std::vector<CLI::App*> subs = app->get_subcommands();
    if (subs.empty()) break;
    app = subs.front();
    out += " " + app->get_name();
  }
  return out;
}

// The message on one line: a library's multi-line text must not break "furrow: <message>".
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App root{"Furrow: calibration and segmentation workbench for field-robot vision rigs.\n"
                "Without a subcommand it opens the workbench on the built-in demo workspace."};
  root.set_version_flag("--version", std::string("furrow ") + FURROW_VERSION);
  CommandContext context;
  add_all_commands(root, context);
  try {
    root.parse(argc, argv);
    if (root.get_subcommands().empty()) context.gui_requested = true;
    if (context.gui_requested) return run_workbench(context.workspace_to_open);
    return context.exit_code;
  } catch (const CLI::ParseError& e) {
    return root.exit(e);
  } catch (const std::bad_alloc&) {
    // Mostly a file whose header declares more data than memory holds; say which command ran.
    std::cerr << "furrow: out of memory while running '" << command_line_of(root) << "'"
              << " (an input file may declare more data than this machine can hold)\n";
    return 1;
  } catch (const std::exception& e) {
    // furrow::Error and anything a library let through: one line, the message, exit 1.
    std::cerr << "furrow: " << one_line(e.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << "furrow: an unknown error stopped '" << command_line_of(root) << "'\n";
    return 1;
  }
}

}  // namespace furrow::app
