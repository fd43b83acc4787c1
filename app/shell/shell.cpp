#include "app/shell/shell.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstring>

#include "app/panels/panel_registry.h"
#include "app/shell/demo_workspace.h"
#include "app/shell/help_pages.h"
#include "app/shell/icons.h"
#include "core/dataset/formats.h"
#include "core/util/error.h"
#include "widgets/file_browser.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

// GLFW key codes (the GLFW backend indexes io.KeysDown with them; letters are ASCII).
constexpr int kKeyF1 = 290;
constexpr double kAutosavePeriodS = 20.0;

const char* region_name(Region r) {
  switch (r) {
    case Region::Left: return "left";
    case Region::Center: return "center";
    case Region::Bottom: return "bottom";
  }
  return "center";
}

bool ctrl_pressed(int key) {
  const ImGuiIO& io = ImGui::GetIO();
  return io.KeyCtrl && ImGui::IsKeyPressed(key, false);
}

}  // namespace

struct Shell::Dialog {
  enum class Kind { None, NewWorkspace, OpenWorkspace, SaveAs, AddFiles, Shortcuts, About } kind = Kind::None;
  std::string path;
  std::string error;
  bool just_opened = true;
  widgets::FileBrowser browser;
};

Shell::Shell(Settings settings, fs::path settings_path, Platform platform, bool headless)
    : context_(std::make_unique<AppContext>()),
      panels_(make_panels()),
      settings_path_(std::move(settings_path)),
      platform_(std::move(platform)),
      dialog_(std::make_unique<Dialog>()) {
  context_->settings = std::move(settings);
  context_->headless = headless;
  context_->workspace = io::Workspace::create(fs::temp_directory_path() / "furrow-untitled");
  context_->jobs.set_failure_sink([this](const std::string& title, const std::string& message) {
    context_->log.error(title + " failed: " + message);
  });
  context_->open_dataset = [this](size_t index) {
    if (index >= context_->workspace.datasets.size()) return false;
    context_->selected_dataset = index;
    for (auto& p : panels_)
      if (p->can_open(context_->workspace, context_->workspace.datasets[index])) {
        p->open_dataset(*context_, index);
        focus(p->name());
        return true;
      }
    return false;
  };
  ImGui::GetIO().IniFilename = nullptr;  // the shell lays out its regions itself (no docking in 1.86)
}

Shell::~Shell() = default;

std::vector<std::string> Shell::panel_names() const {
  std::vector<std::string> names;
  for (const auto& p : panels_) names.push_back(p->name());
  return names;
}

Panel* Shell::find_panel(const std::string& name) {
  for (auto& p : panels_)
    if (p->name() == name) return p.get();
  return nullptr;
}

bool Shell::is_open(const Panel& panel) const {
  auto it = context_->settings.panel_open.find(panel.name());
  return it == context_->settings.panel_open.end() ? panel.open_by_default() : it->second;
}

void Shell::set_open(const Panel& panel, bool open) { context_->settings.panel_open[panel.name()] = open; }

bool Shell::focus(const std::string& name) {
  Panel* p = find_panel(name);
  if (!p) return false;
  set_open(*p, true);
  context_->focus_request = name;
  context_->settings.active_tab[region_name(p->region())] = name;
  return true;
}

void Shell::set_ui_scale(float scale) {
  scale_ = std::clamp(scale, 0.5f, 4.0f);
  fonts_dirty_ = true;
}

bool Shell::open_workspace(const fs::path& dir) {
  try {
    bool recovered = false;
    io::Workspace w = io::Workspace::load_recovering(dir, &recovered);
    context_->workspace = std::move(w);
    context_->selected_dataset.reset();
    context_->selected_result.reset();
    ++context_->workspace_generation;
    const std::string abs = context_->workspace.root().string();
    context_->settings.add_recent(abs);
    context_->settings.last_workspace = abs;
    context_->log.info("opened workspace " + abs + " (" + std::to_string(context_->workspace.datasets.size()) +
                       " datasets, " + std::to_string(context_->workspace.results.size()) + " results)");
    if (recovered) context_->log.warn("recovered unsaved changes from the autosave of " + abs + "; save to keep them");
    return true;
  } catch (const std::exception& e) {
    context_->log.error(std::string("cannot open workspace: ") + e.what());
    return false;
  }
}

