// The ray-casting loop shared by the farm renderers: a posed pinhole camera, supersampling,
// vignetting and sensor noise; the scene supplies a shade(ray) -> colour + class function.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "core/synth/farm_noise.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth::farm {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  double dot(const Vec3& o) const { return x * o.x + y * o.y + z * o.z; }
};

// Camera posed over the floor: yaw = heading (right-handed turn to the right), pitch = tilt down.
struct PosedCamera {
  Vec3 centre, right, down, forward;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  PosedCamera(const FarmCamera& cam, const FarmPose& pose) {
    const double pi = 3.14159265358979323846;
    const double yaw = pose.heading_deg * pi / 180.0, tilt = cam.tilt_deg * pi / 180.0;
    const Vec3 fwd_h{std::sin(yaw), std::cos(yaw), 0};
    centre = {pose.lateral_offset_m, pose.along_m, cam.height_m};
    right = {std::cos(yaw), -std::sin(yaw), 0};
    forward = fwd_h * std::cos(tilt) + Vec3{0, 0, -std::sin(tilt)};
    down = fwd_h * (-std::sin(tilt)) + Vec3{0, 0, -std::cos(tilt)};
    const cv::Matx33d K = cam.camera_matrix();
    fx = K(0, 0);
    fy = K(1, 1);
    cx = K(0, 2);
    cy = K(1, 2);
  }
  Vec3 ray(double u, double v) const { return right * ((u - cx) / fx) + down * ((v - cy) / fy) + forward; }
  cv::Point2d project(const Vec3& p) const {
    const Vec3 d = p - centre;
    const double z = d.dot(forward);
    return {fx * d.dot(right) / z + cx, fy * d.dot(down) / z + cy};
  }
  // The true centre line (x = 0 on the floor): image points 1 m and 5 m ahead of the camera.
  cv::Vec4d centre_line() const {
    const Vec3 fwd_h{forward.x, forward.y, 0};
    const double n = std::hypot(fwd_h.x, fwd_h.y);
    // Floor points on x = 0 whose distance ahead of the camera (along its heading) is 1 m and 5 m.
    auto at = [&](double ahead) {
      // Solve for y: (p - c) . fwd_h/n = ahead with p = (0, y, 0).
      const double y = (ahead * n + centre.x * fwd_h.x) / fwd_h.y + centre.y;
      return project({0, y, 0});
    };
    const cv::Point2d a = at(1.0), b = at(5.0);
    return {a.x, a.y, b.x, b.y};
  }
};

struct Shade {
  Rgb colour;          // 0..1 per channel before exposure
  bool is_class = false;  // road or plant
  bool on_floor = false;  // the ray ended on the floor at (floor_x, floor_y): cast shadows apply
  double floor_x = 0, floor_y = 0;
};

// Where the ray from c along d meets the floor z = 0 (on_floor and the floor point set in s);
// false, with the sky colour in s, for a ray at or above the horizon.
inline bool hit_floor(const Vec3& c, const Vec3& d, const Rgb& sky, Shade& s) {
  if (d.z >= -1e-9) {
    s.colour = sky;
    return false;
  }
  const double t = -c.z / d.z;
  s.on_floor = true;
  s.floor_x = c.x + t * d.x;
  s.floor_y = c.y + t * d.y;
  return true;
}

// Sensor-noise seed of one view: the scene seed and the pose, so every pose has its own noise.
inline uint64_t view_noise_seed(uint64_t seed, const FarmPose& pose) {
  return hash3(seed, std::llround(pose.along_m * 1e6), std::llround(pose.lateral_offset_m * 1e6),
               std::llround(pose.heading_deg * 1e6));
}

// White point of a black body at `kelvin` (Tanner Helland's fit), 0..1 per channel.
inline Rgb black_body(double kelvin) {
  const double t = std::clamp(kelvin, 1000.0, 40000.0) / 100.0;
  Rgb c;
  c.r = t <= 66 ? 1.0 : std::clamp(1.292936 * std::pow(t - 60, -0.1332047592), 0.0, 1.0);
  c.g = t <= 66 ? std::clamp(0.39008157 * std::log(t) - 0.63184144, 0.0, 1.0)
                : std::clamp(1.129890 * std::pow(t - 60, -0.0755148492), 0.0, 1.0);
  c.b = t >= 66 ? 1.0 : t <= 19 ? 0.0 : std::clamp(0.54320679 * std::log(t - 10) - 1.19625409, 0.0, 1.0);
  return c;
}

