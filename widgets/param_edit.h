// Parameter editors bound to fields of an Options struct: one labelled row per parameter
// (label left, control filling the rest), a tooltip on every parameter, and a return value that
// says whether the field changed this frame, so a panel can restart its job only then.
// Labels may carry an ImGui "##suffix" to disambiguate equal labels. Threading: UI thread only.
#pragma once
#include <imgui.h>

#include <limits>
#include <span>
#include <string>
#include <type_traits>

namespace furrow::widgets {

// A titled group of parameters (a separator with text); purely visual.
void param_section(const char* title);

bool slider(const char* label, double& value, double min, double max, const char* tooltip,
            const char* format = "%.3f", bool logarithmic = false);
bool slider(const char* label, float& value, float min, float max, const char* tooltip, const char* format = "%.3f",
            bool logarithmic = false);
bool slider(const char* label, int& value, int min, int max, const char* tooltip, const char* format = "%d");
// Typed entry with optional +/- step buttons (step 0 = none); value clamped to [min, max].
bool input(const char* label, double& value, const char* tooltip, double step = 0.0, const char* format = "%.4f",
           double min = -1e300, double max = 1e300);
bool input(const char* label, int& value, const char* tooltip, int step = 1, int min = std::numeric_limits<int>::min(),
           int max = std::numeric_limits<int>::max());
bool checkbox(const char* label, bool& value, const char* tooltip);
bool text_input(const char* label, std::string& value, const char* tooltip);
// Chooses one of `names`; index is clamped into range before drawing.
bool combo(const char* label, int& index, std::span<const char* const> names, const char* tooltip);

// Combo over an enum whose values are 0..names.size()-1 in order.
template <typename Enum>
  requires std::is_enum_v<Enum>
bool combo(const char* label, Enum& value, std::span<const char* const> names, const char* tooltip) {
  int index = static_cast<int>(value);
  const bool changed = combo(label, index, names, tooltip);
  if (changed) value = static_cast<Enum>(index);
  return changed;
}

// Shows `tooltip` (wrapped) when the last item is hovered; used by every helper above.
void item_tooltip(const char* tooltip);

}  // namespace furrow::widgets
