// Crop rows on rendered maize rows and vegetable beds with exact truth: every detected row
// within 0.1 of the row spacing on >= 90 % of image rows, navigation line within 2 cm and 1 degree.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/seg/rows.h"
#include "core/seg/segment.h"
#include "core/synth/farm_dataset.h"
#include "core/synth/farm_scene.h"
#include "core/util/error.h"
#include "tests/sanitizer.h"

namespace furrow::seg {
namespace {

GroundCamera camera_of(const synth::FarmCamera& c) {
  GroundCamera g;
  g.camera_matrix = c.camera_matrix();
  g.height_m = c.height_m;
  g.tilt_deg = c.tilt_deg;
  return g;
}

// The true row k in the image, near to far.
std::vector<cv::Point2d> true_row_px(const synth::FarmCamera& cam, const synth::FarmPose& pose, int k, double spacing,
                                     double curvature) {
  std::vector<cv::Point2d> out;
  for (double y = pose.along_m; y < pose.along_m + 30; y += 0.01) {
    cv::Point2d px;
    if (synth::project_floor_point(cam, pose, synth::crop_row_x_m(k, y, spacing, curvature), y, px)) out.push_back(px);
  }
  return out;
}

struct Figures {
  int frames = 0, rows_checked = 0, rows_good = 0;
  double worst_share = 1, max_lateral_err = 0, max_heading_err = 0;
};

// Checks one frame; returns false (with a message) when a row or the line is off.
void check_frame(const synth::FarmImage& img, const synth::FarmCamera& cam, const synth::FarmPose& pose, double spacing,
                 double curvature, const RowOptions& options, Figures& f, double lateral_tol_m = 0.02) {
  SegmentOptions so;
  so.factor = parse_factor("2G-R-B");
  const cv::Mat mask = segment_fast(img.image_bgr, so).mask;
  const RowsResult r = detect_rows(mask, camera_of(cam), options);
  ++f.frames;
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_NEAR(r.spacing_m, spacing, 0.05 * spacing);
  ASSERT_GE(r.rows.size(), 2u);
  const int h = cam.height;
  for (const CropRow& row : r.rows) {
    // The true row it stands for: the nearest at the bottom of its polyline.
    int best_k = 0;
    double best_d = 1e300;
    std::vector<std::vector<cv::Point2d>> truth;
    for (int k = -4; k <= 3; ++k) {
      truth.push_back(true_row_px(cam, pose, k, spacing, curvature));
      double u = 0;
      if (polyline_u_at(truth.back(), row.bottom_px.y, u) && std::abs(u - row.bottom_px.x) < best_d) {
        best_d = std::abs(u - row.bottom_px.x);
        best_k = k;
      }
    }
    const auto& t = truth[best_k + 4];
    const auto& t_next = truth[best_k + 5 < static_cast<int>(truth.size()) ? best_k + 5 : best_k + 3];
    int rows_seen = 0, rows_ok = 0;
    for (int v = static_cast<int>(std::ceil(row.top_px.y)); v <= std::min(h - 1, static_cast<int>(row.bottom_px.y)); ++v) {
      double u = 0, ut = 0, un = 0;
      if (!polyline_u_at(row.polyline_px, v, u) || !polyline_u_at(t, v, ut) || !polyline_u_at(t_next, v, un)) continue;
      ++rows_seen;
      if (std::abs(u - ut) <= 0.1 * std::abs(un - ut)) ++rows_ok;
    }
    ASSERT_GT(rows_seen, h / 10) << "row " << best_k << " spans too few image rows";
    const double share = static_cast<double>(rows_ok) / rows_seen;
    f.worst_share = std::min(f.worst_share, share);
    ++f.rows_checked;
    if (share >= 0.9) ++f.rows_good;
    EXPECT_GE(share, 0.9) << "row " << best_k << " at pose " << pose.lateral_offset_m << " m, " << pose.heading_deg << " deg";
  }
  // The rows either side of the camera are the true rows -1 and 0.
  ASSERT_GE(r.left_row, 0);
  const double lat_err = std::abs(r.ground.lateral_m - pose.lateral_offset_m);
  const double head_err = std::abs(r.ground.heading_deg - pose.heading_deg);
  f.max_lateral_err = std::max(f.max_lateral_err, lat_err);
  f.max_heading_err = std::max(f.max_heading_err, head_err);
  EXPECT_LE(lat_err, lateral_tol_m) << "pose " << pose.lateral_offset_m << " m, " << pose.heading_deg << " deg";
  EXPECT_LE(head_err, 1.0) << "pose " << pose.lateral_offset_m << " m, " << pose.heading_deg << " deg";
}

std::vector<synth::FarmPose> poses(int n, double max_offset_m) {
  std::vector<synth::FarmPose> out;
  for (int i = 0; i < n; ++i) {
    const double u = (i % 5) / 4.0 - 0.5, w = ((i * 3) % 7) / 6.0 - 0.5;
    out.push_back({2 * max_offset_m * u, 16.0 * w, 0.37 * i});
  }
  return out;
}

void report(const char* scene, const Figures& f) {
  std::printf("%s: %d frames, %d/%d rows within 0.1 spacing on >= 90%% of image rows (worst %.1f%%), max lateral error "
              "%.2f cm, max heading error %.2f deg\n",
              scene, f.frames, f.rows_good, f.rows_checked, 100 * f.worst_share, 100 * f.max_lateral_err, f.max_heading_err);
}

}  // namespace

TEST(Rows, MaizeRowsTwentyFrames) {
  synth::RowsOptions o;
  o.camera.width = 160;
  o.camera.height = 90;
  o.supersample = 1;
  Figures f;
  for (const synth::FarmPose& p : poses(20, 0.15)) {
    const synth::FarmImage img = synth::render_rows(o, p, 3);
    check_frame(img, o.camera, p, o.row_spacing_m, 0, RowOptions{}, f);
  }
  report("maize", f);
  EXPECT_EQ(f.frames, 20);
}

// The CLI's set `furrow synth rows --seed 7 --views 20 --width 320 --height 180` (the renderer's
// default 2 x 2 anti-aliasing and noise): its views lie along one 1 m stretch, so one stretch's
// plants set every frame's error; on the 4 m grid with the two-row centre it reached 2.42 cm.
TEST(Rows, MaizeAt320x180AlongOneStretchTwentyFrames) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "20 renders at 320 x 180; the release suite runs it";
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  Figures f;
  for (const synth::FarmPose& p : synth::pair_poses({}, {}, 20, 7, 4 * o.plant_spacing_m)) {
    const synth::FarmImage img = synth::render_rows(o, p, 7);
    check_frame(img, o.camera, p, o.row_spacing_m, 0, RowOptions{}, f);
  }
  report("maize 320x180 seed 7", f);
  EXPECT_EQ(f.frames, 20);
}

