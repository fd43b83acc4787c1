// Options shared by `furrow segment eval` and `furrow navline`: --factor, --threshold, --range,
// --morphology, --flatten-light, --smooth, --preset (captures are read by core/dataset).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/seg/segment.h"

namespace furrow::app {

struct SegArgs {
  std::string factor;     // empty: from --preset or 4B-3R-2G
  std::string threshold;  // empty: from --preset or otsu
  std::string range;      // empty: from --preset or minmax
  std::string morphology; // empty: from --preset or none
  int morph_kernel_px = 0;
  double flatten_light_px = -1;  // < 0: from --preset or off
  double smooth_px = -1;         // < 0: from --preset or off
  std::string preset;     // YAML written by `segment tune --save-preset`
};

void add_seg_options(CLI::App& cmd, SegArgs& args);
// Flags override the preset, the preset overrides the defaults.
seg::SegmentOptions make_segment_options(const SegArgs& args);

// A SPEC without spaces that parse_factor reads back: the preset name or the formula.
std::string factor_spec(const seg::Factor& factor);

}  // namespace furrow::app
