#include "app/panels/log_panel.h"

#include <imgui.h>

#include "app/shell/help_button.h"

namespace furrow::app {

void LogPanel::draw(AppContext& context) {
  ImGui::Checkbox("Info", &show_info_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show informational messages, not only warnings and errors");
  ImGui::SameLine();
  if (ImGui::Button("Clear")) context.log.clear();
  ImGui::SameLine();
  ImGui::TextDisabled("%zu errors this session", context.log.error_count());
  ImGui::BeginChild("##log", ImVec2(0, 0), true);
  const auto entries = context.log.entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    const LogEntry& e = entries[i];
    if (e.level == LogLevel::Info && !show_info_) continue;
    const ImVec4 colour = e.level == LogLevel::Error     ? ImVec4(0.95f, 0.45f, 0.40f, 1)
                          : e.level == LogLevel::Warning ? ImVec4(0.95f, 0.80f, 0.35f, 1)
                                                         : ImGui::GetStyleColorVec4(ImGuiCol_Text);
    ImGui::TextDisabled("%s", e.time.c_str());
    if (e.level == LogLevel::Warning) {
      // "?" to the guide's paragraph when the message is a known warning (help_links.cpp).
      ImGui::PushID(static_cast<int>(i));
      help_button(e.text, &context.log, context.headless);
      ImGui::PopID();
    }
    ImGui::SameLine();
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextWrapped("%s", e.text.c_str());
    ImGui::PopStyleColor();
  }
  // Follow new messages unless the user scrolled up to read.
  if (entries.size() != last_count_ && ImGui::GetScrollY() >= ImGui::GetScrollMaxY() - 4) ImGui::SetScrollHereY(1.0f);
  last_count_ = entries.size();
  ImGui::EndChild();
}

}  // namespace furrow::app
