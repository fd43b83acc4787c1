// `furrow open DIR` and `furrow demo`: both end in the GUI workbench.
#include "app/cli/command.h"

namespace furrow::app {

void add_gui_commands(CLI::App& root, CommandContext& context) {
  auto* open = root.add_subcommand("open", "Open the workbench on a workspace folder");
  open->add_option("dir", context.workspace_to_open, "Workspace folder (holds workspace.json)")->required();
  open->callback([&context] { context.gui_requested = true; });
  auto* demo = root.add_subcommand("demo", "Write the demo workspace and open the workbench on it");
  demo->callback([&context] {
    context.workspace_to_open.clear();
    context.gui_requested = true;
  });
}

}  // namespace furrow::app
