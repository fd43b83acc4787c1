#include "app/shell/help_button.h"

#include <imgui.h>

#include <string>

#include "app/shell/help_links.h"
#include "app/shell/help_pages.h"
#include "app/shell/icons.h"
#include "app/shell/log.h"

namespace furrow::app {

bool help_button(std::string_view message, Log* log, bool headless) {
  const WarningTopic* topic = warning_topic(message);
  if (!topic) return false;
  ImGui::SameLine();
  ImGui::PushID(topic->id.data(), topic->id.data() + topic->id.size());
  const bool clicked = ImGui::SmallButton(ICON_QUESTION);
  ImGui::PopID();
  if (!ImGui::IsItemHovered() && !clicked) return false;
  // The file is read only while the pointer is on the button (a few kB from the local disk).
  const std::filesystem::path file = find_guide_file(topic->page, guide_dirs());
  const std::string id(topic->id);
  if (ImGui::IsItemHovered()) {
    std::string text = file.empty() ? std::string() : help_paragraph(file, id);
    if (text.empty()) text = "The user guide is not installed here (" + std::string(topic->page) + ").";
    text += "\n\nClick to open " + std::string(topic->page) + " (" + id + ").";
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
    ImGui::TextUnformatted(text.c_str());
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  if (clicked && !file.empty()) {
    if (log) log->info("help: opening " + file.string() + "#" + id);
    if (!headless) open_with_desktop(file);
  }
  return clicked;
}

}  // namespace furrow::app
