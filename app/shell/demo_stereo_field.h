// The demo's calibrated stereo scene: rectified pairs of the textured crop-row field (core/synth/
// stereo_field.h) with their exact depth, and the rig's stereo calibration as a workspace result,
// so the Features panel shows triangulated depth against truth on the built-in demo.
#pragma once
#include <filesystem>

#include "core/io/calibration_file.h"
#include "core/io/workspace.h"
#include "core/synth/stereo_field.h"

namespace furrow::app {

// Keys of the dataset's meta: "truth_depth" lists one 16-bit PNG per left image (depth along the
// left camera's z axis, `truth_depth_per_m` units per metre, 0 = unknown or beyond 65 m), and
// "calibration" names the stereo calibration result that belongs to the pairs.
inline constexpr const char* kTruthDepthKey = "truth_depth";
inline constexpr const char* kTruthDepthScaleKey = "truth_depth_per_m";
inline constexpr const char* kCalibrationKey = "calibration";

// Writes field_NNN_{left,right,depth}.png and rig_stereo.yaml into `folder` (inside the
// workspace) and adds the "simulated stereo field" dataset and the "simulated field rig (truth)"
// stereo calibration result to `workspace`. Deterministic; two 640x480 renders and six PNG
// writes, so it runs with the demo manifest rather than in the simulation job.
// The rig that rendered a field: identical pinhole cameras, no distortion, right_from_left a pure
// shift by the baseline, so the pairs are already rectified (rectification = identity).
io::CalibrationRecord field_rig(const synth::StereoField& field);

void add_stereo_field_demo(io::Workspace& workspace, const std::filesystem::path& folder, int demo_version);

}  // namespace furrow::app
