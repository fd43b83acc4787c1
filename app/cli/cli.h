// Parses the command line and hands off to a CLI subcommand or to the GUI workbench.
#pragma once

namespace furrow::app {

// Returns the process exit code. No subcommand opens the workbench on the demo workspace.
int run_cli(int argc, char** argv);

}  // namespace furrow::app
