// Maize-row renderer: plants where the rows are, excess green separates them, determinism; the
// farm scenes render the same bytes as before their shared parts moved to farm_render.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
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
  int leafy = 0;
  for (const RowsStem& st : stems) {
    ASSERT_TRUE(st.x_m >= -1.0 && st.x_m <= 1.0 && st.y_m >= 0 && st.y_m <= 10.0);
    const double sown = (st.row + 0.5) * o.row_spacing_m + 0.5 * o.curvature_per_m * st.y_m * st.y_m;
    EXPECT_LE(std::abs(st.x_m - sown), 0.02 + 1e-9);
    bool leaf = false;  // a blade within 3 cm of the stem, in any direction
    for (int a = 0; a < 72 && !leaf; ++a)
      for (double r = 0.01; r <= 0.03 && !leaf; r += 0.005)
        leaf = rows_leaf_at(o, 4, st.x_m + r * std::cos(a * 0.0872665), st.y_m + r * std::sin(a * 0.0872665));
    leafy += leaf;
  }
  EXPECT_EQ(leafy, static_cast<int>(stems.size()));
  // Rows -2, -1 and 0 stay inside x = -1 .. 1 for y = 0.1 .. 9.9 (the bend adds at most 0.49 m),
  // where slots 1 .. 39 put their stems: all 3 x 39 with no plant missing, about 5 % fewer by default.
  RowsOptions full = o;
  full.missing_plant_share = 0;
  const auto count_inner = [](const std::vector<RowsStem>& v) {
    return std::count_if(v.begin(), v.end(), [](const RowsStem& st) { return st.row >= -2 && st.row <= 0; });
  };
  const auto all = count_inner(rows_stems(full, 4, -1.0, 1.0, 0.1, 9.9));
  const auto present = count_inner(rows_stems(o, 4, -1.0, 1.0, 0.1, 9.9));
  EXPECT_EQ(all, 117);
  EXPECT_LT(present, all);
  EXPECT_GE(present, all - 15);
  // Far along a bent row every stem is still found: the bend has carried the rows 2-4.5 m
  // sideways there, and a window eight times as wide, cut down to the same one, agrees.
  std::vector<std::pair<double, double>> narrow, wide;
  for (const RowsStem& st : rows_stems(o, 4, 2.0, 4.0, 20.0, 30.0)) narrow.emplace_back(st.x_m, st.y_m);
  for (const RowsStem& st : rows_stems(o, 4, -6.0, 10.0, 20.0, 30.0))
    if (st.x_m >= 2.0 && st.x_m <= 4.0) wide.emplace_back(st.x_m, st.y_m);
  std::sort(narrow.begin(), narrow.end());
  std::sort(wide.begin(), wide.end());
  EXPECT_GT(narrow.size(), 80u);  // three rows over 10 m
  EXPECT_EQ(narrow, wide);
  RowsOptions left = o;  // bent the other way, and a window behind the camera
  left.curvature_per_m = -0.01;
  std::vector<std::pair<double, double>> behind, behind_wide;
  for (const RowsStem& st : rows_stems(left, 4, -4.0, -2.0, -30.0, -20.0)) behind.emplace_back(st.x_m, st.y_m);
  for (const RowsStem& st : rows_stems(left, 4, -10.0, 6.0, -30.0, -20.0))
    if (st.x_m >= -4.0 && st.x_m <= -2.0) behind_wide.emplace_back(st.x_m, st.y_m);
  std::sort(behind.begin(), behind.end());
  std::sort(behind_wide.begin(), behind_wide.end());
  EXPECT_GT(behind.size(), 80u);
  EXPECT_EQ(behind, behind_wide);
  EXPECT_THROW(rows_stems(o, 4, 0, 1e9, 0, 1), Error);
  EXPECT_THROW(rows_stems(o, 4, 0, 1, 1e7, 1e7 + 1), Error);  // a bend of 5e11 m: refused, not looped over
}

