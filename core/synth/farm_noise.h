// Deterministic hash noise for the farm renderers: every texture value is a pure function of
// the seed and world coordinates, so renders are reproducible and thread-order independent.
#pragma once
#include <cmath>
#include <cstdint>

namespace furrow::synth::farm {

inline uint64_t mix64(uint64_t x) {  // splitmix64 finaliser
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline uint64_t hash3(uint64_t seed, int64_t a, int64_t b, int64_t c = 0) {
  uint64_t h = mix64(seed ^ 0x51ed2701a1f3c5b7ULL);
  h = mix64(h ^ static_cast<uint64_t>(a));
  h = mix64(h ^ static_cast<uint64_t>(b));
  return mix64(h ^ static_cast<uint64_t>(c));
}

// Uniform in [0, 1).
inline double unit(uint64_t h) { return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0); }
inline double hash01(uint64_t seed, int64_t a, int64_t b, int64_t c = 0) { return unit(hash3(seed, a, b, c)); }

// Standard normal from a hash (Box-Muller).
inline double gauss(uint64_t seed, int64_t a, int64_t b, int64_t c = 0) {
  const uint64_t h = hash3(seed, a, b, c);
  const double u1 = (static_cast<double>(h >> 40) + 0.5) / 16777216.0;
  const double u2 = static_cast<double>((h >> 16) & 0xffffff) / 16777216.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Smooth value noise in [0, 1) on a unit lattice.
inline double value_noise(uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  double tx = x - fx, ty = y - fy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  const double a = hash01(seed, ix, iy), b = hash01(seed, ix + 1, iy);
  const double c = hash01(seed, ix, iy + 1), d = hash01(seed, ix + 1, iy + 1);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

// Fractal noise in about [0, 1): `octaves` layers, each twice the frequency and half the weight.
inline double fbm(uint64_t seed, double x, double y, int octaves) {
  double sum = 0, weight = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += weight * value_noise(seed + static_cast<uint64_t>(o) * 7919, x, y);
    norm += weight;
    x *= 2.03;
    y *= 2.03;
    weight *= 0.5;
  }
  return sum / norm;
}

struct Rgb {
  double r = 0, g = 0, b = 0;
  Rgb operator*(double s) const { return {r * s, g * s, b * s}; }
  Rgb operator*(const Rgb& o) const { return {r * o.r, g * o.g, b * o.b}; }
  Rgb operator+(const Rgb& o) const { return {r + o.r, g + o.g, b + o.b}; }
  Rgb& operator+=(const Rgb& o) {
    r += o.r;
    g += o.g;
    b += o.b;
    return *this;
  }
};

inline Rgb mix(const Rgb& a, const Rgb& b, double t) { return a * (1 - t) + b * t; }

}  // namespace furrow::synth::farm
