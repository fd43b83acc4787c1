// Segmentation presets as YAML for the robot's runtime (cv::FileStorage, so the robot reads them
// with plain OpenCV): factor weights, range handling, threshold, morphology.
#pragma once
#include <filesystem>
#include <string>

#include "core/seg/segment.h"

namespace furrow::seg {

// Keys: furrow_preset (format version 1), factor (display name), kind (linear | green_dominant),
// weights_rgb [r, g, b], offset, range (minmax | clamp), threshold (otsu | fixed:T | local:KxL[:G]),
// morphology (none | open | close | open-close), morph_kernel_px. Written atomically.
void save_preset(const std::filesystem::path& path, const SegmentOptions& options);

// Throws furrow::Error naming the file and the missing or bad key.
SegmentOptions load_preset(const std::filesystem::path& path);

// The same from the file's bytes; `source` names the file in messages (fuzz targets call this).
SegmentOptions decode_preset(const std::string& text, const std::string& source);

}  // namespace furrow::seg
