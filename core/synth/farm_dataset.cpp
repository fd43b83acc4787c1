// Farm dataset writer: renders each pose and writes images, masks and truth.yaml atomically.
#include "core/synth/farm_dataset.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "core/io/atomic_file.h"
#include "core/synth/farm_noise.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::synth {
namespace {

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  require(cv::imencode(".png", image, bytes), "cannot encode " + path.string() + " as PNG");
  io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace

std::vector<FarmPose> pair_poses(const std::vector<double>& offsets_m, const std::vector<double>& headings_deg,
                                 int views, uint64_t seed, double along_period_m) {
  std::vector<FarmPose> poses;
  if (offsets_m.empty() && headings_deg.empty()) {
    const int n = views > 0 ? views : 4;
    for (int i = 0; i < n; ++i) {
      FarmPose p;
      p.lateral_offset_m = 0.30 * (farm::hash01(seed, i, 1) - 0.5);
      p.heading_deg = 20.0 * (farm::hash01(seed, i, 2) - 0.5);
      poses.push_back(p);
    }
  } else {
    const std::vector<double> off = offsets_m.empty() ? std::vector<double>{0.0} : offsets_m;
    const std::vector<double> head = headings_deg.empty() ? std::vector<double>{0.0} : headings_deg;
    require(off.size() == head.size() || off.size() == 1 || head.size() == 1,
            "--offset-m has " + std::to_string(off.size()) + " values and --heading-deg " + std::to_string(head.size()) +
                ": the lists pair up element by element, so give both the same length (or one value)");
    const size_t pairs = std::max(off.size(), head.size());
    const size_t n = views > 0 ? static_cast<size_t>(views) : pairs;
    for (size_t i = 0; i < n; ++i) {
      FarmPose p;
      p.lateral_offset_m = off.size() == 1 ? off[0] : off[i % pairs];
      p.heading_deg = head.size() == 1 ? head[0] : head[i % pairs];
      poses.push_back(p);
    }
  }
  for (size_t i = 0; i < poses.size(); ++i)
    poses[i].along_m = along_period_m * farm::hash01(seed, static_cast<int64_t>(i), 3);
  return poses;
}

FarmDatasetReport write_farm_dataset(const std::filesystem::path& out_dir, const FarmDatasetOptions& options,
                                     const Progress& progress) {
  require(!options.poses.empty(), "no poses to render: give --offset-m/--heading-deg or --views");
  require(options.poses.size() <= 1000, "at most 1000 views per dataset (names are NNN.png)");
  Stopwatch watch;
  std::error_code ec;
  std::filesystem::create_directories(out_dir / "images", ec);
  std::filesystem::create_directories(out_dir / "masks", ec);
  require(std::filesystem::is_directory(out_dir / "images") && std::filesystem::is_directory(out_dir / "masks"),
          "cannot create " + (out_dir / "images").string() + ": check the --out path and its permissions");
  const bool aisle = options.kind == FarmSceneKind::Aisle, beds = options.kind == FarmSceneKind::Beds;
  const FarmCamera& cam = aisle ? options.aisle.camera : beds ? options.beds.camera : options.rows.camera;
  const FarmLight& light = aisle ? options.aisle.light : beds ? options.beds.light : options.rows.light;

  cv::FileStorage fs(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "scene" << (aisle ? "aisle" : beds ? "beds" : "rows");
  fs << "seed" << static_cast<int>(options.seed & 0x7fffffff);
  fs << "image_width" << cam.width << "image_height" << cam.height;
  fs << "camera_matrix" << cv::Mat(cam.camera_matrix());
  fs << "distortion_coefficients" << cv::Mat::zeros(1, 5, CV_64F);
  fs << "camera_height_m" << cam.height_m << "tilt_deg" << cam.tilt_deg;
  if (aisle)
    fs << "road_width_m" << options.aisle.road_width_m << "lamp_spacing_m" << options.aisle.lamp_spacing_m;
  else if (beds)
    fs << "row_spacing_m" << options.beds.row_spacing_m << "plant_spacing_m" << options.beds.plant_spacing_m;
  else
    fs << "row_spacing_m" << options.rows.row_spacing_m << "plant_spacing_m" << options.rows.plant_spacing_m;
  fs << "exposure" << light.exposure << "colour_temperature_k" << light.colour_temperature_k << "shadow_strength"
     << light.shadow_strength;
  const double curvature_per_m = aisle ? 0.0 : beds ? options.beds.curvature_per_m : options.rows.curvature_per_m;
  const double row_spacing_m = beds ? options.beds.row_spacing_m : options.rows.row_spacing_m;
  if (curvature_per_m != 0) fs << "curvature_per_m" << curvature_per_m;
  fs << "sign_convention"
     << "lateral_offset_m > 0: camera right of the centre line; heading_deg > 0: camera turned right";
  fs << "images" << "[";
  FarmDatasetReport report;
  for (size_t i = 0; i < options.poses.size(); ++i) {
    progress.check();
    const FarmPose& pose = options.poses[i];
    const FarmImage img = aisle  ? render_aisle(options.aisle, pose, options.seed)
                          : beds ? render_beds(options.beds, pose, options.seed)
                                 : render_rows(options.rows, pose, options.seed);
    char name[32];
    std::snprintf(name, sizeof name, "%03zu.png", i);
    write_png(out_dir / "images" / name, img.image_bgr);
    write_png(out_dir / "masks" / name, img.mask);
    fs << "{";
    fs << "file" << (std::string("images/") + name) << "mask" << (std::string("masks/") + name);
    // Bent rows: the truth is the pose from the centre line at the camera; the pose rendered too.
    const FarmPose truth = pose_from_centre_line(pose, curvature_per_m, row_spacing_m);
    fs << "lateral_offset_m" << truth.lateral_offset_m << "heading_deg" << truth.heading_deg << "along_m" << pose.along_m;
    if (curvature_per_m != 0)
      fs << "camera_x_m" << pose.lateral_offset_m << "camera_heading_deg" << pose.heading_deg;
    cv::Vec4d nav = img.nav_line_px;
    if (curvature_per_m != 0) {
      // The points of the bent centre line the camera stands between (x = m spacing + k/2 y^2)
      // 1 m and 5 m farther along the rows than the camera.
      cv::Point2d p1, p5;
      const double y1 = pose.along_m + 1, y5 = pose.along_m + 5, k = curvature_per_m;
      const double m = std::round((pose.lateral_offset_m - 0.5 * k * pose.along_m * pose.along_m) / row_spacing_m);
      if (project_floor_point(cam, pose, m * row_spacing_m + 0.5 * k * y1 * y1, y1, p1) &&
          project_floor_point(cam, pose, m * row_spacing_m + 0.5 * k * y5 * y5, y5, p5))
        nav = {p1.x, p1.y, p5.x, p5.y};
    }
    fs << "nav_line_px" << std::vector<double>{nav[0], nav[1], nav[2], nav[3]};
    fs << "}";
    ++report.images_written;
    progress.report(static_cast<double>(i + 1) / static_cast<double>(options.poses.size()), "rendering");
  }
  fs << "]";
  report.truth_path = out_dir / "truth.yaml";
  io::write_file_atomic(report.truth_path, fs.releaseAndGetString());
  report.ms = watch.elapsed_ms();
  return report;
}

}  // namespace furrow::synth
