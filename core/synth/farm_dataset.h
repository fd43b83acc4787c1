// Writes a farm-scene dataset for `furrow synth aisle|rows|beds`: images/NNN.png, masks/NNN.png
// (255 = road or plant) and truth.yaml (cv::FileStorage YAML) with camera_matrix,
// distortion_coefficients, camera height and tilt, and per image its file, mask,
// lateral_offset_m, heading_deg and the true navigation line in pixels. Bent rows
// (curvature_per_m != 0) add the curvature, and each image's pose is then taken from the centre
// line at the camera (pose_from_centre_line), with the rendered pose as camera_x_m and
// camera_heading_deg.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/synth/farm_scene.h"
#include "core/util/progress.h"

namespace furrow::synth {

enum class FarmSceneKind { Aisle, Rows, Beds };

struct FarmDatasetOptions {
  FarmSceneKind kind = FarmSceneKind::Aisle;
  AisleOptions aisle;            // used when kind == Aisle
  RowsOptions rows;              // used when kind == Rows
  BedsOptions beds;              // used when kind == Beds
  uint64_t seed = 1;             // same seed, same bytes
  std::vector<FarmPose> poses;   // one image per pose
};

struct FarmDatasetReport {
  int images_written = 0;
  std::filesystem::path truth_path;
  double ms = 0;  // wall time of the whole write
};

// Pairs the comma lists element by element (a list of one value is repeated), then repeats the
// pairs up to `views` images (views <= 0: one image per pair). With both lists empty, `views`
// random poses (|offset| <= 0.15 m, |heading| <= 10 deg) are drawn from `seed`.
// Every pose gets an along-aisle position drawn from `seed` so lamps and debris differ per view.
std::vector<FarmPose> pair_poses(const std::vector<double>& offsets_m, const std::vector<double>& headings_deg,
                                 int views, uint64_t seed, double along_period_m);

FarmDatasetReport write_farm_dataset(const std::filesystem::path& out_dir, const FarmDatasetOptions& options,
                                     const Progress& progress = {});

}  // namespace furrow::synth
