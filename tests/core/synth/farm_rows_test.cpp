// Maize-row renderer: plants where the rows are, excess green separates them, determinism; the
// farm scenes render the same bytes as before their shared parts moved to farm_render.h.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "core/seg/metrics.h"
#include "core/seg/segment.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"

namespace furrow::synth {

TEST(FarmRows, PlantsSitOnTheRowsAndExgFindsThem) {
  RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  const FarmImage img = render_rows(o, {0, 0, 0.3}, 2);
  const double share = cv::countNonZero(img.mask) / static_cast<double>(img.mask.total());
  EXPECT_GT(share, 0.03);
  EXPECT_LT(share, 0.5);
  // The image centre looks between the two rows (x = 0 on the floor): no plant there.
  EXPECT_EQ(cv::countNonZero(img.mask(cv::Rect(155, 170, 10, 10))), 0);
  seg::SegmentOptions s;
  s.factor = seg::parse_factor("2G-R-B");
  const seg::Metrics m = seg::metrics_from(seg::confusion(seg::segment_fast(img.image_bgr, s).mask, img.mask));
  EXPECT_GT(m.iou, 0.6);
  const FarmImage again = render_rows(o, {0, 0, 0.3}, 2);
  EXPECT_EQ(cv::countNonZero(img.image_bgr.reshape(1) != again.image_bgr.reshape(1)), 0);
}

// rows_stems gives the shader's own stems: each sits within 2 cm of its sown row (bent rows too),
// the rows lose about missing_plant_share of their plants, and leaves start at every stem.
TEST(FarmRows, StemsAreThePlantsCentres) {
  RowsOptions o;
  o.curvature_per_m = 0.01;
  const std::vector<RowsStem> stems = rows_stems(o, 4, -1.0, 1.0, 0.0, 10.0);
  std::map<int64_t, int> per_row;
  int leafy = 0;
  for (const RowsStem& st : stems) {
    ASSERT_TRUE(st.x_m >= -1.0 && st.x_m <= 1.0 && st.y_m >= 0 && st.y_m <= 10.0);
    const double sown = (st.row + 0.5) * o.row_spacing_m + 0.5 * o.curvature_per_m * st.y_m * st.y_m;
    EXPECT_LE(std::abs(st.x_m - sown), 0.02 + 1e-9);
    ++per_row[st.row];
    bool leaf = false;  // a blade within 3 cm of the stem, in any direction
    for (int a = 0; a < 72 && !leaf; ++a)
      for (double r = 0.01; r <= 0.03 && !leaf; r += 0.005)
        leaf = rows_leaf_at(o, 4, st.x_m + r * std::cos(a * 0.0872665), st.y_m + r * std::sin(a * 0.0872665));
    leafy += leaf;
  }
  EXPECT_EQ(leafy, static_cast<int>(stems.size()));
  // A row that stays inside the window over its whole 10 m (40 plant slots), at 5 % missing.
  const auto k = static_cast<int64_t>(-1);  // sown at x = -0.325 + 0.005 y^2: -0.325 .. +0.175
  ASSERT_TRUE(per_row.count(k));
  EXPECT_GE(per_row[k], 34);
  EXPECT_LE(per_row[k], 41);
  EXPECT_THROW(rows_stems(o, 4, 0, 1e9, 0, 1), Error);
}

namespace {
uint64_t fnv1a(const cv::Mat& m, uint64_t h) {
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* p = m.ptr<uint8_t>(y);
    for (size_t i = 0; i < m.cols * m.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ULL;
  }
  return h;
}
uint64_t hash_of(const FarmImage& img) { return fnv1a(img.mask, fnv1a(img.image_bgr, 1469598103934665603ULL)); }
}  // namespace

TEST(FarmScenes, SameBytesAsBeforeTheSharedCropSceneHelper) {
  // Hashes of image and mask rendered by main at adf44b6, before render_between_rows, hit_floor
  // and view_noise_seed were factored out of farm_rows.cpp, farm_beds.cpp and farm_aisle.cpp:
  // light, curvature, pose and seed all off their defaults so every path of the shaders runs.
  FarmLight l;
  l.exposure = 0.8;
  l.colour_temperature_k = 4000;
  l.shadow_strength = 0.5;
  l.shadow_seed = 7;
  RowsOptions ro;
  ro.camera.width = 64;
  ro.camera.height = 48;
  ro.curvature_per_m = 0.02;
  ro.light = l;
  BedsOptions bo;
  bo.camera.width = 64;
  bo.camera.height = 48;
  bo.curvature_per_m = 0.02;
  bo.light = l;
  AisleOptions ao;
  ao.camera.width = 64;
  ao.camera.height = 48;
  ao.light = l;
  EXPECT_EQ(hash_of(render_rows(ro, {0.1, 5.0, 3.3}, 9)), 0x3a9e0c4c95099498ULL);
  EXPECT_EQ(hash_of(render_beds(bo, {-0.08, -4.0, 7.1}, 12)), 0x6918b1f6a4acb89bULL);
  EXPECT_EQ(hash_of(render_aisle(ao, {0.1, 4.0, 2.2}, 5)), 0x2c17d64f3119cf71ULL);
}

}  // namespace furrow::synth
