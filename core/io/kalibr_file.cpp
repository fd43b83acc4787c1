// Kalibr camchain YAML: cam0 / cam1 with camera_model, intrinsics [fu fv pu pv],
// distortion_model radtan | equidistant, distortion_coeffs, resolution, and cam1's
// T_cn_cnm1 (cam1_from_cam0 = right_from_left, 4x4).
#include <algorithm>
#include <cmath>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "core/io/calibration_formats.h"
#include "core/io/yaml_fields.h"
#include "core/util/error.h"

namespace furrow::io::detail {
namespace {

void camera_entries(YAML::Emitter& e, const CameraRecord& c, const std::string& topic, std::vector<std::string>& notes) {
  const camera::Intrinsics& in = c.intrinsics;
  const bool fisheye = in.model == camera::Model::Fisheye;
  e << YAML::Key << "camera_model" << YAML::Value << "pinhole";
  e << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << in.fx << in.fy << in.cx << in.cy << YAML::EndSeq;
  e << YAML::Key << "distortion_model" << YAML::Value << (fisheye ? "equidistant" : "radtan");
  e << YAML::Key << "distortion_coeffs" << YAML::Value << YAML::Flow << YAML::BeginSeq << in.dist[0] << in.dist[1] << in.dist[2]
    << in.dist[3] << YAML::EndSeq;
  e << YAML::Key << "resolution" << YAML::Value << YAML::Flow << YAML::BeginSeq << in.width << in.height << YAML::EndSeq;
  e << YAML::Key << "rostopic" << YAML::Value << topic;
  if (!fisheye && in.dist[4] != 0)
    notes.push_back("Kalibr radtan has no k3: " + c.name + " k3 = " + std::to_string(in.dist[4]) +
                    " was dropped (the exported model differs from the calibrated one)");
}

camera::Intrinsics camera_from(const YamlField& cam) {
  camera::Intrinsics in;
  const std::optional<YamlField> model_field = cam.find("camera_model");
  const std::string model = model_field ? model_field->str() : "pinhole";
  if (model != "pinhole") model_field->fail("is '" + model + "': Furrow reads Kalibr's pinhole camera model");
  const std::optional<YamlField> dm_field = cam.find("distortion_model");
  const std::string dm = dm_field ? dm_field->str() : "radtan";
  // Kalibr's models: radtan k1 k2 p1 p2, equidistant k1 k2 k3 k4, none.
  size_t count = 0;
  if (dm == "radtan" || dm == "equidistant")
    count = 4;
  else if (dm != "none")
    dm_field->fail("is '" + dm + "': Furrow reads radtan, equidistant and none");
  in.model = dm == "equidistant" ? camera::Model::Fisheye : camera::Model::Pinhole;
  const YamlField k_field = cam["intrinsics"];
  const std::vector<double> k = k_field.numbers(16);
  if (k.size() != 4) k_field.fail("must be [fu, fv, pu, pv], found " + std::to_string(k.size()) + " numbers");
  in.fx = k[0], in.fy = k[1], in.cx = k[2], in.cy = k[3];
  const std::optional<YamlField> d_field = cam.find("distortion_coeffs");
  const std::vector<double> d = d_field ? d_field->numbers(16) : std::vector<double>{};
  if (d.size() != count) {
    const std::string msg = "holds " + std::to_string(d.size()) + " coefficients; distortion_model " + dm + " has " + std::to_string(count);
    if (d_field) d_field->fail(msg);
    cam.fail("has no distortion_coeffs; distortion_model " + dm + " needs " + std::to_string(count));
  }
  std::copy(d.begin(), d.end(), in.dist.begin());
  const YamlField res_field = cam["resolution"];
  const std::vector<YamlField> res = res_field.items(2);
  if (res.size() != 2) res_field.fail("must be [width, height]");
  in.width = static_cast<int>(res[0].integer(-(1LL << 31), (1LL << 31) - 1));
  in.height = static_cast<int>(res[1].integer(-(1LL << 31), (1LL << 31) - 1));
  return in;
}

}  // namespace

std::string write_kalibr(const CalibrationRecord& r, std::vector<std::string>& notes) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "cam0" << YAML::Value << YAML::BeginMap;
  camera_entries(e, r.cam0, "/cam0/image_raw", notes);
  e << YAML::EndMap;
  if (r.stereo) {
    e << YAML::Key << "cam1" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "T_cn_cnm1" << YAML::Value << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i)
      e << YAML::Flow << YAML::BeginSeq << r.R(i, 0) << r.R(i, 1) << r.R(i, 2) << r.T[i] << YAML::EndSeq;
    e << YAML::Flow << YAML::BeginSeq << 0.0 << 0.0 << 0.0 << 1.0 << YAML::EndSeq;
    e << YAML::EndSeq;
    camera_entries(e, r.cam1, "/cam1/image_raw", notes);
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

CalibrationRecord read_kalibr(const std::string& text, const std::string& source) {
  const YamlField doc(parse_yaml_text(text, source), source);
  CalibrationRecord r;
  r.cam0.name = "cam0";
  r.cam0.intrinsics = camera_from(doc["cam0"]);
  r.cam0.sigma = nan_sigma(r.cam0.intrinsics);
  if (const std::optional<YamlField> cam1 = doc.find("cam1")) {
    r.stereo = true;
    r.cam0.name = "left";
    r.cam1.name = "right";
    r.cam1.intrinsics = camera_from(*cam1);
    r.cam1.sigma = nan_sigma(r.cam1.intrinsics);
    if (r.cam1.intrinsics.model != r.cam0.intrinsics.model)
      (*cam1)["distortion_model"].fail("differs from cam0's: Furrow's stereo calibration has one model for both cameras");
    // T_cn_cnm1: 4x4, the last row 0 0 0 1.
    const YamlField t = (*cam1)["T_cn_cnm1"];
    const std::vector<YamlField> rows = t.items(4);
    if (rows.size() != 4) t.fail("must be a 4x4 matrix (4 rows of 4 numbers)");
    for (int i = 0; i < 4; ++i) {
      const std::vector<double> row = rows[static_cast<size_t>(i)].numbers(4);
      if (row.size() != 4) rows[static_cast<size_t>(i)].fail("must hold 4 numbers");
      if (i == 3) {
        if (row[0] != 0 || row[1] != 0 || row[2] != 0 || row[3] != 1) rows[3].fail("must be [0, 0, 0, 1]");
        continue;
      }
      for (int j = 0; j < 3; ++j) r.R(i, j) = row[static_cast<size_t>(j)];
      r.T[i] = row[3];
    }
  }
  return r;
}

}  // namespace furrow::io::detail
