// Job progress row drawing.
#include "widgets/job_progress.h"

#include <algorithm>
#include <cstdio>

namespace furrow::widgets {

bool job_progress(const char* id, const JobProgressView& job, float width) {
  ImGui::PushID(id);
  const ImGuiStyle& style = ImGui::GetStyle();
  const float w = width > 0 ? width : ImGui::GetContentRegionAvail().x;
  ImGui::BeginGroup();
  const float x0 = ImGui::GetCursorScreenPos().x;
  ImGui::TextUnformatted(job.title);
  if (std::isfinite(job.elapsed_s)) {
    char t[32];
    if (job.elapsed_s < 60)
      std::snprintf(t, sizeof t, "%.1f s", job.elapsed_s);
    else
      std::snprintf(t, sizeof t, "%d min %02d s", int(job.elapsed_s / 60), int(job.elapsed_s) % 60);
    ImGui::SameLine();
    ImGui::SetCursorScreenPos(ImVec2(std::max(x0 + ImGui::CalcTextSize(job.title).x + style.ItemSpacing.x * 2,
                                              x0 + w - ImGui::CalcTextSize(t).x),
                                     ImGui::GetCursorScreenPos().y));
    ImGui::TextDisabled("%s", t);
  }
  const char* cancel_label = job.cancel_requested ? "Cancelling" : "Cancel";
  const float button_w = job.cancellable ? ImGui::CalcTextSize("Cancelling").x + style.FramePadding.x * 2 : 0.0f;
  const float bar_w = std::max(40.0f, w - (job.cancellable ? button_w + style.ItemSpacing.x : 0.0f));
  // The accent colour (check marks, active headers) rather than the plot yellow: progress is not data.
  ImGui::PushStyleColor(ImGuiCol_PlotHistogram, ImGui::GetStyleColorVec4(ImGuiCol_CheckMark));
  char overlay[32] = "";
  if (job.fraction >= 0) {
    std::snprintf(overlay, sizeof overlay, "%.0f%%", std::clamp(job.fraction, 0.0, 1.0) * 100.0);
    ImGui::ProgressBar(float(std::clamp(job.fraction, 0.0, 1.0)), ImVec2(bar_w, 0), overlay);
  } else {
    // Indeterminate: a block sweeping across an empty bar.
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const float h = ImGui::GetFrameHeight();
    ImGui::ProgressBar(0.0f, ImVec2(bar_w, 0), "");
    const float t = float(std::fmod(ImGui::GetTime() * 0.6, 1.0));
    const float bw = bar_w * 0.25f, x = p0.x + (bar_w + bw) * t - bw;
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(std::max(p0.x, x), p0.y),
                                              ImVec2(std::min(p0.x + bar_w, x + bw), p0.y + h),
                                              ImGui::GetColorU32(ImGuiCol_CheckMark), style.FrameRounding);
  }
  ImGui::PopStyleColor();
  bool cancel = false;
  if (job.cancellable) {
    ImGui::SameLine();
    if (job.cancel_requested) ImGui::BeginDisabled();
    cancel = ImGui::Button(cancel_label, ImVec2(button_w, 0));
    if (job.cancel_requested) ImGui::EndDisabled();
  }
  if (job.stage && *job.stage) ImGui::TextDisabled("%s", job.stage);
  ImGui::EndGroup();
  ImGui::PopID();
  return cancel;
}

}  // namespace furrow::widgets
