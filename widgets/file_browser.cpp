// File browser: listing, filtering, navigation and the popup path field.
#include "widgets/file_browser.h"

#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "widgets/param_edit.h"

namespace furrow::widgets {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string human_size(std::uintmax_t bytes) {
  char buf[32];
  if (bytes < 1024)
    std::snprintf(buf, sizeof buf, "%ju B", bytes);
  else if (bytes < 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f KB", double(bytes) / 1024);
  else if (bytes < 1024ull * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MB", double(bytes) / (1024 * 1024));
  else
    std::snprintf(buf, sizeof buf, "%.2f GB", double(bytes) / (1024.0 * 1024 * 1024));
  return buf;
}

}  // namespace

FileBrowser::FileBrowser(fs::path directory, FileBrowserOptions options) : options_(std::move(options)) {
  set_directory(directory);
}

void FileBrowser::set_directory(const fs::path& directory) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(directory, ec);
  directory_ = ec ? directory : p;
  selected_ = -1;
  refresh();
}

void FileBrowser::up() {
  if (directory_.has_parent_path() && directory_.parent_path() != directory_) set_directory(directory_.parent_path());
}

void FileBrowser::refresh() {
  entries_.clear();
  error_.clear();
  std::error_code ec;
  fs::directory_iterator it(directory_, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    error_ = "cannot read " + directory_.string() + ": " + ec.message();
    return;
  }
  std::vector<std::string> exts;
  for (const auto& e : options_.extensions) exts.push_back(lower(e));
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::directory_entry& de = *it;
    const std::string name = de.path().filename().string();
    if (!options_.show_hidden && !name.empty() && name[0] == '.') continue;
    std::error_code e2;
    const bool dir = de.is_directory(e2);
    if (!dir) {
      if (options_.pick_directory) continue;
      if (!exts.empty() && std::find(exts.begin(), exts.end(), lower(de.path().extension().string())) == exts.end())
        continue;
    }
    FileEntry fe;
    fe.name = name;
    fe.is_directory = dir;
    if (!dir) fe.size_bytes = de.file_size(e2);
    entries_.push_back(std::move(fe));
  }
  std::sort(entries_.begin(), entries_.end(), [](const FileEntry& a, const FileEntry& b) {
    if (a.is_directory != b.is_directory) return a.is_directory;
    return lower(a.name) < lower(b.name);
  });
}

bool FileBrowser::accept(const fs::path& p) {
  chosen_ = p;
  return true;
}

ImVec2 FileBrowser::row_min(size_t i) const { return i < rows_.size() ? rows_[i].first : ImVec2(0, 0); }
ImVec2 FileBrowser::row_max(size_t i) const { return i < rows_.size() ? rows_[i].second : ImVec2(0, 0); }

