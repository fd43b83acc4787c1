// `furrow synth aisle|rows|beds --out DIR [--seed N] [--views N] --offset-m LIST --heading-deg LIST
// [--curvature-per-m K]`:
// renders the farm scenes with their masks and truth.yaml (core/synth/farm_dataset.h).
#include <iostream>
#include <memory>

#include "app/cli/command.h"
#include "core/synth/farm_dataset.h"

namespace furrow::app {
namespace {

struct FarmArgs {
  std::string out;
  uint64_t seed = 1;
  int views = 0;
  std::vector<double> offsets_m;
  std::vector<double> headings_deg;
  int width = 1280, height = 720;
  double camera_height_m = -1, tilt_deg = -100;
  double noise_sigma = 2.5;
  int supersample = 2;
  double exposure = 1.0, colour_temperature_k = 6500, shadow_strength = 0;
  double along_m = 0;
  double curvature_per_m = 0;
};

void add_farm_subcommand(CLI::App& group, CommandContext& context, synth::FarmSceneKind kind) {
  const bool aisle = kind == synth::FarmSceneKind::Aisle, beds = kind == synth::FarmSceneKind::Beds;
  auto* cmd = group.add_subcommand(aisle ? "aisle" : beds ? "beds" : "rows",
                                   aisle  ? "Caged poultry-house aisle images with road masks and truth.yaml"
                                   : beds ? "Vegetable-bed images (green and red heads, weeds) with plant masks and truth.yaml"
                                          : "Maize-row images with plant masks and truth.yaml");
  auto a = std::make_shared<FarmArgs>();
  cmd->add_option("--out", a->out, "Output folder (images/, masks/, truth.yaml)")->required();
  cmd->add_option("--seed", a->seed, "Scene and noise seed: same seed, same bytes");
  cmd->add_option("--views", a->views, "Number of images (default: one per offset/heading pair, or 4 random)");
  cmd->add_option("--offset-m", a->offsets_m, "Lateral offsets of the camera, metres, comma list (+ = right)")
      ->delimiter(',');
  cmd->add_option("--heading-deg", a->headings_deg, "Heading errors, degrees, comma list (+ = turned right)")
      ->delimiter(',');
  cmd->add_option("--width", a->width, "Image width in pixels")->check(CLI::Range(16, 8192));
  cmd->add_option("--height", a->height, "Image height in pixels")->check(CLI::Range(16, 8192));
  cmd->add_option("--camera-height", a->camera_height_m,
                  aisle  ? "Camera height above the floor, m (default 0.45)"
                  : beds ? "Camera height, m (default 0.8)"
                         : "Camera height, m (default 1.0)");
  cmd->add_option("--tilt-deg", a->tilt_deg, aisle  ? "Downward tilt, degrees (default 8)"
                                                     : beds ? "Downward tilt, degrees (default 30)"
                                                            : "Downward tilt, degrees (default 25)");
  cmd->add_option("--noise", a->noise_sigma, "Sensor noise sigma, 8-bit units")->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--supersample", a->supersample, "Rays per pixel side")->check(CLI::Range(1, 8));
  cmd->add_option("--exposure", a->exposure, "Light: exposure factor (default 1)")->check(CLI::Range(0.05, 20.0));
  cmd->add_option("--colour-temperature", a->colour_temperature_k, "Light: colour temperature, K (default 6500)")
      ->check(CLI::Range(1000.0, 40000.0));
  cmd->add_option("--shadows", a->shadow_strength, "Light: cast-shadow strength 0..0.95 (default 0)")
      ->check(CLI::Range(0.0, 0.95));
  cmd->add_option("--along-m", a->along_m,
                  "Start the views this far along the aisle or rows, m (default 0): the same field (seed), other plants")
      ->check(CLI::Range(-1e4, 1e4));
  if (!aisle)
    cmd->add_option("--curvature-per-m", a->curvature_per_m,
                    "Bend the rows: x = x_row + curvature/2 * y^2 (default 0, straight); the offsets and headings are then "
                    "from the bent centre line at each view's place along it, as truth.yaml gives them")
        ->check(CLI::Range(-0.2, 0.2));
  cmd->callback([&context, a, kind, aisle, beds] {
    synth::FarmDatasetOptions o;
    o.kind = kind;
    o.seed = a->seed;
    synth::FarmCamera& cam = aisle ? o.aisle.camera : beds ? o.beds.camera : o.rows.camera;
    cam.width = a->width;
    cam.height = a->height;
    if (a->camera_height_m > 0) cam.height_m = a->camera_height_m;
    if (a->tilt_deg > -90) cam.tilt_deg = a->tilt_deg;
    o.aisle.noise_sigma = o.rows.noise_sigma = o.beds.noise_sigma = a->noise_sigma;
    o.aisle.supersample = o.rows.supersample = o.beds.supersample = a->supersample;
    synth::FarmLight light;
    light.exposure = a->exposure;
    light.colour_temperature_k = a->colour_temperature_k;
    light.shadow_strength = a->shadow_strength;
    light.shadow_seed = a->seed + 99;
    o.aisle.light = o.rows.light = o.beds.light = light;
    o.rows.curvature_per_m = o.beds.curvature_per_m = a->curvature_per_m;
    o.poses = synth::pair_poses(a->offsets_m, a->headings_deg, a->views, a->seed,
                                aisle  ? o.aisle.lamp_spacing_m
                                : beds ? 4 * o.beds.plant_spacing_m
                                       : 4 * o.rows.plant_spacing_m);
    for (synth::FarmPose& p : o.poses) {
      p.along_m += a->along_m;
      p = synth::pose_along_centre_line(p, a->curvature_per_m);  // bent rows: from the line where the view is
    }
    const synth::FarmDatasetReport r = synth::write_farm_dataset(a->out, o);
    std::cout << "wrote " << r.images_written << " images, masks and " << r.truth_path.string() << " in "
              << static_cast<int>(r.ms) << " ms\n";
    context.exit_code = 0;
  });
}

}  // namespace

void add_synth_farm_commands(CLI::App& root, CommandContext& context) {
  CLI::App& group = subcommand_group(root, "synth", "Synthetic captures with exact ground truth");
  add_farm_subcommand(group, context, synth::FarmSceneKind::Aisle);
  add_farm_subcommand(group, context, synth::FarmSceneKind::Rows);
  add_farm_subcommand(group, context, synth::FarmSceneKind::Beds);
}

}  // namespace furrow::app
