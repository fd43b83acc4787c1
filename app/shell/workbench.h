// The interactive workbench: a GLFW window running the shell until the user quits.
#pragma once
#include <string>

namespace furrow::app {

// Opens `workspace_dir` (the demo workspace when empty). Returns the process exit code;
// without a display it says how to get one instead of crashing.
int run_workbench(const std::string& workspace_dir);

}  // namespace furrow::app
