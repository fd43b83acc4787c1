// Portable and AVX2 row kernels of the fast path; see index_kernels.h.
#include "core/seg/index_kernels.h"

#include <cstdlib>

#include <opencv2/core/hal/intrin.hpp>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FURROW_HAVE_AVX2_KERNELS 1
#include <immintrin.h>
#else
#define FURROW_HAVE_AVX2_KERNELS 0
#endif

namespace furrow::seg::kernels {
namespace {

inline uint16_t index1(const uint8_t* px, const IntWeights& w) {
  return static_cast<uint16_t>(w.r * px[2] + w.g * px[1] + w.b * px[0] - w.lo);
}

// --- portable ---------------------------------------------------------------------------

#if CV_SIMD128
// The weights and the bias, broadcast to every lane.
struct PortableConsts {
  cv::v_int16x8 r, g, b, lo;
  explicit PortableConsts(const IntWeights& w)
      : r(cv::v_setall_s16(static_cast<short>(w.r))),
        g(cv::v_setall_s16(static_cast<short>(w.g))),
        b(cv::v_setall_s16(static_cast<short>(w.b))),
        lo(cv::v_setall_s16(static_cast<short>(w.lo))) {}
};

// Biased index of 16 BGR pixels. Wrapping arithmetic, like the scalar tail's cast, so both
// compute the same value by construction (no value wraps while sum |w| <= kMaxWeightSum).
inline void index16(const uint8_t* bgr, const PortableConsts& k, cv::v_int16x8& v0, cv::v_int16x8& v1) {
  cv::v_uint8x16 b8, g8, r8;
  cv::v_load_deinterleave(bgr, b8, g8, r8);
  cv::v_uint16x8 b0, b1, g0, g1, r0, r1;
  cv::v_expand(b8, b0, b1);
  cv::v_expand(g8, g0, g1);
  cv::v_expand(r8, r0, r1);
  const auto weigh = [&k](const cv::v_uint16x8& r, const cv::v_uint16x8& g, const cv::v_uint16x8& b) {
    return cv::v_sub_wrap(cv::v_add_wrap(cv::v_add_wrap(cv::v_mul_wrap(cv::v_reinterpret_as_s16(r), k.r),
                                                        cv::v_mul_wrap(cv::v_reinterpret_as_s16(g), k.g)),
                                         cv::v_mul_wrap(cv::v_reinterpret_as_s16(b), k.b)),
                          k.lo);
  };
  v0 = weigh(r0, g0, b0);
  v1 = weigh(r1, g1, b1);
}
#endif

void index_row_portable(const uint8_t* bgr, int n, const IntWeights& w, uint16_t* out) {
  int x = 0;
#if CV_SIMD128
  const PortableConsts k(w);
  for (; x + 16 <= n; x += 16) {
    cv::v_int16x8 v0, v1;
    index16(bgr + 3 * x, k, v0, v1);
    cv::v_store(out + x, cv::v_reinterpret_as_u16(v0));
    cv::v_store(out + x + 8, cv::v_reinterpret_as_u16(v1));
  }
#endif
  for (; x < n; ++x) out[x] = index1(bgr + 3 * x, w);
}

void threshold_row_portable(const uint8_t* bgr, int n, const IntWeights& w, int16_t cut, uint8_t* mask) {
  int x = 0;
#if CV_SIMD128
  const PortableConsts k(w);
  const cv::v_int16x8 vc = cv::v_setall_s16(cut);
  for (; x + 16 <= n; x += 16) {
    cv::v_int16x8 v0, v1;
    index16(bgr + 3 * x, k, v0, v1);
    const cv::v_int16x8 m0 = v0 > vc, m1 = v1 > vc;
    cv::v_store(mask + x, cv::v_reinterpret_as_u8(cv::v_pack(m0, m1)));
  }
#endif
  for (; x < n; ++x) mask[x] = static_cast<int16_t>(index1(bgr + 3 * x, w)) > cut ? 255 : 0;
}

// --- AVX2 -------------------------------------------------------------------------------
// Only these functions are compiled for AVX2 (target attribute), and only pick_isa's CPU check
// lets them run; nothing else in the build assumes more than the baseline. They use compiler
// intrinsics only: OpenCV's inline wrappers compiled for AVX2 in one file would be the same
// symbols as the baseline's, and the linker could hand the baseline code the AVX2 copy.
#if FURROW_HAVE_AVX2_KERNELS

struct Avx2Consts {
  __m256i bg_lo, bg_hi, r_lo, r_hi;  // byte shuffles, see index16_avx2
  __m256i w_bg, w_r;                 // (w_b, w_g) and (w_r, 0) as signed byte pairs
  __m256i lo;
};

__attribute__((target("avx2"))) Avx2Consts avx2_consts(const IntWeights& w) {
  Avx2Consts k;
  // Eight pixels (24 bytes) per 128-bit lane, read as bytes 0-15 ("lo") and 8-23 ("hi"): pixels
  // 0-3 from lo and 4-7 from hi become (B, G) byte pairs and (R, 0) byte pairs; -1 gives 0.
  k.bg_lo = _mm256_broadcastsi128_si256(_mm_setr_epi8(0, 1, 3, 4, 6, 7, 9, 10, -1, -1, -1, -1, -1, -1, -1, -1));
  k.bg_hi = _mm256_broadcastsi128_si256(_mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, 4, 5, 7, 8, 10, 11, 13, 14));
  k.r_lo = _mm256_broadcastsi128_si256(_mm_setr_epi8(2, -1, 5, -1, 8, -1, 11, -1, -1, -1, -1, -1, -1, -1, -1, -1));
  k.r_hi = _mm256_broadcastsi128_si256(_mm_setr_epi8(-1, -1, -1, -1, -1, -1, -1, -1, 6, -1, 9, -1, 12, -1, 15, -1));
  const auto byte = [](int v) { return static_cast<uint16_t>(static_cast<uint8_t>(static_cast<int8_t>(v))); };
  k.w_bg = _mm256_set1_epi16(static_cast<int16_t>(byte(w.b) | (byte(w.g) << 8)));
  k.w_r = _mm256_set1_epi16(static_cast<int16_t>(byte(w.r)));
  k.lo = _mm256_set1_epi16(static_cast<int16_t>(w.lo));
  return k;
}

// Biased index of the 16 pixels at p (48 bytes, none read beyond), pixels 0-7 in the low lane.
// maddubs multiplies unsigned pixel bytes by signed weight bytes and adds each pair into int16:
// |w_b B + w_g G| <= 255 * sum |w| <= 32640, so it never saturates, and the sum and the bias are
// the portable kernel's wrapping arithmetic on the same values.
__attribute__((target("avx2"))) inline __m256i index16_avx2(const uint8_t* p, const Avx2Consts& k) {
  const __m256i lo = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(p + 24), reinterpret_cast<const __m128i*>(p));
  const __m256i hi = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(p + 32), reinterpret_cast<const __m128i*>(p + 8));
  const __m256i bg = _mm256_or_si256(_mm256_shuffle_epi8(lo, k.bg_lo), _mm256_shuffle_epi8(hi, k.bg_hi));
  const __m256i r0 = _mm256_or_si256(_mm256_shuffle_epi8(lo, k.r_lo), _mm256_shuffle_epi8(hi, k.r_hi));
  return _mm256_sub_epi16(_mm256_add_epi16(_mm256_maddubs_epi16(bg, k.w_bg), _mm256_maddubs_epi16(r0, k.w_r)), k.lo);
}