bool Shell::open_demo(bool simulate) {
  try {
    const fs::path dir = io::default_demo_dir();
    ensure_demo_workspace(dir, context_->log);
    if (!open_workspace(dir)) return false;
    if (simulate && demo_needs_simulated_data(context_->workspace)) {
      const int generation = context_->workspace_generation;
      context_->jobs.submit("Simulate demo captures", [this, dir, generation](const Progress& progress) -> JobRunner::UiContinuation {
        auto datasets = write_simulated_demo_data(dir, progress);
        return [this, datasets = std::move(datasets), generation] {
          // The user may have opened another workspace meanwhile: then the data waits for next time.
          if (context_->workspace_generation != generation) return;
          for (const io::Dataset& d : datasets) context_->workspace.add_dataset(d);
          context_->workspace.save();
          context_->log.info("added " + std::to_string(datasets.size()) + " simulated datasets to the demo");
        };
      });
    }
    return true;
  } catch (const std::exception& e) {
    context_->log.error(std::string("cannot write the demo workspace: ") + e.what());
    return false;
  }
}

void Shell::add_files(const std::vector<fs::path>& files) {
  try {
    const std::vector<std::string> created = context_->workspace.add_files(files);
    for (const std::string& n : created) context_->log.info("added dataset '" + n + "'");
    if (!created.empty()) {
      context_->selected_dataset = context_->workspace.datasets.size() - 1;
      focus("Workspace");
    }
  } catch (const std::exception& e) {
    context_->log.error(e.what());
  }
}

void Shell::save_workspace(bool ask_for_folder) {
  if (ask_for_folder) {
    dialog_->kind = Dialog::Kind::SaveAs;
    dialog_->path = context_->workspace.root().string();
    dialog_->just_opened = true;
    return;
  }
  try {
    context_->workspace.save();
    context_->settings.add_recent(context_->workspace.root().string());
    context_->log.info("saved " + context_->workspace.manifest_path().string());
  } catch (const std::exception& e) {
    context_->log.error(std::string("save failed: ") + e.what());
  }
}

void Shell::save_settings() {
  try {
    context_->settings.save(settings_path_);
  } catch (const std::exception& e) {
    context_->log.warn(std::string("settings not saved: ") + e.what());
  }
}

Panel* Shell::active_center_panel() {
  auto it = context_->settings.active_tab.find("center");
  return it == context_->settings.active_tab.end() ? nullptr : find_panel(it->second);
}

void Shell::handle_shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  if (ctrl_pressed('O')) {
    dialog_->kind = Dialog::Kind::OpenWorkspace;
    dialog_->just_opened = true;
  }
  if (ctrl_pressed('N')) {
    dialog_->kind = Dialog::Kind::NewWorkspace;
    dialog_->just_opened = true;
  }
  if (ctrl_pressed('S')) save_workspace(io.KeyShift);
  if (ctrl_pressed('I')) {
    dialog_->kind = Dialog::Kind::AddFiles;
    dialog_->just_opened = true;
  }
  if (ctrl_pressed('Q')) quit_requested_ = true;
  if (ctrl_pressed('T')) context_->settings.theme = context_->settings.theme == "dark" ? "light" : "dark", fonts_dirty_ = true;
  if (ctrl_pressed('=') || ctrl_pressed(334 /* keypad + */)) set_ui_scale(scale_ * 1.1f);
  if (ctrl_pressed('-') || ctrl_pressed(333 /* keypad - */)) set_ui_scale(scale_ / 1.1f);
  if (ImGui::IsKeyPressed(kKeyF1, false)) {
    // The user guide's page of the panel in front; the shortcuts when it has none.
    const Panel* front = active_center_panel();
    const fs::path page = front ? find_help_page(front->name(), help_page_dirs()) : fs::path();
    if (!page.empty()) {
      context_->log.info("help: opening " + page.string());
      if (!context_->headless) open_with_desktop(page);
    } else {
      dialog_->kind = Dialog::Kind::Shortcuts;
      dialog_->just_opened = true;
    }
  }
  Panel* active = active_center_panel();
  if (active) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageDown)) ||
        (io.KeyAlt && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))))
      active->step(*context_, +1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_PageUp)) ||
        (io.KeyAlt && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))))
      active->step(*context_, -1);
  }
}

