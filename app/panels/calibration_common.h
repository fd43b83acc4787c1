// Pieces shared by the Calibration (mono) and Stereo panels: which datasets look like
// calibration sets, the board/model editor with a tooltip on every parameter, status icons for
// detections, the parameter table with sigmas and warnings, the pose scene for Viewport3D and
// export of a result into the workspace folder as a job.
#pragma once
#include <imgui.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/shell/app_context.h"
#include "core/board/chessboard.h"
#include "core/board/detect.h"
#include "core/calib/mono.h"
#include "core/calib/stereo.h"
#include "core/io/workspace.h"

namespace furrow::widgets {
class Viewport3D;
}

namespace furrow::app {

// Font Awesome 4.7 glyphs the calibration panels need beyond app/shell/icons.h.
#define CAL_ICON_EYE_SLASH "\xef\x81\xb0"   // U+F070 too blurred
#define CAL_ICON_BAN "\xef\x81\x9e"         // U+F05E rejected
#define CAL_ICON_EXPAND "\xef\x81\xa5"      // U+F065 partly outside
#define CAL_ICON_SQUARE_O "\xef\x82\x96"    // U+F096 excluded by hand
#define CAL_ICON_DOWNLOAD "\xef\x80\x99"    // U+F019 export
#define CAL_ICON_REFRESH "\xef\x80\xa1"     // U+F021 re-solve
#define CAL_ICON_STOP "\xef\x81\x8d"        // U+F04D cancel
#define CAL_ICON_COLUMNS "\xef\x83\x9b"     // U+F0DB stereo

// True for image sets and stereo pairs that look like chessboard captures: meta names a board,
// or the file names start with left/right/calib/chess/board. Anything else belongs to Images.
bool looks_like_calibration_set(const io::Dataset& dataset);

// What the technician edits: the board, the model and the solver's choices.
struct CalibrationSettings {
  std::string board_text = "9x6";      // inner corners COLSxROWS
  double square_size_m = 0.025;        // edge of one square
  int model = 0;                       // 0 pinhole (radial-tangential), 1 fisheye (equidistant)
  bool estimate_k3 = true;             // pinhole only
  double robust_loss_px = 0;           // Huber scale, 0 = plain least squares
  bool reject_outliers = true;         // automatic outlier-view rejection
  double min_rejection_px = 1.5;       // never reject below this RMS
  double board_margin_m = 0.05;        // camera-LiDAR only: backing board beyond the outer squares
};

// Reads {"board": "9x6", "square_size_m": 0.025, "board_margin_m": 0.05} from a dataset's meta (defaults otherwise).
CalibrationSettings settings_from_meta(const nlohmann::json& meta);
// The chessboard the settings describe; throws furrow::Error for a bad "COLSxROWS".
board::Chessboard board_of(const CalibrationSettings& settings);
calib::MonoOptions mono_options_of(const CalibrationSettings& settings);

struct SettingsChange {
  bool board = false;   // needs a new detection (board size)
  bool solver = false;  // needs a new solve only (square size, model, loss, rejection)
};
// The editor (board, square, model, k3, robust loss, rejection), every row with a tooltip.
SettingsChange draw_settings_editor(CalibrationSettings& settings);

// Glyph, colour and text of a detection outcome (found / not found / partly outside / blurred / wrong size).
struct StatusLook {
  const char* icon;
  ImU32 colour;
};
StatusLook status_look(board::DetectionStatus status);
StatusLook rejected_look();
StatusLook excluded_look();
StatusLook flagged_look();

// Table of intrinsics "fx 535.92 ± 0.41 px" with a warning icon (and tooltip) where poorly observed.
void draw_parameter_table(const char* id, const std::vector<calib::Parameter>& parameters, cv::Size image_size);
// Parameters (name, value, sigma) of an Intrinsics with its sigma (the same layout), for the stereo joint result.
std::vector<calib::Parameter> parameters_of(const camera::Intrinsics& value, const camera::Intrinsics& sigma,
                                            bool estimate_k3);

// A message with quoted full paths shortened to file names ('…/left02.jpg' -> 'left02.jpg').
std::string without_folders(const std::string& text);
// Wrapped text list with an icon per line (warnings, advice); quoted paths shortened.
void draw_bullets(const std::vector<std::string>& lines, const char* icon, ImU32 colour);
// A greyed section heading with an icon and a separator under it.
void section_title(const char* icon, const char* text);
inline ImVec4 to_vec4(ImU32 c) { return ImGui::ColorConvertU32ToFloat4(c); }
// A tooltip on the last item (wrapped at a readable width).
void item_tooltip(const char* text);
// One labelled row of a settings editor: label on the left, the next control filling the rest.
void row_label(const char* label, float label_w);
// Text in the monospace font (numbers line up).
void mono_text(const char* fmt, ...) IM_FMTARGS(1);

// Poses for the 3-D view, world = the (left) camera frame, metres.
struct PoseScene {
  std::vector<cv::Matx44d> camera_from_board;  // one per board view
  std::vector<bool> used;                      // drawn solid (used) or grey (excluded)
  int selected = -1;                           // highlighted board
  std::vector<cv::Matx44d> world_from_cameras = {cv::Matx44d::eye()};  // one frustum each
  double board_width_m = 0, board_height_m = 0;
  double hfov_deg = 60, aspect = 4.0 / 3.0;
};
cv::Matx44d pose_matrix(const cv::Vec3d& rvec, const cv::Vec3d& t);
// Rebuilds the viewport's scene (boards as rectangles, camera frustums, axes); keeps its camera
// unless `reset_camera`.
void fill_pose_viewport(widgets::Viewport3D& viewport, const PoseScene& scene, bool reset_camera);

// Export of a finished result: writes the chosen format into the workspace folder as a job and
// adds a ResultItem in the continuation. Returns false (and logs why) when exports are unavailable.
enum class ExportFormat { OpenCv, Ros, Kalibr, Json };
const char* export_format_label(ExportFormat format);
bool exports_available();
void submit_mono_export(AppContext& context, std::shared_ptr<const calib::MonoResult> result,
                        const board::Chessboard& board, const std::string& dataset_name, ExportFormat format);
void submit_stereo_export(AppContext& context, std::shared_ptr<const calib::StereoResult> result,
                          const board::Chessboard& board, const std::string& dataset_name, ExportFormat format);
// The four export buttons in one row; calls `on_export` with the format clicked.
void draw_export_buttons(bool enabled, const std::function<void(ExportFormat)>& on_export);

// File name of a path without folders ("left01.jpg").
std::string file_label(const std::string& path);
// The UI scale factor relative to the 15 px base font (sizes in code are given at scale 1).
float ui_scale();

}  // namespace furrow::app
