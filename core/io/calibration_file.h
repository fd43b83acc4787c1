// Calibration files the robot loads: OpenCV FileStorage (YAML/XML/JSON, the names OpenCV's
// samples use), ROS camera_info YAML, Kalibr camchain YAML and Furrow's JSON; all written
// atomically and read back into one format-independent record.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/board/chessboard.h"
#include "core/calib/mono.h"
#include "core/calib/stereo.h"
#include "core/camera/camera_model.h"

namespace furrow::io {

struct CameraRecord {
  std::string name = "camera";     // "camera" (mono), "left" / "right" (stereo)
  camera::Intrinsics intrinsics;
  camera::Intrinsics sigma;        // 1-sigma per field; NaN where unknown (e.g. read from ROS)
  cv::Matx33d rectification = cv::Matx33d::eye();  // ROS rectification_matrix (R1 / R2 for stereo)
  cv::Matx34d projection = cv::Matx34d::zeros();   // ROS projection_matrix; zeros = [K | 0]
};

struct ViewRecord {
  std::string name;
  double pixel_rms = 0;
  bool used = true;
  std::string exclusion;  // why not used
  cv::Vec3d rvec_camera_from_board, t_camera_from_board_m;  // used views (OpenCV extrinsic_parameters)
};

// Everything any of the formats can hold. Fields a format lacks stay at their defaults on import.
struct CalibrationRecord {
  bool stereo = false;
  board::Chessboard board;
  CameraRecord cam0;   // the camera (mono) or the left camera
  CameraRecord cam1;   // right camera (stereo)
  double pixel_rms = 0;             // avg_reprojection_error / rms
  int frames = 0;                   // views (mono) or pairs (stereo) used
  std::vector<ViewRecord> views;    // mono: every input view
  double rejection_threshold_px = 0;
  std::vector<std::string> warnings;
  // Stereo: right_from_left (X_right = R X_left + T) and what follows from it.
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T;
  cv::Vec3d T_sigma_m{NAN, NAN, NAN};
  double baseline_sigma_m = NAN;
  cv::Matx33d E = cv::Matx33d::zeros(), F = cv::Matx33d::zeros();
  calib::Rectification rectification;
};

CalibrationRecord make_record(const calib::MonoResult& result, const board::Chessboard& board);
CalibrationRecord make_record(const calib::StereoResult& result, const board::Chessboard& board);

enum class Format { OpenCv, Ros, Kalibr, Json };
Format format_from_name(const std::string& name);  // opencv | ros | kalibr | json; throws on others
std::string to_string(Format format);

struct WriteReport {
  std::vector<std::filesystem::path> files;  // ROS stereo writes the right camera beside the left
  std::vector<std::string> notes;            // information the format cannot hold (e.g. k3 in Kalibr radtan)
};

// Writes atomically. OpenCv picks YAML, XML or JSON from the extension (.yaml/.yml/.xml/.json).
WriteReport write_calibration(const CalibrationRecord& record, Format format, const std::filesystem::path& path);

// Larger files are refused before they are read (a calibration with thousands of views is < 1 MiB).
inline constexpr std::uint64_t kMaxCalibrationFileBytes = std::uint64_t(64) << 20;

// Reads any of the formats above, recognised by content, and refuses what a robot would trip on
// (check_calibration in core/io/calibration_check.h). Throws furrow::Error naming the file.
CalibrationRecord read_calibration(const std::filesystem::path& path);

// The same from the file's bytes; `source` names the file in messages (fuzz targets call this).
CalibrationRecord decode_calibration(const std::string& text, const std::string& source);

// The path ROS stereo export uses for the right camera: "<stem>_right<ext>".
std::filesystem::path ros_right_path(const std::filesystem::path& left_path);

}  // namespace furrow::io
