// The simulated camera's view of a field scene (the same Scene the LiDAR scans): per-pixel ray
// casting through the lens model, simple sun + sky lighting, adaptive supersampling at object
// and board-square boundaries, then the shared imaging chain. Colour (BGR, 8 bit).
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

#include "core/camera/pose.h"
#include "core/synth/imaging.h"
#include "core/synth/ray_map.h"
#include "core/synth/scene.h"

namespace furrow::synth {

cv::Mat render_scene_image(const Scene& scene, const RayMap& rays, const camera::Pose& world_from_camera,
                           const ImagingOptions& imaging, std::uint64_t noise_seed);

}  // namespace furrow::synth
