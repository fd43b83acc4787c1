// OpenCV FileStorage calibration files with the key names of OpenCV's calibration samples
// (calibration.cpp for mono, stereo_calib.cpp for stereo) plus Furrow's sigmas and view lists.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/io/calibration_formats.h"
#include "core/io/yaml_fields.h"
#include "core/util/error.h"

namespace furrow::io::detail {
namespace {

std::string model_name(camera::Model m) { return m == camera::Model::Fisheye ? "fisheye" : "pinhole"; }

cv::Mat K_of(const camera::Intrinsics& in) {
  return (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
}

int dist_count(const camera::Intrinsics& in) { return in.model == camera::Model::Fisheye ? 4 : 5; }

cv::Mat D_of(const camera::Intrinsics& in) {  // column like OpenCV's sample output
  cv::Mat d(dist_count(in), 1, CV_64F);
  for (int i = 0; i < d.rows; ++i) d.at<double>(i) = in.dist[static_cast<size_t>(i)];
  return d;
}

cv::Mat sigma_vector(const camera::Intrinsics& s) {  // fx fy cx cy then the distortion
  const int n = dist_count(s);
  cv::Mat v(1, 4 + n, CV_64F);
  v.at<double>(0) = s.fx, v.at<double>(1) = s.fy, v.at<double>(2) = s.cx, v.at<double>(3) = s.cy;
  for (int i = 0; i < n; ++i) v.at<double>(4 + i) = s.dist[static_cast<size_t>(i)];
  return v;
}

void write_strings(cv::FileStorage& fs, const std::string& key, const std::vector<std::string>& items) {
  fs << key << "[";
  for (const std::string& s : items) fs << (s.empty() ? std::string("-") : s);
  fs << "]";
}

void write_camera_extras(cv::FileStorage& fs, const std::string& suffix, const CameraRecord& c) {
  const camera::Intrinsics& s = c.sigma;
  fs << "camera_matrix_sigma" + suffix << (cv::Mat_<double>(3, 3) << s.fx, 0, s.cx, 0, s.fy, s.cy, 0, 0, 0);
  fs << "distortion_coefficients_sigma" + suffix << D_of(s);
  fs << "intrinsics_sigma" + suffix << sigma_vector(s);
}

// Typed access to a FileStorage with messages naming the file and the key. Matrices are checked
// against the numbers actually present before OpenCV allocates rows x cols.
class Reader {
 public:
  Reader(const cv::FileStorage& fs, std::string source) : fs_(fs), source_(std::move(source)) {}
  const std::string& source() const { return source_; }
  bool has(const std::string& key) const { return !fs_[key].empty(); }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw Error("'" + source_ + "': " + key + " " + message);
  }

  int integer(const std::string& key, int fallback) const {
    const cv::FileNode n = fs_[key];
    if (n.empty()) return fallback;
    if (!n.isInt()) fail(key, "must be an integer");
    return static_cast<int>(n);
  }
  double real(const std::string& key, double fallback) const {
    const cv::FileNode n = fs_[key];
    if (n.empty()) return fallback;
    if (!n.isInt() && !n.isReal()) fail(key, "must be a number");
    return static_cast<double>(n);
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    const cv::FileNode n = fs_[key];
    if (n.empty()) return fallback;
    if (!n.isString()) fail(key, "must be a string");
    return static_cast<std::string>(n);
  }

  // An !!opencv-matrix (or empty when absent), as CV_64F.
  cv::Mat matrix(const std::string& key) const { return matrix_at(fs_[key], key); }

  cv::Mat matrix_at(const cv::FileNode& n, const std::string& key) const {
    if (n.empty()) return {};
    if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["dt"].isString() || n["data"].empty())
      fail(key, "is not an OpenCV matrix (rows, cols, dt and data)");
    const long long rows = static_cast<int>(n["rows"]), cols = static_cast<int>(n["cols"]);
    const std::string dt = static_cast<std::string>(n["dt"]);
    if (dt.size() != 1 || std::string("ucwsifd").find(dt[0]) == std::string::npos)
      fail(key, "has dt '" + dt + "': Furrow reads single-channel matrices (dt d, f, i, ...)");
    const long long present = n["data"].isSeq() ? static_cast<long long>(n["data"].size()) : 1;
    if (rows < 0 || cols < 0 || rows * cols != present)
      fail(key, "says " + std::to_string(rows) + "x" + std::to_string(cols) + " but holds " + std::to_string(present) + " numbers");
    if (n["data"].isSeq())
      for (const cv::FileNode& v : n["data"])
        if (!v.isInt() && !v.isReal()) fail(key, "data must hold numbers only");
    cv::Mat m;
    try {
      n >> m;
    } catch (const cv::Exception& e) {
      fail(key, "cannot be read as a matrix: " + e.err);
    }
    if (!m.empty()) m.convertTo(m, CV_64F);
    return m;
  }

