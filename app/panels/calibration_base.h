// The frame shared by the panels that calibrate from a list of captures (Calibration, Stereo and
// the coming Camera-LiDAR panel): which dataset is open and which capture is selected, the
// board/solver settings with their editor, the job life cycle (auto-start when shown, detect,
// re-solve, cancel, stale continuations ignored), the three-column layout with the toolbar's
// job status, the lazily started 3-D pose view and the export row. A subclass supplies the
// capture list, the centre view, the results column and the two jobs.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "app/panels/calibration_common.h"
#include "app/shell/job_runner.h"
#include "app/shell/panel.h"
#include "core/dataset/workspace_capture.h"

namespace furrow::widgets {
class Viewport3D;
}

namespace furrow::app {

class CalibrationPanelBase : public Panel {
 public:
  // Sizes at UI scale 1 and the texts that differ between the panels.
  struct Layout {
    std::string name;             // the panel's name ("Calibration")
    const char* icon = "";        // its Font Awesome glyph
    io::DatasetKind kind = io::DatasetKind::ImageSet;  // the datasets it opens (when they look like chessboard captures)
    std::string id;               // ImGui id prefix of the columns ("cal", "st")
    float left_w = 250;           // capture list and settings column
    float right_fraction = 0.27f, right_min = 330, right_max = 430;  // results column
    std::string empty_title;      // shown when the workspace has no dataset for the panel
    std::string empty_hint;
    std::string detect_tooltip;   // the Detect + calibrate button
    std::string cancel_tooltip;
  };

  ~CalibrationPanelBase() override;
  std::string name() const override { return layout_.name; }
  const char* icon() const override { return layout_.icon; }
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

  // ---- state, for tests and scripting (UI thread) ----
  int selected_image() const { return selected_; }
  bool busy() const { return job_id_ != 0; }
  const std::string& last_error() const { return last_error_; }
  CalibrationSettings& settings() { return settings_; }

 protected:
  explicit CalibrationPanelBase(Layout layout);

  // ---- what a subclass supplies ----
  virtual void reset_results() = 0;                      // forget the old dataset's detections and results
  virtual void on_selected(AppContext& context) = 0;     // selected_ changed: load its images, overlays
  virtual bool has_detections() const = 0;
  virtual bool has_result() const = 0;
  // Submit the job that detects and solves from scratch, or re-solves the detections (use submit()).
  virtual void start_detection(AppContext& context, const board::Chessboard& board) = 0;
  virtual void start_solve(AppContext& context) = 0;
  virtual std::string toolbar_info(const io::Dataset& d) const = 0;  // "13 images, 640x480 px, ..."
  virtual std::string success_text() const = 0;          // after the icon when the result is in
  // The "Board and solver" rows; a panel whose solve takes other settings shows its own.
  virtual SettingsChange draw_settings(CalibrationSettings& settings) { return draw_settings_editor(settings); }
  virtual void draw_extra_buttons(AppContext&) {}         // beside Detect + calibrate (disabled while busy)
  virtual void draw_capture_list(AppContext& context, const io::Dataset& d, float height) = 0;
  virtual void draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) = 0;
  virtual void draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) = 0;
  virtual void rebuild_scene(bool reset_camera) = 0;      // fill viewport_ from the result
  virtual void poll(AppContext&) {}                        // each frame before drawing: finished image loads
  // A settings edit: a board change re-detects, a solver change re-solves what was detected.
  virtual void on_settings_changed(AppContext& context, const SettingsChange& change);

  // ---- what the base offers ----
  void select_image(AppContext& context, int image);
  void request_detection(AppContext& context);  // the Detect button; also the auto-start
  void request_solve(AppContext& context);      // the Re-solve button
  // Submits `work` as the panel's job. Its continuation runs only while this job is still the
  // panel's latest (a newer job or another dataset makes it stale); job_id_ is cleared first.
  void submit(AppContext& context, const std::string& title, JobRunner::Work work);
  // The open dataset's captures through core/dataset (paths resolved, masks/right images matched).
  dataset::CaptureSpec capture_spec(AppContext& context) const;
  void draw_export_section(const std::function<void(ExportFormat)>& on_export, bool enabled);
  // The 3-D view of poses, started on first use (VTK takes about a second under llvmpipe).
  // Returns whether it was drawn.
  bool draw_pose_view(const char* id, float height);
  void fail(AppContext& context, const std::string& message);  // last_error_ + log

  Layout layout_;
  int generation_ = -1;
  std::optional<size_t> dataset_;
  CalibrationSettings settings_;
  int selected_ = 0;
  bool scroll_to_selected_ = false;
  int job_id_ = 0;
  std::string last_error_;
  bool solve_pending_ = false;
  bool redetect_pending_ = false;  // the board size changed
  std::unique_ptr<widgets::Viewport3D> viewport_;
  bool scene_dirty_ = true, scene_reset_ = true;

 private:
  void reset_state();
  void track_job(AppContext& context);
  void draw_toolbar(AppContext& context, const io::Dataset& d);

  int serial_ = 0;                 // bumps on every submission and reset: stale continuations are ignored
  bool auto_started_ = false;
  int last_draw_frame_ = -10;      // ImGui frame of the last draw()
  std::string job_stage_;
  double job_progress_ = 0;
};

}  // namespace furrow::app
