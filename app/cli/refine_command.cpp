// `furrow refine lidar --image I... --cloud C... --intrinsics CAM.yaml --extrinsic EXT.yaml --out FILE`:
// targetless drift check and refinement of camera_from_lidar on ordinary scenes
// (core/calib/lidar_refine.h), and `furrow synth lidarscene --out DIR`: simulated scenes to try it on.
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/command.h"
#include "core/calib/lidar_refine.h"
#include "core/cloud/cloud_file.h"
#include "core/dataset/formats.h"
#include "core/io/calibration_file.h"
#include "core/io/extrinsic_file.h"
#include "core/synth/capture_set.h"
#include "core/synth/lidar_street_scene.h"
#include "core/util/error.h"

namespace furrow::app {
namespace {

struct RefineArgs {
  std::vector<std::string> images, clouds;
  std::string intrinsics, extrinsic, out;
  double search_deg = 5.0, search_m = 0.15;
};

std::string base(const std::string& path) { return std::filesystem::path(path).filename().string(); }

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// The output format from the file's extension, as a robot's loader expects it.
io::ExtrinsicFormat format_from_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".yaml" || ext == ".yml") return io::ExtrinsicFormat::Yaml;
  if (ext == ".json") return io::ExtrinsicFormat::Json;
  if (ext == ".urdf" || ext == ".xml") return io::ExtrinsicFormat::Urdf;
  if (ext == ".tf" || ext == ".txt") return io::ExtrinsicFormat::Tf;
  throw Error("--out " + path + ": name it .yaml, .json, .urdf or .tf (a static_transform_publisher line) to choose the format");
}

void run_refine(const RefineArgs& a) {
  require(!a.images.empty() && a.images.size() == a.clouds.size(),
          "--image has " + std::to_string(a.images.size()) + " files but --cloud has " + std::to_string(a.clouds.size()) +
              ": give one cloud per image, in the same order");
  const io::ExtrinsicFormat out_format = format_from_extension(a.out);
  const io::CalibrationRecord cam = io::read_calibration(a.intrinsics);
  const io::ExtrinsicRecord given = io::read_extrinsic(a.extrinsic);
  std::vector<calib::LidarRefineFrame> frames(a.images.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].name = base(a.images[i]) + " + " + base(a.clouds[i]);
    frames[i].image = dataset::read_image_bgr(a.images[i]);
    frames[i].cloud = cloud::read_cloud(a.clouds[i]).cloud;
    if (given.lidar_range_offset_m != 0) {
      // The extrinsic carries a range offset: apply it as the overlay and the robot do.
      for (cloud::LidarPoint& p : frames[i].cloud.points) {
        const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
        if (r <= 0) continue;
        const float s = static_cast<float>((r + given.lidar_range_offset_m) / r);
        p.x *= s, p.y *= s, p.z *= s;
      }
    }
  }
  calib::LidarRefineOptions options;
  options.search_rotation_deg = a.search_deg;
  options.search_translation_m = a.search_m;
  const calib::LidarRefineResult r = calib::refine_camera_lidar(cam.cam0.intrinsics, given.camera_from_lidar, frames, options);

  std::cout << std::left << std::setw(36) << "frame" << std::right << std::setw(8) << "edges" << std::setw(9) << "in view" << std::setw(9)
            << "img edge" << std::setw(8) << "given" << std::setw(9) << "refined\n";
  for (const calib::LidarRefineFrameReport& f : r.frames)
    std::cout << std::left << std::setw(36) << f.name << std::right << std::setw(8) << f.lidar_edge_points << std::setw(9)
              << f.edge_points_in_view << std::setw(8) << fixed(100 * f.image_edge_fraction, 1) << "%" << std::setw(8)
              << fixed(f.score_given, 3) << std::setw(8) << fixed(f.score_refined, 3) << "\n";
  std::cout << std::left << std::setw(36) << "total" << std::right << std::setw(34) << fixed(r.score_given, 3) << std::setw(8)
            << fixed(r.score_refined, 3) << "\n";
  std::cout << "drift check: " << fixed(100 * r.fraction_lower_given, 1) << "% of neighbours score lower at the given extrinsic, "
            << fixed(100 * r.fraction_lower_refined, 1) << "% at the refined one; peak contrast " << fixed(r.peak_contrast, 3) << "\n";
  std::cout << "change: rotation " << fixed(r.rotation_change_deg, 3) << " deg, LiDAR origin " << fixed(r.translation_change_m * 1000, 1)
            << " mm (" << r.evaluations << " score evaluations)\n";
  const Eigen::Matrix4d m = r.refined_camera_from_lidar.matrix();
  std::cout << "camera_from_lidar (LiDAR points into the camera frame: x right, y down, z forward):\n";
  for (int i = 0; i < 4; ++i)
    std::cout << "  " << fixed(m(i, 0), 6) << " " << fixed(m(i, 1), 6) << " " << fixed(m(i, 2), 6) << " " << fixed(m(i, 3), 4) << "\n";
  std::cout << "verdict: " << calib::to_string(r.verdict) << ": " << r.reason << "\n";
  io::ExtrinsicRecord out = given;
  out.camera_from_lidar = r.refined_camera_from_lidar;
  if (r.verdict != calib::RefineVerdict::Insufficient && r.rotation_change_deg > 0) out.sigma.reset();  // the board solver's sigma no longer applies
  io::write_extrinsic(out, out_format, a.out);
  std::cout << "wrote " << a.out << (r.verdict == calib::RefineVerdict::Insufficient ? " (the given extrinsic, unchanged)" : "") << "\n";
  std::cout << "verdict=" << calib::to_string(r.verdict) << " rotation_change_deg=" << fixed(r.rotation_change_deg, 3)
            << " translation_change_m=" << fixed(r.translation_change_m, 4) << "\n";
}

}  // namespace

