#include "app/panels/jobs_panel.h"

#include <imgui.h>

namespace furrow::app {

void JobsPanel::draw(AppContext& context) {
  const auto jobs = context.jobs.snapshot();
  if (ImGui::Button("Clear finished")) context.jobs.clear_finished();
  ImGui::SameLine();
  ImGui::TextDisabled("%zu active, %zu listed", context.jobs.active_count(), jobs.size());
  if (jobs.empty()) {
    ImGui::TextDisabled("No jobs yet. Calibrations, evaluations and exports run here, off the UI thread.");
    return;
  }
  if (!ImGui::BeginTable("##jobs", 5, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_ScrollY |
                                          ImGuiTableFlags_Resizable))
    return;
  ImGui::TableSetupColumn("Job", ImGuiTableColumnFlags_WidthStretch, 2.0f);
  ImGui::TableSetupColumn("State", ImGuiTableColumnFlags_WidthFixed, 80);
  ImGui::TableSetupColumn("Progress", ImGuiTableColumnFlags_WidthStretch, 2.0f);
  ImGui::TableSetupColumn("Time", ImGuiTableColumnFlags_WidthFixed, 70);
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 70);
  ImGui::TableHeadersRow();
  for (auto it = jobs.rbegin(); it != jobs.rend(); ++it) {
    const JobInfo& j = *it;
    ImGui::PushID(j.id);
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(j.title.c_str());
    ImGui::TableNextColumn();
    const ImVec4 colour = j.state == JobState::Failed      ? ImVec4(0.95f, 0.45f, 0.40f, 1)
                          : j.state == JobState::Done      ? ImVec4(0.55f, 0.80f, 0.45f, 1)
                          : j.state == JobState::Cancelled ? ImVec4(0.75f, 0.75f, 0.75f, 1)
                                                           : ImVec4(0.95f, 0.80f, 0.35f, 1);
    ImGui::TextColored(colour, "%s", to_string(j.state));
    ImGui::TableNextColumn();
    if (j.state == JobState::Failed) {
      ImGui::TextWrapped("%s", j.error.c_str());
    } else {
      ImGui::ProgressBar(static_cast<float>(j.progress), ImVec2(-1, 0), j.stage.empty() ? nullptr : j.stage.c_str());
    }
    ImGui::TableNextColumn();
    ImGui::Text("%.1f s", j.elapsed_s);
    ImGui::TableNextColumn();
    if (j.state == JobState::Running || j.state == JobState::Queued) {
      if (ImGui::SmallButton("Cancel")) context.jobs.cancel(j.id);
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
}

}  // namespace furrow::app