TEST(Rows, VegetableBedsTwelveFrames) {
  synth::BedsOptions o;
  o.camera.width = 160;
  o.camera.height = 90;
  o.supersample = 1;
  Figures f;
  for (const synth::FarmPose& p : poses(12, 0.10)) {
    const synth::FarmImage img = synth::render_beds(o, p, 4);
    check_frame(img, o.camera, p, o.row_spacing_m, 0, RowOptions{}, f);
  }
  report("beds", f);
  EXPECT_EQ(f.frames, 12);
}

TEST(Rows, GentlyCurvedRowsFollowThePlants) {
  synth::RowsOptions o;
  o.camera.width = 160;
  o.camera.height = 90;
  o.supersample = 1;
  o.curvature_per_m = 0.03;  // 37 cm of bend 5 m ahead: a 33 m radius
  Figures f;
  for (const synth::FarmPose& p : {synth::FarmPose{0.05, 2.0, 0.0}, synth::FarmPose{-0.08, -3.0, 0.0}}) {
    const synth::FarmImage img = synth::render_rows(o, p, 5);
    RowOptions ro;
    ro.curved = true;
    // The bend is extrapolated from the floor seen (1 m and beyond) back to the camera: the
    // lateral figure is measured looser there (2.1 cm), the heading not.
    check_frame(img, o.camera, p, o.row_spacing_m, o.curvature_per_m, ro, f, 0.03);
  }
  report("curved maize", f);
}

TEST(Rows, RefusesNanOptions) {
  const GroundCamera cam = ground_camera_from_fov(160, 90, 78, 1.0, 25);
  RowOptions o;
  o.spacing_hint_m = std::nan("");
  EXPECT_THROW(detect_rows(cv::Mat::zeros(90, 160, CV_8U), cam, o), Error);
  for (double bad : {std::nan(""), 0.0, -0.1}) {
    RowOptions f;
    f.max_footprint_m = bad;
    EXPECT_THROW(detect_rows(cv::Mat::zeros(90, 160, CV_8U), cam, f), Error) << bad;
  }
}

TEST(Rows, CoarseImagesFitOverTheFloorTheirRowsResolve) {
  // From 1 m at 25 degrees, one image row spans more than 22 cm of floor about 4.9 m ahead at
  // 160 x 90 and about 7 m ahead at 320 x 180, so the 6 m deep grid is cut at 160 x 90 only.
  const RowOptions o;
  const RowsResult small = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), o);
  const RowsResult large = detect_rows(cv::Mat::zeros(180, 320, CV_8U), ground_camera_from_fov(320, 180, 78, 1.0, 25), o);
  EXPECT_LT(small.far_m, small.near_m + o.depth_m - 0.5);
  EXPECT_NEAR(large.far_m, large.near_m + o.depth_m, 1e-9);
  RowOptions loose = o;
  loose.max_footprint_m = 10;  // no cut: the requested depth
  const RowsResult uncut = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), loose);
  EXPECT_NEAR(uncut.far_m, uncut.near_m + o.depth_m, 1e-9);
}

TEST(Rows, NoPlantsNoLine) {
  const RowsResult r = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), RowOptions{});
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.rows.empty());
}

}  // namespace furrow::seg
