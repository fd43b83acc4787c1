// ROS camera_info YAML, the layout camera_calibration_parsers reads and writes
// (image_width, camera_name, camera_matrix, distortion_model, ..., projection_matrix).
#include <yaml-cpp/yaml.h>

#include "core/io/calibration_formats.h"
#include "core/util/error.h"

namespace furrow::io::detail {
namespace {

void matrix(YAML::Emitter& e, const std::string& key, int rows, int cols, const double* data) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rows" << YAML::Value << rows << YAML::Key << "cols" << YAML::Value << cols;
  e << YAML::Key << "data" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < rows * cols; ++i) e << data[i];
  e << YAML::EndSeq << YAML::EndMap;
}

std::vector<double> data_of(const YAML::Node& node, const std::string& key, size_t at_least, const std::string& source) {
  require(node[key].IsDefined() && node[key]["data"].IsDefined(), "'" + source + "' has no " + key + ".data");
  std::vector<double> v = node[key]["data"].as<std::vector<double>>();
  require(v.size() >= at_least, "'" + source + "': " + key + " holds " + std::to_string(v.size()) + " numbers, expected " +
                                    std::to_string(at_least));
  return v;
}

}  // namespace

std::string write_ros(const CalibrationRecord& r, int camera) {
  const CameraRecord& c = camera == 0 ? r.cam0 : r.cam1;
  const camera::Intrinsics& in = c.intrinsics;
  const bool fisheye = in.model == camera::Model::Fisheye;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "image_width" << YAML::Value << in.width;
  e << YAML::Key << "image_height" << YAML::Value << in.height;
  e << YAML::Key << "camera_name" << YAML::Value << c.name;
  const double K[9] = {in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1};
  matrix(e, "camera_matrix", 3, 3, K);
  e << YAML::Key << "distortion_model" << YAML::Value << (fisheye ? "equidistant" : "plumb_bob");
  matrix(e, "distortion_coefficients", 1, fisheye ? 4 : 5, in.dist.data());
  matrix(e, "rectification_matrix", 3, 3, c.rectification.val);
  const cv::Matx34d P = projection_or_default(c);
  matrix(e, "projection_matrix", 3, 4, P.val);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

CalibrationRecord read_ros(const std::string& text, const std::string& source) {
  const YAML::Node n = YAML::Load(text);
  CalibrationRecord r;
  CameraRecord& c = r.cam0;
  c.name = n["camera_name"] ? n["camera_name"].as<std::string>() : "camera";
  const std::string model = n["distortion_model"] ? n["distortion_model"].as<std::string>() : "plumb_bob";
  require(model == "plumb_bob" || model == "equidistant" || model == "rational_polynomial",
          "'" + source + "': distortion_model '" + model + "' is not plumb_bob or equidistant");
  camera::Intrinsics& in = c.intrinsics;
  in.model = model == "equidistant" ? camera::Model::Fisheye : camera::Model::Pinhole;
  in.width = n["image_width"].as<int>();
  in.height = n["image_height"].as<int>();
  const std::vector<double> K = data_of(n, "camera_matrix", 9, source);
  in.fx = K[0], in.fy = K[4], in.cx = K[2], in.cy = K[5];
  const std::vector<double> D = n["distortion_coefficients"] ? n["distortion_coefficients"]["data"].as<std::vector<double>>()
                                                             : std::vector<double>{};
  for (size_t i = 0; i < D.size() && i < (in.model == camera::Model::Fisheye ? 4u : 5u); ++i) in.dist[i] = D[i];
  if (n["rectification_matrix"]) c.rectification = cv::Matx33d(data_of(n, "rectification_matrix", 9, source).data());
  if (n["projection_matrix"]) c.projection = cv::Matx34d(data_of(n, "projection_matrix", 12, source).data());
  c.sigma = nan_sigma(in);
  return r;
}

}  // namespace furrow::io::detail
