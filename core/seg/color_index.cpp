// Preset table and SPEC parsing for colour-index factors.
#include "core/seg/color_index.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/util/error.h"

namespace furrow::seg {
namespace {

Factor linear(const std::string& name, double r, double g, double b, double offset = 0) {
  Factor f;
  f.kind = FactorKind::Linear;
  f.r = r;
  f.g = g;
  f.b = b;
  f.offset = offset;
  f.name = name;
  return f;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  s.erase(std::remove_if(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }), s.end());
  return s;
}

bool is_integer(double v) { return std::abs(v - std::round(v)) < 1e-12; }

// Parses a formula like "4B-3R-2G", "2G-R-B" or "0.5R+G"; false when it is not one.
bool parse_formula(const std::string& key, std::array<double, 3>& w) {
  w = {0, 0, 0};
  size_t i = 0;
  bool any = false;
  while (i < key.size()) {
    double sign = 1;
    if (key[i] == '+' || key[i] == '-') {
      sign = key[i] == '-' ? -1 : 1;
      ++i;
    } else if (any) {
      return false;
    }
    size_t start = i;
    while (i < key.size() && (std::isdigit(static_cast<unsigned char>(key[i])) || key[i] == '.')) ++i;
    double mag = 1;
    if (i > start) {
      try {
        mag = std::stod(key.substr(start, i - start));
      } catch (const std::exception&) {
        return false;
      }
    }
    if (i >= key.size()) return false;
    const char c = key[i++];
    const int idx = c == 'r' ? 0 : c == 'g' ? 1 : c == 'b' ? 2 : -1;
    if (idx < 0) return false;
    w[idx] += sign * mag;
    any = true;
  }
  return any;
}

}  // namespace

bool Factor::is_small_integer() const {
  if (kind != FactorKind::Linear) return true;
  // Weights that all round to 0 without being 0 (e.g. 1e-13) are not integers for this purpose:
  // the fast path would see an all-zero factor. Scaling them (the rounded path) keeps their
  // direction. An all-zero factor stays integral (a constant index, an empty mask).
  const double sum = std::abs(std::round(r)) + std::abs(std::round(g)) + std::abs(std::round(b));
  const bool all_zero = r == 0 && g == 0 && b == 0;
  return is_integer(r) && is_integer(g) && is_integer(b) && (sum > 0 || all_zero) && sum <= 128.0;
}

std::vector<Factor> presets() {
  Factor rule;
  rule.kind = FactorKind::GreenDominant;
  rule.name = "G>R and G>B";
  return {
      linear("4B-3R-2G", -3, -2, 4),
      linear("2G-R-B", -1, 2, -1),
      linear("R-G", 1, -1, 0),
      // ExG - ExR = (2G - R - B) - (1.4R - G)
      linear("ExG-ExR", -2.4, 3, -1),
      // CIVE = 0.441R - 0.811G + 0.385B + 18.78745 is LOW on plants; negated so plants are high.
      linear("CIVE", -0.441, 0.811, -0.385, -18.78745),
      rule,
  };
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  for (const Factor& f : presets()) names.push_back(f.name);
  return names;
}

Factor parse_factor(const std::string& spec) {
  const std::string key = lower(spec);
  for (const Factor& f : presets())
    if (lower(f.name) == key) return f;
  if (key == "exg") return presets()[1];
  if (key == "g>r&g>b" || key == "g>r&&g>b" || key == "g>randg>b" || key == "rule") return presets().back();

  std::array<double, 3> w{};
  if (key.find(',') == std::string::npos && parse_formula(key, w) && (w[0] != 0 || w[1] != 0 || w[2] != 0)) {
    Factor f = linear(spec, w[0], w[1], w[2]);
    f.name = factor_to_string(f);
    return f;
  }
  // "a,b,c": weights of R, G, B.
  std::stringstream ss(spec);
  std::string item;
  int n = 0;
  bool ok = true;
  while (std::getline(ss, item, ',')) {
    if (n >= 3) {
      ok = false;
      break;
    }
    try {
      size_t used = 0;
      w[n] = std::stod(item, &used);
      while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
      if (used != item.size()) ok = false;
    } catch (const std::exception&) {
      ok = false;
    }
    ++n;
  }
  if (!ok || n != 3) {
    std::string names;
    for (const std::string& p : preset_names()) names += (names.empty() ? "" : ", ") + p;
    throw Error("unknown colour factor '" + spec + "': give a preset (" + names +
                ") or three weights of R,G,B such as \"-3,-2,4\" or a formula such as \"5B-3R-3G\"");
  }
  require(std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2]),
          "colour factor '" + spec + "' has a weight that is not a finite number");
  require(w[0] != 0 || w[1] != 0 || w[2] != 0, "colour factor '" + spec + "' has all weights zero");
  Factor f = linear(spec, w[0], w[1], w[2]);
  f.name = factor_to_string(f);
  return f;
}

std::string factor_to_string(const Factor& factor) {
  if (factor.kind == FactorKind::GreenDominant) return "G>R and G>B";
  struct Term {
    double w;
    char c;
  };
  std::array<Term, 3> terms{{{factor.r, 'R'}, {factor.g, 'G'}, {factor.b, 'B'}}};
  // Positive weights first, then by magnitude: "4B-3R-2G", "2G-R-B".
  std::stable_sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) {
    if ((a.w > 0) != (b.w > 0)) return a.w > 0;
    return std::abs(a.w) > std::abs(b.w);
  });
  const bool integers = is_integer(factor.r) && is_integer(factor.g) && is_integer(factor.b);
  std::string out;
  for (const Term& t : terms) {
    if (t.w == 0) continue;
    const double mag = std::abs(t.w);
    std::string num;
    if (integers) {
      const long long v = std::llround(mag);
      num = v == 1 ? "" : std::to_string(v);
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", mag);
      num = buf;
    }
    if (out.empty())
      out += (t.w < 0 ? "-" : "") + num + t.c;
    else
      out += (t.w < 0 ? "-" : "+") + num + t.c;
  }
  return out.empty() ? "0" : out;
}

}  // namespace furrow::seg
