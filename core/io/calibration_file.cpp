// Format dispatch, records from solver results, atomic writes and content-based import.
#include "core/io/calibration_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <new>

#include "core/io/atomic_file.h"
#include "core/io/calibration_check.h"
#include "core/io/calibration_formats.h"
#include "core/util/error.h"

namespace furrow::io {

namespace detail {

cv::Matx34d projection_or_default(const CameraRecord& c) {
  if (cv::norm(c.projection) > 0) return c.projection;
  const camera::Intrinsics& in = c.intrinsics;
  return cv::Matx34d(in.fx, 0, in.cx, 0, 0, in.fy, in.cy, 0, 0, 0, 1, 0);
}

camera::Intrinsics nan_sigma(const camera::Intrinsics& like) {
  camera::Intrinsics s = like;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  s.fx = s.fy = s.cx = s.cy = nan;
  s.dist.fill(nan);
  return s;
}

}  // namespace detail

namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

CalibrationRecord make_record(const calib::MonoResult& r, const board::Chessboard& board) {
  CalibrationRecord rec;
  rec.board = board;
  rec.cam0.name = "camera";
  rec.cam0.intrinsics = r.intrinsics;
  rec.cam0.sigma = r.intrinsics_sigma;
  rec.pixel_rms = r.pixel_rms;
  rec.frames = r.views_used;
  rec.rejection_threshold_px = r.rejection_threshold_px;
  rec.warnings = r.warnings;
  for (const calib::ViewResult& v : r.views)
    rec.views.push_back({v.name, v.pixel_rms, v.used, v.exclusion, v.rvec_camera_from_board, v.t_camera_from_board_m});
  return rec;
}

CalibrationRecord make_record(const calib::StereoResult& r, const board::Chessboard& board) {
  CalibrationRecord rec;
  rec.stereo = true;
  rec.board = board;
  rec.cam0.name = "left";
  rec.cam0.intrinsics = r.left_intrinsics;
  rec.cam0.sigma = r.left_sigma;
  rec.cam0.rectification = r.rectification.R1;
  rec.cam0.projection = r.rectification.P1;
  rec.cam1.name = "right";
  rec.cam1.intrinsics = r.right_intrinsics;
  rec.cam1.sigma = r.right_sigma;
  rec.cam1.rectification = r.rectification.R2;
  rec.cam1.projection = r.rectification.P2;
  rec.pixel_rms = r.pixel_rms;
  rec.frames = r.pairs_used;
  rec.warnings = r.warnings;
  rec.R = r.R;
  rec.T = r.T;
  rec.T_sigma_m = r.T_sigma_m;
  rec.baseline_sigma_m = r.baseline_sigma_m;
  rec.E = r.E;
  rec.F = r.F;
  rec.rectification = r.rectification;
  for (const calib::StereoPairResult& p : r.pairs) rec.views.push_back({p.left_name, p.pixel_rms, p.used, p.exclusion, {}, {}});
  return rec;
}

Format format_from_name(const std::string& name) {
  if (name == "opencv") return Format::OpenCv;
  if (name == "ros") return Format::Ros;
  if (name == "kalibr") return Format::Kalibr;
  if (name == "json") return Format::Json;
  throw Error("unknown format '" + name + "': use opencv, ros, kalibr or json");
}

std::string to_string(Format format) {
  switch (format) {
    case Format::OpenCv: return "opencv";
    case Format::Ros: return "ros";
    case Format::Kalibr: return "kalibr";
    case Format::Json: return "json";
  }
  return "?";
}

std::filesystem::path ros_right_path(const std::filesystem::path& left) {
  return left.parent_path() / (left.stem().string() + "_right" + left.extension().string());
}

WriteReport write_calibration(const CalibrationRecord& record, Format format, const std::filesystem::path& path) {
  WriteReport report;
  switch (format) {
    case Format::OpenCv: {
      const std::string ext = lower_extension(path);
      require(ext == ".yaml" || ext == ".yml" || ext == ".xml" || ext == ".json",
              "cannot tell the OpenCV file type of '" + path.string() + "': end it in .yaml, .yml, .xml or .json");
      write_file_atomic(path, detail::write_opencv(record, ext == ".yml" ? ".yaml" : ext));
      report.files.push_back(path);
      break;
    }
    case Format::Ros:
      write_file_atomic(path, detail::write_ros(record, 0));
      report.files.push_back(path);
      if (record.stereo) {
        write_file_atomic(ros_right_path(path), detail::write_ros(record, 1));
        report.files.push_back(ros_right_path(path));
        report.notes.push_back("ROS camera_info holds one camera: the right camera went to " + ros_right_path(path).string());
      }
      break;
    case Format::Kalibr:
      write_file_atomic(path, detail::write_kalibr(record, report.notes));
      report.files.push_back(path);
      break;
    case Format::Json:
      write_file_atomic(path, detail::write_json(record));
      report.files.push_back(path);
      break;
  }
  return report;
}

CalibrationRecord decode_calibration(const std::string& text, const std::string& source) {
  size_t first = text.find_first_not_of(" \t\r\n");
  require(first != std::string::npos, "calibration file '" + source + "' is empty");
  // Every format is text. OpenCV 4.6's in-memory parser reads past the end on embedded NUL bytes
  // (a SEGV found by fuzzing decode_calibration), so they are refused before any parser sees them.
  require(text.find('\0') == std::string::npos,
          "'" + source + "' holds NUL bytes at offset " + std::to_string(text.find('\0')) + ": not a text calibration file");
  // One document: OpenCV's YAML parser spins on a second %YAML directive (found fuzzing presets).
  require(text.find("%YAML", text.find("%YAML") == first ? first + 1 : 0) == std::string::npos,
          "'" + source + "' holds more than one YAML document: not a calibration file");
  size_t markers = text.rfind("---", 0) == 0 ? 1 : 0;
  for (size_t at = text.find("\n---"); at != std::string::npos; at = text.find("\n---", at + 1)) ++markers;
  require(markers <= 1, "'" + source + "' holds more than one YAML document marker (---): not a calibration file");
  CalibrationRecord r;
  bool known = true;
  try {
    if (text.compare(first, 5, "%YAML") == 0)
      r = detail::read_opencv(text, ".yaml", source);
    else if (text.compare(first, 5, "<?xml") == 0 || text[first] == '<')
      r = detail::read_opencv(text, ".xml", source);
    else if (text[first] == '{' && text.find("\"furrow-calibration\"") != std::string::npos)
      r = detail::read_json(text, source);
    else if (text[first] == '{')
      r = detail::read_opencv(text, ".json", source);
    else if (text.find("cam0:") != std::string::npos)
      r = detail::read_kalibr(text, source);
    else if (text.find("distortion_model") != std::string::npos)
      r = detail::read_ros(text, source);
    else
      known = false;
  } catch (const Error&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw Error("out of memory while reading calibration file '" + source + "' (" + std::to_string(text.size()) + " bytes)");
  } catch (const std::exception& e) {
    throw Error("cannot read calibration file '" + source + "': " + e.what());
  }
  if (!known)
    throw Error("'" + source + "' is not a calibration file Furrow knows (OpenCV YAML/XML/JSON, ROS camera_info, Kalibr camchain, Furrow JSON)");
  check_calibration(r, source);
  return r;
}

CalibrationRecord read_calibration(const std::filesystem::path& path) {
  return decode_calibration(read_file(path, kMaxCalibrationFileBytes), path.string());
}

}  // namespace furrow::io
