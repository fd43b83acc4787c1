// Vegetable beds: round lettuce-like heads (green, or red-leaf in some rows) every 0.30 m in rows
// 0.45 m apart on dark moist soil, black drip tape between the rows, sparse small weeds. The
// camera stands between two rows; the class is every plant (heads and weeds), the rows are the
// heads only, so weeds are clutter the row finder must ignore.
#include <cmath>

#include "core/synth/farm_render.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {

using namespace farm;  // the renderer's vectors, colours and noise

namespace {

struct BedsShader {
  const BedsOptions& o;
  uint64_t seed;

  // Head coverage at floor point (x, y): 0 none; colour in `c`.
  bool head_at(double x, double y, Rgb& c) const {
    const double sp = o.row_spacing_m, ps = o.plant_spacing_m;
    x -= 0.5 * o.curvature_per_m * y * y;
    const auto row = static_cast<int64_t>(std::floor(x / sp));
    for (int64_t r = row - 1; r <= row + 1; ++r) {
      const double rx = (r + 0.5) * sp;
      if (std::abs(x - rx) > 0.2) continue;
      const bool red = hash01(seed + 80, r, 0) < o.red_variety_share;
      const auto j0 = static_cast<int64_t>(std::floor(y / ps));
      for (int64_t j = j0 - 1; j <= j0 + 1; ++j) {
        if (hash01(seed + 81, r, j) < o.missing_plant_share) continue;
        const double px = rx + 0.03 * (hash01(seed + 82, r, j) - 0.5);
        const double py = (j + 0.5) * ps + 0.05 * (hash01(seed + 83, r, j) - 0.5);
        const double dx = x - px, dy = y - py;
        const double radius = 0.09 + 0.04 * hash01(seed + 84, r, j);
        // Ruffled outline: the radius varies with the angle around the head.
        const double a = std::atan2(dy, dx);
        const double ruffle = 1.0 + 0.12 * std::sin(7 * a + 6.28 * hash01(seed + 85, r, j));
        const double d = std::hypot(dx, dy) / (radius * ruffle);
        if (d >= 1) continue;
        const double vein = 0.9 + 0.2 * fbm(seed + 86, x * 60, y * 60, 2);
        const Rgb heart{0.62, 0.80, 0.35}, outer{0.22, 0.52, 0.14};
        const Rgb red_outer{0.42, 0.14, 0.16};
        c = mix(heart, red ? red_outer : outer, std::pow(d, 0.8)) * vein;
        return true;
      }
    }
    return false;
  }

  bool weed_at(double x, double y, Rgb& c) const {
    const double cell = 0.12;
    const auto ci = static_cast<int64_t>(std::floor(x / cell)), cj = static_cast<int64_t>(std::floor(y / cell));
    if (hash01(seed + 90, ci, cj) >= 0.05 * o.weed_density) return false;
    const double wx = (ci + hash01(seed + 91, ci, cj)) * cell, wy = (cj + hash01(seed + 92, ci, cj)) * cell;
    const double r = 0.012 + 0.02 * hash01(seed + 93, ci, cj);
    if ((x - wx) * (x - wx) + (y - wy) * (y - wy) >= r * r) return false;
    c = Rgb{0.30, 0.55, 0.18} * (0.8 + 0.3 * hash01(seed + 94, ci, cj));
    return true;
  }

  Rgb soil_colour(double x, double y) const {
    const Rgb soil{0.26, 0.20, 0.15};  // moist, dark
    Rgb c = soil * (0.80 + 0.30 * fbm(seed + 95, x * 4, y * 4, 3) + 0.15 * (fbm(seed + 96, x * 50, y * 50, 2) - 0.5));
    // Drip tape midway between rows, 16 mm wide, black with a faint sheen.
    const double sp = o.row_spacing_m;
    const double xs = x - 0.5 * o.curvature_per_m * y * y;
    const double between = xs - sp * std::round(xs / sp);  // 0 midway between rows (rows at (k+0.5) sp)
    if (std::abs(between) < 0.008) c = Rgb{0.06, 0.06, 0.065} * (1.0 + 0.8 * (0.008 - std::abs(between)) / 0.008);
    return c;
  }

  farm::Shade operator()(const Vec3& c, const Vec3& d) const {
    farm::Shade s;
    if (!farm::hit_floor(c, d, Rgb{0.72, 0.80, 0.92}, s)) return s;  // sky
    const double x = s.floor_x, y = s.floor_y;
    Rgb col;
    if (head_at(x, y, col) || weed_at(x, y, col)) {
      s.colour = col;
      s.is_class = true;
      return s;
    }
    Rgb ignored;
    const bool shadowed = head_at(x - 0.03, y + 0.02, ignored);
    s.colour = soil_colour(x, y) * (shadowed ? 0.6 : 1.0);
    return s;
  }
};

}  // namespace

FarmImage render_beds(const BedsOptions& options, const FarmPose& pose, uint64_t seed) {
  require(options.row_spacing_m > 0.2 && options.plant_spacing_m > 0.1, "bed row spacing must exceed 0.2 m, plant spacing 0.1 m");
  return farm::render_between_rows("beds", options.camera, options.row_spacing_m, options.curvature_per_m, pose, options.light,
                                   options.supersample,
                                   options.noise_sigma, seed + 7, BedsShader{options, seed});
}

}  // namespace furrow::synth
