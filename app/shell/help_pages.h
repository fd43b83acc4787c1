// Where the user guide's page for a panel is, for F1: docs/panels/<slug>.md as the package
// installs it beside the binary (/usr/bin/furrow -> /usr/share/doc/furrow/panels/), or in the
// source tree of a development build; and opening it with the desktop's viewer.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace furrow::app {

// "Point clouds" -> "point-clouds": lower case, spaces as hyphens (docs/render-screenshots.sh
// names the pages and screenshots the same way).
std::string help_page_slug(const std::string& panel_name);

// The folders searched, in order: <binary's folder>/../share/doc/furrow/panels (installed), then
// the source tree's docs/panels (a build that has not been installed).
std::vector<std::filesystem::path> help_page_dirs();

// The first <dir>/<slug>.md that exists; empty when none does.
std::filesystem::path find_help_page(const std::string& panel_name, const std::vector<std::filesystem::path>& dirs);

// Opens the file with xdg-open, off the UI thread, without a shell (no quoting of the path).
void open_with_desktop(const std::filesystem::path& file);

}  // namespace furrow::app
