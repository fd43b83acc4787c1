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

#include "app/panels/calibration_base.h"
#include "app/shell/async_image.h"
#include "app/shell/icons.h"
#include "widgets/plots.h"

namespace furrow::widgets {
class ImageView;
}

namespace furrow::app {

class CalibrationPanel : public CalibrationPanelBase {
 public:
  CalibrationPanel();
  ~CalibrationPanel() override;

  // ---- state, for tests and scripting (UI thread) ----
  const board::DetectionSet* detections() const { return detections_.get(); }
  const calib::MonoResult* result() const { return result_.get(); }
  // The found view shown (index into result()->views), or -1 when the image has no board.
  int selected_view() const;
  // Geometry of the per-view chart in the last frame (bar i spans x in [i, i+1)).
  const widgets::PlotFrame& view_chart_frame() const { return chart_frame_; }
  bool view_chart_drawn() const { return chart_drawn_; }
  // Puts a found view in or out of the solve by hand; the panel re-solves on its next frame.
  void set_view_included(size_t view, bool included);

 private:
  void reset_results() override;
  void on_selected(AppContext& context) override;
  bool has_detections() const override { return detections_ != nullptr; }
  bool has_result() const override { return result_ != nullptr; }
  void start_detection(AppContext& context, const board::Chessboard& board) override;
  void start_solve(AppContext& context) override;
  std::string toolbar_info(const io::Dataset& d) const override;
  std::string success_text() const override;
  void draw_extra_buttons(AppContext& context) override;
  void draw_capture_list(AppContext& context, const io::Dataset& d, float height) override;
  void draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void rebuild_scene(bool reset_camera) override;
  void poll(AppContext& context) override;
  void on_settings_changed(AppContext& context, const SettingsChange& change) override;
  void rebuild_overlay();
  void draw_image(AppContext& context, const io::Dataset& d, ImVec2 size);
  void draw_charts(AppContext& context, ImVec2 size);

  board::Chessboard board_;  // the board of the current detection
  std::shared_ptr<const board::DetectionSet> detections_;
  std::shared_ptr<const calib::MonoResult> result_;
  std::vector<int> view_of_image_;  // image index -> found view index, -1 when not found
  std::vector<int> image_of_view_;
  std::vector<bool> included_;      // per found view: in the solve by hand
  bool result_stale_ = false;       // settings changed since the result
  float residual_scale_ = 50.0f;
  AsyncImage loader_;
  std::unique_ptr<widgets::ImageView> image_view_;
  widgets::PlotFrame chart_frame_;
  bool chart_drawn_ = false;
  std::string image_info_;
};

}  // namespace furrow::app
