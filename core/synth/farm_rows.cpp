// Maize rows: brown soil with clods, stones and straw; plants every 0.25 m in rows 0.65 m
// apart, each a rosette of leaves with a midrib, casting a soft shadow. The camera stands
// between two rows; the class is the plants.
#include <algorithm>
#include <cmath>

#include "core/synth/farm_render.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {

using namespace farm;  // the renderer's vectors, colours and noise

namespace {

struct RowsShader {
  const RowsOptions& o;
  uint64_t seed;

  // Stem of plant j in row r, in the straightened frame; false where the plant is missing.
  bool stem(int64_t r, int64_t j, double& px, double& py) const {
    if (hash01(seed + 50, r, j) < o.missing_plant_share) return false;
    px = (r + 0.5) * o.row_spacing_m + 0.04 * (hash01(seed + 51, r, j) - 0.5);
    py = j * o.plant_spacing_m + 0.06 * (hash01(seed + 52, r, j) - 0.5);
    return true;
  }

  // Leaf coverage at floor point (x, y): 0 none, 1 blade, 2 midrib; shadow tests a shifted point.
  int leaf_at(double x, double y, double& shade) const {
    x -= 0.5 * o.curvature_per_m * y * y;  // straighten curved rows
    const double sp = o.row_spacing_m, ps = o.plant_spacing_m;
    const auto row = static_cast<int64_t>(std::floor(x / sp));  // rows at (row + 0.5) * sp
    for (int64_t r = row - 1; r <= row + 1; ++r) {
      if (std::abs(x - (r + 0.5) * sp) > 0.3) continue;
      const auto j0 = static_cast<int64_t>(std::floor(y / ps));
      for (int64_t j = j0 - 1; j <= j0 + 2; ++j) {
        double px = 0, py = 0;
        if (!stem(r, j, px, py)) continue;
        const double dx = x - px, dy = y - py;
        if (dx * dx + dy * dy > 0.28 * 0.28) continue;
        const int leaves = 5 + static_cast<int>(3 * hash01(seed + 53, r, j));
        for (int l = 0; l < leaves; ++l) {
          const double a = 6.2831853 * hash01(seed + 54, r * 16 + l, j);
          const double len = 0.10 + 0.14 * hash01(seed + 55, r * 16 + l, j);
          const double wid = 0.018 + 0.016 * hash01(seed + 56, r * 16 + l, j);
          const double u = dx * std::cos(a) + dy * std::sin(a), v = -dx * std::sin(a) + dy * std::cos(a);
          if (u < 0 || u > len) continue;
          const double half = wid * std::sin(3.14159265 * std::pow(u / len, 0.7));
          if (std::abs(v) < half) {
            shade = 0.75 + 0.35 * hash01(seed + 57, r * 16 + l, j) + 0.15 * (u / len);
            return std::abs(v) < 0.12 * half ? 2 : 1;
          }
        }
      }
    }
    return 0;
  }

  Rgb soil_colour(double x, double y) const {
    const Rgb soil{0.45, 0.34, 0.24};
    Rgb c = soil * (0.80 + 0.30 * fbm(seed + 60, x * 3, y * 3, 3) + 0.12 * (fbm(seed + 61, x * 40, y * 40, 2) - 0.5));
    if (fbm(seed + 62, x * 8, y * 8, 2) > 0.68) c = c * 0.72;  // clods and their shade
    // Stones and straw in 10 cm cells.
    const double cell = 0.10;
    const auto ci = static_cast<int64_t>(std::floor(x / cell)), cj = static_cast<int64_t>(std::floor(y / cell));
    for (int64_t j = cj - 1; j <= cj + 1; ++j)
      for (int64_t i = ci - 1; i <= ci + 1; ++i) {
        const double h = hash01(seed + 63, i, j);
        const double sx = (i + hash01(seed + 64, i, j)) * cell, sy = (j + hash01(seed + 65, i, j)) * cell;
        const double dx = x - sx, dy = y - sy;
        if (h < 0.06 * o.stone_density) {
          const double r = 0.01 + 0.03 * hash01(seed + 66, i, j);
          const double e = (dx * dx) / (r * r) + (dy * dy) / (0.6 * r * r);
          if (e < 1) return Rgb{0.55, 0.54, 0.51} * (0.75 + 0.35 * (1 - e));
        } else if (h > 0.96) {
          const double a = 6.2831853 * hash01(seed + 67, i, j);
          const double u = dx * std::cos(a) + dy * std::sin(a), v = -dx * std::sin(a) + dy * std::cos(a);
          if (std::abs(u) < 0.05 && std::abs(v) < 0.002) return Rgb{0.66, 0.58, 0.40};
        }
      }
    return c;
  }

