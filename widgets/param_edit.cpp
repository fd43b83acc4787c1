// Parameter rows: label column, control column, tooltip on both.
#include "widgets/param_edit.h"

#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <algorithm>

namespace furrow::widgets {

namespace {

// Draws the label column and prepares the control column; returns with the ID pushed.
void begin_row(const char* label, const char* tooltip) {
  ImGui::PushID(label);
  const float avail = ImGui::GetContentRegionAvail().x;
  const float label_w = std::clamp(avail * 0.42f, 90.0f, 260.0f);
  const float x0 = ImGui::GetCursorScreenPos().x;
  ImGui::AlignTextToFramePadding();
  const char* end = ImGui::FindRenderedTextEnd(label);
  ImGui::TextUnformatted(label, end);
  item_tooltip(tooltip);
  ImGui::SameLine();
  // Screen coordinates: SameLine(x) would be relative to an enclosing group and misalign rows.
  ImGui::SetCursorScreenPos(ImVec2(x0 + label_w, ImGui::GetCursorScreenPos().y));
  ImGui::SetNextItemWidth(-1.0f);
}

bool end_row(bool changed, const char* tooltip) {
  item_tooltip(tooltip);
  ImGui::PopID();
  return changed;
}

}  // namespace

void item_tooltip(const char* tooltip) {
  if (!tooltip || !*tooltip || !ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextUnformatted(tooltip);
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

void param_section(const char* title) {
  ImGui::Spacing();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextUnformatted(title);
  ImGui::PopStyleColor();
  ImGui::Separator();
}

bool slider(const char* label, double& value, double min, double max, const char* tooltip, const char* format,
            bool logarithmic) {
  begin_row(label, tooltip);
  const bool changed = ImGui::SliderScalar("##v", ImGuiDataType_Double, &value, &min, &max, format,
                                           logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
  return end_row(changed, tooltip);
}

bool slider(const char* label, float& value, float min, float max, const char* tooltip, const char* format,
            bool logarithmic) {
  begin_row(label, tooltip);
  const bool changed = ImGui::SliderFloat("##v", &value, min, max, format, logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
  return end_row(changed, tooltip);
}

bool slider(const char* label, int& value, int min, int max, const char* tooltip, const char* format) {
  begin_row(label, tooltip);
  const bool changed = ImGui::SliderInt("##v", &value, min, max, format);
  return end_row(changed, tooltip);
}

bool input(const char* label, double& value, const char* tooltip, double step, const char* format, double min,
           double max) {
  begin_row(label, tooltip);
  double v = value;
  const double fast = step * 10;
  ImGui::InputScalar("##v", ImGuiDataType_Double, &v, step > 0 ? &step : nullptr, step > 0 ? &fast : nullptr, format);
  v = std::clamp(v, min, max);
  const bool changed = v != value;
  value = v;
  return end_row(changed, tooltip);
}

bool input(const char* label, int& value, const char* tooltip, int step, int min, int max) {
  begin_row(label, tooltip);
  int v = value;
  ImGui::InputInt("##v", &v, step, step * 10);
  v = std::clamp(v, min, max);
  const bool changed = v != value;
  value = v;
  return end_row(changed, tooltip);
}

bool checkbox(const char* label, bool& value, const char* tooltip) {
  begin_row(label, tooltip);
  const bool changed = ImGui::Checkbox("##v", &value);
  return end_row(changed, tooltip);
}

bool text_input(const char* label, std::string& value, const char* tooltip) {
  begin_row(label, tooltip);
  const bool changed = ImGui::InputText("##v", &value);
  return end_row(changed, tooltip);
}

bool combo(const char* label, int& index, std::span<const char* const> names, const char* tooltip) {
  begin_row(label, tooltip);
  if (names.empty()) {
    ImGui::TextDisabled("(no choices)");
    return end_row(false, tooltip);
  }
  index = std::clamp(index, 0, int(names.size()) - 1);
  bool changed = false;
  if (ImGui::BeginCombo("##v", names[size_t(index)])) {
    for (int i = 0; i < int(names.size()); ++i) {
      const bool selected = i == index;
      if (ImGui::Selectable(names[size_t(i)], selected) && !selected) {
        index = i;
        changed = true;
      }
      if (selected) ImGui::SetItemDefaultFocus();
    }
    ImGui::EndCombo();
  }
  return end_row(changed, tooltip);
}

}  // namespace furrow::widgets
