#include "app/shell/settings.h"

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"

namespace furrow::app {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path Settings::default_path() {
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) return fs::path(xdg) / "furrow" / "settings.json";
  const char* home = std::getenv("HOME");
  return fs::path(home && *home ? home : "/tmp") / ".config" / "furrow" / "settings.json";
}

Settings Settings::load(const fs::path& path, std::string* problem) {
  Settings s;
  std::error_code ec;
  if (!fs::exists(path, ec)) return s;
  try {
    const json j = json::parse(io::read_file(path));
    s.theme = j.value("theme", s.theme);
    s.ui_scale = j.value("ui_scale", s.ui_scale);
    s.left_width = j.value("left_width", s.left_width);
    s.right_width = j.value("right_width", s.right_width);
    s.bottom_height = j.value("bottom_height", s.bottom_height);
    s.panel_open = j.value("panel_open", s.panel_open);
    s.active_tab = j.value("active_tab", s.active_tab);
    s.recent_workspaces = j.value("recent_workspaces", s.recent_workspaces);
    s.last_workspace = j.value("last_workspace", s.last_workspace);
    s.window_width = std::clamp(j.value("window_width", s.window_width), 640, 16384);
    s.window_height = std::clamp(j.value("window_height", s.window_height), 480, 16384);
  } catch (const std::exception& e) {
    if (problem) *problem = "settings " + path.string() + " could not be read (" + e.what() + "); using defaults";
    return Settings{};
  }
  return s;
}

void Settings::save(const fs::path& path) const {
  const json j{{"theme", theme},
               {"ui_scale", ui_scale},
               {"left_width", left_width},
               {"right_width", right_width},
               {"bottom_height", bottom_height},
               {"panel_open", panel_open},
               {"active_tab", active_tab},
               {"recent_workspaces", recent_workspaces},
               {"last_workspace", last_workspace},
               {"window_width", window_width},
               {"window_height", window_height}};
  io::write_file_atomic(path, j.dump(2) + "\n");
}

void Settings::add_recent(const std::string& workspace_dir) {
  recent_workspaces.erase(std::remove(recent_workspaces.begin(), recent_workspaces.end(), workspace_dir),
                          recent_workspaces.end());
  recent_workspaces.insert(recent_workspaces.begin(), workspace_dir);
  if (recent_workspaces.size() > 10) recent_workspaces.resize(10);
}

}  // namespace furrow::app
