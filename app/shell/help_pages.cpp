#include "app/shell/help_pages.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cctype>
#include <system_error>
#include <thread>

extern char** environ;

namespace furrow::app {

namespace fs = std::filesystem;

std::string help_page_slug(const std::string& panel_name) {
  std::string slug;
  for (const char c : panel_name) slug += c == ' ' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return slug;
}

std::vector<fs::path> help_page_dirs() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "doc" / "furrow" / "panels");
  dirs.push_back(fs::path(FURROW_ASSET_DIR).parent_path() / "docs" / "panels");
  return dirs;
}

fs::path find_help_page(const std::string& panel_name, const std::vector<fs::path>& dirs) {
  const std::string file = help_page_slug(panel_name) + ".md";
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (fs::is_regular_file(dir / file, ec)) return dir / file;
  }
  return {};
}

void open_with_desktop(const fs::path& file) {
  std::thread([file] {
    std::string program = "xdg-open", arg = file.string();
    char* argv[] = {program.data(), arg.data(), nullptr};
    pid_t pid = 0;
    if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, argv, environ) == 0) waitpid(pid, nullptr, 0);
  }).detach();
}

}  // namespace furrow::app
