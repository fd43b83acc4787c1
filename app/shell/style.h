// Look and feel: a TrueType UI font from Debian's font packages with Font Awesome icons merged,
// HiDPI scaling, and the dark and light themes.
#pragma once
#include <string>

namespace furrow::app {

// Loads DejaVu Sans (or ImGui's built-in font when no TTF is installed) at 15 px * scale with
// the icon font merged; also a monospace font for tables (ImGui::GetIO().Fonts->Fonts[1]).
// Returns a description of what was loaded, for the log.
std::string load_fonts(float scale);

// Applies "dark" or "light" (anything else: dark) and scales paddings and sizes.
void apply_theme(const std::string& theme, float scale);

}  // namespace furrow::app
