// Furrow's own JSON calibration file: everything in the record, with explicit units in the names.
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/io/calibration_formats.h"
#include "core/util/error.h"

namespace furrow::io::detail {
namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }  // JSON has no NaN
double num_of(const json& j) { return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN(); }

template <int R, int C>
json mat(const cv::Matx<double, R, C>& m) {
  json a = json::array();
  for (int i = 0; i < R * C; ++i) a.push_back(num(m.val[i]));
  return a;
}

template <int R, int C>
cv::Matx<double, R, C> mat_of(const json& j) {
  cv::Matx<double, R, C> m;
  if (!j.is_array() || j.size() != static_cast<size_t>(R * C)) return m;
  for (int i = 0; i < R * C; ++i) m.val[i] = num_of(j[static_cast<size_t>(i)]);
  return m;
}

json intrinsics_json(const camera::Intrinsics& in) {
  json d = json::array();
  const int n = in.model == camera::Model::Fisheye ? 4 : 5;
  for (int i = 0; i < n; ++i) d.push_back(num(in.dist[static_cast<size_t>(i)]));
  return {{"fx_px", num(in.fx)}, {"fy_px", num(in.fy)}, {"cx_px", num(in.cx)}, {"cy_px", num(in.cy)}, {"distortion", d}};
}

void intrinsics_of(const json& j, camera::Intrinsics& in) {
  in.fx = num_of(j.at("fx_px"));
  in.fy = num_of(j.at("fy_px"));
  in.cx = num_of(j.at("cx_px"));
  in.cy = num_of(j.at("cy_px"));
  const json& d = j.at("distortion");
  for (size_t i = 0; i < d.size() && i < 5; ++i) in.dist[i] = num_of(d[i]);
}

json camera_json(const CameraRecord& c) {
  const camera::Intrinsics& in = c.intrinsics;
  return {{"name", c.name},
          {"model", in.model == camera::Model::Fisheye ? "fisheye" : "pinhole"},
          {"width_px", in.width},
          {"height_px", in.height},
          {"intrinsics", intrinsics_json(in)},
          {"sigma", intrinsics_json(c.sigma)},
          {"rectification", mat(c.rectification)},
          {"projection", mat(c.projection)}};
}

CameraRecord camera_of(const json& j) {
  CameraRecord c;
  c.name = j.at("name").get<std::string>();
  c.intrinsics.model = j.at("model").get<std::string>() == "fisheye" ? camera::Model::Fisheye : camera::Model::Pinhole;
  c.intrinsics.width = j.at("width_px").get<int>();
  c.intrinsics.height = j.at("height_px").get<int>();
  intrinsics_of(j.at("intrinsics"), c.intrinsics);
  c.sigma = nan_sigma(c.intrinsics);
  if (j.contains("sigma")) intrinsics_of(j.at("sigma"), c.sigma);
  if (j.contains("rectification")) c.rectification = mat_of<3, 3>(j.at("rectification"));
  if (j.contains("projection")) c.projection = mat_of<3, 4>(j.at("projection"));
  return c;
}

}  // namespace

