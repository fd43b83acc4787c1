// Stereo panel: calibrates a stereo pair from synchronised chessboard captures and shows the
// result the way a technician checks it — per-camera intrinsics with sigmas, right_from_left
// (rotation in degrees, translation and baseline in mm), the rectified pair side by side with
// horizontal epipolar lines, and the measured vertical disparity of the corner nearest the
// cursor, updated as the cursor moves. Detection, the solve and the rectified images are all
// computed off the UI thread.
#pragma once
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/panels/calibration_base.h"
#include "app/shell/icons.h"
#include "widgets/plots.h"

namespace furrow::widgets {
class ImageView;
}

namespace furrow::app {

class StereoPanel : public CalibrationPanelBase {
 public:
  StereoPanel();
  ~StereoPanel() override;

  // What the solve produced, in the panel's terms (UI thread).
  struct Solved {
    calib::StereoResult result;
    calib::RectificationMaps maps;
    // Per input pair (index into result.pairs): corners in rectified pixels, right in the left's order.
    std::vector<std::vector<cv::Point2f>> left_rectified, right_rectified;
  };
  // The corner the cursor is nearest to, with its measured disparities.
  struct CursorCorner {
    bool valid = false;
    int corner = -1;
    cv::Point2f left, right;      // rectified pixels
    double vertical_px = 0;       // y_left - y_right: 0 for a perfect rectification
    double disparity_px = 0;      // x_left - x_right
    double depth_m = 0;           // Z = f b / d
  };
  const Solved* solved() const { return solved_.get(); }
  const CursorCorner& cursor_corner() const { return cursor_; }
  // The rectified left/right image views (screen <-> image mapping for tests).
  const widgets::ImageView& left_image_view() const { return *left_view_; }
  const widgets::ImageView& right_image_view() const { return *right_view_; }

 private:
  struct Rectified {
    int image = -1;
    cv::Mat left, right;
    std::string error;
  };
  void reset_results() override;
  void on_selected(AppContext& context) override;
  bool has_detections() const override { return left_det_ && right_det_; }
  bool has_result() const override { return solved_ != nullptr; }
  void start_detection(AppContext& context, const board::Chessboard& board) override;
  void start_solve(AppContext& context) override;
  std::string toolbar_info(const io::Dataset& d) const override;
  std::string success_text() const override;
  void draw_capture_list(AppContext& context, const io::Dataset& d, float height) override;
  void draw_center(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void draw_results(AppContext& context, const io::Dataset& d, ImVec2 size) override;
  void rebuild_scene(bool reset_camera) override;
  void poll(AppContext& context) override;
  void start(AppContext& context, const board::Chessboard& board, bool reuse_detections);
  void request_images(AppContext& context);
  void rebuild_overlays();
  void update_cursor(const cv::Point2d& image_pt, bool on_left);

  board::Chessboard board_;
  std::shared_ptr<const board::DetectionSet> left_det_, right_det_;
  std::shared_ptr<const Solved> solved_;
  std::shared_ptr<const calib::StereoResult> result_ptr_;  // aliases solved_->result, for export jobs
  std::vector<int> pair_of_image_;  // image index -> index into result.pairs, -1 when not in both
  CursorCorner cursor_;
  float epipolar_step_px_ = 32;
  std::future<Rectified> pending_;
  std::vector<std::future<Rectified>> abandoned_;
  int shown_image_ = -1;
  bool shown_rectified_ = false;
  std::unique_ptr<widgets::ImageView> left_view_, right_view_;
};

}  // namespace furrow::app
