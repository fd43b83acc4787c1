// The caged poultry-house aisle: a grey concrete road (feed, feathers, droppings, stains,
// shadowed edges under the troughs) between three-tier wire cages with hens, bulbs over the
// centre every 2.5 m, an end wall. Colours: the road is lit by cool-white LEDs, so it is the
// bluish class the paper's 4B-3R-2G factor lifts; cages are dark, hens, feed and lamps warm.
#include <cmath>

#include "core/synth/farm_render.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {

using namespace farm;  // the renderer's vectors, colours and noise

cv::Matx33d FarmCamera::camera_matrix() const {
  const double pi = 3.14159265358979323846;
  const double f = 0.5 * std::hypot(width, height) / std::tan(0.5 * diagonal_fov_deg * pi / 180.0);
  return {f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1};
}

bool project_floor_point(const FarmCamera& camera, const FarmPose& pose, double x_m, double y_m, cv::Point2d& pixel) {
  const farm::PosedCamera pc(camera, pose);
  const farm::Vec3 d = farm::Vec3{x_m, y_m, 0} - pc.centre;
  if (d.dot(pc.forward) <= 1e-9) return false;
  pixel = pc.project({x_m, y_m, 0});
  return true;
}

namespace {

struct AisleShader {
  const AisleOptions& o;
  uint64_t seed;
  double half_w;

  // Light reaching the floor point (x, y): bulbs every lamp_spacing_m plus ambient; 1 under a bulb.
  double floor_light(double x, double y) const {
    const double h = o.lamp_height_m, s = o.lamp_spacing_m;
    const double k0 = std::floor(y / s);
    double e = 0;
    for (int k = -3; k <= 4; ++k) {
      const double ly = (k0 + k) * s;
      const double d2 = x * x + (y - ly) * (y - ly) + h * h;
      e += h / (d2 * std::sqrt(d2));
    }
    const double under = 1.0 / (h * h) * 1.45;  // about the sum right under one bulb
    return 0.25 + 0.75 * e / under;
  }

  Rgb floor_colour(double x, double y) const {
    // Concrete: slate-grey under cool light, with large stains, trowel texture and fine grain.
    const Rgb concrete{0.36, 0.40, 0.52};
    double tone = 0.86 + 0.22 * fbm(seed + 1, x * 1.6, y * 1.6, 3) + 0.10 * (fbm(seed + 2, x * 18, y * 18, 2) - 0.5);
    tone += 0.06 * (hash01(seed + 3, static_cast<int64_t>(std::floor(x * 400)), static_cast<int64_t>(std::floor(y * 400))) - 0.5);
    Rgb c = concrete * tone;
    const double stain = fbm(seed + 4, x * 0.9 + 7.1, y * 0.9, 3);
    if (stain > 0.62) c = mix(c, c * Rgb{0.92, 0.88, 0.86}, std::min(1.0, (stain - 0.62) * 6));  // damp, dirty patches
    // Debris in 4 cm cells, denser near the cage fronts where feed spills.
    const double edge = half_w - std::abs(x);
    const double p = o.debris_density * (0.10 + 0.40 * std::exp(-edge / 0.07));
    const double cell = 0.04;
    const auto cx = static_cast<int64_t>(std::floor(x / cell)), cy = static_cast<int64_t>(std::floor(y / cell));
    for (int64_t j = cy - 1; j <= cy + 1; ++j)
      for (int64_t i = cx - 1; i <= cx + 1; ++i) {
        if (hash01(seed + 10, i, j) >= p) continue;
        const double px = (i + hash01(seed + 11, i, j)) * cell, py = (j + hash01(seed + 12, i, j)) * cell;
        const double kind = hash01(seed + 13, i, j);
        const double dx = x - px, dy = y - py;
        if (kind < 0.5) {  // feed pellets
          const double r = 0.003 + 0.005 * hash01(seed + 14, i, j);
          if (dx * dx + dy * dy < r * r) return Rgb{0.62, 0.50, 0.24} * (0.8 + 0.4 * hash01(seed + 15, i, j));
        } else if (kind < 0.8) {  // droppings, dark with a chalky cap
          const double r = 0.008 + 0.010 * hash01(seed + 14, i, j);
          const double d2 = dx * dx + dy * dy;
          if (d2 < 0.2 * r * r) return Rgb{0.72, 0.71, 0.66};
          if (d2 < r * r) return Rgb{0.26, 0.20, 0.14};
        } else {  // feathers: thin white ellipses
          const double a = 6.2831853 * hash01(seed + 16, i, j);
          const double u = dx * std::cos(a) + dy * std::sin(a), v = -dx * std::sin(a) + dy * std::cos(a);
          const double len = 0.012 + 0.018 * hash01(seed + 14, i, j), wid = 0.003;
          if ((u * u) / (len * len) + (v * v) / (wid * wid) < 1) return Rgb{0.88, 0.86, 0.82};
        }
      }
    return c;
  }

