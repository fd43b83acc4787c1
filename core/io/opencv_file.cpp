// OpenCV FileStorage calibration files with the key names of OpenCV's calibration samples
// (calibration.cpp for mono, stereo_calib.cpp for stereo) plus Furrow's sigmas and view lists.
#include <cmath>
#include <limits>

#include "core/io/calibration_formats.h"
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

camera::Intrinsics intrinsics_from(camera::Model model, int w, int h, const cv::Mat& K, const cv::Mat& D, const std::string& source) {
  require(K.rows == 3 && K.cols == 3, "'" + source + "' has no 3x3 camera matrix");
  camera::Intrinsics in;
  in.model = model;
  in.width = w;
  in.height = h;
  cv::Mat k;
  K.convertTo(k, CV_64F);
  in.fx = k.at<double>(0, 0), in.fy = k.at<double>(1, 1), in.cx = k.at<double>(0, 2), in.cy = k.at<double>(1, 2);
  cv::Mat d;
  if (!D.empty()) D.convertTo(d, CV_64F);
  const int n = std::min<int>(static_cast<int>(d.total()), model == camera::Model::Fisheye ? 4 : 5);
  for (int i = 0; i < n; ++i) in.dist[static_cast<size_t>(i)] = d.at<double>(i);
  return in;
}

camera::Intrinsics sigma_from(const cv::FileNode& node, const camera::Intrinsics& like) {
  camera::Intrinsics s = nan_sigma(like);
  cv::Mat v;
  if (!node.empty()) node >> v;
  if (v.empty()) return s;
  v.convertTo(v, CV_64F);
  const double* p = v.ptr<double>();
  if (v.total() >= 4) s.fx = p[0], s.fy = p[1], s.cx = p[2], s.cy = p[3];
  for (size_t i = 4; i < v.total() && i < 9; ++i) s.dist[i - 4] = p[i];
  if (like.model == camera::Model::Fisheye) s.dist[4] = 0;
  return s;
}

std::vector<std::string> read_strings(const cv::FileNode& node) {
  std::vector<std::string> out;
  if (node.empty()) return out;
  if (node.isString()) return {static_cast<std::string>(node)};  // XML stores a one-item list as a plain string
  if (!node.isSeq()) return out;
  for (const cv::FileNode& n : node) out.push_back(static_cast<std::string>(n));
  return out;
}

