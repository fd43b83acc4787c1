// Segmentation panel (issue #5): live tuning of the colour-index segmentation and the
// navigation line on a folder, video or camera — sliders for every parameter, the index
// histogram with a draggable threshold, mask and line overlays (one road, or crop rows and the
// line between them, issue #12), floor deviation, per-stage
// timings, metrics against ground-truth masks, playback, sequence stability, auto-tune and
// preset YAML for the robot. The fast path runs synchronously on every change (it takes a few
// ms a frame); decoding, sequences and tuning run off the UI thread.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset/async_reader.h"
#include "core/dataset/workspace_capture.h"
#include "core/seg/sequence.h"
#include "app/shell/icons.h"
#include "app/shell/panel.h"
#include "core/seg/cross_validation.h"
#include "widgets/image_view.h"
#include "widgets/plots.h"

namespace furrow::app {

// Which navigation line(s) the panel fits and draws.
enum class LineChoice { Triangle, LeastSquares, Hough, All };

// Everything the researcher tunes, with the defaults.
struct SegPanelOptions {
  seg::SegmentOptions segment;      // factor, range handling, threshold, morphology (the preset)
  int preset = 0;                   // index into seg::preset_names(); -1 = free a, b, c weights
  seg::Navigation navigation = seg::Navigation::Aisle;  // set from a synth truth.yaml's scene on open
  LineChoice lines = LineChoice::Triangle;          // Navigation::Aisle: which methods
  seg::RowNavMode row_nav = seg::RowNavMode::Between;  // Navigation::Rows: between two rows or along one
  seg::RowStems row_stems = seg::RowStems::Auto;  // Navigation::Rows: fit to the stems, the leaf mass, or by resolution
  bool curved_rows = false;         // Navigation::Rows: the rows may bend (RowOptions::curved); set from a bent scene
  double camera_height_m = 0.45;    // optical centre above the floor
  double tilt_deg = 8.0;            // optical axis below the horizontal
  bool show_mask = true;            // mask overlay on the image
  float mask_colour[3] = {0.15f, 0.95f, 0.35f};  // overlay colour, RGB 0..1
  float mask_alpha = 0.40f;         // overlay opacity
  bool show_lines = true;           // navigation line(s), boundaries and triangle
  bool show_region = false;         // outline of the largest region
  bool show_index = false;          // show the 8-bit colour index instead of the colour frame
  int max_width_px = 1920;          // frames wider than this are reduced (live preview and Stability)
  double live_budget_ms = 20.0;     // three live frames in a row slower than this halve the preview's
                                    // width (the Stability job, off the UI thread, keeps max_width_px)
  float playback_fps = 10.0f;       // image folders; videos use their own rate
  bool loop = true;                 // playback wraps at the end
};

class SegmentationPanel : public Panel {
 public:
  SegmentationPanel();
  ~SegmentationPanel() override;
  std::string name() const override { return "Segmentation"; }
  const char* icon() const override { return ICON_ROAD; }
  bool can_open(const io::Workspace& workspace, const io::Dataset& d) const override;
  void open_dataset(AppContext& context, size_t dataset_index) override;
  void step(AppContext& context, int delta) override;
  void draw(AppContext& context) override;

  // For tests and scripting: the options, the last analysis and the histogram geometry.
  const SegPanelOptions& options() const { return options_; }
  void set_options(const SegPanelOptions& options);  // re-runs the fast path on the next frame
  const seg::ScaledFrameAnalysis* analysis() const { return analysis_ ? &*analysis_ : nullptr; }
  int current_frame() const { return current_; }                  // frame asked for (slider)
  int shown_frame() const { return frame_ ? frame_->index : -1; }  // frame decoded and analysed
  const widgets::PlotFrame& histogram_frame() const { return histogram_frame_; }
  widgets::ImageView& view() { return *view_; }
  std::optional<size_t> dataset() const { return dataset_; }
  const std::optional<seg::SequenceResult>& sequence() const { return sequence_; }
  const std::optional<seg::RecipeTuneResult>& tune_result() const { return tune_; }
  // The Stability and Auto-tune buttons: start the background jobs.
  void start_sequence_job(AppContext& context);
  void start_tune_job(AppContext& context);
  void show_tab(int index) { tab_request_ = index; }  // 0 Frame, 1 Stability, 2 Auto-tune
  // The Save / Load buttons: presets/<name>.yaml in the workspace plus a Preset result item.
  void set_preset_name(const std::string& name);
  void save_preset(AppContext& context);
  void load_preset(AppContext& context, const std::filesystem::path& path);

 private:
  void open_source(AppContext& context, const dataset::CaptureSpec& spec);
  void request_frame(int index);
  void receive_frames(AppContext& context);
  void recompute(AppContext& context);
  void update_overlays();
  void tick_playback();
  seg::SequenceOptions analysis_options() const;
  std::string settings_key() const;  // what a sequence result was computed with
  void set_factor_preset(int index);

  void draw_viewer(AppContext& context, float width, float height);
  void draw_source_bar(AppContext& context);
  void draw_playback_bar(AppContext& context);
  void draw_measurements(AppContext& context);
  void draw_stability(AppContext& context);
  void draw_autotune(AppContext& context);
  void draw_controls(AppContext& context);
  void draw_histogram();
  void draw_preset_section(AppContext& context);

  std::shared_ptr<int> alive_ = std::make_shared<int>(0);  // jobs' continuations check it
  int generation_ = -1;
  size_t searched_count_ = static_cast<size_t>(-1);  // datasets there were when we last looked for one
  std::optional<size_t> dataset_;
  std::unique_ptr<dataset::AsyncReader> reader_;
  dataset::CaptureSpec spec_;
  int camera_index_ = 0;

  SegPanelOptions options_;
  bool dirty_ = true;                     // options changed: re-run the fast path
  int current_ = 0;                       // frame shown
  int requested_ = -1;                    // frame asked of the reader
  std::optional<dataset::AsyncReader::Result> frame_;
  std::optional<seg::FloorCameraModel> camera_;
  std::optional<seg::ScaledFrameAnalysis> analysis_;
  int live_max_width_px_ = 1920;          // lowered automatically when a frame takes too long
  std::string frame_error_;

  int slow_frames_ = 0;                   // consecutive frames over the live budget
  std::map<std::string, cv::Vec4d> true_lines_;  // simulator truth per file stem (truth.yaml nav_line_px)
  int tab_request_ = -1;
  bool playing_ = false;
  double last_advance_s_ = 0;

  std::unique_ptr<widgets::ImageView> view_;
  widgets::PlotFrame histogram_frame_;
  bool applied_show_mask_ = true;
  bool shown_index_ = false;              // the view holds the index image

  // Sequence stability.
  std::optional<seg::SequenceResult> sequence_;
  int sequence_job_ = 0;
  std::string sequence_settings_;
  // Auto-tune.
  std::optional<seg::RecipeTuneResult> tune_;
  int tune_job_ = 0;
  // Presets.
  char preset_name_[96] = "aisle preset";
  char preset_path_[512] = "";
  std::string preset_message_;
};

}  // namespace furrow::app
