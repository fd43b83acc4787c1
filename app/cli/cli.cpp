#include "app/cli/cli.h"

#include <cstdio>
#include <iostream>

#include "app/cli/command.h"
#include "app/shell/workbench.h"
#include "core/util/error.h"

namespace furrow::app {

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
  } catch (const furrow::Error& e) {
    std::cerr << "furrow: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "furrow: unexpected error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace furrow::app
