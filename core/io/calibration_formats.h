// Per-format writers and readers behind core/io/calibration_file.h (internal).
#pragma once
#include <string>

#include "core/io/calibration_file.h"

namespace furrow::io::detail {

std::string write_opencv(const CalibrationRecord& r, const std::string& extension);  // ".yaml" ".xml" ".json"
CalibrationRecord read_opencv(const std::string& text, const std::string& extension, const std::string& source);

std::string write_ros(const CalibrationRecord& r, int camera);  // camera 0 or 1
CalibrationRecord read_ros(const std::string& text, const std::string& source);

std::string write_kalibr(const CalibrationRecord& r, std::vector<std::string>& notes);
CalibrationRecord read_kalibr(const std::string& text, const std::string& source);

std::string write_json(const CalibrationRecord& r);
CalibrationRecord read_json(const std::string& text, const std::string& source);

// [K | 0] when the record holds no projection.
cv::Matx34d projection_or_default(const CameraRecord& c);
camera::Intrinsics nan_sigma(const camera::Intrinsics& like);

}  // namespace furrow::io::detail
