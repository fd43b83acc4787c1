// Shared pieces of the calibration panels (see calibration_common.h).
#include "app/panels/calibration_common.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <filesystem>

#include <imgui_stdlib.h>

#include <opencv2/calib3d.hpp>

#include "app/shell/help_button.h"
#include "app/shell/icons.h"
#include "core/util/error.h"
#include "widgets/viewport3d.h"

#include "core/io/calibration_file.h"

namespace furrow::app {

namespace fs = std::filesystem;

namespace {

bool starts_with_any(std::string name, std::initializer_list<const char*> prefixes) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

std::string slug(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
  return s.empty() ? std::string("calibration") : s;
}

}  // namespace

float ui_scale() { return ImGui::GetFontSize() / 15.0f; }

std::string file_label(const std::string& path) { return fs::path(path).filename().string(); }

bool looks_like_calibration_set(const io::Dataset& d) {
  if (d.kind != io::DatasetKind::ImageSet && d.kind != io::DatasetKind::StereoPairs) return false;
  if (d.files.empty()) return false;
  if (d.meta.contains("board")) return true;
  const std::string first = file_label(d.files.front());
  if (d.kind == io::DatasetKind::StereoPairs) return starts_with_any(first, {"left", "right", "l_", "cam0"});
  return starts_with_any(first, {"left", "right", "calib", "chess", "board", "checker"});
}

CalibrationSettings settings_from_meta(const nlohmann::json& meta) {
  CalibrationSettings s;
  if (meta.contains("board") && meta["board"].is_string()) s.board_text = meta["board"].get<std::string>();
  if (meta.contains("square_size_m") && meta["square_size_m"].is_number()) s.square_size_m = meta["square_size_m"].get<double>();
  if (meta.contains("model") && meta["model"].is_string()) s.model = meta["model"].get<std::string>() == "fisheye" ? 1 : 0;
  if (meta.contains("board_margin_m") && meta["board_margin_m"].is_number()) s.board_margin_m = meta["board_margin_m"].get<double>();
  return s;
}

board::Chessboard board_of(const CalibrationSettings& s) { return board::parse_chessboard(s.board_text, s.square_size_m); }

calib::MonoOptions mono_options_of(const CalibrationSettings& s) {
  calib::MonoOptions o;
  o.model = s.model == 1 ? camera::Model::Fisheye : camera::Model::Pinhole;
  o.estimate_k3 = s.estimate_k3;
  o.robust_loss_px = s.robust_loss_px;
  o.reject_outlier_views = s.reject_outliers;
  o.min_rejection_px = s.min_rejection_px;
  return o;
}

void section_title(const char* icon, const char* text) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::Text("%s  %s", icon, text);
  ImGui::PopStyleColor();
  ImGui::Separator();
}

void item_tooltip(const char* text) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
  ImGui::TextUnformatted(text);
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

void mono_text(const char* fmt, ...) {
  ImFont* mono = ImGui::GetIO().Fonts->Fonts.Size > 1 ? ImGui::GetIO().Fonts->Fonts[1] : nullptr;
  if (mono) ImGui::PushFont(mono);
  va_list args;
  va_start(args, fmt);
  ImGui::TextV(fmt, args);
  va_end(args);
  if (mono) ImGui::PopFont();
}

void row_label(const char* label, float label_w) {
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label);
  ImGui::SameLine(label_w);
  ImGui::SetNextItemWidth(-1);
}

