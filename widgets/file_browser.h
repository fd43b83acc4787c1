// A small in-ImGui file browser (ImGui 1.86 has no file dialog): a path bar with Up, the folder's
// entries (folders first, files filtered by extension), a name field and Open/Cancel; plus
// path_input(), a text field with a Browse button that opens the browser in a popup.
// The listing is read when the folder changes or on Refresh, never every frame.
// Threading: UI thread only.
#pragma once
#include <imgui.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow::widgets {

struct FileBrowserOptions {
  std::vector<std::string> extensions;  // e.g. {".png", ".jpg"}, case-insensitive; empty = all files
  bool pick_directory = false;          // choose a folder instead of a file ("Open" picks the current folder)
  bool show_hidden = false;             // list dot-files
};

struct FileEntry {
  std::string name;
  bool is_directory = false;
  std::uintmax_t size_bytes = 0;  // files only
};

class FileBrowser {
 public:
  explicit FileBrowser(std::filesystem::path directory = std::filesystem::current_path(),
                       FileBrowserOptions options = {});

  // Changes folder and re-reads it; a folder that cannot be read leaves an error line shown in the browser.
  void set_directory(const std::filesystem::path& directory);
  const std::filesystem::path& directory() const { return directory_; }
  void up();       // parent folder
  void refresh();  // re-read the current folder
  FileBrowserOptions& options() { return options_; }
  const std::vector<FileEntry>& entries() const { return entries_; }
  const std::string& error() const { return error_; }

  // Draws the browser; returns true in the frame a path is chosen (double-click, Enter in the name field,
  // or Open). `cancelled` (optional) is set when Cancel is clicked.
  bool draw(const char* id, ImVec2 size, bool* cancelled = nullptr);
  const std::filesystem::path& chosen() const { return chosen_; }
  // Screen rectangle of entry row i in the last draw (for tests and drag-and-drop); zero size when not shown.
  ImVec2 row_min(size_t i) const;
  ImVec2 row_max(size_t i) const;

 private:
  bool accept(const std::filesystem::path& p);
  std::filesystem::path directory_;
  FileBrowserOptions options_;
  std::vector<FileEntry> entries_;
  std::vector<std::pair<ImVec2, ImVec2>> rows_;
  std::string error_;
  std::string name_;  // the name field
  int selected_ = -1;
  std::filesystem::path chosen_;
};

// A text field holding a path, with a "..." button that opens `browser` in a popup next to it.
// Returns true when the path changed (typed or chosen).
bool path_input(const char* label, std::string& path, FileBrowser& browser, const char* tooltip);

}  // namespace furrow::widgets