  // A matrix that must have rows x cols numbers when present.
  cv::Mat sized(const std::string& key, int rows, int cols) const {
    cv::Mat m = matrix(key);
    if (!m.empty() && m.total() != static_cast<size_t>(rows * cols))
      fail(key, "holds " + std::to_string(m.total()) + " numbers, expected " + std::to_string(rows) + "x" + std::to_string(cols));
    return m;
  }

  std::vector<std::string> strings(const std::string& key) const {
    const cv::FileNode node = fs_[key];
    std::vector<std::string> out;
    if (node.empty()) return out;
    if (node.isString()) return {static_cast<std::string>(node)};  // XML stores a one-item list as a plain string
    if (!node.isSeq()) fail(key, "must be a list of names");
    for (const cv::FileNode& n : node) {
      if (!n.isString()) fail(key, "must be a list of names");
      out.push_back(static_cast<std::string>(n));
    }
    return out;
  }

  const cv::FileStorage& storage() const { return fs_; }

 private:
  const cv::FileStorage& fs_;
  std::string source_;
};

// Pinhole files hold k1 k2 p1 p2 [k3 [k4 k5 k6 [s1 s2 s3 s4 [tx ty]]]] (OpenCV's 4, 5, 8, 12 or 14);
// Furrow's model holds the first five, so the longer forms are read only when their extra terms are 0.
void distortion_into(camera::Intrinsics& in, const cv::Mat& D, const std::string& key, const Reader& rd) {
  if (D.empty()) rd.fail(key, "is missing: a calibration needs its distortion coefficients");
  const size_t n = D.total();
  const double* d = D.ptr<double>();
  if (in.model == camera::Model::Fisheye) {
    if (n != 4) rd.fail(key, "holds " + std::to_string(n) + " coefficients; the fisheye model has exactly 4 (k1 k2 k3 k4)");
  } else {
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      rd.fail(key, "holds " + std::to_string(n) + " coefficients; OpenCV's pinhole model has 4, 5, 8, 12 or 14");
    for (size_t i = 5; i < n; ++i)
      if (d[i] != 0)
        rd.fail(key, "coefficient " + std::to_string(i) + " = " + std::to_string(d[i]) +
                         " is a rational, thin-prism or tilt term, which Furrow's k1 k2 p1 p2 k3 model cannot hold");
  }
  for (size_t i = 0; i < n && i < 5; ++i) in.dist[i] = d[i];
}

camera::Intrinsics intrinsics_from(camera::Model model, int w, int h, const std::string& k_key, const std::string& d_key,
                                   const Reader& rd) {
  const cv::Mat K = rd.matrix(k_key);
  if (K.rows != 3 || K.cols != 3) rd.fail(k_key, K.empty() ? "is missing" : "must be a 3x3 camera matrix");
  camera::Intrinsics in;
  in.model = model;
  in.width = w;
  in.height = h;
  in.fx = K.at<double>(0, 0), in.fy = K.at<double>(1, 1), in.cx = K.at<double>(0, 2), in.cy = K.at<double>(1, 2);
  distortion_into(in, rd.matrix(d_key), d_key, rd);
  return in;
}

camera::Intrinsics sigma_from(const std::string& key, const camera::Intrinsics& like, const Reader& rd) {
  camera::Intrinsics s = nan_sigma(like);
  const cv::Mat v = rd.matrix(key);
  if (v.empty()) return s;
  const double* p = v.ptr<double>();
  if (v.total() >= 4) s.fx = p[0], s.fy = p[1], s.cx = p[2], s.cy = p[3];
  for (size_t i = 4; i < v.total() && i < 9; ++i) s.dist[i - 4] = p[i];
  if (like.model == camera::Model::Fisheye) s.dist[4] = 0;
  return s;
}

}  // namespace