bool FileBrowser::draw(const char* id, ImVec2 size, bool* cancelled) {
  ImGui::PushID(id);
  bool chosen = false;
  const ImGuiStyle& style = ImGui::GetStyle();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 sz(size.x > 0 ? size.x : avail.x, size.y > 0 ? size.y : std::max(avail.y, 200.0f));
  ImGui::BeginGroup();
  // Path bar.
  if (ImGui::Button("Up")) up();
  item_tooltip("Parent folder (Backspace)");
  ImGui::SameLine();
  if (ImGui::Button("Refresh")) refresh();
  ImGui::SameLine();
  ImGui::SetNextItemWidth(sz.x - ImGui::GetCursorPosX() + ImGui::GetCursorStartPos().x);
  std::string dir_text = directory_.string();
  if (ImGui::InputText("##dir", &dir_text, ImGuiInputTextFlags_EnterReturnsTrue)) set_directory(dir_text);
  item_tooltip("Current folder: type a path and press Enter to go there");

  // Entry list.
  const float footer = ImGui::GetFrameHeightWithSpacing() * 2 + style.ItemSpacing.y;
  const float list_h = std::max(60.0f, sz.y - ImGui::GetFrameHeightWithSpacing() - footer);
  rows_.assign(entries_.size(), {ImVec2(0, 0), ImVec2(0, 0)});
  fs::path navigate_to;
  if (ImGui::BeginChild("list", ImVec2(sz.x, list_h), true)) {
    if (!error_.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", error_.c_str());
    if (entries_.empty() && error_.empty()) ImGui::TextDisabled("(no matching files)");
    const float size_col = sz.x - ImGui::CalcTextSize("9999.9 MB").x - style.WindowPadding.x * 2 - style.ScrollbarSize;
    for (size_t i = 0; i < entries_.size(); ++i) {
      const FileEntry& e = entries_[i];
      const std::string label = e.is_directory ? e.name + "/" : e.name;
      ImGui::PushID(int(i));
      if (e.is_directory) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.55f, 0.75f, 1.0f, 1.0f));
      const bool clicked = ImGui::Selectable(label.c_str(), selected_ == int(i), ImGuiSelectableFlags_AllowDoubleClick);
      if (e.is_directory) ImGui::PopStyleColor();
      if (clicked) {
        selected_ = int(i);
        if (!e.is_directory || options_.pick_directory) name_ = e.name;
        if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
          if (e.is_directory)
            navigate_to = directory_ / e.name;
          else
            chosen = accept(directory_ / e.name);
        }
      }
      rows_[i] = {ImGui::GetItemRectMin(), ImGui::GetItemRectMax()};
      if (!e.is_directory) {
        const std::string sz_text = human_size(e.size_bytes);
        const float right = size_col + ImGui::CalcTextSize("9999.9 MB").x - ImGui::CalcTextSize(sz_text.c_str()).x;
        ImGui::SameLine(std::max(right, ImGui::CalcTextSize(label.c_str()).x + 20));
        ImGui::TextDisabled("%s", sz_text.c_str());
      }
      ImGui::PopID();
    }
    if (ImGui::IsWindowFocused() && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Backspace))) navigate_to = "..";
  }
  ImGui::EndChild();
  if (navigate_to == "..")
    up();
  else if (!navigate_to.empty())
    set_directory(navigate_to);

  // Name field and buttons.
  const float buttons_w = ImGui::CalcTextSize("Open").x + ImGui::CalcTextSize("Cancel").x + style.FramePadding.x * 4 +
                          style.ItemSpacing.x * 2;
  ImGui::SetNextItemWidth(std::max(80.0f, sz.x - buttons_w));
  const bool enter = ImGui::InputTextWithHint("##name", options_.pick_directory ? "folder" : "file name", &name_,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  const bool open = ImGui::Button("Open");
  ImGui::SameLine();
  if (ImGui::Button("Cancel") && cancelled) *cancelled = true;
  if ((enter || open) && !chosen) {
    if (options_.pick_directory)
      chosen = accept(name_.empty() ? directory_ : directory_ / name_);
    else if (!name_.empty()) {
      const fs::path p = fs::path(name_).is_absolute() ? fs::path(name_) : directory_ / name_;
      std::error_code ec;
      if (fs::is_directory(p, ec))
        set_directory(p), name_.clear();
      else
        chosen = accept(p);
    }
  }
  if (!options_.extensions.empty()) {
    std::string filter;
    for (const auto& e : options_.extensions) filter += (filter.empty() ? "" : " ") + ("*" + e);
    ImGui::TextDisabled("showing %s", filter.c_str());
  }
  ImGui::EndGroup();
  ImGui::PopID();
  return chosen;
}

bool path_input(const char* label, std::string& path, FileBrowser& browser, const char* tooltip) {
  ImGui::PushID(label);
  const float avail = ImGui::GetContentRegionAvail().x;
  const float label_w = std::clamp(avail * 0.42f, 90.0f, 260.0f);
  const float x0 = ImGui::GetCursorScreenPos().x;
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label, ImGui::FindRenderedTextEnd(label));
  item_tooltip(tooltip);
  ImGui::SameLine();
  // Screen coordinates: SameLine(x) would be relative to an enclosing group and misalign rows.
  ImGui::SetCursorScreenPos(ImVec2(x0 + label_w, ImGui::GetCursorScreenPos().y));
  const float button_w = ImGui::GetFrameHeight() * 1.6f;
  ImGui::SetNextItemWidth(std::max(40.0f, ImGui::GetContentRegionAvail().x - button_w - ImGui::GetStyle().ItemSpacing.x));
  bool changed = ImGui::InputText("##path", &path);
  item_tooltip(tooltip);
  ImGui::SameLine();
  if (ImGui::Button("...", ImVec2(button_w, 0))) {
    std::error_code ec;
    const fs::path p(path);
    if (!path.empty() && fs::is_directory(p, ec))
      browser.set_directory(p);
    else if (!path.empty() && p.has_parent_path() && fs::is_directory(p.parent_path(), ec))
      browser.set_directory(p.parent_path());
    ImGui::OpenPopup("browse");
  }
  item_tooltip("Browse for the file");
  ImGui::SetNextWindowSize(ImVec2(560, 380), ImGuiCond_Appearing);
  if (ImGui::BeginPopup("browse")) {
    bool cancelled = false;
    if (browser.draw("browser", ImVec2(0, 0), &cancelled)) {
      path = browser.chosen().string();
      changed = true;
      ImGui::CloseCurrentPopup();
    }
    if (cancelled) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::PopID();
  return changed;
}

}  // namespace furrow::widgets