SettingsChange draw_settings_editor(CalibrationSettings& s) {
  // Text fields and sliders apply when released (one job per edit, not one per keystroke);
  // combos and checkboxes apply at once. A change made while a job runs waits for it.
  SettingsChange change;
  const float label_w = 92 * ui_scale();
  row_label("Board", label_w);
  ImGui::InputText("##board", &s.board_text);
  if (ImGui::IsItemDeactivatedAfterEdit()) change.board = true;
  item_tooltip("Inner corners of the chessboard as COLSxROWS (a board of 10x7 squares has 9x6 inner corners). "
               "Detection runs again when you leave the field. If images are reported as 'wrong size', the reason "
               "says which size was seen.");
  row_label("Square", label_w);
  double square_mm = s.square_size_m * 1000.0;
  if (ImGui::InputDouble("##square", &square_mm, 0.0, 0.0, "%.2f mm")) s.square_size_m = std::clamp(square_mm, 0.1, 1000.0) / 1000.0;
  if (ImGui::IsItemDeactivatedAfterEdit()) change.solver = true;
  item_tooltip("Edge length of one printed square in millimetres, measured on the board with a calliper. Scales every "
               "translation (board poses, stereo baseline) but not the intrinsics.");
  row_label("Model", label_w);
  const char* models[] = {"pinhole (radial-tangential)", "fisheye (equidistant)"};
  if (ImGui::Combo("##model", &s.model, models, 2)) change.solver = true;
  item_tooltip("Pinhole with k1 k2 p1 p2 [k3] suits lenses up to about 100 deg field of view; "
               "fisheye (Kannala-Brandt k1..k4, OpenCV's cv::fisheye) suits wide-angle lenses.");
  ImGui::BeginDisabled(s.model != 0);
  row_label("k3", label_w);
  if (ImGui::Checkbox("estimate k3##k3", &s.estimate_k3)) change.solver = true;
  ImGui::EndDisabled();
  item_tooltip("Third radial coefficient (pinhole only). On narrow lenses it is often poorly observed (its sigma larger "
               "than its value); turn it off then. OpenCV's sample estimates it.");
  row_label("Robust loss", label_w);
  float loss = static_cast<float>(s.robust_loss_px);
  if (ImGui::SliderFloat("##loss", &loss, 0.0f, 5.0f, loss < 0.05f ? "off" : "Huber %.2f px")) s.robust_loss_px = loss < 0.05f ? 0.0 : loss;
  if (ImGui::IsItemDeactivatedAfterEdit()) change.solver = true;
  item_tooltip("Huber loss scale for the Ceres refinement: residuals above it count linearly, so a few bad corners "
               "pull less. Off (far left) = plain least squares, comparable with OpenCV's RMS.");
  row_label("Outliers", label_w);
  if (ImGui::Checkbox("reject automatically##rej", &s.reject_outliers)) change.solver = true;
  item_tooltip("Leave out views whose RMS exceeds median + 5 MAD of the others (never below the floor); "
               "the threshold is drawn on the per-view chart. You can still toggle each view by hand.");
  ImGui::BeginDisabled(!s.reject_outliers);
  row_label("Floor", label_w);
  float floor_px = static_cast<float>(s.min_rejection_px);
  if (ImGui::SliderFloat("##floor", &floor_px, 0.2f, 5.0f, "%.2f px")) s.min_rejection_px = floor_px;
  if (ImGui::IsItemDeactivatedAfterEdit()) change.solver = true;
  ImGui::EndDisabled();
  item_tooltip("A view is never rejected automatically below this RMS: sub-pixel views are usable even when the "
               "others are better.");
  return change;
}

StatusLook status_look(board::DetectionStatus status) {
  switch (status) {
    case board::DetectionStatus::Found: return {ICON_CHECK, IM_COL32(110, 200, 90, 255)};
    case board::DetectionStatus::NotFound: return {ICON_TIMES, IM_COL32(230, 90, 80, 255)};
    case board::DetectionStatus::WrongSize: return {ICON_EXCHANGE, IM_COL32(240, 160, 60, 255)};
    case board::DetectionStatus::PartlyOutside: return {CAL_ICON_EXPAND, IM_COL32(240, 160, 60, 255)};
    case board::DetectionStatus::TooBlurred: return {CAL_ICON_EYE_SLASH, IM_COL32(240, 160, 60, 255)};
  }
  return {ICON_QUESTION, IM_COL32(160, 160, 160, 255)};
}
StatusLook rejected_look() { return {CAL_ICON_BAN, IM_COL32(230, 90, 80, 255)}; }
StatusLook excluded_look() { return {CAL_ICON_SQUARE_O, IM_COL32(150, 150, 150, 255)}; }
StatusLook flagged_look() { return {ICON_WARNING, IM_COL32(240, 200, 60, 255)}; }

