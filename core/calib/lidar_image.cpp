// Board poses from image points for camera-LiDAR calibration, and the image-corner file.
#include "core/calib/lidar_image.h"

#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>

#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace furrow::calib {

namespace {
double rms_of(const camera::Intrinsics& in, const BoardInImage& b) {
  double s = 0;
  for (size_t k = 0; k < b.object_points.size(); ++k) {
    const Eigen::Vector3d pc = b.camera_from_board * b.object_points[k];
    if (pc.z() <= 0) return 1e9;
    s += (camera::project(in, pc) - b.image_points[k]).squaredNorm();
  }
  return std::sqrt(s / static_cast<double>(b.object_points.size()));
}
}  // namespace

BoardInImage board_pose_from_points(const camera::Intrinsics& in, const std::vector<Eigen::Vector3d>& object_points,
                                    const std::vector<Eigen::Vector2d>& image_points) {
  require(object_points.size() == image_points.size() && object_points.size() >= 4, "a board pose needs 4 or more points");
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (size_t k = 0; k < object_points.size(); ++k) {
    obj.emplace_back(object_points[k].x(), object_points[k].y(), 0.0);
    img.emplace_back(image_points[k].x(), image_points[k].y());
  }
  const cv::Mat K(in.camera_matrix()), D = in.distortion_coefficients();
  cv::Mat rvec, tvec;
  std::vector<cv::Point2d> undist;
  BoardInImage b;
  b.object_points = object_points;
  b.image_points = image_points;
  if (in.model == camera::Model::Fisheye) {
    cv::fisheye::undistortPoints(img, undist, K, D, cv::noArray(), K);
    cv::solvePnP(obj, undist, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_IPPE);
    cv::solvePnP(obj, undist, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  } else {
    cv::solvePnP(obj, img, K, D, rvec, tvec, false, cv::SOLVEPNP_IPPE);
    cv::solvePnP(obj, img, K, D, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  }
  b.camera_from_board = camera::Pose::from_rotation_vector({rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)},
                                                           {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)});
  b.rms_px = rms_of(in, b);
  return b;
}

BoardInImage board_pose_from_clicks(const camera::Intrinsics& in, const LidarTarget& target, const std::array<Eigen::Vector2d, 4>& clicks,
                                    double max_rms_px) {
  const std::vector<Eigen::Vector3d> outline = target.outline();
  BoardInImage best;
  best.rms_px = 1e300;
  for (int start = 0; start < 4; ++start)
    for (int step : {1, 3}) {
      std::vector<Eigen::Vector2d> img(4);
      for (int k = 0; k < 4; ++k) img[static_cast<size_t>(k)] = clicks[static_cast<size_t>((start + k * step) % 4)];
      BoardInImage b = board_pose_from_points(in, outline, img);
      if (b.rms_px < best.rms_px) best = b;
    }
  require(best.rms_px <= max_rms_px, "the four corners do not fit a " + target.describe() + " (best fit " +
                                         std::to_string(static_cast<int>(std::round(best.rms_px))) +
                                         " px): click them in order around the board, and check --target");
  return best;
}

std::map<std::string, std::array<Eigen::Vector2d, 4>> parse_image_corners(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for numbers like 1e400 (fuzz finding)
    throw Error(name + ": not valid JSON (" + e.what() + "); expected {\"image.png\": [[u,v],[u,v],[u,v],[u,v]], ...}");
  }
  require(j.is_object(), name + ": expected a JSON object {\"image.png\": [[u,v],[u,v],[u,v],[u,v]], ...}");
  std::map<std::string, std::array<Eigen::Vector2d, 4>> out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string where = name + ": entry \"" + it.key() + "\"";
    require(it->is_array() && it->size() == 4, where + " must hold exactly four [u,v] corners in order around the board");
    std::array<Eigen::Vector2d, 4> c;
    for (size_t k = 0; k < 4; ++k) {
      const auto& p = (*it)[k];
      require(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number(),
              where + ", corner " + std::to_string(k + 1) + " is not [u,v] with two numbers");
      c[k] = {p[0].get<double>(), p[1].get<double>()};
      require(c[k].allFinite(), where + ", corner " + std::to_string(k + 1) + " is not finite");
    }
    out[it.key()] = c;
  }
  require(!out.empty(), name + ": no images listed");
  return out;
}

std::map<std::string, std::array<Eigen::Vector2d, 4>> read_image_corners(const std::filesystem::path& path) {
  // Bounded before reading: four corners per image need a few dozen bytes, 16 MiB is ~100k images.
  return parse_image_corners(io::read_file(path, std::uint64_t(16) << 20), path.string());
}

}  // namespace furrow::calib
