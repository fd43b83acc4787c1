// Furrow's own JSON calibration file: everything in the record, with explicit units in the names.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/io/calibration_formats.h"
#include "core/io/json_fields.h"
#include "core/util/error.h"

namespace furrow::io::detail {
namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }  // JSON has no NaN
template <int R, int C>
json mat(const cv::Matx<double, R, C>& m) {
  json a = json::array();
  for (int i = 0; i < R * C; ++i) a.push_back(num(m.val[i]));
  return a;
}

// An array of exactly R*C numbers; null (how NaN is written) only where `nan_ok`.
template <int R, int C>
cv::Matx<double, R, C> mat_of(const JsonField& f, bool nan_ok = false) {
  const std::vector<JsonField> items = f.items(R * C);
  if (items.size() != static_cast<size_t>(R * C))
    f.fail("holds " + std::to_string(items.size()) + " numbers, expected " + std::to_string(R * C));
  cv::Matx<double, R, C> m;
  for (int i = 0; i < R * C; ++i) m.val[i] = nan_ok ? items[static_cast<size_t>(i)].number_or_nan() : items[static_cast<size_t>(i)].number();
  return m;
}

json intrinsics_json(const camera::Intrinsics& in) {
  json d = json::array();
  const int n = in.model == camera::Model::Fisheye ? 4 : 5;
  for (int i = 0; i < n; ++i) d.push_back(num(in.dist[static_cast<size_t>(i)]));
  return {{"fx_px", num(in.fx)}, {"fy_px", num(in.fy)}, {"cx_px", num(in.cx)}, {"cy_px", num(in.cy)}, {"distortion", d}};
}

// Sigmas may be null (unknown); the intrinsics themselves must be numbers, and the distortion
// must have the model's count (5 pinhole, 4 fisheye).
void intrinsics_of(const JsonField& j, camera::Intrinsics& in, bool sigma) {
  auto value = [&](const char* key) { return sigma ? j[key].number_or_nan() : j[key].number(); };
  in.fx = value("fx_px");
  in.fy = value("fy_px");
  in.cx = value("cx_px");
  in.cy = value("cy_px");
  const JsonField d = j["distortion"];
  const std::vector<JsonField> items = d.items(16);
  const size_t count = in.model == camera::Model::Fisheye ? 4 : 5;
  if (items.size() != count)
    d.fail("holds " + std::to_string(items.size()) + " coefficients; the " + camera::to_string(in.model) + " model has " +
           std::to_string(count));
  for (size_t i = 0; i < count; ++i) in.dist[i] = sigma ? items[i].number_or_nan() : items[i].number();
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

CameraRecord camera_of(const JsonField& j) {
  CameraRecord c;
  c.name = j["name"].str();
  const JsonField model = j["model"];
  if (model.str() != "pinhole" && model.str() != "fisheye") model.fail("is '" + model.str() + "': Furrow knows pinhole and fisheye");
  c.intrinsics.model = model.str() == "fisheye" ? camera::Model::Fisheye : camera::Model::Pinhole;
  c.intrinsics.width = static_cast<int>(j["width_px"].integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  c.intrinsics.height = static_cast<int>(j["height_px"].integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  intrinsics_of(j["intrinsics"], c.intrinsics, false);
  c.sigma = nan_sigma(c.intrinsics);
  if (const auto s = j.find("sigma")) intrinsics_of(*s, c.sigma, true);
  if (const auto m = j.find("rectification")) c.rectification = mat_of<3, 3>(*m);
  if (const auto m = j.find("projection")) c.projection = mat_of<3, 4>(*m);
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
  // View names are image file names, which need not be UTF-8: replaced by U+FFFD rather than failing.
  return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

CalibrationRecord read_json(const std::string& text, const std::string& source) {
  const json doc = parse_json_text(text, "'" + source + "'");
  const JsonField j(doc, "'" + source + "'");
  constexpr long long kMaxInt = std::numeric_limits<int>::max();
  CalibrationRecord r;
  const JsonField kind = j["kind"];
  if (kind.str() != "mono" && kind.str() != "stereo") kind.fail("is '" + kind.str() + "': must be mono or stereo");
  r.stereo = kind.str() == "stereo";
  const JsonField board = j["board"];
  r.board.cols = static_cast<int>(board["cols"].integer(0, kMaxInt));
  r.board.rows = static_cast<int>(board["rows"].integer(0, kMaxInt));
  r.board.square_size_m = board["square_size_m"].number();
  const JsonField cameras = j["cameras"];
  r.cam0 = camera_of(cameras.at(0));
  if (r.stereo) r.cam1 = camera_of(cameras.at(1));
  if (r.stereo && r.cam1.intrinsics.model != r.cam0.intrinsics.model)
    cameras.at(1)["model"].fail("differs from the left camera's: a stereo calibration has one model for both cameras");
  r.pixel_rms = j["pixel_rms"].number_or_nan();
  r.frames = static_cast<int>(j["frames"].integer(0, kMaxInt));
  if (const auto t = j.find("rejection_threshold_px")) r.rejection_threshold_px = t->number_or_nan();
  for (const JsonField& v : j["views"].items(1000000)) {
    ViewRecord w;
    w.name = v["name"].str();
    w.pixel_rms = v["pixel_rms"].number_or_nan();
    w.used = v["used"].boolean();
    w.exclusion = v["exclusion"].str();
    const cv::Matx31d rv = mat_of<3, 1>(v["rvec_camera_from_board"], true), tv = mat_of<3, 1>(v["t_camera_from_board_m"], true);
    w.rvec_camera_from_board = cv::Vec3d(rv(0), rv(1), rv(2));
    w.t_camera_from_board_m = cv::Vec3d(tv(0), tv(1), tv(2));
    r.views.push_back(w);
  }
  if (const auto w = j.find("warnings")) r.warnings = w->strings(100000);
  if (r.stereo) {
    const JsonField s = j["right_from_left"];
    r.R = mat_of<3, 3>(s["R"]);
    const cv::Matx31d T = mat_of<3, 1>(s["T_m"]), Ts = mat_of<3, 1>(s["T_sigma_m"], true);
    r.T = cv::Vec3d(T(0), T(1), T(2));
    r.T_sigma_m = cv::Vec3d(Ts(0), Ts(1), Ts(2));
    r.baseline_sigma_m = s["baseline_sigma_m"].number_or_nan();
    r.E = mat_of<3, 3>(j["E"]);
    r.F = mat_of<3, 3>(j["F"]);
    const JsonField q = j["rectification"];
    r.rectification.R1 = mat_of<3, 3>(q["R1"]);
    r.rectification.R2 = mat_of<3, 3>(q["R2"]);
    r.rectification.P1 = mat_of<3, 4>(q["P1"]);
    r.rectification.P2 = mat_of<3, 4>(q["P2"]);
    r.rectification.Q = mat_of<4, 4>(q["Q"]);
    r.rectification.size = cv::Size(static_cast<int>(q["width_px"].integer(0, kMaxInt)), static_cast<int>(q["height_px"].integer(0, kMaxInt)));
    r.rectification.vertical_error_px = q["vertical_error_px"].number_or_nan();
  }
  return r;
}

}  // namespace furrow::io::detail
