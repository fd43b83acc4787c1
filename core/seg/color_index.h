// Colour-index factors that turn a BGR frame into one grey channel: a*R + b*G + c*B (the
// poultry-house paper's 4B-3R-2G, excess green 2G-R-B, R-G, ExG-ExR, CIVE) and the
// binocular-navigation paper's rule "G > R and G > B". The class of interest (road or plant)
// is always the HIGH side of the index, so every preset is oriented that way (CIVE is negated).
#pragma once
#include <string>
#include <vector>

namespace furrow::seg {

enum class FactorKind {
  Linear,        // index = r*R + g*G + b*B + offset
  GreenDominant  // rule G > R and G > B (eq. 18 of the binocular paper): binary, no threshold
};

struct Factor {
  FactorKind kind = FactorKind::Linear;
  double r = 0, g = 0, b = 0;  // weights of the R, G and B channels (values 0..255)
  double offset = 0;           // constant term (CIVE has one; irrelevant after min-max normalise)
  std::string name;            // preset name or the SPEC it was parsed from, e.g. "4B-3R-2G"

  // True when all weights are integers with sum |w| <= 128, the fast path's exact domain
  // (the index then fits int16 and equals the float pipeline's value exactly).
  bool is_small_integer() const;
};

// Preset names in display order: 4B-3R-2G, 2G-R-B, R-G, ExG-ExR, CIVE, "G>R and G>B".
std::vector<std::string> preset_names();
std::vector<Factor> presets();

// SPEC: a preset name (case-insensitive; "ExG" = 2G-R-B, "G>R&G>B" also accepted) or "a,b,c"
// meaning a*R + b*G + c*B. Throws furrow::Error naming the accepted forms otherwise.
Factor parse_factor(const std::string& spec);

// "4B-3R-2G"-style text for integer weights, "0.44R-0.81G+0.39B"-style otherwise.
// Term order follows the paper's habit: the largest positive weight first.
std::string factor_to_string(const Factor& factor);

}  // namespace furrow::seg
