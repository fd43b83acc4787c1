// ROS camera_info YAML, the layout camera_calibration_parsers reads and writes
// (image_width, camera_name, camera_matrix, distortion_model, ..., projection_matrix).
#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "core/io/calibration_formats.h"
#include "core/io/yaml_fields.h"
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

// key.data with exactly `count` numbers (and rows x cols agreeing when given).
std::vector<double> data_of(const YamlField& doc, const std::string& key, size_t count) {
  const YamlField m = doc[key];
  const std::vector<double> v = m["data"].numbers(1000);
  if (v.size() != count)
    m["data"].fail("holds " + std::to_string(v.size()) + " numbers, expected " + std::to_string(count));
  if (const auto rows = m.find("rows"), cols = m.find("cols"); rows && cols &&
      static_cast<size_t>(rows->integer(0, 1000) * cols->integer(0, 1000)) != count)
    m.fail("says " + rows->str() + "x" + cols->str() + " but must hold " + std::to_string(count) + " numbers");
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
  const YamlField doc(parse_yaml_text(text, source), source);
  CalibrationRecord r;
  CameraRecord& c = r.cam0;
  if (const auto name = doc.find("camera_name")) c.name = name->str();
  const YamlField model_field = doc["distortion_model"];
  const std::string model = model_field.str();
  camera::Intrinsics& in = c.intrinsics;
  in.width = static_cast<int>(doc["image_width"].integer(-(1LL << 31), (1LL << 31) - 1));
  in.height = static_cast<int>(doc["image_height"].integer(-(1LL << 31), (1LL << 31) - 1));
  const std::vector<double> K = data_of(doc, "camera_matrix", 9);
  in.fx = K[0], in.fy = K[4], in.cx = K[2], in.cy = K[5];
  // camera_info's models: plumb_bob k1 k2 p1 p2 k3, rational_polynomial k1 k2 p1 p2 k3 k4 k5 k6,
  // equidistant k1 k2 k3 k4. Furrow's pinhole model is plumb_bob, so a rational_polynomial file is
  // read only when k4..k6 are 0 (then the two models are the same); otherwise it is refused.
  const YamlField dist = doc["distortion_coefficients"];
  if (model == "plumb_bob") {
    const std::vector<double> D = data_of(doc, "distortion_coefficients", 5);
    std::copy(D.begin(), D.end(), in.dist.begin());
  } else if (model == "rational_polynomial") {
    const std::vector<double> D = data_of(doc, "distortion_coefficients", 8);
    for (size_t i = 5; i < 8; ++i)
      if (D[i] != 0)
        dist["data"].fail("k" + std::to_string(i - 1) + " = " + std::to_string(D[i]) +
                          ": the rational_polynomial terms k4..k6 are not 0 and Furrow's pinhole model (plumb_bob) "
                          "cannot hold them; refusing rather than dropping them");
    std::copy(D.begin(), D.begin() + 5, in.dist.begin());
    r.warnings.push_back("read rational_polynomial with k4 = k5 = k6 = 0 as plumb_bob");
  } else if (model == "equidistant") {
    in.model = camera::Model::Fisheye;
    const std::vector<double> D = data_of(doc, "distortion_coefficients", 4);
    std::copy(D.begin(), D.end(), in.dist.begin());
  } else {
    model_field.fail("is '" + model + "': Furrow reads plumb_bob, rational_polynomial (with k4..k6 = 0) and equidistant");
  }
  if (doc.find("rectification_matrix")) c.rectification = cv::Matx33d(data_of(doc, "rectification_matrix", 9).data());
  if (doc.find("projection_matrix")) c.projection = cv::Matx34d(data_of(doc, "projection_matrix", 12).data());
  c.sigma = nan_sigma(in);
  return r;
}

}  // namespace furrow::io::detail