void add_refine_command(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "refine", "Check and refine a calibration on ordinary scenes, without a target");
  auto a = std::make_shared<RefineArgs>();
  CLI::App* cmd = group.add_subcommand(
      "lidar", "Drift check and targetless refinement of camera_from_lidar: LiDAR range edges against image edges (Levinson & Thrun)");
  cmd->add_option("--image", a->images, "Camera image(s); repeat or list several, one per cloud")->required();
  cmd->add_option("--cloud", a->clouds, "Cloud(s) (.pcd .ply .bin) taken with each image, same order")->required();
  cmd->add_option("--intrinsics", a->intrinsics, "Camera calibration file (any format Furrow reads)")->required();
  cmd->add_option("--extrinsic", a->extrinsic, "The current camera_from_lidar (YAML, JSON, TF line or URDF)")->required();
  cmd->add_option("--out", a->out, "Refined camera_from_lidar; format from the extension: .yaml .json .urdf .tf")->required();
  cmd->add_option("--search-deg", a->search_deg, "Search at most this rotation from the given extrinsic, degrees")
      ->capture_default_str()->check(CLI::Range(0.1, 30.0));
  cmd->add_option("--search-m", a->search_m, "Search at most this LiDAR-origin shift, metres")->capture_default_str()->check(CLI::Range(0.005, 1.0));
  cmd->callback([&context, a] {
    run_refine(*a);
    context.exit_code = 0;
  });

  CLI::App& synth = subcommand_group(root, "synth", "Rig simulator: synthetic captures with exact ground truth");
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(1);
  auto frames = std::make_shared<int>(4);
  auto width = std::make_shared<int>(1280);
  auto perturb_deg = std::make_shared<double>(2.0);
  auto perturb_m = std::make_shared<double>(0.05);
  auto featureless = std::make_shared<bool>(false);
  CLI::App* s = synth.add_subcommand(
      "lidarscene", "Camera + VLP-16 ordinary scenes (posts, braces, boxes, trunks, a wall) for `refine lidar`: images, clouds, truth");
  s->add_option("--out", *out, "Output folder (created if missing)")->required();
  s->add_option("--seed", *seed, "Random seed: the same seed gives the same files")->capture_default_str();
  s->add_option("--frames", *frames, "Frames, a fresh scene each")->capture_default_str()->check(CLI::Range(1, 100));
  s->add_option("--width", *width, "Image width in pixels (height 9/16 of it; same field of view)")->capture_default_str()->check(CLI::Range(160, 4096));
  s->add_option("--perturb-deg", *perturb_deg, "extrinsic_start.yaml: the truth rotated by this, degrees")->capture_default_str();
  s->add_option("--perturb-m", *perturb_m, "... and shifted by this, metres")->capture_default_str();
  s->add_flag("--featureless", *featureless, "Flat ground only: a scene refinement must refuse");
  s->callback([=, &context] {
    synth::LidarStreetOptions o;
    o.seed = *seed;
    o.frames = *frames;
    o.featureless = *featureless;
    o.camera = synth::resized(synth::default_camera(), *width, *width * 9 / 16);
    const synth::LidarStreetScenes sc = synth::write_lidar_street_set(o, *out, *perturb_deg, *perturb_m);
    size_t points = 0;
    for (const auto& f : sc.frames) points += f.scan.cloud.size();
    std::cout << "synth lidarscene: " << sc.frames.size() << " frames (" << points << " points" << (*featureless ? ", flat ground only" : "")
              << ") in " << *out << "; extrinsic_truth.yaml"
              << (*perturb_deg != 0 || *perturb_m != 0 ? ", extrinsic_start.yaml (" + fixed(*perturb_deg, 2) + " deg, " + fixed(*perturb_m, 3) + " m off)" : "")
              << "\n";
    context.exit_code = 0;
  });
}

}  // namespace furrow::app
