// User settings that survive restarts: theme, UI scale, region sizes, which panels are open,
// active tabs, recent workspaces, window size. Stored as JSON in $XDG_CONFIG_HOME/furrow/.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace furrow::app {

struct Settings {
  std::string theme = "dark";       // "dark" | "light"
  float ui_scale = 0;               // 0: follow the monitor's content scale
  float left_width = 320;           // side column width in unscaled pixels
  float right_width = 0;            // reserved for panels that ask for a right column
  float bottom_height = 190;        // jobs/log strip height in unscaled pixels
  std::map<std::string, bool> panel_open;  // by panel name; absent = the panel's default
  std::map<std::string, std::string> active_tab;  // region name -> panel name
  std::vector<std::string> recent_workspaces;     // newest first
  std::string last_workspace;       // reopened on start when it still exists
  int window_width = 1440;
  int window_height = 900;

  static std::filesystem::path default_path();
  // A missing file gives defaults; a damaged one gives defaults and a message in *problem.
  static Settings load(const std::filesystem::path& path, std::string* problem = nullptr);
  void save(const std::filesystem::path& path) const;  // atomic
  void add_recent(const std::string& workspace_dir);
};

}  // namespace furrow::app