  farm::Shade operator()(const Vec3& c, const Vec3& d) const {
    farm::Shade s;
    if (!farm::hit_floor(c, d, Rgb{0.70, 0.78, 0.90}, s)) return s;  // sky
    const double x = s.floor_x, y = s.floor_y;
    const double light = 0.85 + 0.25 * fbm(seed + 70, x * 0.3, y * 0.3, 2);  // passing clouds
    double leaf_shade = 1;
    const int leaf = leaf_at(x, y, leaf_shade);
    if (leaf) {
      const Rgb blade{0.24, 0.50, 0.11}, rib{0.45, 0.66, 0.28};
      s.colour = (leaf == 2 ? rib : blade) * (leaf_shade * light);
      s.is_class = true;
      return s;
    }
    double ignored = 1;
    const bool shadowed = leaf_at(x - 0.035, y + 0.025, ignored) != 0;
    s.colour = soil_colour(x, y) * (light * (shadowed ? 0.6 : 1.0));
    return s;
  }
};

}  // namespace

namespace {

// Called per floor point by rows_leaf_at: the message is built only on failure.
void check_spacing(const RowsOptions& options) {
  if (!(options.row_spacing_m > 0.2 && options.plant_spacing_m > 0.05))
    throw Error("row spacing must exceed 0.2 m, plant spacing 0.05 m");
}

}  // namespace

bool rows_leaf_at(const RowsOptions& options, uint64_t seed, double x_m, double y_m) {
  check_spacing(options);
  double ignored = 1;
  return RowsShader{options, seed}.leaf_at(x_m, y_m, ignored) != 0;
}

std::vector<RowsStem> rows_stems(const RowsOptions& options, uint64_t seed, double x_min_m, double x_max_m,
                                 double y_min_m, double y_max_m) {
  check_spacing(options);
  constexpr double kMaxCoordinate_m = 1e5;  // keeps every slot and row index far inside int64_t
  require(std::isfinite(x_min_m) && std::isfinite(x_max_m) && std::isfinite(y_min_m) && std::isfinite(y_max_m) &&
              std::isfinite(options.curvature_per_m) && std::abs(x_min_m) <= kMaxCoordinate_m &&
              std::abs(x_max_m) <= kMaxCoordinate_m && std::abs(y_min_m) <= kMaxCoordinate_m &&
              std::abs(y_max_m) <= kMaxCoordinate_m && x_max_m - x_min_m <= 100 && y_max_m - y_min_m <= 1000,
          "stem window must be finite, within 100 km of the origin, at most 100 m across and 1000 m along");
  const RowsShader shader{options, seed};
  const double sp = options.row_spacing_m, ps = options.plant_spacing_m;
  std::vector<RowsStem> out;
  for (auto j = static_cast<int64_t>(std::floor(y_min_m / ps)) - 1; j * ps <= y_max_m + ps; ++j) {
    // A slot's stems lie within 3 cm of j * ps and 2 cm of their straight row, and the bend moves
    // them by half kappa y^2 there: only the rows that can reach the window are visited, however
    // far the bend has carried them.
    const double y_lo = j * ps - 0.03, y_hi = j * ps + 0.03;
    const double shift_a = 0.5 * options.curvature_per_m * y_lo * y_lo, shift_b = 0.5 * options.curvature_per_m * y_hi * y_hi;
    const double y0_shift = y_lo < 0 && y_hi > 0 ? 0.0 : shift_a;  // the slot straddles y = 0
    const double shift_min_m = std::min({shift_a, shift_b, y0_shift}), shift_max_m = std::max({shift_a, shift_b, y0_shift});
    const auto r0 = static_cast<int64_t>(std::floor((x_min_m - shift_max_m - 0.02) / sp - 0.5)) - 1;
    const auto r1 = static_cast<int64_t>(std::ceil((x_max_m - shift_min_m + 0.02) / sp - 0.5)) + 1;
    for (int64_t r = r0; r <= r1; ++r) {
      double px = 0, py = 0;
      if (!shader.stem(r, j, px, py)) continue;
      px += 0.5 * options.curvature_per_m * py * py;  // back to the bent row
      if (px >= x_min_m && px <= x_max_m && py >= y_min_m && py <= y_max_m) out.push_back({px, py, r});
    }
  }
  return out;
}

FarmImage render_rows(const RowsOptions& options, const FarmPose& pose, uint64_t seed) {
  check_spacing(options);
  return farm::render_between_rows("rows", options.camera, options.row_spacing_m, options.curvature_per_m, pose, options.light,
                                   options.supersample,
                                   options.noise_sigma, seed, RowsShader{options, seed});
}

}  // namespace furrow::synth
