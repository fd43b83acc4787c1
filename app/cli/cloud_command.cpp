// `furrow cloud info|convert`: what a point-cloud file holds, and conversion between the formats
// Furrow reads and writes (PCD ascii/binary/binary_compressed, PLY, KITTI .bin).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

#include "app/cli/command.h"
#include "core/cloud/cloud_file.h"
#include "core/cloud/filters.h"
#include "core/cloud/projection.h"
#include "core/dataset/formats.h"
#include "core/io/atomic_file.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/util/error.h"
#include "core/util/timing.h"

#include <opencv2/imgcodecs.hpp>  // imencode of the overlay
#include <opencv2/imgproc.hpp>

namespace furrow::app {
namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

void print_info(const cloud::CloudReadResult& r) {
  const cloud::CloudFileInfo& i = r.info;
  std::cout << "format " << i.format << " (" << i.encoding << "), " << i.fields.size() << " fields\n";
  if (i.height > 1) std::cout << "organised " << i.width << " x " << i.height << "\n";
  if (i.skipped_non_finite > 0) std::cout << "skipped " << i.skipped_non_finite << " points with NaN or infinite values\n";
  if (!r.cloud.empty()) {
    float lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = std::numeric_limits<float>::max(), hi[k] = -lo[k];
    unsigned rings_max = 0;
    for (const cloud::LidarPoint& p : r.cloud.points) {
      const float v[3] = {p.x, p.y, p.z};
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
      rings_max = std::max<unsigned>(rings_max, p.ring);
    }
    char buf[256];
    std::snprintf(buf, sizeof buf, "bounds_m x %.3f..%.3f y %.3f..%.3f z %.3f..%.3f\n", lo[0], hi[0], lo[1], hi[1], lo[2],
                  hi[2]);
    std::cout << buf;
    if (r.cloud.has_ring) std::cout << "rings 0.." << rings_max << "\n";
  }
  std::cout << "points=" << r.cloud.size() << " fields=" << joined(i.fields) << "\n";
}

// The ground and obstacle options both `cloud ground` and `cloud clusters` take.
struct ObstacleFlags {
  std::string cloud, csv, roi;
  double voxel_m = 0, threshold_m = 0.05, max_tilt_deg = 25, min_height_m = 0.02, max_height_m = 0.10;
  double tolerance_m = 0.2;
  size_t min_points = 5;
  bool skip_nan = false;

