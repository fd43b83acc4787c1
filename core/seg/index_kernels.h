// Row kernels of segment_fast: the integer colour index w_r R + w_g G + w_b B of BGR pixels,
// biased to start at 0, and its comparison with a cut. Each comes in two builds that give the
// same values bit for bit:
//  - portable: OpenCV's universal intrinsics at the compiler's baseline (SSE2 on x86-64, NEON
//    on arm64), where the 3-channel deinterleave alone is most of the cost;
//  - avx2: byte shuffles and byte-by-byte multiply-adds on 16 pixels at a time, chosen at run
//    time on CPUs that have AVX2, because the Debian package must run on any x86-64.
// tests/core/seg/index_kernels_test.cpp holds the two against each other.
#pragma once
#include <cstdint>
#include <initializer_list>

namespace furrow::seg::kernels {

// Largest sum |w| the int16 kernels take: 255 * 128 = 32640 < 32767, so no product, partial
// sum or biased value can overflow, and the vector bodies and the scalar tails agree exactly.
inline constexpr int kMaxWeightSum = 128;

struct IntWeights {
  int r = 0, g = 0, b = 0;
  int lo = 0, hi = 0;  // the smallest and largest raw index any pixel can have
};

// The weights with their index range: lo sums the negative weights times 255, hi the positive.
inline IntWeights int_weights(int r, int g, int b) {
  IntWeights w;
  w.r = r;
  w.g = g;
  w.b = b;
  for (int c : {r, g, b}) (c < 0 ? w.lo : w.hi) += 255 * c;
  return w;
}

enum class Isa { Portable, Avx2 };
const char* to_string(Isa isa);  // "portable" | "avx2"

// Avx2 when allowed, when this CPU (and its OS) runs AVX2, and when every |weight| <= 127 (the
// AVX2 kernels multiply by signed bytes) and sum |w| <= kMaxWeightSum; Portable otherwise.
Isa pick_isa(const IntWeights& w, bool allow_avx2);

// The row kernels take the Isa pick_isa returned; Avx2 on a CPU without it runs the portable code.

// Biased index (raw - lo, in 0 .. hi - lo) of `n` BGR pixels into `out`.
void index_row(const uint8_t* bgr, int n, const IntWeights& w, uint16_t* out, Isa isa);

// mask = 255 where the biased index > cut (cut in -1 .. hi - lo), else 0, for `n` pixels.
void threshold_row(const uint8_t* bgr, int n, const IntWeights& w, int16_t cut, uint8_t* mask, Isa isa);

}  // namespace furrow::seg::kernels