__attribute__((target("avx2"))) void index_row_avx2(const uint8_t* bgr, int n, const IntWeights& w, uint16_t* out) {
  const Avx2Consts k = avx2_consts(w);
  int x = 0;
  for (; x + 16 <= n; x += 16)
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + x), index16_avx2(bgr + 3 * x, k));
  for (; x < n; ++x) out[x] = index1(bgr + 3 * x, w);
}

__attribute__((target("avx2"))) void threshold_row_avx2(const uint8_t* bgr, int n, const IntWeights& w, int16_t cut,
                                                        uint8_t* mask) {
  const Avx2Consts k = avx2_consts(w);
  const __m256i vc = _mm256_set1_epi16(cut);
  int x = 0;
  // packs works per lane: (a 0-7, b 0-7 | a 8-15, b 8-15); the permute puts the quarters in order.
  for (; x + 32 <= n; x += 32) {
    const __m256i a = _mm256_cmpgt_epi16(index16_avx2(bgr + 3 * x, k), vc);
    const __m256i b = _mm256_cmpgt_epi16(index16_avx2(bgr + 3 * x + 48, k), vc);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(mask + x), _mm256_permute4x64_epi64(_mm256_packs_epi16(a, b), 0xD8));
  }
  if (x + 16 <= n) {
    const __m256i a = _mm256_cmpgt_epi16(index16_avx2(bgr + 3 * x, k), vc);
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packs_epi16(a, a), 0xD8);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(mask + x), _mm256_castsi256_si128(packed));
    x += 16;
  }
  for (; x < n; ++x) mask[x] = static_cast<int16_t>(index1(bgr + 3 * x, w)) > cut ? 255 : 0;
}

#endif

}  // namespace

#if FURROW_HAVE_AVX2_KERNELS
// __builtin_cpu_supports reads what libgcc's constructor found (AVX2, and the OS saving the YMM
// registers): a load and a test, cheap enough to ask per row, so no flag is cached.
namespace {
bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }
}  // namespace
#endif

const char* to_string(Isa isa) { return isa == Isa::Avx2 ? "avx2" : "portable"; }

Isa pick_isa(const IntWeights& w, bool allow_avx2) {
#if FURROW_HAVE_AVX2_KERNELS
  // Outside sum |w| <= kMaxWeightSum maddubs would saturate where the portable code wraps.
  const bool fits = std::abs(w.r) <= 127 && std::abs(w.g) <= 127 && std::abs(w.b) <= 127 &&
                    std::abs(w.r) + std::abs(w.g) + std::abs(w.b) <= kMaxWeightSum;
  if (allow_avx2 && fits && cpu_has_avx2()) return Isa::Avx2;
#else
  (void)w;
  (void)allow_avx2;
#endif
  return Isa::Portable;
}

void index_row(const uint8_t* bgr, int n, const IntWeights& w, uint16_t* out, Isa isa) {
#if FURROW_HAVE_AVX2_KERNELS
  if (isa == Isa::Avx2 && cpu_has_avx2()) return index_row_avx2(bgr, n, w, out);
#endif
  (void)isa;
  index_row_portable(bgr, n, w, out);
}

void threshold_row(const uint8_t* bgr, int n, const IntWeights& w, int16_t cut, uint8_t* mask, Isa isa) {
#if FURROW_HAVE_AVX2_KERNELS
  if (isa == Isa::Avx2 && cpu_has_avx2()) return threshold_row_avx2(bgr, n, w, cut, mask);
#endif
  (void)isa;
  threshold_row_portable(bgr, n, w, cut, mask);
}

}  // namespace furrow::seg::kernels