std::string write_opencv(const CalibrationRecord& r, const std::string& extension) {
  cv::FileStorage fs(extension, cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const camera::Intrinsics& a = r.cam0.intrinsics;
  fs << "calibration_time" << "furrow";
  fs << "camera_model" << model_name(a.model);
  fs << "board_width" << r.board.cols << "board_height" << r.board.rows << "square_size" << r.board.square_size_m;
  fs << "nr_of_frames" << r.frames;
  if (!r.stereo) {
    fs << "image_width" << a.width << "image_height" << a.height;
    fs << "camera_matrix" << K_of(a) << "distortion_coefficients" << D_of(a);
    fs << "avg_reprojection_error" << r.pixel_rms;
    std::vector<const ViewRecord*> used, left_out;
    for (const ViewRecord& v : r.views) (v.used ? used : left_out).push_back(&v);
    cv::Mat per_view(static_cast<int>(used.size()), 1, CV_64F), extrinsics(static_cast<int>(used.size()), 6, CV_64F);
    std::vector<std::string> names, out_names, out_reasons;
    for (size_t i = 0; i < used.size(); ++i) {
      per_view.ptr<double>()[i] = used[i]->pixel_rms;
      for (int k = 0; k < 3; ++k) {
        extrinsics.at<double>(static_cast<int>(i), k) = used[i]->rvec_camera_from_board[k];
        extrinsics.at<double>(static_cast<int>(i), 3 + k) = used[i]->t_camera_from_board_m[k];
      }
      names.push_back(used[i]->name);
    }
    cv::Mat out_errors(static_cast<int>(left_out.size()), 1, CV_64F);
    for (size_t i = 0; i < left_out.size(); ++i) {
      out_errors.ptr<double>()[i] = left_out[i]->pixel_rms;
      out_names.push_back(left_out[i]->name);
      out_reasons.push_back(left_out[i]->exclusion);
    }
    fs << "per_view_reprojection_errors" << per_view;
    fs << "extrinsic_parameters" << extrinsics;
    write_strings(fs, "view_names", names);
    write_camera_extras(fs, "", r.cam0);
    fs << "rejection_threshold" << r.rejection_threshold_px;
    write_strings(fs, "rejected_views", out_names);
    if (!left_out.empty()) fs << "rejected_view_errors" << out_errors;
    write_strings(fs, "rejected_view_reasons", out_reasons);
  } else {
    const camera::Intrinsics& b = r.cam1.intrinsics;
    fs << "image_width" << a.width << "image_height" << a.height;
    fs << "image_width_2" << b.width << "image_height_2" << b.height;
    fs << "M1" << K_of(a) << "D1" << D_of(a) << "M2" << K_of(b) << "D2" << D_of(b);
    fs << "R" << cv::Mat(r.R) << "T" << cv::Mat(r.T) << "E" << cv::Mat(r.E) << "F" << cv::Mat(r.F);
    fs << "R1" << cv::Mat(r.rectification.R1) << "R2" << cv::Mat(r.rectification.R2);
    fs << "P1" << cv::Mat(r.rectification.P1) << "P2" << cv::Mat(r.rectification.P2) << "Q" << cv::Mat(r.rectification.Q);
    fs << "rms" << r.pixel_rms << "avg_reprojection_error" << r.pixel_rms;
    fs << "baseline" << cv::norm(r.T) << "baseline_sigma" << r.baseline_sigma_m << "T_sigma" << cv::Mat(r.T_sigma_m);
    fs << "rectified_vertical_error" << r.rectification.vertical_error_px;
    fs << "M1_sigma" << sigma_vector(r.cam0.sigma) << "M2_sigma" << sigma_vector(r.cam1.sigma);
    std::vector<std::string> names, out_names, out_reasons;
    cv::Mat per_pair(0, 1, CV_64F);
    for (const ViewRecord& v : r.views) {
      if (v.used) {
        names.push_back(v.name);
        per_pair.push_back(v.pixel_rms);
      } else {
        out_names.push_back(v.name);
        out_reasons.push_back(v.exclusion);
      }
    }
    fs << "per_view_reprojection_errors" << per_pair;
    write_strings(fs, "view_names", names);
    write_strings(fs, "rejected_views", out_names);
    write_strings(fs, "rejected_view_reasons", out_reasons);
  }
  write_strings(fs, "warnings", r.warnings);
  return fs.releaseAndGetString();
}

CalibrationRecord read_opencv(const std::string& text, const std::string& extension, const std::string& source) {
  // OpenCV 4.6's YAML parser spins for minutes on some malformed input (five found by fuzzing,
  // each a different shape), so YAML is first parsed by yaml-cpp, which fails cleanly; only
  // well-formed YAML reaches cv::FileStorage. OpenCV's "%YAML:1.0" line is not YAML 1.2 and is
  // dropped for that check. (JSON is not pre-checked: OpenCV writes \' escapes strict JSON refuses.)
  if (extension == ".yaml") {
    const size_t directive = text.find("%YAML:");
    const std::string body = directive == std::string::npos ? text : text.substr(std::min(text.size(), text.find('\n', directive)));
    (void)parse_yaml_text(body, source);
  }
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw Error("cannot parse '" + source + "' as an OpenCV file: " + e.err);
  }
  require(fs.isOpened(), "cannot parse '" + source + "' as an OpenCV file");
  const Reader rd(fs, source);
  CalibrationRecord r;
  const std::string model_name = rd.text("camera_model", "pinhole");
  if (model_name != "pinhole" && model_name != "fisheye")
    rd.fail("camera_model", "is '" + model_name + "': Furrow knows pinhole and fisheye");
  const camera::Model model = model_name == "fisheye" ? camera::Model::Fisheye : camera::Model::Pinhole;
  r.board.cols = rd.integer("board_width", r.board.cols);
  r.board.rows = rd.integer("board_height", r.board.rows);
  r.board.square_size_m = rd.real("square_size", r.board.square_size_m);
  r.frames = rd.has("nr_of_frames") ? rd.integer("nr_of_frames", 0) : rd.integer("nframes", 0);
  r.warnings = rd.strings("warnings");
  if (!rd.has("image_width") || !rd.has("image_height")) rd.fail("image_width", "or image_height is missing");
  const int w = rd.integer("image_width", 0), h = rd.integer("image_height", 0);
  const std::vector<std::string> names = rd.strings("view_names");
  const std::vector<std::string> out_names = rd.strings("rejected_views");
  const std::vector<std::string> out_reasons = rd.strings("rejected_view_reasons");
  const cv::Mat per_view = rd.matrix("per_view_reprojection_errors");
  if (rd.has("M1")) {
    r.stereo = true;
    r.cam0.name = "left";
    r.cam1.name = "right";
    const int w2 = rd.integer("image_width_2", w);
    const int h2 = rd.integer("image_height_2", h);
    r.cam0.intrinsics = intrinsics_from(model, w, h, "M1", "D1", rd);
    r.cam1.intrinsics = intrinsics_from(model, w2, h2, "M2", "D2", rd);
    r.cam0.sigma = sigma_from("M1_sigma", r.cam0.intrinsics, rd);
    r.cam1.sigma = sigma_from("M2_sigma", r.cam1.intrinsics, rd);
    const cv::Mat R = rd.sized("R", 3, 3), T = rd.sized("T", 3, 1);
    if (R.empty() || T.empty()) rd.fail(R.empty() ? "R" : "T", "is missing: a stereo file (M1) needs the 3x3 R and 3x1 T");
    r.R = cv::Matx33d(R);
    r.T = cv::Vec3d(T.ptr<double>());
    if (const cv::Mat m = rd.sized("E", 3, 3); !m.empty()) r.E = cv::Matx33d(m);
    if (const cv::Mat m = rd.sized("F", 3, 3); !m.empty()) r.F = cv::Matx33d(m);
    if (const cv::Mat m = rd.sized("R1", 3, 3); !m.empty()) r.rectification.R1 = r.cam0.rectification = cv::Matx33d(m);
    if (const cv::Mat m = rd.sized("R2", 3, 3); !m.empty()) r.rectification.R2 = r.cam1.rectification = cv::Matx33d(m);
    if (const cv::Mat m = rd.sized("P1", 3, 4); !m.empty()) r.rectification.P1 = r.cam0.projection = cv::Matx34d(m);
    if (const cv::Mat m = rd.sized("P2", 3, 4); !m.empty()) r.rectification.P2 = r.cam1.projection = cv::Matx34d(m);
    if (const cv::Mat m = rd.sized("Q", 4, 4); !m.empty()) r.rectification.Q = cv::Matx44d(m);
    r.rectification.size = cv::Size(w, h);
    r.rectification.vertical_error_px = rd.real("rectified_vertical_error", r.rectification.vertical_error_px);
    r.pixel_rms = rd.real("rms", 0);
    r.baseline_sigma_m = rd.real("baseline_sigma", r.baseline_sigma_m);
    if (const cv::Mat m = rd.sized("T_sigma", 3, 1); !m.empty()) r.T_sigma_m = cv::Vec3d(m.ptr<double>());
    for (size_t i = 0; i < names.size(); ++i)
      r.views.push_back({names[i], i < per_view.total() ? per_view.ptr<double>()[i] : 0.0, true, "", {}, {}});
  } else {
    if (!rd.has("camera_matrix")) rd.fail("camera_matrix", "is missing, and so is M1: neither a mono nor a stereo calibration");
    r.cam0.intrinsics = intrinsics_from(model, w, h, "camera_matrix", "distortion_coefficients", rd);
    r.cam0.sigma = sigma_from("intrinsics_sigma", r.cam0.intrinsics, rd);
    r.pixel_rms = rd.real("avg_reprojection_error", 0);
    r.rejection_threshold_px = rd.real("rejection_threshold", 0);
    const cv::Mat ext = rd.matrix("extrinsic_parameters");
    if (!ext.empty() && ext.cols != 6) rd.fail("extrinsic_parameters", "must have 6 columns (rvec | tvec per view)");
    const size_t n_used = std::max(names.size(), static_cast<size_t>(per_view.total()));
    for (size_t i = 0; i < n_used; ++i) {
      ViewRecord v;
      v.name = i < names.size() ? names[i] : "view" + std::to_string(i + 1);
      v.pixel_rms = i < per_view.total() ? per_view.ptr<double>()[i] : 0.0;
      if (ext.rows > static_cast<int>(i))
        for (int k = 0; k < 3; ++k) {
          v.rvec_camera_from_board[k] = ext.at<double>(static_cast<int>(i), k);
          v.t_camera_from_board_m[k] = ext.at<double>(static_cast<int>(i), 3 + k);
        }
      r.views.push_back(v);
    }
    const cv::Mat out_errors = rd.matrix("rejected_view_errors");
    for (size_t i = 0; i < out_names.size(); ++i)
      r.views.push_back({out_names[i], i < out_errors.total() ? out_errors.ptr<double>()[i] : 0.0, false,
                         i < out_reasons.size() ? out_reasons[i] : "", {}, {}});
  }
  return r;
}

}  // namespace furrow::io::detail