void Shell::draw_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem(ICON_FILE "  New workspace...", "Ctrl+N")) dialog_->kind = Dialog::Kind::NewWorkspace, dialog_->just_opened = true;
    if (ImGui::MenuItem(ICON_FOLDER_OPEN "  Open workspace...", "Ctrl+O")) dialog_->kind = Dialog::Kind::OpenWorkspace, dialog_->just_opened = true;
    if (ImGui::BeginMenu("Open recent", !context_->settings.recent_workspaces.empty())) {
      std::string chosen;
      for (const std::string& r : context_->settings.recent_workspaces)
        if (ImGui::MenuItem(r.c_str())) chosen = r;
      ImGui::EndMenu();
      if (!chosen.empty()) open_workspace(chosen);
    }
    if (ImGui::MenuItem(ICON_LEAF "  Open demo workspace")) open_demo();
    ImGui::Separator();
    if (ImGui::MenuItem(ICON_SAVE "  Save", "Ctrl+S")) save_workspace(false);
    if (ImGui::MenuItem("     Save as...", "Ctrl+Shift+S")) save_workspace(true);
    ImGui::Separator();
    if (ImGui::MenuItem(ICON_PICTURE "  Add files or folder...", "Ctrl+I")) dialog_->kind = Dialog::Kind::AddFiles, dialog_->just_opened = true;
    ImGui::Separator();
    if (ImGui::MenuItem("     Quit", "Ctrl+Q")) quit_requested_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    for (auto& p : panels_) {
      bool open = is_open(*p);
      const std::string label = std::string(p->icon()) + "  " + p->name();
      if (ImGui::MenuItem(label.c_str(), nullptr, &open)) {
        set_open(*p, open);
        if (open) focus(p->name());
      }
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Dark theme", "Ctrl+T", context_->settings.theme == "dark")) context_->settings.theme = "dark", fonts_dirty_ = true;
    if (ImGui::MenuItem("Light theme", "Ctrl+T", context_->settings.theme == "light")) context_->settings.theme = "light", fonts_dirty_ = true;
    if (ImGui::MenuItem("Larger text", "Ctrl+=")) set_ui_scale(scale_ * 1.1f);
    if (ImGui::MenuItem("Smaller text", "Ctrl+-")) set_ui_scale(scale_ / 1.1f);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem(ICON_QUESTION "  Keyboard shortcuts")) dialog_->kind = Dialog::Kind::Shortcuts, dialog_->just_opened = true;
    if (ImGui::MenuItem(ICON_INFO "  About Furrow")) dialog_->kind = Dialog::Kind::About, dialog_->just_opened = true;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void Shell::draw_region(Region region, const char* window_name, float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                 ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoSavedSettings;
  if (ImGui::Begin(window_name, nullptr, flags)) {
    const std::string tabs_id = std::string("##tabs_") + window_name;
    if (ImGui::BeginTabBar(tabs_id.c_str(), ImGuiTabBarFlags_Reorderable | ImGuiTabBarFlags_FittingPolicyScroll)) {
      for (auto& p : panels_) {
        if (p->region() != region || !is_open(*p)) continue;
        bool open = true;
        ImGuiTabItemFlags tab_flags = 0;
        if (context_->focus_request == p->name()) {
          tab_flags |= ImGuiTabItemFlags_SetSelected;
          context_->focus_request.clear();
        }
        const std::string label = std::string(p->icon()) + "  " + p->name() + "###" + p->name();
        if (ImGui::BeginTabItem(label.c_str(), &open, tab_flags)) {
          context_->settings.active_tab[region_name(region)] = p->name();
          ImGui::BeginChild("##panel", ImVec2(0, 0), false, ImGuiWindowFlags_NoScrollbar);
          p->draw(*context_);
          ImGui::EndChild();
          ImGui::EndTabItem();
        }
        if (!open) set_open(*p, false);
      }
      ImGui::EndTabBar();
    }
  }
  ImGui::End();
}