  Rgb cage_colour(double y, double z) const {
    if (z > o.cage_height_m) return Rgb{0.10, 0.10, 0.11} * (0.8 + 0.4 * fbm(seed + 30, y, z, 2));
    if (z < 0.30) return Rgb{0.07, 0.065, 0.06} * (0.8 + 0.4 * fbm(seed + 31, y * 3, z * 3, 2));
    const double tiers[3] = {0.30, 0.90, 1.50};
    int tier = 0;
    for (int t = 0; t < 3; ++t)
      if (z >= tiers[t]) tier = t;
    const double zt = z - tiers[tier];
    if (zt < 0.10) {  // galvanised feed trough with a line of feed on top
      if (zt > 0.085) return Rgb{0.42, 0.37, 0.25};  // feed, seen over the trough lip
      return Rgb{0.34, 0.34, 0.35} * (0.85 + 0.3 * fbm(seed + 32, y * 4, z * 4, 2));
    }
    const double post = std::fmod(std::abs(y), 2.0);
    if (post < 0.04) return Rgb{0.30, 0.30, 0.31};
    const double wire_v = std::fmod(std::abs(y), 0.025), wire_h = std::fmod(zt, 0.05);
    if (wire_v < 0.0025 || wire_h < 0.0025) return Rgb{0.26, 0.26, 0.27};
    // Behind the mesh: hens in 0.35 m cells, or the dark cage interior.
    const double cell = 0.35;
    const auto ci = static_cast<int64_t>(std::floor(y / cell));
    if (hash01(seed + 33, ci, tier) < 0.65) {
      const double hy = (ci + 0.5 + 0.3 * (hash01(seed + 34, ci, tier) - 0.5)) * cell;
      const double hz = tiers[tier] + 0.28 + 0.08 * hash01(seed + 35, ci, tier);
      const double ry = 0.12, rz = 0.10;
      const double e = (y - hy) * (y - hy) / (ry * ry) + (z - hz) * (z - hz) / (rz * rz);
      if (e < 1) {
        const bool white = hash01(seed + 36, ci, tier) < 0.5;
        const Rgb plumage = white ? Rgb{0.80, 0.78, 0.72} : Rgb{0.50, 0.30, 0.16};
        // Inside the cage, under the trough's shade: hens are much dimmer than the aisle floor.
        return plumage * (0.28 + 0.12 * (1 - e)) * (0.85 + 0.3 * fbm(seed + 37, y * 30, z * 30, 2));
      }
    }
    return Rgb{0.05, 0.048, 0.045} * (0.7 + 0.6 * fbm(seed + 38, y * 6, z * 6, 2));
  }

  farm::Shade operator()(const Vec3& c, const Vec3& d) const {
    farm::Shade s;
    double t_best = 1e30;
    int what = 0;  // 1 floor, 2 side, 3 end wall, 4 ceiling
    if (d.z < 0) {
      const double t = -c.z / d.z;
      const double x = c.x + t * d.x, y = c.y + t * d.y;
      if (std::abs(x) <= half_w && y < o.aisle_end_m && t < t_best) {
        t_best = t;
        what = 1;
      }
    }
    if (d.x != 0) {
      const double t = ((d.x > 0 ? half_w : -half_w) - c.x) / d.x;
      const double z = c.z + t * d.z;
      if (t > 0 && z >= 0 && z <= 2.6 && c.y + t * d.y < o.aisle_end_m && t < t_best) {
        t_best = t;
        what = 2;
      }
    }
    if (d.y > 0) {
      const double t = (o.aisle_end_m - c.y) / d.y;
      const double z = c.z + t * d.z;
      if (z >= 0 && z <= 2.6 && t < t_best) {
        t_best = t;
        what = 3;
      }
    }
    if (d.z > 0) {
      const double t = (2.6 - c.z) / d.z;
      if (t < t_best) {
        t_best = t;
        what = 4;
      }
    }
    const double dist = t_best * std::sqrt(d.dot(d));
    const double haze = std::exp(-dist / 35.0);
    const Vec3 p = c + d * t_best;
    Rgb col;
    if (what == 1) {
      const double edge = half_w - std::abs(p.x);
      const double shadow = 1.0 - 0.45 * std::exp(-edge / 0.05);
      col = floor_colour(p.x, p.y) * (floor_light(p.x, p.y) * shadow);
      s.is_class = true;
      s.on_floor = true;
      s.floor_x = p.x;
      s.floor_y = p.y;
    } else if (what == 2) {
      col = cage_colour(p.y, p.z) * (0.6 * floor_light(0.3, p.y));
    } else if (what == 3) {
      col = Rgb{0.55, 0.55, 0.53} * (0.6 + 0.2 * fbm(seed + 40, p.x * 2, p.z * 2, 2));
    } else {
      col = Rgb{0.08, 0.08, 0.09};
    }
    // Bulbs: bright warm discs 5 cm across where the ray passes close to one.
    if (d.z > 0) {
      const double s_l = o.lamp_spacing_m;
      const double dn = std::sqrt(d.dot(d));
      const double k0 = std::ceil(c.y / s_l);
      for (int k = 0; k < 30; ++k) {
        const Vec3 lamp{0, (k0 + k) * s_l, o.lamp_height_m};
        if (lamp.y > o.aisle_end_m) break;
        const Vec3 to = lamp - c;
        const double along = to.dot(d) / dn;
        if (along <= 0 || along > t_best * dn) continue;
        const Vec3 closest = c + d * (along / dn);
        const Vec3 off = lamp - closest;
        if (off.dot(off) < 0.025 * 0.025) {
          col = Rgb{1.6, 1.5, 1.2};
          break;
        }
      }
    }
    s.colour = col * haze;
    return s;
  }
};

}  // namespace

FarmImage render_aisle(const AisleOptions& options, const FarmPose& pose, uint64_t seed) {
  require(options.camera.width >= 16 && options.camera.height >= 16, "aisle image must be at least 16x16 pixels");
  require(options.road_width_m > 0.1, "road width must exceed 0.1 m");
  require(std::abs(pose.lateral_offset_m) < 0.5 * options.road_width_m,
          "lateral offset must keep the camera over the road (|offset| < half the road width)");
  require(std::abs(pose.heading_deg) < 45, "heading must be within +-45 degrees of the aisle");
  AisleShader shader{options, seed, 0.5 * options.road_width_m};
  return farm::render(options.camera, pose, options.light, options.supersample, options.noise_sigma,
                      farm::view_noise_seed(seed, pose), shader);
}

}  // namespace furrow::synth