// The truth for bent rows: the camera's distance from the bent centre line and its heading from
// the line's tangent there, checked against a dense search along the line.
TEST(FarmRows, PoseFromTheBentCentreLineIsTheNearestPointsTangent) {
  const FarmPose straight{0.07, 3.0, 2.5};
  const FarmPose same = pose_from_centre_line(straight, 0.0, 0.65);
  EXPECT_EQ(same.lateral_offset_m, straight.lateral_offset_m);
  EXPECT_EQ(same.heading_deg, straight.heading_deg);
  for (const double k : {0.03, -0.03, 0.1}) {
    for (const FarmPose& p : {FarmPose{0.12, 4.0, 0.0}, FarmPose{-0.2, -6.0, 0.9}, FarmPose{0.05, 1.0, -3.0}}) {
      const FarmPose r = pose_from_centre_line(p, k, 0.65);
      // The nearest point of the centre lines x = m 0.65 + k/2 y^2 (every m from -3 to 3) to the
      // camera, by brute force over 20 m at 0.1 mm.
      double best_d2 = 1e300, best_y = 0, best_x = 0;
      for (int m = -3; m <= 3; ++m)
        for (double y = p.along_m - 10; y <= p.along_m + 10; y += 1e-4) {
          const double x = m * 0.65 + 0.5 * k * y * y, dx = p.lateral_offset_m - x, dy = p.along_m - y;
          if (dx * dx + dy * dy < best_d2) {
            best_d2 = dx * dx + dy * dy;
            best_y = y;
            best_x = x;
          }
        }
      EXPECT_NEAR(std::abs(r.lateral_offset_m), std::sqrt(best_d2), 1e-7) << k;
      EXPECT_NEAR(r.along_m, best_y, 2e-4) << k;
      EXPECT_LT(std::abs(r.lateral_offset_m), 0.325) << k;  // always between the two rows beside it
      // Right of the line (+) where the camera's x exceeds the line's there.
      EXPECT_EQ(r.lateral_offset_m > 0, p.lateral_offset_m > best_x) << k;
      EXPECT_NEAR(r.heading_deg, p.heading_deg - std::atan(k * best_y) * 180 / 3.14159265358979323846, 1e-3) << k;
    }
  }
  // At along 0 the tangent is the world's y axis: the pose is the truth as it stands.
  const FarmPose at0 = pose_from_centre_line(FarmPose{0.1, 5.0, 0.0}, 0.03, 0.65);
  EXPECT_NEAR(at0.lateral_offset_m, 0.1, 1e-12);
  EXPECT_NEAR(at0.heading_deg, 5.0, 1e-12);
  // 20 m along a 0.03 /m bend the rows have moved 6 m right: the camera at world x 0.1 stands
  // 0.1 - 6 + 9 * 0.65 = -0.05 m from the centre line nearest it (m = -9), not 5.9 m.
  const FarmPose far = pose_from_centre_line(FarmPose{0.1, 0.0, 20.0}, 0.03, 0.65);
  EXPECT_NEAR(far.lateral_offset_m, -0.05 * std::cos(std::atan(0.6)), 2e-3);
  EXPECT_NEAR(far.heading_deg, -std::atan(0.6) * 180 / 3.14159265358979323846, 0.2);
  // A pose given from the bent line (pose_along_centre_line, what `synth --curvature-per-m` renders)
  // comes back as given, wherever along the bend.
  for (const double k : {0.03, -0.05})
    for (const FarmPose& rel : {FarmPose{0.1, 3.0, 0.0}, FarmPose{-0.2, -7.0, 20.0}, FarmPose{0.0, 0.0, -12.0}}) {
      const FarmPose world = pose_along_centre_line(rel, k);
      const FarmPose back = pose_from_centre_line(world, k, 0.65);
      EXPECT_NEAR(back.lateral_offset_m, rel.lateral_offset_m, 1e-9) << k << " " << rel.along_m;
      EXPECT_NEAR(back.heading_deg, rel.heading_deg, 1e-7) << k << " " << rel.along_m;
      EXPECT_NEAR(back.along_m, rel.along_m, 1e-9) << k << " " << rel.along_m;
    }
  EXPECT_EQ(pose_along_centre_line(FarmPose{0.1, 3.0, 5.0}, 0.0).lateral_offset_m, 0.1);
  // Hostile input: no numbers, no spacing, or a bend too tight for the camera's place.
  EXPECT_THROW(pose_from_centre_line(FarmPose{std::nan(""), 0.0, 0.0}, 0.03, 0.65), Error);
  EXPECT_THROW(pose_from_centre_line(FarmPose{0.1, 0.0, 0.0}, 0.03, 0.0), Error);
  EXPECT_THROW(pose_from_centre_line(FarmPose{0.3, 0.0, 0.0}, 3.0, 0.65), Error);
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