void Shell::draw_regions() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float menu_h = ImGui::GetFrameHeight();
  const float status_h = ImGui::GetFrameHeight() + 4;
  const float top = vp->Pos.y + menu_h;
  const float height = vp->Size.y - menu_h - status_h;
  Settings& s = context_->settings;
  const float left_w = std::clamp(s.left_width * scale_, 160.0f, vp->Size.x * 0.45f);
  const float bottom_h = std::clamp(s.bottom_height * scale_, 80.0f, height * 0.6f);
  const float right_w = vp->Size.x - left_w;

  draw_region(Region::Left, "##left", vp->Pos.x, top, left_w, height);
  draw_region(Region::Center, "##center", vp->Pos.x + left_w, top, right_w, height - bottom_h);
  draw_region(Region::Bottom, "##bottom", vp->Pos.x + left_w, top + height - bottom_h, right_w, bottom_h);

  // Splitters: thin invisible handles on the region borders; dragging resizes and persists.
  const ImGuiWindowFlags handle_flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                                        ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + left_w - 3, top));
  ImGui::SetNextWindowSize(ImVec2(6, height));
  if (ImGui::Begin("##split_left", nullptr, handle_flags)) {
    ImGui::InvisibleButton("##h", ImVec2(6, height));
    if (ImGui::IsItemHovered() || ImGui::IsItemActive()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
    if (ImGui::IsItemActive()) s.left_width += ImGui::GetIO().MouseDelta.x / scale_;
  }
  ImGui::End();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + left_w, top + height - bottom_h - 3));
  ImGui::SetNextWindowSize(ImVec2(right_w, 6));
  if (ImGui::Begin("##split_bottom", nullptr, handle_flags)) {
    ImGui::InvisibleButton("##v", ImVec2(right_w, 6));
    if (ImGui::IsItemHovered() || ImGui::IsItemActive()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeNS);
    if (ImGui::IsItemActive()) s.bottom_height -= ImGui::GetIO().MouseDelta.y / scale_;
  }
  ImGui::End();
  ImGui::PopStyleVar();
  draw_status_bar(vp->Pos.y + vp->Size.y - status_h, status_h);
}

