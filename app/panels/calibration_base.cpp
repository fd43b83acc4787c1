// The shared frame of the calibration panels; see calibration_base.h.
#include "app/panels/calibration_base.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "app/shell/icons.h"
#include "core/dataset/workspace_capture.h"
#include "widgets/viewport3d.h"

namespace furrow::app {

CalibrationPanelBase::CalibrationPanelBase(Layout layout) : layout_(std::move(layout)) {}
CalibrationPanelBase::~CalibrationPanelBase() = default;

bool CalibrationPanelBase::can_open(const io::Workspace&, const io::Dataset& d) const {
  return d.kind == layout_.kind && looks_like_calibration_set(d);
}

void CalibrationPanelBase::reset_state() {
  selected_ = 0;
  auto_started_ = false;
  solve_pending_ = redetect_pending_ = false;
  last_error_.clear();
  ++serial_;  // whatever is still running belongs to the old dataset: its continuation is ignored
  job_id_ = 0;
  scene_dirty_ = scene_reset_ = true;
  reset_results();
}

void CalibrationPanelBase::open_dataset(AppContext& context, size_t dataset_index) {
  generation_ = context.workspace_generation;
  if (dataset_ == dataset_index) return;
  reset_state();
  dataset_ = dataset_index;
  if (dataset_index < context.workspace.datasets.size())
    settings_ = settings_from_meta(context.workspace.datasets[dataset_index].meta);
  select_image(context, 0);
}

void CalibrationPanelBase::select_image(AppContext& context, int image) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const int n = static_cast<int>(context.workspace.datasets[*dataset_].files.size());
  if (n == 0) return;
  selected_ = std::clamp(image, 0, n - 1);
  scroll_to_selected_ = true;
  on_selected(context);
  scene_dirty_ = true;
}

void CalibrationPanelBase::step(AppContext& context, int delta) {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return;
  const int n = static_cast<int>(context.workspace.datasets[*dataset_].files.size());
  if (n > 0) select_image(context, ((selected_ + delta) % n + n) % n);
}

dataset::CaptureSpec CalibrationPanelBase::capture_spec(AppContext& context) const {
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) return {};
  return dataset::capture_spec(context.workspace, context.workspace.datasets[*dataset_]);
}

void CalibrationPanelBase::fail(AppContext& context, const std::string& message) {
  last_error_ = message;
  context.log.error(message);
}

void CalibrationPanelBase::request_detection(AppContext& context) {
  if (!dataset_ || job_id_ != 0) return;
  auto_started_ = true;  // also after a failure: never retry every frame
  redetect_pending_ = false;
  board::Chessboard board;
  try {
    board = board_of(settings_);
  } catch (const std::exception& e) {
    fail(context, e.what());
    return;
  }
  start_detection(context, board);
}

void CalibrationPanelBase::request_solve(AppContext& context) {
  if (!has_detections() || job_id_ != 0) return;
  solve_pending_ = false;
  start_solve(context);
}

void CalibrationPanelBase::submit(AppContext& context, const std::string& title, JobRunner::Work work) {
  const int serial = ++serial_;
  last_error_.clear();
  // Worker thread: only `work`; `this` is used in the continuation alone, on the UI thread.
  job_id_ = context.jobs.submit(title, [this, serial, work = std::move(work)](const Progress& progress) -> JobRunner::UiContinuation {
    JobRunner::UiContinuation done = work(progress);
    return [this, serial, done = std::move(done)] {
      if (serial != serial_) return;
      job_id_ = 0;
      if (done) done();
    };
  });
}

void CalibrationPanelBase::track_job(AppContext& context) {
  if (job_id_ == 0) return;
  for (const JobInfo& j : context.jobs.snapshot()) {
    if (j.id != job_id_) continue;
    job_progress_ = j.progress;
    job_stage_ = j.stage;
    if (j.state == JobState::Failed || j.state == JobState::Cancelled) {
      last_error_ = j.state == JobState::Failed ? j.error : "cancelled";  // the shell's failure sink has logged it
      job_id_ = 0;
    }
    return;
  }
  job_id_ = 0;  // cleared from the jobs list
}

void CalibrationPanelBase::on_settings_changed(AppContext& context, const SettingsChange& change) {
  if (change.board) {
    // Another board size needs a new detection: stop what runs and start over.
    if (job_id_ != 0) context.jobs.cancel(job_id_);
    redetect_pending_ = true;
  } else if (change.solver && (has_detections() || job_id_ != 0)) {
    solve_pending_ = true;
  }
}