namespace {

// Why a parameter is poorly observed, or empty.
std::string parameter_warning(const calib::Parameter& p, cv::Size size) {
  if (!std::isfinite(p.sigma)) return "no uncertainty: the views do not constrain " + p.name;
  if (p.name == "fx" || p.name == "fy") {
    if (p.sigma > 0.005 * std::abs(p.value))
      return p.name + " is poorly determined (sigma above 0.5 %): add boards tilted 30-45 deg at several distances";
  } else if (p.name == "cx" || p.name == "cy") {
    const double dim = p.name == "cx" ? size.width : size.height;
    if (dim > 0 && p.sigma > 0.01 * dim)
      return p.name + " is poorly determined (sigma above 1 % of the image): tilt the board about both axes";
  } else if (p.sigma > std::abs(p.value)) {
    return p.name + " is not distinguishable from zero (sigma larger than the value): fix it (e.g. turn k3 off) or "
                    "capture boards near the image corners";
  }
  return {};
}

const char* unit_of(const std::string& name) {
  return name == "fx" || name == "fy" || name == "cx" || name == "cy" ? "px" : "";
}

}  // namespace

void draw_parameter_table(const char* id, const std::vector<calib::Parameter>& parameters, cv::Size image_size) {
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_SizingFixedFit;
  if (!ImGui::BeginTable(id, 4, flags)) return;
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 30 * ui_scale());
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("1 sigma", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 58 * ui_scale());  // the % or a warning and its "?"
  ImGui::TableHeadersRow();
  for (const calib::Parameter& p : parameters) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(p.name.c_str());
    const bool pixel = *unit_of(p.name) != '\0';
    ImGui::TableNextColumn();
    if (pixel)
      mono_text("%9.2f", p.value);
    else
      mono_text("%+9.5f", p.value);
    ImGui::TableNextColumn();
    if (!std::isfinite(p.sigma))
      mono_text("  ± n/a");
    else if (pixel)
      mono_text("± %.2f %s", p.sigma, unit_of(p.name));
    else
      mono_text("± %.5f", p.sigma);
    ImGui::TableNextColumn();
    const std::string warning = parameter_warning(p, image_size);
    if (!warning.empty()) {
      ImGui::TextColored(ImVec4(0.95f, 0.78f, 0.25f, 1), ICON_WARNING);
      item_tooltip(warning.c_str());
      ImGui::PushID(p.name.c_str());
      help_button(warning);
      ImGui::PopID();
    } else if (std::isfinite(p.sigma) && p.value != 0) {
      // Relative uncertainty, as a quick read of how well the parameter is observed.
      const double rel = 100.0 * p.sigma / std::abs(p.value);
      ImGui::TextDisabled(rel < 10 ? "%.1f%%" : "%.0f%%", rel);
      item_tooltip("relative 1-sigma uncertainty of this parameter");
    }
  }
  ImGui::EndTable();
}

std::vector<calib::Parameter> parameters_of(const camera::Intrinsics& v, const camera::Intrinsics& s, bool estimate_k3) {
  std::vector<calib::Parameter> out = {{"fx", v.fx, s.fx}, {"fy", v.fy, s.fy}, {"cx", v.cx, s.cx}, {"cy", v.cy, s.cy}};
  if (v.model == camera::Model::Fisheye) {
    const char* names[] = {"k1", "k2", "k3", "k4"};
    for (size_t i = 0; i < 4; ++i) out.push_back({names[i], v.dist[i], s.dist[i]});
  } else {
    const char* names[] = {"k1", "k2", "p1", "p2", "k3"};
    for (size_t i = 0; i < (estimate_k3 ? 5u : 4u); ++i) out.push_back({names[i], v.dist[i], s.dist[i]});
  }
  return out;
}

std::string without_folders(const std::string& text) {
  // Core messages quote view names, which are full paths: 'a/b/left02.jpg' -> 'left02.jpg'.
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    const size_t open = text.find('\'', i);
    if (open == std::string::npos) break;
    const size_t close = text.find('\'', open + 1);
    if (close == std::string::npos) break;
    const std::string quoted = text.substr(open + 1, close - open - 1);
    out += text.substr(i, open - i) + "'" + (quoted.find('/') != std::string::npos ? file_label(quoted) : quoted) + "'";
    i = close + 1;
  }
  return out + text.substr(std::min(i, text.size()));
}

void draw_bullets(const std::vector<std::string>& lines, const char* icon, ImU32 colour) {
  ImGui::PushTextWrapPos(0.0f);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string l = without_folders(lines[i]);
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    ImGui::TextUnformatted(icon);
    ImGui::PopStyleColor();
    ImGui::PushID(static_cast<int>(i));
    help_button(lines[i]);  // "?" to the guide's paragraph, when the line is a known warning
    ImGui::PopID();
    ImGui::SameLine();
    ImGui::TextWrapped("%s", l.c_str());
  }
  ImGui::PopTextWrapPos();
}

