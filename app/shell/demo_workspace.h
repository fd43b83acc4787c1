// The built-in demo workspace a new user sees on first start: real data in every panel.
#pragma once
#include <filesystem>

#include "app/shell/log.h"

namespace furrow::app {

// Writes the demo workspace into `dir` unless an up-to-date one is there already.
void ensure_demo_workspace(const std::filesystem::path& dir, Log& log);

}  // namespace furrow::app