  void add_to(CLI::App* cmd) {
    cmd->add_option("--cloud", cloud, "Cloud file (.pcd, .ply, .bin)")->required();
    cmd->add_option("--csv", csv, "Write per-point (ground) or per-obstacle (clusters) rows to this CSV file");
    cmd->add_option("--roi", roi, "Keep only x0,x1,y0,y1,z0,z1 (metres, LiDAR frame) before fitting");
    cmd->add_option("--voxel", voxel_m, "Voxel size for downsampling in metres (0: none)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--threshold", threshold_m, "Ground inlier distance in metres")->check(CLI::PositiveNumber);
    cmd->add_option("--max-tilt", max_tilt_deg, "Ground normal at most this far from +z, degrees (0: any plane)");
    cmd->add_option("--min-height", min_height_m, "Obstacle band: lowest height over the ground, metres");
    cmd->add_option("--max-height", max_height_m, "Obstacle band: highest height over the ground, metres (paper: 0.10)");
    cmd->add_option("--tolerance", tolerance_m, "Cluster distance tolerance, metres")->check(CLI::PositiveNumber);
    cmd->add_option("--min-points", min_points, "Smallest obstacle, points");
    cmd->add_flag("--skip-nan", skip_nan, "Skip points with NaN coordinates instead of refusing");
  }
  cloud::ObstacleOptions options() const {
    cloud::ObstacleOptions o;
    if (!roi.empty()) o.roi = cloud::parse_box(roi);
    o.voxel_m = voxel_m;
    o.ground.distance_threshold_m = threshold_m;
    o.ground.max_tilt_deg = max_tilt_deg;
    o.min_height_m = min_height_m;
    o.max_height_m = max_height_m;
    o.clusters.tolerance_m = tolerance_m;
    o.clusters.min_points = min_points;
    return o;
  }
  cloud::PointCloud read() const {
    cloud::CloudReadOptions o;
    o.skip_non_finite = skip_nan;
    return cloud::read_cloud(cloud, o).cloud;
  }
};

void print_ground(const cloud::PlaneFit& g, size_t points) {
  char b[256];
  std::snprintf(b, sizeof b, "ground normal %.4f %.4f %.4f d %.4f m, %zu of %zu points, rms %.4f m\n", g.normal.x(),
                g.normal.y(), g.normal.z(), g.d, g.inliers, points, g.rms_m);
  std::cout << b << "ransac iterations=" << g.iterations << " predicted_iterations=" << g.predicted_iterations << "\n";
}

void print_timings(const std::vector<cloud::StageTime>& t) {
  for (const cloud::StageTime& s : t) {
    char b[128];
    std::snprintf(b, sizeof b, "time %-16s %8.2f ms\n", s.stage.c_str(), s.ms);
    std::cout << b;
  }
}

// Colour for value t in [0, 1]: OpenCV's TURBO map, near = red, far = blue for depth.
cv::Scalar turbo(double t) {
  cv::Mat one(1, 1, CV_8U, cv::Scalar(std::clamp(t, 0.0, 1.0) * 255.0)), bgr;
  cv::applyColorMap(one, bgr, cv::COLORMAP_TURBO);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

struct ProjectFlags {
  std::string cloud, image, intrinsics, extrinsic, out, csv, colour = "depth";
  int point_size_px = 2;
  bool skip_nan = false;
};

void project_command(const ProjectFlags& f) {
  cloud::CloudReadOptions ro;
  ro.skip_non_finite = f.skip_nan;
  const cloud::PointCloud c = cloud::read_cloud(f.cloud, ro).cloud;
  const io::CalibrationRecord cal = io::read_calibration(f.intrinsics);
  const io::ExtrinsicRecord ext = io::read_extrinsic(f.extrinsic);
  cv::Mat img = dataset::read_image_bgr(f.image);
  const camera::Intrinsics& k = cal.cam0.intrinsics;
  require(img.cols == k.width && img.rows == k.height,
          f.image + " is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " but " + f.intrinsics +
              " is calibrated for " + std::to_string(k.width) + "x" + std::to_string(k.height) +
              ": wrong camera, or a resized image?");
  Stopwatch sw;
  const cloud::ProjectionResult r = cloud::project_cloud(c, k, ext.camera_from_lidar);
  const double ms = sw.elapsed_ms();
  // Colour scale over the visible points' 2nd..98th percentile, robust to a few far returns.
  std::vector<float> key;
  for (const cloud::ProjectedPoint& p : r.points) {
    const cloud::LidarPoint& q = c.points[p.index];
    key.push_back(f.colour == "depth" ? p.depth_m : f.colour == "intensity" ? q.intensity : f.colour == "ring" ? q.ring : q.z);
  }
  std::vector<float> sorted = key;
  std::sort(sorted.begin(), sorted.end());
  const float lo = sorted.empty() ? 0 : sorted[sorted.size() * 2 / 100], hi = sorted.empty() ? 1 : sorted[sorted.size() * 98 / 100];
  std::string csv = "index,x_m,y_m,z_m,u_px,v_px,depth_m\n";
  char b[200];
  for (size_t i = 0; i < r.points.size(); ++i) {
    const cloud::ProjectedPoint& p = r.points[i];
    const double t = hi > lo ? (key[i] - lo) / (hi - lo) : 0.5;
    cv::circle(img, cv::Point(cvRound(p.u), cvRound(p.v)), f.point_size_px, turbo(f.colour == "depth" ? 1 - t : t),
               cv::FILLED, cv::LINE_AA);
    const cloud::LidarPoint& q = c.points[p.index];
    std::snprintf(b, sizeof b, "%u,%.4f,%.4f,%.4f,%.2f,%.2f,%.4f\n", p.index, q.x, q.y, q.z, p.u, p.v, p.depth_m);
    csv += b;
  }
  std::vector<uchar> png;
  require(cv::imencode(".png", img, png), "cannot encode the overlay as PNG");
  io::write_file_atomic(f.out, std::string(png.begin(), png.end()));
  if (!f.csv.empty()) io::write_file_atomic(f.csv, csv);
  std::snprintf(b, sizeof b, "projected %zu points in %.2f ms; %zu behind the camera, %zu outside the image\n",
                r.points.size(), ms, r.behind, r.outside);
  std::cout << b << "wrote " << f.out << "\nprojected=" << r.points.size() << " of " << c.size() << "\n";
}

}  // namespace

void add_cloud_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "cloud", "Point clouds: inspect and convert PCD, PLY and KITTI .bin files");

  auto* info = group.add_subcommand("info", "Print a cloud file's format, fields, size and bounds");
  auto path = std::make_shared<std::string>();
  auto skip_nan = std::make_shared<bool>(false);
  info->add_option("--cloud", *path, "Cloud file (.pcd, .ply, .bin)")->required();
  info->add_flag("--skip-nan", *skip_nan, "Skip points with NaN coordinates (organised clouds) instead of refusing");
  info->callback([&context, path, skip_nan] {
    cloud::CloudReadOptions o;
    o.skip_non_finite = *skip_nan;
    print_info(cloud::read_cloud(*path, o));
    context.exit_code = 0;
  });

  auto* convert = group.add_subcommand("convert", "Convert a cloud file; the output format follows --out's extension");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto encoding = std::make_shared<std::string>("binary");
  auto skip = std::make_shared<bool>(false);
  convert->add_option("--cloud", *in, "Input cloud file")->required();
  convert->add_option("--out", *out, "Output file (.pcd, .ply, .bin)")->required();
  convert->add_option("--encoding", *encoding, "ascii | binary | binary_compressed (PCD only)")
      ->check(CLI::IsMember({"ascii", "binary", "binary_compressed"}));
  convert->add_flag("--skip-nan", *skip, "Drop points with NaN coordinates instead of refusing");
  convert->callback([&context, in, out, encoding, skip] {
    cloud::CloudReadOptions o;
    o.skip_non_finite = *skip;
    const cloud::CloudReadResult r = cloud::read_cloud(*in, o);
    cloud::write_cloud(*out, r.cloud, *encoding);
    std::cout << "wrote " << *out << " (" << r.cloud.size() << " points)\n";
    context.exit_code = 0;
  });

  auto pf = std::make_shared<ProjectFlags>();
  auto* project = group.add_subcommand("project", "Draw a cloud's points on an image through intrinsics and camera_from_lidar");
  project->add_option("--cloud", pf->cloud, "Cloud file (.pcd, .ply, .bin)")->required();
  project->add_option("--image", pf->image, "The camera image taken with the scan")->required();
  project->add_option("--intrinsics", pf->intrinsics, "Camera calibration (any file furrow export reads)")->required();
  project->add_option("--extrinsic", pf->extrinsic, "camera_from_lidar (YAML, JSON, TF line or URDF)")->required();
  project->add_option("--out", pf->out, "Overlay PNG")->required();
  project->add_option("--csv", pf->csv, "Per visible point: index,x_m,y_m,z_m,u_px,v_px,depth_m");
  project->add_option("--colour", pf->colour, "depth | intensity | ring | height")
      ->check(CLI::IsMember({"depth", "intensity", "ring", "height"}));
  project->add_option("--point-size", pf->point_size_px, "Dot radius in pixels")->check(CLI::Range(1, 20));
  project->add_flag("--skip-nan", pf->skip_nan, "Skip points with NaN coordinates instead of refusing");
  project->callback([&context, pf] {
    project_command(*pf);
    context.exit_code = 0;
  });

  auto ground_flags = std::make_shared<ObstacleFlags>();
  auto* ground = group.add_subcommand("ground", "Fit the ground plane (RANSAC with the adaptive iteration count)");
  ground_flags->add_to(ground);
  ground->callback([&context, ground_flags] {
    const cloud::ObstacleResult r = cloud::detect_obstacles(ground_flags->read(), ground_flags->options());
    print_ground(r.ground, r.filtered.size());
    print_timings(r.timings);
    if (!ground_flags->csv.empty()) {
      std::string csv = "x,y,z,height_m,class\n";
      const char* names[] = {"dropped", "ground", "obstacle", "above", "noise"};
      char b[160];
      for (size_t i = 0; i < r.filtered.size(); ++i) {
        const cloud::LidarPoint& p = r.filtered.points[i];
        std::snprintf(b, sizeof b, "%.4f,%.4f,%.4f,%.4f,%s\n", p.x, p.y, p.z, r.ground.signed_distance(p),
                      names[r.point_class[i]]);
        csv += b;
      }
      io::write_file_atomic(ground_flags->csv, csv);
    }
    std::cout << "ground_points=" << r.ground.inliers << " points=" << r.filtered.size() << "\n";
    context.exit_code = 0;
  });

  auto cluster_flags = std::make_shared<ObstacleFlags>();
  auto* clusters = group.add_subcommand(
      "clusters", "Obstacles: ground removal, the height band over the ground, then Euclidean clustering");
  cluster_flags->add_to(clusters);
  clusters->callback([&context, cluster_flags] {
    const cloud::ObstacleResult r = cloud::detect_obstacles(cluster_flags->read(), cluster_flags->options());
    print_ground(r.ground, r.filtered.size());
    std::string csv = "id,x_m,y_m,z_m,size_x_m,size_y_m,size_z_m,points,distance_m,bearing_deg\n";
    char b[256];
    for (size_t i = 0; i < r.obstacles.size(); ++i) {
      const cloud::Cluster& c = r.obstacles[i];
      const Eigen::Vector3d s = c.size();
      // Distance and bearing in the LiDAR frame's ground plane: bearing positive to the left (+y).
      const double dist = std::hypot(c.centroid.x(), c.centroid.y());
      const double bearing = std::atan2(c.centroid.y(), c.centroid.x()) * 180.0 / 3.14159265358979323846;
      std::snprintf(b, sizeof b, "%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%zu,%.3f,%.2f\n", i, c.centroid.x(), c.centroid.y(),
                    c.centroid.z(), s.x(), s.y(), s.z(), c.indices.size(), dist, bearing);
      csv += b;
      std::snprintf(b, sizeof b, "obstacle %zu at %.2f m, bearing %+.1f deg, %.2f x %.2f x %.2f m, %zu points\n", i,
                    dist, bearing, s.x(), s.y(), s.z(), c.indices.size());
      std::cout << b;
    }
    print_timings(r.timings);
    if (!cluster_flags->csv.empty()) io::write_file_atomic(cluster_flags->csv, csv);
    std::cout << "obstacles=" << r.obstacles.size() << " points=" << r.filtered.size() << "\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