// Per-channel gain of the light: exposure times the white point relative to 6500 K, scaled to
// keep the luma of grey, so a colour temperature shifts hue but not overall brightness.
inline Rgb light_gain(const FarmLight& light) {
  const Rgb w = black_body(light.colour_temperature_k), ref = black_body(6500);
  Rgb g{w.r / ref.r, w.g / ref.g, w.b / ref.b};
  const double luma = 0.299 * g.r + 0.587 * g.g + 0.114 * g.b;
  return g * (light.exposure / luma);
}

// Cast-shadow factor at a floor point: 1 in the sun; in a shadow the light drops by the
// strength and turns bluish (the shadow is lit by the sky only).
inline Rgb shadow_factor(const FarmLight& light, double x, double y) {
  if (light.shadow_strength <= 0) return {1, 1, 1};
  const double n = fbm(light.shadow_seed, x / light.shadow_scale_m, y / light.shadow_scale_m, 3);
  const double s = std::clamp((n - 0.47) / 0.06, 0.0, 1.0);  // soft edge
  const double k = 1.0 - light.shadow_strength * s;
  return Rgb{k * (1 - 0.12 * s), k, k * (1 + 0.15 * s)};
}

// Renders width x height: supersample^2 rays per pixel; mask from the ray through the centre.
template <typename ShadeFn>
FarmImage render(const FarmCamera& cam, const FarmPose& pose, const FarmLight& light, int supersample, double noise_sigma,
                 uint64_t noise_seed, ShadeFn&& shade) {
  const Rgb gain = light_gain(light);
  const PosedCamera pc(cam, pose);
  FarmImage out;
  out.image_bgr.create(cam.height, cam.width, CV_8UC3);
  out.mask.create(cam.height, cam.width, CV_8U);
  const int ss = std::max(1, supersample);
  const double half_diag2 = 0.25 * (cam.width * cam.width + cam.height * cam.height);
  cv::parallel_for_(cv::Range(0, cam.height), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      uint8_t* px = out.image_bgr.ptr<uint8_t>(v);
      uint8_t* mk = out.mask.ptr<uint8_t>(v);
      for (int u = 0; u < cam.width; ++u) {
        Rgb sum;
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const double du = (i + 0.5) / ss - 0.5, dv = (j + 0.5) / ss - 0.5;
            const Shade sh = shade(pc.centre, pc.ray(u + du, v + dv));
            sum += sh.on_floor ? sh.colour * shadow_factor(light, sh.floor_x, sh.floor_y) : sh.colour;
          }
        sum = sum * gain * (1.0 / (ss * ss));
        mk[u] = shade(pc.centre, pc.ray(u, v)).is_class ? 255 : 0;
        const double r2 = ((u - pc.cx) * (u - pc.cx) + (v - pc.cy) * (v - pc.cy)) / half_diag2;
        const double vignette = 1.0 - 0.22 * r2;
        const double c[3] = {sum.b, sum.g, sum.r};
        for (int k = 0; k < 3; ++k) {
          const double n = noise_sigma * gauss(noise_seed, u, v, k);
          px[3 * u + k] = cv::saturate_cast<uint8_t>(255.0 * c[k] * vignette + n);
        }
      }
    }
  });
  out.nav_line_px = pc.centre_line();
  return out;
}

// The crop scenes (maize rows, vegetable beds): the camera stands between two rows, so the pose
// must keep it there (bent rows: the two beside it, its heading from their tangent); then the
// shared render. `scene` names the scene in the messages.
template <typename ShadeFn>
FarmImage render_between_rows(const std::string& scene, const FarmCamera& camera, double row_spacing_m, double curvature_per_m,
                              const FarmPose& pose, const FarmLight& light, int supersample, double noise_sigma,
                              uint64_t noise_seed, ShadeFn&& shade) {
  require(camera.width >= 16 && camera.height >= 16, scene + " image must be at least 16x16 pixels");
  const FarmPose rows = pose_from_centre_line(pose, curvature_per_m, row_spacing_m);
  require(std::abs(rows.lateral_offset_m) < 0.5 * row_spacing_m,
          "lateral offset must keep the camera between the two rows (|offset| < half the row spacing)");
  require(std::abs(rows.heading_deg) < 45, "heading must be within +-45 degrees of the rows");
  return render(camera, pose, light, supersample, noise_sigma, view_noise_seed(noise_seed, pose), shade);
}

}  // namespace furrow::synth::farm
