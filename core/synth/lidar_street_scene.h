// Ordinary camera + VLP-16 scenes with no calibration target, for targetless extrinsic
// refinement and drift checks (core/calib/lidar_refine.h): poles and posts (some leaning, as
// fence and trellis posts do, so edges are not all vertical), diagonal braces, boxes, tree
// trunks, a wall, on flat ground, rendered into the camera image and scanned by the LiDAR with
// the same ray caster (scene.h, scene_image.h, lidar.h) and a known camera_from_lidar.
// `featureless` leaves only the flat ground: the case where no refinement can be trusted.
// Same options and seed, same output.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "core/camera/camera_model.h"
#include "core/camera/pose.h"
#include "core/synth/imaging.h"
#include "core/synth/lidar.h"
#include "core/synth/scene.h"

namespace furrow::synth {

struct LidarStreetOptions {
  camera::Intrinsics camera;               // default: default_camera() (1280 x 720)
  SpinningLidar lidar;                     // VLP-16, the camera's 120-degree sector only
  camera::Pose camera_from_lidar;          // default: default_camera_from_lidar()
  ImagingOptions imaging;                  // supersampling lowered to 2 (speed; edges stay sub-pixel)
  int frames = 2;                          // one fresh scene per frame, as the rig drives on
  int poles = 8;                           // posts 5-8 cm thick, 1.5-3 m tall, up to 25 degrees off vertical
  int braces = 6;                          // diagonal struts 30-60 degrees from the ground
  int boxes = 4;                           // crates and bales 0.3-0.9 m
  int trees = 3;                           // trunks 12-20 cm thick, 3-4 m tall
  bool wall = true;                        // a shed wall 12-16 m ahead, narrower than the view
  bool featureless = false;                // flat ground only (overrides the counts above)
  double lidar_height_m = 1.0;
  double min_distance_m = 2.5;             // objects from the LiDAR
  double max_distance_m = 11.0;
  bool render_images = true;
  std::uint64_t seed = 1;

  LidarStreetOptions();
  void validate() const;
};

struct LidarStreetFrame {
  Scene scene;                             // world: z up, ground z = 0
  LidarScan scan;                          // sensor frame
  cv::Mat image;                           // BGR 8 bit; empty unless render_images
};

struct LidarStreetScenes {
  LidarStreetOptions options;
  camera::Pose camera_from_lidar;          // truth
  std::vector<LidarStreetFrame> frames;
};

LidarStreetScenes simulate_lidar_street(const LidarStreetOptions& options);

// Writes image_NNN.png, cloud_NNN.pcd (binary), intrinsics.yaml (OpenCV), extrinsic_truth.yaml
// (camera_from_lidar as `furrow refine lidar --extrinsic` reads it) and, when
// `perturb_deg` or `perturb_m` is non-zero, extrinsic_start.yaml: the truth rotated by
// perturb_deg about a fixed oblique axis and shifted by perturb_m along another, a drifted
// extrinsic to try the refinement on.
LidarStreetScenes write_lidar_street_set(LidarStreetOptions options, const std::filesystem::path& out, double perturb_deg = 0,
                                         double perturb_m = 0);

// The perturbation write_lidar_street_set applies: rotation about (1, -2, 1.5)/|.| by `deg`
// (in the camera frame) and translation along (2, 1, -1)/|.| by `m`.
camera::Pose perturb_extrinsic(const camera::Pose& camera_from_lidar, double deg, double m);

}  // namespace furrow::synth
