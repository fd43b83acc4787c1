// The "?" after a warning: hovering it shows the user guide's paragraph for that warning, a click
// opens the guide page with the desktop's viewer (as F1 does for a panel). Drawn by the shared
// warning list (draw_bullets), the parameter table and the Log panel, so panels need no change.
// The page is opened without its #fragment: xdg-open takes a file or a URL, a path with "#id" is
// no file, and the desktop's Markdown viewers ignore fragments; so the paragraph itself is shown
// here, in the tooltip, and the page is opened for the rest.
#pragma once
#include <string_view>

namespace furrow::app {

class Log;

// After the last item, on the same line: a small "?" when `message` has a warning topic
// (help_links.h); nothing otherwise. A click opens the page (not when `headless`) and, with a log,
// says which page in it. Push an ImGui id per row around it. Returns whether it was clicked.
bool help_button(std::string_view message, Log* log = nullptr, bool headless = false);

}  // namespace furrow::app
