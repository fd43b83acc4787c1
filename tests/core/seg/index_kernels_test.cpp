// The row kernels against a scalar evaluation of the index, and the AVX2 ones against the
// portable ones: widths 0 to 70 one by one, then to 100 in steps of 6 (each length of the 16- and
// 32-pixel bodies' tails), weights at the edges of the exact domain (a weight of +-127; sum
// |w| = 128 with both byte-pair weights of one sign, where maddubs comes closest to saturating)
// and random ones, six cuts from below the range to its top. The portable half runs everywhere;
// the AVX2 half wherever the CPU has AVX2, and there it fails if the dispatch would not pick it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include <opencv2/core.hpp>

#include "core/seg/index_kernels.h"
#include "core/seg/segment.h"
#include "core/synth/farm_scene.h"

namespace furrow::seg::kernels {
namespace {

IntWeights weights(int r, int g, int b) { return int_weights(r, g, b); }

// The index as the issue defines it, in plain int arithmetic: what both kernels must return.
uint16_t scalar_index(const uint8_t* px, const IntWeights& w) {
  return static_cast<uint16_t>(w.r * px[2] + w.g * px[1] + w.b * px[0] - w.lo);
}

std::vector<IntWeights> weight_cases(cv::RNG& rng) {
  std::vector<IntWeights> out = {weights(-3, -2, 4),  weights(-1, 2, -1),  weights(127, 1, 0),    weights(-127, 0, -1),
                                 weights(64, -64, 0), weights(0, 0, 1),    weights(-43, 42, -43), weights(1, 127, 0),
                                 weights(0, -127, 1), weights(0, 127, 1),  weights(0, 1, 127),    weights(0, 64, 64),
                                 weights(0, -127, -1), weights(0, -64, -64), weights(1, -63, -64)};
  while (out.size() < 40) {
    const int r = rng.uniform(-127, 128), g = rng.uniform(-127, 128), b = rng.uniform(-127, 128);
    if ((r != 0 || g != 0 || b != 0) && std::abs(r) + std::abs(g) + std::abs(b) <= kMaxWeightSum) out.push_back(weights(r, g, b));
  }
  return out;
}

// One row of random pixels, with the extremes (0 and 255 in every channel) placed in it too.
std::vector<uint8_t> random_row(cv::RNG& rng, int n) {
  std::vector<uint8_t> row(3 * static_cast<size_t>(n));
  for (uint8_t& v : row) v = static_cast<uint8_t>(rng.uniform(0, 256));
  if (n > 2) {
    for (int c = 0; c < 3; ++c) row[c] = 255, row[3 + c] = 0;
    row[3 * (n - 1)] = 255, row[3 * (n - 1) + 1] = 0, row[3 * (n - 1) + 2] = 255;
  }
  return row;
}

TEST(IndexKernels, PickIsaRefusesWhatTheAvx2KernelsCannotTake) {
  EXPECT_EQ(pick_isa(weights(-3, -2, 4), false), Isa::Portable);
  EXPECT_EQ(pick_isa(weights(128, 0, 0), true), Isa::Portable);  // beyond a signed byte
  EXPECT_EQ(pick_isa(weights(0, -128, 0), true), Isa::Portable);
  EXPECT_STREQ(to_string(Isa::Avx2), "avx2");
  EXPECT_STREQ(to_string(Isa::Portable), "portable");
}

// Whether this CPU runs AVX2, asked without the code under test.
bool cpu_has_avx2() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

TEST(IndexKernels, PickIsaTakesAvx2WhereverTheCpuHasIt) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
  EXPECT_EQ(pick_isa(weights(-3, -2, 4), true), Isa::Avx2);
  EXPECT_EQ(pick_isa(weights(0, 127, 1), true), Isa::Avx2);
}

// Both kernels against the scalar index and mask; sentinels past the row catch a store beyond n.
void check_kernels(Isa isa) {
  cv::RNG rng(20261224);
  int rows_checked = 0;
  for (const IntWeights& w : weight_cases(rng))
    for (int n = 0; n <= 100; n += (n < 70 ? 1 : 6)) {
      const std::vector<uint8_t> px = random_row(rng, n);
      std::vector<uint16_t> idx(n + 8, 0xBEEF);
      index_row(px.data(), n, w, idx.data(), isa);
      for (int x = 0; x < n; ++x)
        ASSERT_EQ(idx[x], scalar_index(&px[3 * x], w))
            << to_string(isa) << ", w " << w.r << "," << w.g << "," << w.b << " n " << n << " x " << x;
      for (int x = n; x < n + 8; ++x) ASSERT_EQ(idx[x], 0xBEEF) << to_string(isa) << " index wrote past the row, n " << n;
      const int range = w.hi - w.lo;
      for (const int cut : {-1, 0, range / 3, range / 2, range - 1, range}) {
        std::vector<uint8_t> mask(n + 8, 7);
        threshold_row(px.data(), n, w, static_cast<int16_t>(cut), mask.data(), isa);
        for (int x = 0; x < n; ++x)
          ASSERT_EQ(mask[x], scalar_index(&px[3 * x], w) > cut ? 255 : 0)
              << to_string(isa) << " mask, w " << w.r << "," << w.g << "," << w.b << " n " << n << " cut " << cut << " x " << x;
        for (int x = n; x < n + 8; ++x) ASSERT_EQ(mask[x], 7) << to_string(isa) << " mask wrote past the row, n " << n;
      }
      ++rows_checked;
    }
  EXPECT_EQ(rows_checked, static_cast<int>(weight_cases(rng).size()) * 76);
}

TEST(IndexKernels, PortableGivesTheScalarIndexAndMaskAtEveryWidth) { check_kernels(Isa::Portable); }

TEST(IndexKernels, Avx2GivesTheScalarIndexAndMaskAtEveryWidth) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2";
  check_kernels(Isa::Avx2);
}

// Through segment_fast on a rendered frame: the same mask, histogram and threshold either way,
// and the result says which kernels ran.
TEST(IndexKernels, SegmentFastIsTheSameWithAndWithoutAvx2) {
  synth::AisleOptions aisle;
  aisle.camera.width = 333;  // not a multiple of 16 or 32
  aisle.camera.height = 181;
  aisle.supersample = 1;
  const cv::Mat frame = synth::render_aisle(aisle, {0.05, 3.0, 1.0}, 5).image_bgr;
  for (const char* spec : {"4B-3R-2G", "2G-R-B", "1.4G-R-0.4B"}) {
    SegmentOptions with, without;
    with.factor = without.factor = parse_factor(spec);
    with.want_index_image = without.want_index_image = true;
    without.allow_avx2 = false;
    const SegmentResult a = segment_fast(frame, with), b = segment_fast(frame, without);
    EXPECT_EQ(b.kernels, "portable") << spec;
    EXPECT_EQ(a.kernels, cpu_has_avx2() ? "avx2" : "portable") << spec;  // every weight here fits a byte
    EXPECT_EQ(a.threshold, b.threshold) << spec;
    EXPECT_EQ(a.histogram, b.histogram) << spec;
    EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0) << spec;
    EXPECT_EQ(cv::countNonZero(a.index_image != b.index_image), 0) << spec;
    EXPECT_GT(cv::countNonZero(a.mask), 0) << spec;  // a mask with both classes, not an empty one
    EXPECT_LT(cv::countNonZero(a.mask), static_cast<int>(a.mask.total())) << spec;
  }
}

}  // namespace
}  // namespace furrow::seg::kernels
