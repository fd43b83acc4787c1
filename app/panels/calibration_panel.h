// Calibration panel (mono): the technician's view of one camera's chessboard captures — image
// list with detection status, the selected image with corners and scaled residual vectors, the
// per-view error chart (click a bar to open that view), coverage and what to capture next, the
// intrinsics with their sigmas, board poses around the camera in 3-D, hand toggling of views with
// a re-solve, and export. Detection and the solve run as jobs; results enter only in the continuation.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/panels/calibration_common.h"
#include "app/shell/async_image.h"
#include "app/shell/icons.h"
#include "app/shell/panel.h"
#include "widgets/plots.h"

namespace furrow::widgets {
class ImageView;
class Viewport3D;
}  // namespace furrow::widgets

namespace furrow::app {

class CalibrationPanel : public Panel {
 public:
  CalibrationPanel();
  ~CalibrationPanel() override;
  std::string name() const override { return "Calibration"; }
  const char* icon() const override { return ICON_CAMERA; }
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

  // ---- state, for tests and scripting (UI thread) ----
  const board::DetectionSet* detections() const { return detections_.get(); }
  const calib::MonoResult* result() const { return result_.get(); }
  int selected_image() const { return selected_; }
  // The found view shown (index into result()->views), or -1 when the image has no board.
  int selected_view() const;
  // Geometry of the per-view chart in the last frame (bar i spans x in [i, i+1)).
  const widgets::PlotFrame& view_chart_frame() const { return chart_frame_; }
  bool view_chart_drawn() const { return chart_drawn_; }
  bool busy() const { return job_id_ != 0; }
  const std::string& last_error() const { return last_error_; }
  // Puts a found view in or out of the solve by hand; the panel re-solves on its next frame.
  void set_view_included(size_t view, bool included);
  CalibrationSettings& settings() { return settings_; }

 private:
  void select_image(AppContext& context, int image);
  void start_detect_and_calibrate(AppContext& context);
  void start_solve(AppContext& context);
  void track_job(AppContext& context);
  void rebuild_overlay();
  void rebuild_scene(bool reset_camera);
  void draw_toolbar(AppContext& context, const io::Dataset& d);
  void draw_view_list(AppContext& context, const io::Dataset& d, float height);
  void draw_image(AppContext& context, const io::Dataset& d, ImVec2 size);
  void draw_charts(AppContext& context, ImVec2 size);
  void draw_results(AppContext& context, const io::Dataset& d, ImVec2 size);
  void reset_state();

  int generation_ = -1;
  std::optional<size_t> dataset_;
  CalibrationSettings settings_;
  board::Chessboard board_;  // the board of the current detection
  std::shared_ptr<const board::DetectionSet> detections_;
  std::shared_ptr<const calib::MonoResult> result_;
  std::vector<int> view_of_image_;  // image index -> found view index, -1 when not found
  std::vector<int> image_of_view_;
  std::vector<bool> included_;      // per found view: in the solve by hand
  int selected_ = 0;
  bool scroll_to_selected_ = false;
  int job_id_ = 0;
  int serial_ = 0;                  // bumps on every submission: stale continuations are ignored
  bool auto_started_ = false;
  int last_draw_frame_ = -10;     // ImGui frame of the last draw()
  bool solve_pending_ = false;
  bool redetect_pending_ = false;  // the board size changed
  bool result_stale_ = false;       // settings changed since the result
  std::string last_error_;
  std::string job_stage_;
  double job_progress_ = 0;
  float residual_scale_ = 50.0f;
  AsyncImage loader_;
  std::unique_ptr<widgets::ImageView> image_view_;
  std::unique_ptr<widgets::Viewport3D> viewport_;
  bool scene_dirty_ = true;
  bool scene_reset_ = true;
  widgets::PlotFrame chart_frame_;
  bool chart_drawn_ = false;
  std::string image_info_;
};

}  // namespace furrow::app
