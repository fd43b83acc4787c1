// Sub-seeds and numbered file names shared by the simulators, so every scene derives its streams
// the same way and a set's files sort in view order.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace furrow::synth {

// SplitMix64: decorrelated sub-seeds (per view, per camera, per stream) from one set seed.
inline std::uint64_t mix_seed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// "<prefix><index as 3 digits><ext>", e.g. numbered_file("image_", 7, ".png") = "image_007.png".
inline std::string numbered_file(const std::string& prefix, int index, const std::string& ext) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%03d", index);
  return prefix + buf + ext;
}

}  // namespace furrow::synth