void Shell::draw_status_bar(float y, float height) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x, y));
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x, height));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 2));
  if (ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove)) {
    const io::Workspace& w = context_->workspace;
    ImGui::Text(ICON_FOLDER "  %s%s", w.title.c_str(), w.dirty() ? " *" : "");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", w.root().string().c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("|  %zu datasets, %zu results", w.datasets.size(), w.results.size());
    const auto jobs = context_->jobs.snapshot();
    int running = 0;
    double progress = 0;
    std::string title;
    for (const JobInfo& j : jobs)
      if (j.state == JobState::Running || j.state == JobState::Queued) {
        ++running;
        progress = j.progress;
        title = j.title;
      }
    if (running > 0) {
      ImGui::SameLine();
      ImGui::TextUnformatted(ICON_TASKS);
      ImGui::SameLine();
      ImGui::ProgressBar(static_cast<float>(progress), ImVec2(160, 0), title.c_str());
      if (running > 1) {
        ImGui::SameLine();
        ImGui::TextDisabled("+%d", running - 1);
      }
    }
    const LogEntry last = context_->log.last();
    if (!last.text.empty()) {
      ImGui::SameLine();
      const ImVec4 colour = last.level == LogLevel::Error     ? ImVec4(0.95f, 0.45f, 0.40f, 1)
                            : last.level == LogLevel::Warning ? ImVec4(0.95f, 0.80f, 0.35f, 1)
                                                              : ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled);
      ImGui::TextColored(colour, "|  %s", last.text.c_str());
    }
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void Shell::draw_dialogs() {
  if (dialog_->kind == Dialog::Kind::None) return;
  const char* titles[] = {"", "New workspace", "Open workspace", "Save workspace as", "Add files or folder",
                          "Keyboard shortcuts", "About Furrow"};
  const char* title = titles[static_cast<int>(dialog_->kind)];
  if (dialog_->just_opened) {
    ImGui::OpenPopup(title);
    if (dialog_->kind == Dialog::Kind::OpenWorkspace || dialog_->kind == Dialog::Kind::AddFiles) dialog_->path.clear();
    if (dialog_->kind == Dialog::Kind::NewWorkspace) dialog_->path = (fs::current_path() / "new-workspace").string();
    dialog_->error.clear();
    dialog_->browser.options().pick_directory = dialog_->kind != Dialog::Kind::AddFiles;
    dialog_->browser.options().extensions.clear();
    if (dialog_->kind == Dialog::Kind::AddFiles)
      dialog_->browser.options().extensions = dataset::capture_extensions();  // what Workspace::add_files accepts
    dialog_->browser.set_directory(fs::current_path());
    dialog_->just_opened = false;
  }
  ImGui::SetNextWindowSize(ImVec2(560 * scale_, 0), ImGuiCond_Appearing);
  bool open = true;
  if (!ImGui::BeginPopupModal(title, &open)) {
    dialog_->kind = Dialog::Kind::None;
    return;
  }
  auto close = [&] {
    ImGui::CloseCurrentPopup();
    dialog_->kind = Dialog::Kind::None;
  };
  switch (dialog_->kind) {
    case Dialog::Kind::Shortcuts:
      ImGui::TextUnformatted(
          "Ctrl+N  new workspace        Ctrl+O  open workspace\n"
          "Ctrl+S  save                 Ctrl+Shift+S  save as\n"
          "Ctrl+I  add files or folder  Ctrl+Q  quit\n"
          "PageDown / Alt+Right   next image or frame\n"
          "PageUp / Alt+Left      previous image or frame\n"
          "Mouse wheel            zoom the image about the cursor\n"
          "F  fit image    1  pixels 1:1    +/-  zoom (image hovered)\n"
          "Ctrl+= / Ctrl+-  larger / smaller text   Ctrl+T  dark/light theme\n"
          "F1  the user guide's page of the panel in front\n"
          "Drop files or folders on the window to add them to the workspace.");
      if (ImGui::Button("Close") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) close();
      break;
    case Dialog::Kind::About:
      ImGui::Text("Furrow %s", FURROW_VERSION);
      ImGui::TextWrapped("A workbench for the vision rigs of field robots: camera, stereo and camera-LiDAR "
                         "calibration; colour-index segmentation and navigation-line tuning.");
      if (ImGui::Button("Close")) close();
      break;
    default: {
      const bool folder_only = dialog_->kind != Dialog::Kind::AddFiles;
      ImGui::TextUnformatted(folder_only ? "Workspace folder (type it or browse below):"
                                         : "File or folder to add (several: separate with ';'):");
      ImGui::SetNextItemWidth(-1);
      if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
      bool enter = ImGui::InputText("##path", &dialog_->path, ImGuiInputTextFlags_EnterReturnsTrue);
      // Browse instead of typing: a chosen entry fills the path; a chosen file is accepted at once.
      bool browser_cancelled = false;
      if (dialog_->browser.draw("##browse", ImVec2(-1, 260 * scale_), &browser_cancelled)) {
        dialog_->path = dialog_->browser.chosen().string();
        enter = true;
      }
      if (browser_cancelled) close();
      if (dialog_->kind == Dialog::Kind::OpenWorkspace && !context_->settings.recent_workspaces.empty()) {
        ImGui::TextDisabled("Recent:");
        for (const std::string& r : context_->settings.recent_workspaces)
          if (ImGui::Selectable(r.c_str())) dialog_->path = r;
      }
      if (!dialog_->error.empty()) ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.4f, 1), "%s", dialog_->error.c_str());
      if (ImGui::Button("OK") || enter) {
        try {
          require(!dialog_->path.empty(), "enter a path");
          if (dialog_->kind == Dialog::Kind::OpenWorkspace) {
            require(open_workspace(dialog_->path), "see the log for why it could not be opened");
          } else if (dialog_->kind == Dialog::Kind::NewWorkspace) {
            require(!fs::exists(fs::path(dialog_->path) / io::Workspace::kManifestName),
                    "there is a workspace in that folder already: open it instead");
            context_->workspace = io::Workspace::create(dialog_->path);
            context_->workspace.save();
            ++context_->workspace_generation;
            context_->settings.add_recent(context_->workspace.root().string());
            context_->log.info("created workspace " + context_->workspace.root().string());
          } else if (dialog_->kind == Dialog::Kind::SaveAs) {
            context_->workspace.save_as(dialog_->path);
            context_->settings.add_recent(context_->workspace.root().string());
            context_->log.info("saved as " + context_->workspace.manifest_path().string());
          } else if (dialog_->kind == Dialog::Kind::AddFiles) {
            std::vector<fs::path> files;
            size_t start = 0;
            while (start <= dialog_->path.size()) {
              const size_t end = dialog_->path.find(';', start);
              std::string part = dialog_->path.substr(start, end == std::string::npos ? std::string::npos : end - start);
              if (!part.empty()) {
                require(fs::exists(part), "no such file or folder: " + part);
                files.emplace_back(part);
              }
              if (end == std::string::npos) break;
              start = end + 1;
            }
            add_files(files);
          }
          close();
        } catch (const std::exception& e) {
          dialog_->error = e.what();
        }
      }
      ImGui::SameLine();
      if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) close();
    }
  }
  if (!open) dialog_->kind = Dialog::Kind::None;
  ImGui::EndPopup();
}

