// What every CLI subcommand file provides: an add_*_command(root, context) function that
// attaches its CLI11 subcommand and a callback. The callbacks set context.exit_code; errors
// are thrown as furrow::Error and printed as one line by run_cli.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace furrow::app {

struct CommandContext {
  int exit_code = 0;
  bool gui_requested = false;      // set by `open` / `demo` / no subcommand
  std::string workspace_to_open;   // empty: the demo workspace
};

// Returns the subcommand `name` of `root`, creating it when it is not there yet, so that
// several files can add children to one group (e.g. `furrow synth mono` and `furrow synth aisle`).
CLI::App& subcommand_group(CLI::App& root, const std::string& name, const std::string& description);

// Every subcommand adder; the list in commands.cpp is the one place they are registered.
void add_all_commands(CLI::App& root, CommandContext& context);

}  // namespace furrow::app