cv::Mat mat(const cv::FileStorage& fs, const std::string& key) {
  cv::Mat m;
  if (!fs[key].empty()) fs[key] >> m;
  if (!m.empty()) m.convertTo(m, CV_64F);
  return m;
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
      per_view.at<double>(static_cast<int>(i)) = used[i]->pixel_rms;
      for (int k = 0; k < 3; ++k) {
        extrinsics.at<double>(static_cast<int>(i), k) = used[i]->rvec_camera_from_board[k];
        extrinsics.at<double>(static_cast<int>(i), 3 + k) = used[i]->t_camera_from_board_m[k];
      }
      names.push_back(used[i]->name);
    }
    cv::Mat out_errors(static_cast<int>(left_out.size()), 1, CV_64F);
    for (size_t i = 0; i < left_out.size(); ++i) {
      out_errors.at<double>(static_cast<int>(i)) = left_out[i]->pixel_rms;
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
  (void)extension;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    throw Error("cannot parse '" + source + "' as an OpenCV file: " + e.err);
  }
  require(fs.isOpened(), "cannot parse '" + source + "' as an OpenCV file");
  CalibrationRecord r;
  const camera::Model model =
      static_cast<std::string>(fs["camera_model"]) == "fisheye" ? camera::Model::Fisheye : camera::Model::Pinhole;
  if (!fs["board_width"].empty()) r.board.cols = static_cast<int>(fs["board_width"]);
  if (!fs["board_height"].empty()) r.board.rows = static_cast<int>(fs["board_height"]);
  if (!fs["square_size"].empty()) r.board.square_size_m = static_cast<double>(fs["square_size"]);
  r.frames = fs["nr_of_frames"].empty() ? static_cast<int>(fs["nframes"]) : static_cast<int>(fs["nr_of_frames"]);
  r.warnings = read_strings(fs["warnings"]);
  const int w = static_cast<int>(fs["image_width"]), h = static_cast<int>(fs["image_height"]);
  const std::vector<std::string> names = read_strings(fs["view_names"]);
  const std::vector<std::string> out_names = read_strings(fs["rejected_views"]);
  const std::vector<std::string> out_reasons = read_strings(fs["rejected_view_reasons"]);
  const cv::Mat per_view = mat(fs, "per_view_reprojection_errors");
  if (!fs["M1"].empty()) {
    r.stereo = true;
    r.cam0.name = "left";
    r.cam1.name = "right";
    const int w2 = fs["image_width_2"].empty() ? w : static_cast<int>(fs["image_width_2"]);
    const int h2 = fs["image_height_2"].empty() ? h : static_cast<int>(fs["image_height_2"]);
    r.cam0.intrinsics = intrinsics_from(model, w, h, mat(fs, "M1"), mat(fs, "D1"), source);
    r.cam1.intrinsics = intrinsics_from(model, w2, h2, mat(fs, "M2"), mat(fs, "D2"), source);
    r.cam0.sigma = sigma_from(fs["M1_sigma"], r.cam0.intrinsics);
    r.cam1.sigma = sigma_from(fs["M2_sigma"], r.cam1.intrinsics);
    const cv::Mat R = mat(fs, "R"), T = mat(fs, "T");
    require(R.total() == 9 && T.total() == 3, "'" + source + "' has M1 but no 3x3 R and 3x1 T");
    r.R = cv::Matx33d(R);
    r.T = cv::Vec3d(T.ptr<double>());
    if (mat(fs, "E").total() == 9) r.E = cv::Matx33d(mat(fs, "E"));
    if (mat(fs, "F").total() == 9) r.F = cv::Matx33d(mat(fs, "F"));
    if (mat(fs, "R1").total() == 9) r.rectification.R1 = r.cam0.rectification = cv::Matx33d(mat(fs, "R1"));
    if (mat(fs, "R2").total() == 9) r.rectification.R2 = r.cam1.rectification = cv::Matx33d(mat(fs, "R2"));
    if (mat(fs, "P1").total() == 12) r.rectification.P1 = r.cam0.projection = cv::Matx34d(mat(fs, "P1"));
    if (mat(fs, "P2").total() == 12) r.rectification.P2 = r.cam1.projection = cv::Matx34d(mat(fs, "P2"));
    if (mat(fs, "Q").total() == 16) r.rectification.Q = cv::Matx44d(mat(fs, "Q"));
    r.rectification.size = cv::Size(w, h);
    if (!fs["rectified_vertical_error"].empty()) r.rectification.vertical_error_px = static_cast<double>(fs["rectified_vertical_error"]);
    r.pixel_rms = static_cast<double>(fs["rms"]);
    if (!fs["baseline_sigma"].empty()) r.baseline_sigma_m = static_cast<double>(fs["baseline_sigma"]);
    if (mat(fs, "T_sigma").total() == 3) r.T_sigma_m = cv::Vec3d(mat(fs, "T_sigma").ptr<double>());
    for (size_t i = 0; i < names.size(); ++i)
      r.views.push_back({names[i], i < per_view.total() ? per_view.at<double>(static_cast<int>(i)) : 0.0, true, "", {}, {}});
  } else {
    require(!fs["camera_matrix"].empty(), "'" + source + "' has neither camera_matrix (mono) nor M1 (stereo)");
    r.cam0.intrinsics = intrinsics_from(model, w, h, mat(fs, "camera_matrix"), mat(fs, "distortion_coefficients"), source);
    r.cam0.sigma = sigma_from(fs["intrinsics_sigma"], r.cam0.intrinsics);
    r.pixel_rms = static_cast<double>(fs["avg_reprojection_error"]);
    r.rejection_threshold_px = static_cast<double>(fs["rejection_threshold"]);
    const cv::Mat ext = mat(fs, "extrinsic_parameters");
    const size_t n_used = std::max(names.size(), static_cast<size_t>(per_view.total()));
    for (size_t i = 0; i < n_used; ++i) {
      ViewRecord v;
      v.name = i < names.size() ? names[i] : "view" + std::to_string(i + 1);
      v.pixel_rms = i < per_view.total() ? per_view.at<double>(static_cast<int>(i)) : 0.0;
      if (ext.rows > static_cast<int>(i) && ext.cols == 6)
        for (int k = 0; k < 3; ++k) {
          v.rvec_camera_from_board[k] = ext.at<double>(static_cast<int>(i), k);
          v.t_camera_from_board_m[k] = ext.at<double>(static_cast<int>(i), 3 + k);
        }
      r.views.push_back(v);
    }
    const cv::Mat out_errors = mat(fs, "rejected_view_errors");
    for (size_t i = 0; i < out_names.size(); ++i)
      r.views.push_back({out_names[i], i < out_errors.total() ? out_errors.at<double>(static_cast<int>(i)) : 0.0, false,
                         i < out_reasons.size() ? out_reasons[i] : "", {}, {}});
  }
  return r;
}

}  // namespace furrow::io::detail