void Shell::tick_autosave() {
  if (context_->headless) return;
  const double now = ImGui::GetTime();
  if (!context_->workspace.dirty() || now - last_autosave_s_ < kAutosavePeriodS) return;
  last_autosave_s_ = now;
  try {
    if (fs::exists(context_->workspace.root())) context_->workspace.autosave();
  } catch (const std::exception& e) {
    context_->log.warn(std::string("autosave failed: ") + e.what());
  }
}

void Shell::update_title() {
  if (!platform_.set_title) return;
  const std::string title = "Furrow - " + context_->workspace.title + (context_->workspace.dirty() ? " *" : "");
  if (title != last_title_) {
    platform_.set_title(title);
    last_title_ = title;
  }
}

void Shell::draw_frame() {
  context_->jobs.pump();
  handle_shortcuts();
  draw_menu();
  draw_regions();
  draw_dialogs();
  tick_autosave();
  update_title();
  if (quit_requested_ && platform_.request_quit) platform_.request_quit();
}

void Shell::draw_panel_alone(const std::string& name) {
  context_->jobs.pump();
  Panel* p = find_panel(name);
  if (!p) throw Error("no panel named '" + name + "' (furrow screenshot --list shows them)");
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(vp->Pos);
  ImGui::SetNextWindowSize(vp->Size);
  const std::string title = std::string(p->icon()) + "  " + p->name() + "###alone";
  if (ImGui::Begin(title.c_str(), nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                               ImGuiWindowFlags_NoSavedSettings))
    p->draw(*context_);
  ImGui::End();
}

}  // namespace furrow::app