cv::Matx44d pose_matrix(const cv::Vec3d& rvec, const cv::Vec3d& t) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  cv::Matx44d m = cv::Matx44d::eye();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = R(i, j);
    m(i, 3) = t[i];
  }
  return m;
}

void fill_pose_viewport(widgets::Viewport3D& viewport, const PoseScene& scene, bool reset_camera) {
  viewport.clear();
  std::vector<double> depths;
  for (const cv::Matx44d& m : scene.camera_from_board) depths.push_back(std::abs(m(2, 3)));
  std::sort(depths.begin(), depths.end());
  const double depth = depths.empty() ? 0.5 : std::max(0.05, depths[depths.size() / 2]);
  for (size_t i = 0; i < scene.camera_from_board.size(); ++i) {
    const bool used = i < scene.used.size() ? scene.used[i] : true;
    const bool selected = static_cast<int>(i) == scene.selected;
    const cv::Vec3f colour = selected ? cv::Vec3f(1.0f, 0.8f, 0.25f) : used ? cv::Vec3f(0.35f, 0.65f, 1.0f) : cv::Vec3f(0.5f, 0.5f, 0.5f);
    viewport.add_board(scene.camera_from_board[i], scene.board_width_m, scene.board_height_m, colour,
                       selected ? 0.7 : used ? 0.35 : 0.15);
  }
  for (size_t c = 0; c < scene.world_from_cameras.size(); ++c) {
    const cv::Vec3f colour = c == 0 ? cv::Vec3f(1.0f, 0.75f, 0.2f) : cv::Vec3f(0.9f, 0.4f, 0.9f);
    viewport.add_frustum(scene.world_from_cameras[c], scene.hfov_deg, scene.aspect, depth * 0.35, colour);
    viewport.add_axes(scene.world_from_cameras[c], depth * 0.15);
  }
  if (reset_camera) {
    // From behind and above the camera (OpenCV frame: y down, z forward), looking at the boards.
    widgets::ViewportCamera cam;
    cam.position = {-0.9 * depth, -1.1 * depth, -1.2 * depth};
    cam.focal_point = {0, 0, 0.6 * depth};
    cam.view_up = {0, -1, 0};
    viewport.set_camera(cam);
    viewport.reset_camera();
  }
}

const char* export_format_label(ExportFormat f) {
  switch (f) {
    case ExportFormat::OpenCv: return "OpenCV YAML";
    case ExportFormat::Ros: return "ROS camera_info";
    case ExportFormat::Kalibr: return "Kalibr";
    case ExportFormat::Json: return "JSON";
  }
  return "?";
}

bool exports_available() { return true; }

namespace {

io::Format io_format(ExportFormat f) {
  switch (f) {
    case ExportFormat::OpenCv: return io::Format::OpenCv;
    case ExportFormat::Ros: return io::Format::Ros;
    case ExportFormat::Kalibr: return io::Format::Kalibr;
    case ExportFormat::Json: return io::Format::Json;
  }
  return io::Format::Json;
}

std::string export_file_name(const std::string& dataset, ExportFormat f) {
  const std::string base = slug(dataset);
  switch (f) {
    case ExportFormat::OpenCv: return base + "_opencv.yaml";
    case ExportFormat::Ros: return base + "_camera_info.yaml";
    case ExportFormat::Kalibr: return base + "_kalibr_camchain.yaml";
    case ExportFormat::Json: return base + "_calibration.json";
  }
  return base + ".json";
}

const char* format_key(ExportFormat f) {
  switch (f) {
    case ExportFormat::OpenCv: return "opencv";
    case ExportFormat::Ros: return "ros";
    case ExportFormat::Kalibr: return "kalibr";
    case ExportFormat::Json: return "json";
  }
  return "json";
}

// Shared by mono and stereo: `write` runs on the worker and returns the files written.
using Writer = std::function<std::vector<fs::path>(const fs::path& out)>;

void submit_export(AppContext& context, const std::string& dataset_name, ExportFormat format, io::ResultKind kind,
                   nlohmann::json summary, Writer write) {
  const fs::path out = context.workspace.root() / export_file_name(dataset_name, format);
  const std::string result_name = dataset_name + (kind == io::ResultKind::StereoCalibration ? " stereo" : "") + " (" +
                                  export_format_label(format) + ")";
  const int generation = context.workspace_generation;
  summary["format"] = format_key(format);
  AppContext* ctx = &context;  // the context outlives every job (the Shell owns both)
  context.jobs.submit("Export " + std::string(export_format_label(format)),
                      [out, write, summary, result_name, kind, generation, ctx](const Progress& progress) -> JobRunner::UiContinuation {
                        progress.report(0.1, "writing " + out.filename().string());
                        fs::create_directories(out.parent_path());
                        const std::vector<fs::path> files = write(out);
                        return [files, summary, result_name, kind, generation, ctx] {
                          if (ctx->workspace_generation != generation || files.empty()) return;
                          io::ResultItem item;
                          item.name = result_name;
                          item.kind = kind;
                          item.file = ctx->workspace.relative(files.front());
                          item.summary = summary;
                          ctx->workspace.add_result(item);
                          ctx->workspace.mark_dirty();
                          std::string list;
                          for (const fs::path& f : files) list += (list.empty() ? "" : ", ") + f.string();
                          ctx->log.info("exported " + list);
                        };
                      });
}

}  // namespace

