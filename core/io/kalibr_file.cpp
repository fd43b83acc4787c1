// Kalibr camchain YAML: cam0 / cam1 with camera_model, intrinsics [fu fv pu pv],
// distortion_model radtan | equidistant, distortion_coeffs, resolution, and cam1's
// T_cn_cnm1 (cam1_from_cam0 = right_from_left, 4x4).
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "core/io/calibration_formats.h"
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

camera::Intrinsics camera_from(const YAML::Node& n, const std::string& source) {
  require(n["intrinsics"].IsDefined() && n["resolution"].IsDefined(), "'" + source + "': camera entry needs intrinsics and resolution");
  camera::Intrinsics in;
  const std::string model = n["camera_model"] ? n["camera_model"].as<std::string>() : "pinhole";
  require(model == "pinhole", "'" + source + "': Kalibr camera_model '" + model + "' is not pinhole");
  const std::string dm = n["distortion_model"] ? n["distortion_model"].as<std::string>() : "radtan";
  require(dm == "radtan" || dm == "equidistant" || dm == "none",
          "'" + source + "': Kalibr distortion_model '" + dm + "' is not radtan or equidistant");
  in.model = dm == "equidistant" ? camera::Model::Fisheye : camera::Model::Pinhole;
  const std::vector<double> k = n["intrinsics"].as<std::vector<double>>();
  require(k.size() == 4, "'" + source + "': intrinsics must be [fu, fv, pu, pv]");
  in.fx = k[0], in.fy = k[1], in.cx = k[2], in.cy = k[3];
  if (n["distortion_coeffs"]) {
    const std::vector<double> d = n["distortion_coeffs"].as<std::vector<double>>();
    for (size_t i = 0; i < d.size() && i < 4; ++i) in.dist[i] = d[i];
  }
  const std::vector<int> res = n["resolution"].as<std::vector<int>>();
  require(res.size() == 2, "'" + source + "': resolution must be [width, height]");
  in.width = res[0];
  in.height = res[1];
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
  const YAML::Node n = YAML::Load(text);
  require(n["cam0"].IsDefined(), "'" + source + "' has no cam0");
  CalibrationRecord r;
  r.cam0.name = "cam0";
  r.cam0.intrinsics = camera_from(n["cam0"], source);
  r.cam0.sigma = nan_sigma(r.cam0.intrinsics);
  if (n["cam1"]) {
    r.stereo = true;
    r.cam0.name = "left";
    r.cam1.name = "right";
    r.cam1.intrinsics = camera_from(n["cam1"], source);
    r.cam1.sigma = nan_sigma(r.cam1.intrinsics);
    r.cam1.intrinsics.model = r.cam0.intrinsics.model;
    require(n["cam1"]["T_cn_cnm1"].IsDefined() && n["cam1"]["T_cn_cnm1"].size() >= 3, "'" + source + "': cam1 has no 4x4 T_cn_cnm1");
    for (int i = 0; i < 3; ++i) {
      const std::vector<double> row = n["cam1"]["T_cn_cnm1"][i].as<std::vector<double>>();
      require(row.size() == 4, "'" + source + "': T_cn_cnm1 rows need 4 numbers");
      for (int j = 0; j < 3; ++j) r.R(i, j) = row[static_cast<size_t>(j)];
      r.T[i] = row[3];
    }
  }
  return r;
}

}  // namespace furrow::io::detail