void CalibrationPanelBase::draw(AppContext& context) {
  if (generation_ != context.workspace_generation) {
    dataset_.reset();
    reset_state();
    generation_ = context.workspace_generation;
  }
  if (!dataset_) open_first_dataset(context);
  if (!dataset_ || *dataset_ >= context.workspace.datasets.size()) {
    ImGui::Spacing();
    ImGui::TextDisabled("%s", layout_.empty_title.c_str());
    ImGui::TextDisabled("%s", layout_.empty_hint.c_str());
    return;
  }
  const io::Dataset& d = context.workspace.datasets[*dataset_];
  track_job(context);
  // Auto-start only when shown on consecutive frames: a tab bar draws its first tab for one frame
  // before another tab's selection takes effect, which must not start a calibration.
  const int frame = ImGui::GetFrameCount();
  const bool shown_steadily = last_draw_frame_ == frame - 1;
  last_draw_frame_ = frame;
  if (job_id_ == 0 && (redetect_pending_ || (!has_detections() && !auto_started_ && shown_steadily))) request_detection(context);
  if (solve_pending_ && job_id_ == 0 && has_detections()) request_solve(context);
  poll(context);

  const float s = ui_scale();
  const ImGuiStyle& style = ImGui::GetStyle();
  draw_toolbar(context, d);
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float left_w = std::round(layout_.left_w * s);
  const float right_w = std::round(std::clamp(avail.x * layout_.right_fraction, layout_.right_min * s, layout_.right_max * s));
  const float center_w = std::max(200.0f, avail.x - left_w - right_w - 2 * style.ItemSpacing.x);

  ImGui::BeginChild(("##" + layout_.id + "_left").c_str(), ImVec2(left_w, avail.y), false);
  {
    const float editor_h = 10 * ImGui::GetFrameHeightWithSpacing();
    draw_capture_list(context, d, std::max(120.0f, ImGui::GetContentRegionAvail().y - editor_h));
    section_title(ICON_COGS, "Board and solver");
    const SettingsChange change = draw_settings(settings_);
    if (change.board || change.solver) on_settings_changed(context, change);
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild(("##" + layout_.id + "_center").c_str(), ImVec2(center_w, avail.y), false, ImGuiWindowFlags_NoScrollbar);
  draw_center(context, d, ImVec2(center_w, avail.y));
  ImGui::EndChild();
  ImGui::SameLine();
  draw_results(context, d, ImVec2(right_w, avail.y));
}

void CalibrationPanelBase::draw_toolbar(AppContext& context, const io::Dataset& d) {
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%s  %s", icon(), d.name.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("%s", toolbar_info(d).c_str());
  ImGui::SameLine();
  ImGui::Dummy(ImVec2(12 * ui_scale(), 0));
  ImGui::SameLine();
  const bool busy = job_id_ != 0;
  ImGui::BeginDisabled(busy);
  if (ImGui::Button(ICON_CROSSHAIRS "  Detect + calibrate")) request_detection(context);
  item_tooltip(layout_.detect_tooltip.c_str());
  draw_extra_buttons(context);
  ImGui::EndDisabled();
  if (busy) {
    ImGui::SameLine();
    ImGui::ProgressBar(static_cast<float>(job_progress_), ImVec2(200 * ui_scale(), 0), job_stage_.empty() ? "queued" : job_stage_.c_str());
    ImGui::SameLine();
    if (ImGui::Button(CAL_ICON_STOP "  Cancel")) context.jobs.cancel(job_id_);
    item_tooltip(layout_.cancel_tooltip.c_str());
  } else if (!last_error_.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.40f, 1), "%s  %s", ICON_WARNING, last_error_.c_str());
    item_tooltip(last_error_.c_str());
  } else if (has_result()) {
    ImGui::SameLine();
    ImGui::TextColored(to_vec4(IM_COL32(110, 200, 90, 255)), "%s  %s", ICON_CHECK, success_text().c_str());
  }
  ImGui::Spacing();
}

void CalibrationPanelBase::draw_export_section(const std::function<void(ExportFormat)>& on_export, bool enabled) {
  section_title(CAL_ICON_DOWNLOAD, "Export to the workspace folder");
  draw_export_buttons(enabled && job_id_ == 0, on_export);
}

bool CalibrationPanelBase::draw_pose_view(const char* id, float height) {
  if (!has_result()) {
    ImGui::TextDisabled("(after the solve)");
    return false;
  }
  if (height <= 60 * ui_scale()) return false;
  if (!viewport_) {
    widgets::ViewportOptions vo;
    vo.show_hint = false;
    viewport_ = std::make_unique<widgets::Viewport3D>(vo);
    scene_dirty_ = scene_reset_ = true;
  }
  if (scene_dirty_) {
    rebuild_scene(scene_reset_);
    scene_dirty_ = scene_reset_ = false;
  }
  viewport_->draw(id, ImVec2(ImGui::GetContentRegionAvail().x, height));
  return true;
}

}  // namespace furrow::app