void submit_mono_export(AppContext& context, std::shared_ptr<const calib::MonoResult> result, const board::Chessboard& board,
                        const std::string& dataset_name, ExportFormat format) {
  nlohmann::json summary = {{"rms_px", result->pixel_rms},     {"fx", result->intrinsics.fx}, {"fy", result->intrinsics.fy},
                            {"cx", result->intrinsics.cx},     {"cy", result->intrinsics.cy}, {"views", result->views_used},
                            {"model", camera::to_string(result->intrinsics.model)}};
  submit_export(context, dataset_name, format, io::ResultKind::Calibration, summary,
                [result, board, format](const fs::path& out) {
                  const io::WriteReport report = io::write_calibration(io::make_record(*result, board), io_format(format), out);
                  return report.files.empty() ? std::vector<fs::path>{out} : report.files;
                });
}

void submit_stereo_export(AppContext& context, std::shared_ptr<const calib::StereoResult> result, const board::Chessboard& board,
                          const std::string& dataset_name, ExportFormat format) {
  nlohmann::json summary = {{"rms_px", result->pixel_rms},
                            {"baseline_mm", result->baseline_m * 1000.0},
                            {"rotation_deg", result->rotation_deg},
                            {"pairs", result->pairs_used},
                            {"fx_left", result->left_intrinsics.fx},
                            {"fx_right", result->right_intrinsics.fx}};
  submit_export(context, dataset_name, format, io::ResultKind::StereoCalibration, summary,
                [result, board, format](const fs::path& out) {
                  const io::WriteReport report = io::write_calibration(io::make_record(*result, board), io_format(format), out);
                  return report.files.empty() ? std::vector<fs::path>{out} : report.files;
                });
}

void draw_export_buttons(bool enabled, const std::function<void(ExportFormat)>& on_export) {
  const bool available = exports_available();
  ImGui::BeginDisabled(!enabled || !available);
  bool first = true;
  for (ExportFormat f : {ExportFormat::OpenCv, ExportFormat::Ros, ExportFormat::Kalibr, ExportFormat::Json}) {
    if (!first) ImGui::SameLine();
    const char* short_names[] = {"OpenCV", "ROS", "Kalibr", "JSON"};
    const std::string label = std::string(first ? CAL_ICON_DOWNLOAD "  " : "") + short_names[static_cast<int>(f)];
    first = false;
    if (ImGui::Button(label.c_str())) on_export(f);
    ImGui::EndDisabled();
    item_tooltip(!available ? "Export needs core/io/calibration_file.h (not in this build)."
                 : !enabled ? "Calibrate first."
                 : f == ExportFormat::OpenCv ? "OpenCV FileStorage YAML with the names OpenCV's samples use "
                                               "(camera_matrix, distortion_coefficients, per-view errors, sigmas), "
                                               "written atomically into the workspace folder."
                 : f == ExportFormat::Ros    ? "ROS camera_info YAML as camera_calibration_parsers reads it (stereo: "
                                               "a second file for the right camera)."
                 : f == ExportFormat::Kalibr ? "Kalibr camchain YAML (pinhole-radtan or pinhole-equi)."
                                             : "Furrow's JSON with everything, including sigmas and per-view results.");
    ImGui::BeginDisabled(!enabled || !available);
  }
  ImGui::EndDisabled();
}

}  // namespace furrow::app
