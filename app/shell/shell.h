// The workbench shell: main menu, panel regions with tabs, status bar, dialogs, shortcuts,
// file drops and autosave. It only talks to ImGui, so the same code runs in the GLFW window
// (app/shell/workbench.cpp) and headless under EGL (app/shell/headless.cpp).
#pragma once
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/shell/app_context.h"
#include "app/shell/panel.h"

namespace furrow::app {

class Shell {
 public:
  struct Platform {
    std::function<void(const std::string&)> set_title;  // window title; may be empty
    std::function<void()> request_quit;                  // close the window; may be empty
  };

  Shell(Settings settings, std::filesystem::path settings_path, Platform platform, bool headless = false);
  ~Shell();

  // Opens a workspace folder (recovering an autosave after a crash). Errors go to the log and
  // leave the current workspace as it was. Returns success.
  bool open_workspace(const std::filesystem::path& dir);
  // Writes (when missing) and opens the built-in demo workspace. With `simulate`, a job also
  // renders the simulated capture sets into it when they are missing (seconds of work).
  bool open_demo(bool simulate = true);
  void add_files(const std::vector<std::filesystem::path>& files);  // e.g. dropped on the window

  // One frame of the whole workbench, between ImGui::NewFrame() and ImGui::Render().
  void draw_frame();
  // One frame of a single panel filling the display (screenshots of one panel for the docs).
  void draw_panel_alone(const std::string& name);

  std::vector<std::string> panel_names() const;
  Panel* find_panel(const std::string& name);
  // Opens a panel and makes it the active tab of its region; false for an unknown name.
  bool focus(const std::string& name);

  AppContext& context() { return *context_; }
  // Saves settings (window size, layout, open panels). Called on quit.
  void save_settings();
  bool wants_quit() const { return quit_requested_; }
  float ui_scale() const { return scale_; }
  void set_ui_scale(float scale);  // takes effect on the next frame (fonts are rebuilt)
  bool fonts_dirty() const { return fonts_dirty_; }
  void fonts_rebuilt() { fonts_dirty_ = false; }

 private:
  struct Dialog;
  void draw_menu();
  void draw_regions();
  void draw_region(Region region, const char* window_name, float x, float y, float w, float h);
  void draw_status_bar(float y, float height);
  void draw_dialogs();
  void handle_shortcuts();
  void tick_autosave();
  bool is_open(const Panel& panel) const;
  void set_open(const Panel& panel, bool open);
  void save_workspace(bool ask_for_folder);
  void update_title();
  Panel* active_center_panel();

  std::unique_ptr<AppContext> context_;
  std::vector<std::unique_ptr<Panel>> panels_;
  std::filesystem::path settings_path_;
  Platform platform_;
  std::unique_ptr<Dialog> dialog_;
  float scale_ = 1.0f;
  bool fonts_dirty_ = false;
  bool quit_requested_ = false;
  double last_autosave_s_ = 0;
  std::string last_title_;
};

}  // namespace furrow::app