std::string write_json(const CalibrationRecord& r) {
  json j;
  j["format"] = "furrow-calibration";
  j["version"] = 1;
  j["kind"] = r.stereo ? "stereo" : "mono";
  j["board"] = {{"cols", r.board.cols}, {"rows", r.board.rows}, {"square_size_m", r.board.square_size_m}};
  j["cameras"] = json::array({camera_json(r.cam0)});
  if (r.stereo) j["cameras"].push_back(camera_json(r.cam1));
  j["pixel_rms"] = num(r.pixel_rms);
  j["frames"] = r.frames;
  j["rejection_threshold_px"] = num(r.rejection_threshold_px);
  json views = json::array();
  for (const ViewRecord& v : r.views)
    views.push_back({{"name", v.name},
                     {"pixel_rms", num(v.pixel_rms)},
                     {"used", v.used},
                     {"exclusion", v.exclusion},
                     {"rvec_camera_from_board", {num(v.rvec_camera_from_board[0]), num(v.rvec_camera_from_board[1]), num(v.rvec_camera_from_board[2])}},
                     {"t_camera_from_board_m", {num(v.t_camera_from_board_m[0]), num(v.t_camera_from_board_m[1]), num(v.t_camera_from_board_m[2])}}});
  j["views"] = views;
  j["warnings"] = r.warnings;
  if (r.stereo) {
    j["right_from_left"] = {{"R", mat(r.R)}, {"T_m", mat(cv::Matx31d(r.T))}, {"T_sigma_m", mat(cv::Matx31d(r.T_sigma_m))},
                            {"baseline_m", num(cv::norm(r.T))}, {"baseline_sigma_m", num(r.baseline_sigma_m)}};
    j["E"] = mat(r.E);
    j["F"] = mat(r.F);
    const calib::Rectification& q = r.rectification;
    j["rectification"] = {{"R1", mat(q.R1)}, {"R2", mat(q.R2)}, {"P1", mat(q.P1)}, {"P2", mat(q.P2)}, {"Q", mat(q.Q)},
                          {"width_px", q.size.width}, {"height_px", q.size.height}, {"vertical_error_px", num(q.vertical_error_px)}};
  }
  return j.dump(2) + "\n";
}

CalibrationRecord read_json(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw Error("cannot parse '" + source + "' as JSON: " + e.what());
  }
  try {
    CalibrationRecord r;
    r.stereo = j.at("kind").get<std::string>() == "stereo";
    r.board.cols = j.at("board").at("cols").get<int>();
    r.board.rows = j.at("board").at("rows").get<int>();
    r.board.square_size_m = j.at("board").at("square_size_m").get<double>();
    r.cam0 = camera_of(j.at("cameras").at(0));
    if (r.stereo) r.cam1 = camera_of(j.at("cameras").at(1));
    r.pixel_rms = num_of(j.at("pixel_rms"));
    r.frames = j.at("frames").get<int>();
    r.rejection_threshold_px = num_of(j.value("rejection_threshold_px", json(0.0)));
    for (const json& v : j.at("views")) {
      ViewRecord w;
      w.name = v.at("name").get<std::string>();
      w.pixel_rms = num_of(v.at("pixel_rms"));
      w.used = v.at("used").get<bool>();
      w.exclusion = v.at("exclusion").get<std::string>();
      for (size_t k = 0; k < 3; ++k) {
        w.rvec_camera_from_board[static_cast<int>(k)] = num_of(v.at("rvec_camera_from_board")[k]);
        w.t_camera_from_board_m[static_cast<int>(k)] = num_of(v.at("t_camera_from_board_m")[k]);
      }
      r.views.push_back(w);
    }
    r.warnings = j.value("warnings", std::vector<std::string>{});
    if (r.stereo) {
      const json& s = j.at("right_from_left");
      r.R = mat_of<3, 3>(s.at("R"));
      const cv::Matx31d T = mat_of<3, 1>(s.at("T_m")), Ts = mat_of<3, 1>(s.at("T_sigma_m"));
      r.T = cv::Vec3d(T(0), T(1), T(2));
      r.T_sigma_m = cv::Vec3d(Ts(0), Ts(1), Ts(2));
      r.baseline_sigma_m = num_of(s.at("baseline_sigma_m"));
      r.E = mat_of<3, 3>(j.at("E"));
      r.F = mat_of<3, 3>(j.at("F"));
      const json& q = j.at("rectification");
      r.rectification.R1 = mat_of<3, 3>(q.at("R1"));
      r.rectification.R2 = mat_of<3, 3>(q.at("R2"));
      r.rectification.P1 = mat_of<3, 4>(q.at("P1"));
      r.rectification.P2 = mat_of<3, 4>(q.at("P2"));
      r.rectification.Q = mat_of<4, 4>(q.at("Q"));
      r.rectification.size = cv::Size(q.at("width_px").get<int>(), q.at("height_px").get<int>());
      r.rectification.vertical_error_px = num_of(q.at("vertical_error_px"));
    }
    return r;
  } catch (const json::exception& e) {
    throw Error("'" + source + "' is not a complete Furrow calibration JSON: " + e.what());
  }
}

}  // namespace furrow::io::detail
