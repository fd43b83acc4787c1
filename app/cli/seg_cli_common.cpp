// Shared segmentation CLI options.
#include "app/cli/seg_cli_common.h"

#include <algorithm>

#include "core/seg/preset_io.h"
#include "core/util/error.h"

namespace furrow::app {

void add_seg_options(CLI::App& cmd, SegArgs& a) {
  cmd.add_option("--factor", a.factor, "Colour factor: preset (4B-3R-2G, 2G-R-B, R-G, ExG-ExR, CIVE, G>R&G>B) or a,b,c");
  cmd.add_option("--threshold", a.threshold, "otsu | fixed:T | local:KxL[:GAIN]");
  cmd.add_option("--range", a.range, "Range handling: minmax (default) | clamp");
  cmd.add_option("--morphology", a.morphology, "none (default) | open | close | open-close");
  cmd.add_option("--morph-kernel", a.morph_kernel_px, "Morphology kernel side, pixels (default 5)");
  cmd.add_option("--flatten-light", a.flatten_light_px,
                 "Divide out local light (cast shadows) first: brightness blur sigma, pixels (0 = off, default)")
      ->check(CLI::Range(0.0, 1000.0));
  cmd.add_option("--smooth", a.smooth_px,
                 "Gaussian blur of the frame before the index: sigma, pixels (0 = off, default; the tuner tries 0.5-1)")
      ->check(CLI::Range(0.0, seg::kMaxSmoothSigmaPx));
  cmd.add_option("--preset", a.preset, "Preset YAML from `furrow segment tune --save-preset`");
}

seg::SegmentOptions make_segment_options(const SegArgs& a) {
  seg::SegmentOptions o = a.preset.empty() ? seg::SegmentOptions{} : seg::load_preset(a.preset);
  if (!a.factor.empty()) o.factor = seg::parse_factor(a.factor);
  if (!a.threshold.empty()) o.threshold = seg::parse_threshold(a.threshold);
  if (!a.range.empty()) o.range = seg::range_mode_from_string(a.range);
  if (!a.morphology.empty()) o.morphology = seg::morphology_from_string(a.morphology);
  if (a.morph_kernel_px > 0) o.morph_kernel_px = a.morph_kernel_px;
  if (a.flatten_light_px >= 0) o.flatten_light_sigma_px = a.flatten_light_px;
  if (a.smooth_px >= 0) o.smooth_sigma_px = a.smooth_px;
  return o;
}

std::string factor_spec(const seg::Factor& f) {
  if (f.kind == seg::FactorKind::GreenDominant) return "G>R&G>B";
  for (const std::string& name : seg::preset_names())
    if (name == f.name && name.find(' ') == std::string::npos) return name;
  return seg::factor_to_string(f);
}

}  // namespace furrow::app
