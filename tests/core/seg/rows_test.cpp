// Crop rows on rendered maize rows and vegetable beds with exact truth: every detected row
// within 0.1 of the row spacing on >= 90 % of image rows, navigation line within 2 cm and 1 degree.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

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

// The mask every test here segments with: 2G-R-B, min-max, Otsu, the fast path.
cv::Mat plant_mask(const cv::Mat& bgr) {
  SegmentOptions so;
  so.factor = parse_factor("2G-R-B");
  return segment_fast(bgr, so).mask;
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
  int rows_short = 0;  // seen over at most a tenth of the image's rows (outer rows at the image's side)
  double worst_share = 1, max_lateral_err = 0, max_heading_err = 0;
};

// True rows -kTruthRows ... kTruthRows - 1 are matched to the detected ones (row k sown at (k + 0.5) spacing).
constexpr int kTruthRows = 8;

// Checks one frame; returns false (with a message) when a row or the line is off.
void check_frame(const synth::FarmImage& img, const synth::FarmCamera& cam, const synth::FarmPose& pose, double spacing,
                 double curvature, const RowOptions& options, Figures& f, double lateral_tol_m = 0.02,
                 RowsResult* result = nullptr, cv::Mat* mask_out = nullptr) {
  const cv::Mat mask = plant_mask(img.image_bgr);
  const RowsResult r = detect_rows(mask, camera_of(cam), options);
  if (result) *result = r;
  if (mask_out) *mask_out = mask;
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
    for (int k = -kTruthRows; k < kTruthRows; ++k) {
      truth.push_back(true_row_px(cam, pose, k, spacing, curvature));
      double u = 0;
      if (polyline_u_at(truth.back(), row.bottom_px.y, u) && std::abs(u - row.bottom_px.x) < best_d) {
        best_d = std::abs(u - row.bottom_px.x);
        best_k = k;
      }
    }
    const auto& t = truth[best_k + kTruthRows];
    const auto& t_next = truth[best_k + kTruthRows + 1 < static_cast<int>(truth.size()) ? best_k + kTruthRows + 1
                                                                                         : best_k + kTruthRows - 1];
    int rows_seen = 0, rows_ok = 0;
    for (int v = static_cast<int>(std::ceil(row.top_px.y)); v <= std::min(h - 1, static_cast<int>(row.bottom_px.y)); ++v) {
      double u = 0, ut = 0, un = 0;
      if (!polyline_u_at(row.polyline_px, v, u) || !polyline_u_at(t, v, ut) || !polyline_u_at(t_next, v, un)) continue;
      ++rows_seen;
      if (std::abs(u - ut) <= 0.1 * std::abs(un - ut)) ++rows_ok;
    }
    // An outer row the grid reaches only at the image's side may span few image rows; it must be
    // as close over those, but is counted apart (enough rows to judge: 8).
    ASSERT_GE(rows_seen, 8) << "row " << best_k << " spans too few image rows to judge";
    if (rows_seen <= h / 10) ++f.rows_short;
    const double share = static_cast<double>(rows_ok) / rows_seen;
    f.worst_share = std::min(f.worst_share, share);
    ++f.rows_checked;
    if (share >= 0.9) ++f.rows_good;
    EXPECT_GE(share, 0.9) << "row " << best_k << " at pose " << pose.lateral_offset_m << " m, " << pose.heading_deg << " deg";
  }
  // The rows either side of the camera are the true rows -1 and 0; bent, the line is measured from
  // its tangent at the camera.
  ASSERT_GE(r.left_row, 0);
  const synth::FarmPose truth = synth::pose_from_centre_line(pose, curvature, spacing);
  const double lat_err = std::abs(r.ground.lateral_m - truth.lateral_offset_m);
  const double head_err = std::abs(r.ground.heading_deg - truth.heading_deg);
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
  std::printf("%s: %d frames, %d/%d rows within 0.1 spacing on >= 90%% of image rows (worst %.1f%%; %d rows seen over "
              "at most a tenth of the image), max lateral error %.2f cm, max heading error %.2f deg\n",
              scene, f.frames, f.rows_good, f.rows_checked, 100 * f.worst_share, f.rows_short, 100 * f.max_lateral_err,
              f.max_heading_err);
}

// What the plants alone tell of the sown line, for one frame: points of each row on the floor the
// detector's grid covered inside the image, fitted as detect_rows fits its rows.

// Per-row sums of floor points (world frame) that a line x = a + b y is fitted to.
struct RowSums {
  double n = 0, y = 0, x = 0, yy = 0, xy = 0;
  void add(double wx, double wy) {
    n += 1;
    y += wy;
    x += wx;
    yy += wy * wy;
    xy += wx * wy;
  }
};

// One slope for all rows, each row its own offset, then the comb a_k = a0 + k d through the
// offsets (as the detector does); returns the camera's lateral offset from the line between rows
// -1 and 0 minus its offset from the sown line x = 0. Rows with fewer than min_points are left
// out (a row corner at the edge of the view); NaN with fewer than two rows.
double comb_fit_lateral_error_m(std::map<int64_t, RowSums> rows, int min_points, const synth::FarmPose& pose) {
  double num = 0, den = 0;
  for (auto it = rows.begin(); it != rows.end();)
    if (it->second.n < min_points) {
      it = rows.erase(it);
    } else {
      const RowSums& r = it->second;
      num += r.xy - r.x * r.y / r.n;
      den += r.yy - r.y * r.y / r.n;
      ++it;
    }
  if (rows.size() < 2 || den <= 0) return std::nan("");  // no comb to measure: the caller's finiteness check fails
  const double b = num / den;
  double n = 0, sk = 0, skk = 0, sa = 0, ska = 0;
  for (const auto& [k, r] : rows) {
    const double a = (r.x - b * r.y) / r.n;
    n += 1;
    sk += static_cast<double>(k);
    skk += static_cast<double>(k * k);
    sa += a;
    ska += static_cast<double>(k) * a;
  }
  const double d = (n * ska - sk * sa) / (n * skk - sk * sk), a0 = (sa - d * sk) / n;
  const double centre_x = a0 - 0.5 * d + b * pose.along_m;  // between rows -1 and 0, level with the camera
  return -centre_x;
}

// Whether the floor point at (X right, Y ahead) of the camera's floor point is inside the
// floor window the detector used and inside the image; (wx, wy) is the same point in the world.
bool in_view(const synth::RowsOptions& o, const synth::FarmPose& pose, double near_m, double far_m, double half_width_m,
             double X, double Y, double& wx, double& wy) {
  const double psi = pose.heading_deg * 3.14159265358979323846 / 180, c = std::cos(psi), s = std::sin(psi);
  wx = pose.lateral_offset_m + X * c + Y * s;
  wy = pose.along_m - X * s + Y * c;
  cv::Point2d px;
  return Y >= near_m && Y <= far_m && std::abs(X) <= half_width_m && synth::project_floor_point(o.camera, pose, wx, wy, px) &&
         px.x >= 0 && px.y >= 0 && px.x <= o.camera.width - 1 && px.y <= o.camera.height - 1;
}

// The lateral error of lines fitted to the renderer's true leaves on the floor the detector's grid
// covered inside the image, sampled every centimetre, each leaf point given to its true row.
double leaf_fit_lateral_error_m(const synth::RowsOptions& o, uint64_t seed, const synth::FarmPose& pose, double near_m,
                                double far_m, double half_width_m) {
  if (o.curvature_per_m != 0) return std::nan("");  // straight rows only: the fit is a line per row
  std::map<int64_t, RowSums> rows;
  for (double Y = near_m + 0.005; Y < far_m; Y += 0.01)
    for (double X = -half_width_m + 0.005; X < half_width_m; X += 0.01) {
      double wx = 0, wy = 0;
      if (in_view(o, pose, near_m, far_m, half_width_m, X, Y, wx, wy) && synth::rows_leaf_at(o, seed, wx, wy))
        rows[static_cast<int64_t>(std::floor(wx / o.row_spacing_m))].add(wx, wy);
    }
  return comb_fit_lateral_error_m(std::move(rows), 200, pose);
}

// The same with the true stems in that window, one point a plant: what a detector that found
// every stem could know.
double stem_fit_lateral_error_m(const synth::RowsOptions& o, uint64_t seed, const synth::FarmPose& pose, double near_m,
                                double far_m, double half_width_m) {
  if (o.curvature_per_m != 0) return std::nan("");
  const double reach_m = std::hypot(far_m, half_width_m);  // a world square around the camera that holds its view
  const double psi = pose.heading_deg * 3.14159265358979323846 / 180, c = std::cos(psi), s = std::sin(psi);
  std::map<int64_t, RowSums> rows;
  for (const synth::RowsStem& st : synth::rows_stems(o, seed, pose.lateral_offset_m - reach_m, pose.lateral_offset_m + reach_m,
                                                     pose.along_m - reach_m, pose.along_m + reach_m)) {
    const double dx = st.x_m - pose.lateral_offset_m, dy = st.y_m - pose.along_m;  // world -> camera floor frame
    double wx = 0, wy = 0;
    if (!in_view(o, pose, near_m, far_m, half_width_m, dx * c - dy * s, dx * s + dy * c, wx, wy)) continue;
    // in_view maps back to the world: it must land on the stem, or the two frames disagree.
    EXPECT_NEAR(wx, st.x_m, 1e-9);
    EXPECT_NEAR(wy, st.y_m, 1e-9);
    rows[st.row].add(st.x_m, st.y_m);
  }
  return comb_fit_lateral_error_m(std::move(rows), 4, pose);
}

// Bent rows: one bend for all rows in the world frame, x = a_k + b y + c y^2, fitted to the true
// leaves on the floor the detector's grid covered inside the image, each leaf point given to its
// true row (as detect_rows' common curve fits them, but with the truth's rows and no pixels); then
// the comb through the offsets as above. Returns the lateral error at the camera of the centre line
// between rows -1 and 0 against pose_from_centre_line's truth; NaN with fewer than two rows.
double bent_leaf_fit_lateral_error_m(const synth::RowsOptions& o, uint64_t seed, const synth::FarmPose& pose, double near_m,
                                     double far_m, double half_width_m) {
  struct Sums {
    double n = 0, y = 0, y2 = 0, y3 = 0, y4 = 0, x = 0, xy = 0, xy2 = 0;
  };
  std::map<int64_t, Sums> rows;
  const double k = o.curvature_per_m;
  for (double Y = near_m + 0.005; Y < far_m; Y += 0.01)
    for (double X = -half_width_m + 0.005; X < half_width_m; X += 0.01) {
      double wx = 0, wy = 0;
      if (!in_view(o, pose, near_m, far_m, half_width_m, X, Y, wx, wy) || !synth::rows_leaf_at(o, seed, wx, wy)) continue;
      Sums& r = rows[static_cast<int64_t>(std::floor((wx - 0.5 * k * wy * wy) / o.row_spacing_m))];
      r.n += 1;
      r.y += wy;
      r.y2 += wy * wy;
      r.y3 += wy * wy * wy;
      r.y4 += wy * wy * wy * wy;
      r.x += wx;
      r.xy += wx * wy;
      r.xy2 += wx * wy * wy;
    }
  cv::Matx22d A = cv::Matx22d::zeros();
  cv::Vec2d rhs(0, 0);
  for (auto it = rows.begin(); it != rows.end();) {
    const Sums& r = it->second;
    if (r.n < 200) {
      it = rows.erase(it);
      continue;
    }
    A(0, 0) += r.y2 - r.y * r.y / r.n;
    A(0, 1) += r.y3 - r.y * r.y2 / r.n;
    A(1, 1) += r.y4 - r.y2 * r.y2 / r.n;
    rhs[0] += r.xy - r.y * r.x / r.n;
    rhs[1] += r.xy2 - r.y2 * r.x / r.n;
    ++it;
  }
  A(1, 0) = A(0, 1);
  cv::Vec2d bc;
  if (rows.size() < 2 || !cv::solve(A, rhs, bc, cv::DECOMP_SVD)) return std::nan("");
  double n = 0, sk = 0, skk = 0, sa = 0, ska = 0;
  for (const auto& [row, r] : rows) {
    const double a = (r.x - bc[0] * r.y - bc[1] * r.y2) / r.n;
    n += 1;
    sk += static_cast<double>(row);
    skk += static_cast<double>(row * row);
    sa += a;
    ska += static_cast<double>(row) * a;
  }
  const double d = (n * ska - sk * sa) / (n * skk - sk * sk), a0 = (sa - d * sk) / n;
  // The fitted centre line x = (a0 - d/2) + b y + c y^2: the camera's signed distance from it, by a
  // search along it (0.1 mm steps over 4 m about the camera).
  const double centre = a0 - 0.5 * d;
  double best_d2 = 1e300, best_y = pose.along_m;
  for (double y = pose.along_m - 2; y <= pose.along_m + 2; y += 1e-4) {
    const double dx = pose.lateral_offset_m - (centre + bc[0] * y + bc[1] * y * y), dy = pose.along_m - y;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      best_y = y;
    }
  }
  const bool right = pose.lateral_offset_m > centre + bc[0] * best_y + bc[1] * best_y * best_y;
  return (right ? 1 : -1) * std::sqrt(best_d2) - synth::pose_from_centre_line(pose, k, o.row_spacing_m).lateral_offset_m;
}

// `synth rows --width W --height H --curvature-per-m K`'s scene, and the detector's options for it.
synth::RowsOptions bent_maize(int width, int height, double curvature_per_m) {
  synth::RowsOptions o;
  o.camera.width = width;
  o.camera.height = height;
  o.curvature_per_m = curvature_per_m;
  return o;
}
RowOptions curved_rows() {
  RowOptions ro;
  ro.curved = true;
  return ro;
}

// The views of `furrow synth rows --seed SEED --views N --curvature-per-m K`: pair_poses' draws,
// each placed from the bent centre line where it is, as the CLI places them.
std::vector<synth::FarmPose> bent_views(int views, uint64_t seed, double plant_spacing_m, double curvature_per_m) {
  std::vector<synth::FarmPose> out = synth::pair_poses({}, {}, views, seed, 4 * plant_spacing_m);
  for (synth::FarmPose& p : out) p = synth::pose_along_centre_line(p, curvature_per_m);
  return out;
}

// Lateral error of the detector, the leaf fit and the stem fit on each view of one field at 320 x 180
// (the views of `furrow synth rows --seed SEED --views N --width 320 --height 180`).
struct FieldErrors {
  std::vector<double> detector_m, leaf_fit_m, stem_fit_m;
};
FieldErrors field_errors(uint64_t seed, int views) {
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  const RowOptions ro;
  FieldErrors out;
  for (const synth::FarmPose& p : synth::pair_poses({}, {}, views, seed, 4 * o.plant_spacing_m)) {
    const synth::FarmImage img = synth::render_rows(o, p, seed);
    const RowsResult r = detect_rows(plant_mask(img.image_bgr), camera_of(o.camera), ro);
    EXPECT_TRUE(r.found) << r.reason;
    if (!r.found) continue;
    const double leaf = leaf_fit_lateral_error_m(o, seed, p, r.near_m, r.far_m, ro.active_floor().half_width_m);
    const double stem = stem_fit_lateral_error_m(o, seed, p, r.near_m, r.far_m, ro.active_floor().half_width_m);
    EXPECT_TRUE(std::isfinite(leaf)) << "field " << seed << ": fewer than two rows of leaves in view";
    EXPECT_TRUE(std::isfinite(stem)) << "field " << seed << ": fewer than two rows of stems in view";
    if (!std::isfinite(leaf) || !std::isfinite(stem)) continue;
    out.detector_m.push_back(r.ground.lateral_m - p.lateral_offset_m);
    out.leaf_fit_m.push_back(leaf);
    out.stem_fit_m.push_back(stem);
  }
  return out;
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

// Field 41 at 320 x 180 (`furrow synth rows --seed 41 --views 20 --width 320 --height 180`): a
// stretch whose leaf mass is biased, every frame the same way. The near floor the rows were once
// fitted over (6 m deep, +-1.5 m, 22 cm footprint) puts it 3.5 cm off; the straight rows' deep,
// wide floor sees enough plants to keep it within 2 cm.
TEST(Rows, DeepWideFloorSteadiesABiasedStretch) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "20 renders at 320 x 180; the release suite runs it";
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  RowOptions near;
  near.straight_floor = RowFloor{1.5, 6.0, 12.0, 0.22};
  double worst_deep = 0, worst_near = 0;
  int lines = 0;
  for (const synth::FarmPose& p : synth::pair_poses({}, {}, 20, 41, 4 * o.plant_spacing_m)) {
    const cv::Mat mask = plant_mask(synth::render_rows(o, p, 41).image_bgr);
    const RowsResult deep = detect_rows(mask, camera_of(o.camera), RowOptions{});
    const RowsResult shallow = detect_rows(mask, camera_of(o.camera), near);
    ASSERT_TRUE(deep.found && shallow.found) << deep.reason << " / " << shallow.reason;
    ++lines;
    EXPECT_GT(deep.far_m, shallow.far_m + 5);  // the deep floor is what is tested
    worst_deep = std::max(worst_deep, std::abs(deep.ground.lateral_m - p.lateral_offset_m));
    worst_near = std::max(worst_near, std::abs(shallow.ground.lateral_m - p.lateral_offset_m));
    EXPECT_LE(std::abs(deep.ground.heading_deg - p.heading_deg), 1.0);
  }
  std::printf("field 41 at 320 x 180: worst lateral error %.2f cm on the deep, wide floor, %.2f cm on the near one\n",
              100 * worst_deep, 100 * worst_near);
  EXPECT_EQ(lines, 20);
  EXPECT_LE(worst_deep, 0.02);
  EXPECT_GT(worst_near, 0.025);
}

// Beds of red and green lettuce, 2G-R-B: the red heads are not plants to it, so on field 112 the
// row right of the camera is not seen at all. Its place follows from the pitch of the rows that are.
TEST(Rows, ARowTheMaskMissesIsFilledInFromThePitch) {
  synth::BedsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  o.supersample = 1;
  RowOptions strict;
  strict.fill_missing_rows = false;
  int filled = 0;
  for (const synth::FarmPose& p : synth::pair_poses({}, {}, 3, 112, 4 * o.plant_spacing_m)) {
    const cv::Mat mask = plant_mask(synth::render_beds(o, p, 112).image_bgr);
    const RowsResult r = detect_rows(mask, camera_of(o.camera), RowOptions{});
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_NEAR(r.spacing_m, o.row_spacing_m, 0.05 * o.row_spacing_m);
    EXPECT_LE(std::abs(r.ground.lateral_m - p.lateral_offset_m), 0.02);
    EXPECT_LE(std::abs(r.ground.heading_deg - p.heading_deg), 1.0);
    if (r.filled_rows == 0) continue;
    ++filled;
    // Placed between rows that were seen, never beyond them.
    const auto left_seen = std::count_if(r.rows.begin(), r.rows.end(), [&](const CropRow& row) { return row.a < r.nav.a; });
    EXPECT_GT(left_seen, 0);
    EXPECT_LT(left_seen, static_cast<long>(r.rows.size()));
    const RowsResult no_fill = detect_rows(mask, camera_of(o.camera), strict);
    EXPECT_FALSE(no_fill.found);
    EXPECT_NE(no_fill.reason.find("a row is missing"), std::string::npos) << no_fill.reason;
  }
  EXPECT_GE(filled, 2);
}

// Rows seen on one side only may be the field's edge: no row is invented beyond the last one.
TEST(Rows, NoRowIsInventedBeyondTheLastOneSeen) {
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  o.supersample = 1;
  // Straight ahead on the centre line the rows right of the camera stay right of the image's
  // middle column, up to the vanishing point there: blank that half.
  const synth::FarmPose pose{0.0, 0.0, 0.0};
  cv::Mat mask = plant_mask(synth::render_rows(o, pose, 7).image_bgr);
  const RowsResult both = detect_rows(mask, camera_of(o.camera), RowOptions{});
  ASSERT_TRUE(both.found) << both.reason;
  mask.colRange(o.camera.width / 2, o.camera.width).setTo(0);
  const RowsResult left_only = detect_rows(mask, camera_of(o.camera), RowOptions{});
  EXPECT_GE(left_only.rows.size(), 2u);
  EXPECT_FALSE(left_only.found);
  EXPECT_EQ(left_only.filled_rows, 0);
  EXPECT_NE(left_only.reason.find("no row found on one side"), std::string::npos) << left_only.reason;
}

// The error left at 320 x 180 is the plants', not the detector's: the centre of a simulated maize
// plant's whole leaf area lies 2.5 cm (rms, across the row) from its stem (measured on the floor
// at 5 mm), so one stretch's plants can put every frame's line 1-2 cm off the sown line. Field 14
// is such a stretch: a fit to the true leaves on the floor is off by as much on average as the
// detector (measured +1.16 cm against +1.55 cm); frame by frame they differ by 0.74 cm rms, the
// pixels' and the segmentation's share. Over many fields see DISABLED_LeafFitAcrossFields.
TEST(Rows, MaizeLateralErrorIsWhatTheLeavesShow) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "10 renders at 320 x 180 and a floor sweep; the release suite runs it";
  const FieldErrors e = field_errors(14, 10);
  ASSERT_EQ(e.detector_m.size(), 10u);
  double mean_leaf = 0, mean_det = 0, rms_diff = 0;
  for (size_t i = 0; i < e.detector_m.size(); ++i) {
    std::printf("frame %zu: detector %+.2f cm, leaf fit %+.2f cm\n", i, 100 * e.detector_m[i], 100 * e.leaf_fit_m[i]);
    mean_det += e.detector_m[i] / 10;
    mean_leaf += e.leaf_fit_m[i] / 10;
    rms_diff += (e.detector_m[i] - e.leaf_fit_m[i]) * (e.detector_m[i] - e.leaf_fit_m[i]) / 10;
  }
  rms_diff = std::sqrt(rms_diff);
  std::printf("field 14: mean error detector %+.2f cm, leaf fit %+.2f cm, rms difference %.2f cm\n", 100 * mean_det,
              100 * mean_leaf, 100 * rms_diff);
  EXPECT_GT(mean_leaf, 0.008);              // the leaves themselves lie off the sown line here
  EXPECT_NEAR(mean_det, mean_leaf, 0.006);  // and the detector's bias on this field is theirs
  EXPECT_LT(rms_diff, 0.009);               // with no more frame-to-frame noise than measured (0.74 cm)
}

// At the simulator's default 1280 x 720 the blades are resolved and `stems` fits the rows to the
// plants' stems near the camera. Field 41 (the poses of `--seed 41 --views 20`, the first 6) and
// field 72 (`--seed 72 --views 4 --along-m 5`) are stretches whose leaf mass lies off the sown
// line. Rendered with one ray a pixel (the CLI casts 2 x 2): the leaf-mass fit is off by 1.47 cm
// on average, the stems by 0.77 cm. A stem is some 1.6 cm off
// its row against the leaf mass's 2.75 cm, so the stems should halve the error, more where the
// leaves mislead most; the test allows 0.65 of it.
TEST(Rows, StemsAt1280x720SteadyFieldsWhoseLeavesMislead) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "10 renders at 1280 x 720; the release suite runs it";
  synth::RowsOptions o;  // 1280 x 720
  o.supersample = 1;      // a quarter of the rays: the same plants, a quarter of the time
  RowOptions with_stems, leaf_mass;
  with_stems.stems = RowStems::On;
  leaf_mass.stems = RowStems::Off;
  Figures f;
  double leaf_mean = 0, stem_mean = 0;
  int n = 0;
  std::vector<std::pair<uint64_t, synth::FarmPose>> views;
  const std::vector<synth::FarmPose> p41 = synth::pair_poses({}, {}, 20, 41, 4 * o.plant_spacing_m);
  for (int i = 0; i < 6; ++i) views.emplace_back(41, p41[i]);
  for (synth::FarmPose p : synth::pair_poses({}, {}, 4, 72, 4 * o.plant_spacing_m)) {
    p.along_m += 5;
    views.emplace_back(72, p);
  }
  for (const auto& [seed, pose] : views) {
    const synth::FarmImage img = synth::render_rows(o, pose, seed);
    RowsResult stem;
    cv::Mat mask;
    check_frame(img, o.camera, pose, o.row_spacing_m, 0, with_stems, f, 0.02, &stem, &mask);
    const RowsResult leaf = detect_rows(mask, camera_of(o.camera), leaf_mass);
    ASSERT_TRUE(leaf.found && stem.found);
    EXPECT_TRUE(stem.used_stems && !leaf.used_stems);
    // The default (auto) takes the stems at this resolution: the same fit.
    const RowsResult by_default = detect_rows(mask, camera_of(o.camera), RowOptions{});
    EXPECT_TRUE(by_default.used_stems);
    EXPECT_EQ(by_default.ground.lateral_m, stem.ground.lateral_m);
    leaf_mean += std::abs(leaf.ground.lateral_m - pose.lateral_offset_m);
    stem_mean += std::abs(stem.ground.lateral_m - pose.lateral_offset_m);
    ++n;
  }
  leaf_mean /= n;
  stem_mean /= n;
  report("maize 1280x720 with stems", f);
  std::printf("mean lateral error: leaf mass %.2f cm, stems %.2f cm\n", 100 * leaf_mean, 100 * stem_mean);
  EXPECT_EQ(f.frames, 10);
  EXPECT_LT(stem_mean, 0.65 * leaf_mean);
}

// The stem path on a frame small enough for the sanitizers: it runs, finds the rows and keeps the
// line near the truth, though at 320 x 180 the blades are not resolved (hence the loose bound).
TEST(Rows, StemsOnACoarseFrameStillFindTheLine) {
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  o.supersample = 1;
  const synth::FarmPose pose{0.06, 3.0, 0.4};
  const synth::FarmImage img = synth::render_rows(o, pose, 7);
  RowOptions ro;
  ro.stems = RowStems::On;
  const RowsResult r = detect_rows(plant_mask(img.image_bgr), camera_of(o.camera), ro);
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_TRUE(r.used_stems);
  EXPECT_GE(r.rows.size(), 3u);
  EXPECT_NEAR(r.ground.lateral_m, pose.lateral_offset_m, 0.04);
  EXPECT_NEAR(r.ground.heading_deg, pose.heading_deg, 1.0);
  ro.stem_weight_cells = 0;
  EXPECT_THROW(detect_rows(plant_mask(img.image_bgr), camera_of(o.camera), ro), Error);
}

// Auto takes the stems only where a pixel spans at most stem_max_pixel_m of floor across the view
// at stem_depth_m (the plants' thickness, its other gate, is lifted here): for the maize rig (78 degrees diagonal, 1 m, 25 degrees down) that is
// z / f with z = 4.5 cos 25 + sin 25 = 4.50 m along the axis and f = hypot(W, H) / 2 / tan 39:
// 0.50 cm at 1280 x 720, 0.66 cm at 960 x 540, 0.99 cm at 640 x 360 and 1.99 cm at 320 x 180.
TEST(Rows, AutoStemsFollowThePixelFootprint) {
  const double kDeg = 3.14159265358979323846 / 180;
  cv::Mat mask(180, 320, CV_8U, cv::Scalar(0));
  for (int x = 20; x < 320; x += 80) mask.colRange(x, x + 12).setTo(255);  // rows of a sort: the gate comes first
  struct Size {
    int w, h;
    bool stems;
  };
  for (const Size s : {Size{1280, 720, true}, Size{960, 540, false}, Size{640, 360, false}, Size{320, 180, false}}) {
    const GroundCamera cam = ground_camera_from_fov(s.w, s.h, 78.0, 1.0, 25.0);
    cv::Mat m;
    cv::resize(mask, m, {s.w, s.h}, 0, 0, cv::INTER_NEAREST);
    const double f = 0.5 * std::hypot(s.w, s.h) / std::tan(39 * kDeg);
    const double expected_m = (4.5 * std::cos(25 * kDeg) + std::sin(25 * kDeg)) / f;
    RowOptions any_thickness;
    any_thickness.stem_max_thickness_m = 1.0;
    const RowsResult r = detect_rows(m, cam, any_thickness);
    EXPECT_NEAR(r.stem_pixel_m, expected_m, 1e-6) << s.w << " x " << s.h;
    EXPECT_EQ(r.used_stems, s.stems) << s.w << " x " << s.h << ": " << 100 * r.stem_pixel_m << " cm a pixel";
    RowOptions forced;
    forced.stems = RowStems::On;
    EXPECT_TRUE(detect_rows(m, cam, forced).used_stems);
    forced.stems = RowStems::Off;
    EXPECT_FALSE(detect_rows(m, cam, forced).used_stems);
  }
  EXPECT_EQ(row_stems_from_string("auto"), RowStems::Auto);
  EXPECT_EQ(to_string(RowStems::Off), "off");
  EXPECT_THROW(row_stems_from_string("maybe"), Error);
}

// Auto's other gate, at 1280 x 720: lettuce heads are solid, so their leaf mass marks the row and
// votes along blades they do not have do not (on the 20 views of `synth beds --seed 8` the forced
// stems were up to 2.42 cm off where the leaf mass stayed under 0.8 cm, docs/segmentation.md).
// Plant area over boundary on the near floor tells them from maize blades: measured 5.0 cm and
// 2.6-2.7 cm; the gate is at 3.5 cm.
TEST(Rows, AutoStemsTellBladesFromHeadsAt1280x720) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "two renders at 1280 x 720; the release suite runs it";
  synth::BedsOptions beds;
  synth::RowsOptions maize;
  beds.supersample = maize.supersample = 1;
  const synth::FarmPose pose{0.04, 3.0, 0.5};
  const cv::Mat bm = plant_mask(synth::render_beds(beds, pose, 8).image_bgr);
  const cv::Mat mm = plant_mask(synth::render_rows(maize, pose, 94).image_bgr);
  const RowsResult b = detect_rows(bm, camera_of(beds.camera), RowOptions{});
  const RowsResult m = detect_rows(mm, camera_of(maize.camera), RowOptions{});
  EXPECT_LT(b.stem_pixel_m, 0.006);  // fine enough for the stems: only the thickness says no
  EXPECT_FALSE(b.used_stems) << 100 * b.plant_thickness_m << " cm thick";
  EXPECT_GT(b.plant_thickness_m, 0.045);
  EXPECT_TRUE(m.used_stems) << 100 * m.plant_thickness_m << " cm thick";
  EXPECT_GT(m.plant_thickness_m, 0.015);
  EXPECT_LT(m.plant_thickness_m, 0.03);
  RowOptions leaf_mass;
  leaf_mass.stems = RowStems::Off;
  const RowsResult b_leaf = detect_rows(bm, camera_of(beds.camera), leaf_mass);
  ASSERT_TRUE(b.found && b_leaf.found) << b.reason;
  EXPECT_EQ(b.ground.lateral_m, b_leaf.ground.lateral_m);
  EXPECT_NEAR(b.ground.lateral_m, pose.lateral_offset_m, 0.02);
  EXPECT_NEAR(b.ground.heading_deg, pose.heading_deg, 1.0);
  ASSERT_TRUE(m.found) << m.reason;
  EXPECT_NEAR(m.ground.lateral_m, pose.lateral_offset_m, 0.02);
}

// What the detector would reach if it found every stem instead of the leaf mass: lines through the
// true stems in view (1 to 7 m ahead, 1.5 m either side, inside a 320 x 180 image) of fields
// 11-25, 20 views each as `synth rows --views 20` places them. Stems lie within +-2 cm of their
// row (sigma 1.15 cm); with about 100 in view and the lateral error mostly the slope's error
// carried some 3.5 m back to the camera, the expected rms is about 0.27 cm. The leaf mass on the
// same frames is 2-3 times worse and the detector's tail over 2 cm (docs/segmentation.md).
TEST(Rows, StemsWouldPutEveryFrameWithinOneCentimetre) {
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  double rms = 0, worst = 0;
  int frames = 0;
  for (uint64_t seed = 11; seed <= 25; ++seed)
    for (const synth::FarmPose& p : synth::pair_poses({}, {}, 20, seed, 4 * o.plant_spacing_m)) {
      const double e = stem_fit_lateral_error_m(o, seed, p, 1.0, 7.0, 1.5);
      ASSERT_TRUE(std::isfinite(e)) << "field " << seed << ": fewer than two rows of stems in view";
      rms += e * e;
      worst = std::max(worst, std::abs(e));
      ++frames;
    }
  rms = std::sqrt(rms / frames);
  std::printf("stem fit over %d frames: rms %.2f cm, max %.2f cm\n", frames, 100 * rms, 100 * worst);
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(rms, 0.0012);  // the stems' own scatter must show: not a fit to the sown line itself
  EXPECT_LT(rms, 0.005);
}

// Measurement, not a check (about 70-90 s): detector, leaf fit and stem fit over fields 11-25 (10 views
// each) and 31-70 (3 views each), the sets docs/segmentation.md quotes. Run with (one line)
//   build/release/tests/furrow_core_tests --gtest_also_run_disabled_tests
//     --gtest_filter='Rows.DISABLED_LeafFitAcrossFields'
TEST(Rows, DISABLED_LeafFitAcrossFields) {
  std::vector<double> det, leaf, stem;
  for (int seed = 11; seed <= 70; ++seed) {
    if (seed > 25 && seed < 31) continue;
    const FieldErrors e = field_errors(seed, seed <= 25 ? 10 : 3);
    det.insert(det.end(), e.detector_m.begin(), e.detector_m.end());
    leaf.insert(leaf.end(), e.leaf_fit_m.begin(), e.leaf_fit_m.end());
    stem.insert(stem.end(), e.stem_fit_m.begin(), e.stem_fit_m.end());
  }
  const auto summary = [](const char* name, std::vector<double> v) {
    if (v.empty()) return;
    double rms = 0;
    for (double& x : v) {
      x = std::abs(x);
      rms += x * x;
    }
    std::sort(v.begin(), v.end());
    const auto over = std::count_if(v.begin(), v.end(), [](double x) { return x > 0.02; });
    std::printf("%s: %zu frames, rms %.2f cm, median %.2f cm, p95 %.2f cm, max %.2f cm, %ld over 2 cm\n", name, v.size(),
                100 * std::sqrt(rms / v.size()), 100 * v[v.size() / 2], 100 * v[v.size() * 95 / 100], 100 * v.back(),
                static_cast<long>(over));
  };
  summary("detector", det);
  summary("leaf fit", leaf);
  summary("stem fit", stem);
  EXPECT_EQ(det.size(), 270u);
}

// The curved-row figures of docs/segmentation.md: `furrow synth rows --seed S --views 5 --width 320
// --height 180 --curvature-per-m K` for S = 300 ... 315 and K = +-0.03, the detector's lateral and
// heading error from the centre line's tangent at the camera, beside a common curve fitted to the
// true leaves (bent_leaf_fit_lateral_error_m). 160 renders, about two minutes.
//   build/release/tests/furrow_core_tests --gtest_also_run_disabled_tests
//     --gtest_filter='Rows.DISABLED_CurvedRowsAcrossFields'  (one command line)
TEST(Rows, DISABLED_CurvedRowsAcrossFields) {
  const RowOptions ro = curved_rows();
  for (const double k : {0.03, -0.03}) {
    const synth::RowsOptions o = bent_maize(320, 180, k);
    std::vector<double> det, leaf, head;
    for (uint64_t seed = 300; seed <= 315; ++seed)
      for (const synth::FarmPose& p : bent_views(5, seed, o.plant_spacing_m, k)) {
        const RowsResult r = detect_rows(plant_mask(synth::render_rows(o, p, seed).image_bgr), camera_of(o.camera), ro);
        EXPECT_TRUE(r.found) << r.reason;
        if (!r.found) continue;
        const synth::FarmPose truth = synth::pose_from_centre_line(p, k, o.row_spacing_m);
        det.push_back(r.ground.lateral_m - truth.lateral_offset_m);
        head.push_back(std::abs(r.ground.heading_deg - truth.heading_deg));
        leaf.push_back(bent_leaf_fit_lateral_error_m(o, seed, p, r.near_m, r.far_m, ro.active_floor().half_width_m));
      }
    double sd = 0, sl = 0, sdd = 0, sll = 0, sdl = 0;
    for (size_t i = 0; i < det.size(); ++i) {
      sd += det[i];
      sl += leaf[i];
      sdd += det[i] * det[i];
      sll += leaf[i] * leaf[i];
      sdl += det[i] * leaf[i];
    }
    const double m = static_cast<double>(det.size());
    const double corr = (sdl - sd * sl / m) / std::sqrt((sdd - sd * sd / m) * (sll - sl * sl / m));
    std::vector<double> a = det;
    for (double& x : a) x = std::abs(x);
    std::sort(a.begin(), a.end());
    std::vector<double> al = leaf;
    for (double& x : al) x = std::abs(x);
    std::sort(al.begin(), al.end());
    std::printf("curvature %+.2f /m: %zu frames; detector |lateral| median %.2f p95 %.2f max %.2f cm, %ld over 2 cm, heading max "
                "%.2f deg; leaf fit median %.2f p95 %.2f max %.2f cm, %ld over 2 cm; correlation %.2f\n",
                k, a.size(), 100 * a[a.size() / 2], 100 * a[a.size() * 95 / 100], 100 * a.back(),
                static_cast<long>(std::count_if(a.begin(), a.end(), [](double x) { return x > 0.02; })),
                *std::max_element(head.begin(), head.end()), 100 * al[al.size() / 2], 100 * al[al.size() * 95 / 100],
                100 * al.back(), static_cast<long>(std::count_if(al.begin(), al.end(), [](double x) { return x > 0.02; })), corr);
    EXPECT_EQ(det.size(), 80u);
  }
}

// The table of docs/segmentation.md, "The floor": the navigation line's lateral error over the
// 20-view sets of `furrow synth rows --seed S --views 20 --width 320 --height 180` on the near floor
// straight rows were once fitted over (6 m deep, 12 m range, 22 cm footprint, +-1.5 m)
// and on today's straight_floor (12 m, 14 m, 1 m, +-1.75 m). Prints a line per set and per floor;
// 640 renders, about four minutes.
//   build/release/tests/furrow_core_tests --gtest_also_run_disabled_tests
//     --gtest_filter='Rows.DISABLED_FloorOverTwentyViewSets'  (one command line)
TEST(Rows, DISABLED_FloorOverTwentyViewSets) {
  synth::RowsOptions o;
  o.camera.width = 320;
  o.camera.height = 180;
  RowOptions near;
  near.straight_floor = RowFloor{1.5, 6.0, 12.0, 0.22};
  struct Tally {
    int sets_over = 0, frames_over = 0, lines = 0;
    double sum_of_means = 0, worst = 0, worst_heading_deg = 0;
  };
  Tally tally[2];
  std::vector<uint64_t> seeds = {7, 14, 19, 41, 88, 89, 90, 91};
  for (uint64_t s = 100; s <= 123; ++s) seeds.push_back(s);
  for (const uint64_t seed : seeds) {
    double mean[2] = {0, 0}, worst[2] = {0, 0};
    int found[2] = {0, 0};
    for (const synth::FarmPose& p : synth::pair_poses({}, {}, 20, seed, 4 * o.plant_spacing_m)) {
      const cv::Mat mask = plant_mask(synth::render_rows(o, p, seed).image_bgr);
      for (int k = 0; k < 2; ++k) {
        const RowsResult r = detect_rows(mask, camera_of(o.camera), k == 0 ? near : RowOptions{});
        if (!r.found) continue;
        const double e = std::abs(r.ground.lateral_m - p.lateral_offset_m);
        mean[k] += e;
        worst[k] = std::max(worst[k], e);
        ++found[k];
        tally[k].frames_over += e > 0.02 ? 1 : 0;
        tally[k].worst_heading_deg = std::max(tally[k].worst_heading_deg, std::abs(r.ground.heading_deg - p.heading_deg));
      }
    }
    for (int k = 0; k < 2; ++k) {
      tally[k].lines += found[k];
      tally[k].sum_of_means += found[k] > 0 ? mean[k] / found[k] : 0.0;
      tally[k].worst = std::max(tally[k].worst, worst[k]);
      tally[k].sets_over += worst[k] > 0.02 ? 1 : 0;
    }
    std::printf("seed %3llu: near %d lines mean %.2f max %.2f cm | deep and wide (default) %d lines mean %.2f max %.2f cm\n",
                static_cast<unsigned long long>(seed), found[0], 100 * mean[0] / std::max(1, found[0]), 100 * worst[0],
                found[1], 100 * mean[1] / std::max(1, found[1]), 100 * worst[1]);
  }
  for (int k = 0; k < 2; ++k)
    std::printf("%s: %d of %zu sets over 2 cm, %d frames, mean of the sets' means %.2f cm, worst %.2f cm, heading %.2f deg, "
                "%d lines\n",
                k == 0 ? "near         " : "deep and wide", tally[k].sets_over, seeds.size(), tally[k].frames_over,
                100 * tally[k].sum_of_means / static_cast<double>(seeds.size()), 100 * tally[k].worst, tally[k].worst_heading_deg, tally[k].lines);
  EXPECT_EQ(tally[0].lines, 20 * static_cast<int>(seeds.size()));
  EXPECT_EQ(tally[1].lines, 20 * static_cast<int>(seeds.size()));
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

// `furrow synth rows --seed 5 --views 20 --width 320 --height 180 --curvature-per-m 0.03` (the
// poses spread over 1 m along the rows, each from the bent line where it is): all of the issue's
// figures on a bent field, measured from the centre line's tangent at the camera (measured
// 144/144 rows, at most 0.95 cm and 0.28 degrees).
TEST(Rows, CurvedRowsAt320x180TwentyFrames) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "20 renders at 320 x 180; the release suite runs it";
  const synth::RowsOptions o = bent_maize(320, 180, 0.03);
  const RowOptions ro = curved_rows();
  Figures f;
  for (const synth::FarmPose& p : bent_views(20, 5, o.plant_spacing_m, o.curvature_per_m)) {
    RowsResult r;
    check_frame(synth::render_rows(o, p, 5), o.camera, p, o.row_spacing_m, o.curvature_per_m, ro, f, 0.02, &r);
    ASSERT_FALSE(r.rows.empty());
    EXPECT_NEAR(r.rows.front().c, 0.5 * o.curvature_per_m, 0.2 * 0.5 * o.curvature_per_m);  // the bend was kept
  }
  report("curved maize 320x180 seed 5", f);
  EXPECT_EQ(f.frames, 20);
}

// A mask of discs `radius_m` wide drawn on the floor at render_rows' stems: plants that mark their
// rows exactly (each stem within 2 cm of its row), seen through the same camera.
cv::Mat stem_disc_mask(const synth::RowsOptions& o, uint64_t seed, const synth::FarmPose& pose, double radius_m) {
  const GroundCamera cam = camera_of(o.camera);
  const double h = pose.heading_deg * 3.14159265358979323846 / 180;
  std::map<std::pair<int64_t, int64_t>, std::vector<cv::Point2d>> cells;  // stems by 25 cm cell
  for (const synth::RowsStem& st : synth::rows_stems(o, seed, pose.lateral_offset_m - 20, pose.lateral_offset_m + 20,
                                                     pose.along_m - 1, pose.along_m + 40))
    cells[{static_cast<int64_t>(std::floor(st.x_m / 0.25)), static_cast<int64_t>(std::floor(st.y_m / 0.25))}].push_back(
        {st.x_m, st.y_m});
  cv::Mat mask = cv::Mat::zeros(o.camera.height, o.camera.width, CV_8U);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      cv::Point2d g;
      if (!pixel_to_ground(cam, {static_cast<double>(u), static_cast<double>(v)}, g)) continue;
      const double x = pose.lateral_offset_m + g.x * std::cos(h) + g.y * std::sin(h);
      const double y = pose.along_m - g.x * std::sin(h) + g.y * std::cos(h);
      const auto cx = static_cast<int64_t>(std::floor(x / 0.25)), cy = static_cast<int64_t>(std::floor(y / 0.25));
      for (int64_t i = cx - 1; i <= cx + 1 && !mask.at<uchar>(v, u); ++i)
        for (int64_t j = cy - 1; j <= cy + 1; ++j) {
          const auto it = cells.find({i, j});
          if (it == cells.end()) continue;
          for (const cv::Point2d& st : it->second)
            if (std::hypot(st.x - x, st.y - y) < radius_m) mask.at<uchar>(v, u) = 255;
        }
    }
  return mask;
}

// Where bent rows miss 2 cm it is the plants' leaves, carried back to the camera by the bend, not
// the fit. On field 303 (`--seed 303 --views 5 --curvature-per-m 0.03` at 320 x 180) a common
// curve fitted to the true leaves on the floor, with no camera and no pixels, is off the same way
// as the detector (measured +1.48 cm and +2.37 cm on average; over 16 fields the two correlate,
// DISABLED_CurvedRowsAcrossFields); and given plants that mark their rows, discs drawn at the
// stems, the detector puts every frame within 0.8 cm (measured at most 0.65 cm, 0.37 cm on
// average).
TEST(Rows, CurvedRowsErrorIsTheLeavesNotTheFit) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "5 renders at 320 x 180 and a floor sweep; the release suite runs it";
  const synth::RowsOptions o = bent_maize(320, 180, 0.03);
  const RowOptions ro = curved_rows();
  double mean_det = 0, mean_leaf = 0, worst_stems = 0;
  int n = 0;
  for (const synth::FarmPose& p : bent_views(5, 303, o.plant_spacing_m, o.curvature_per_m)) {
    const double truth = synth::pose_from_centre_line(p, o.curvature_per_m, o.row_spacing_m).lateral_offset_m;
    const RowsResult r = detect_rows(plant_mask(synth::render_rows(o, p, 303).image_bgr), camera_of(o.camera), ro);
    const RowsResult s = detect_rows(stem_disc_mask(o, 303, p, 0.08), camera_of(o.camera), ro);
    ASSERT_TRUE(r.found && s.found) << r.reason << " / " << s.reason;
    const double leaf = bent_leaf_fit_lateral_error_m(o, 303, p, r.near_m, r.far_m, ro.active_floor().half_width_m);
    ASSERT_TRUE(std::isfinite(leaf));
    const double det = r.ground.lateral_m - truth, stems = s.ground.lateral_m - truth;
    std::printf("frame %d: detector %+.2f cm, leaf fit %+.2f cm, detector on the stems %+.2f cm\n", n, 100 * det, 100 * leaf,
                100 * stems);
    mean_det += det / 5;
    mean_leaf += leaf / 5;
    worst_stems = std::max(worst_stems, std::abs(stems));
    ++n;
  }
  std::printf("field 303 bent: mean error detector %+.2f cm, leaf fit %+.2f cm; on the stems at most %.2f cm\n",
              100 * mean_det, 100 * mean_leaf, 100 * worst_stems);
  EXPECT_EQ(n, 5);
  EXPECT_GT(mean_leaf, 0.01);              // the leaves themselves lie off the sown line here
  EXPECT_GT(mean_det, 0.01);                 // and the detector is off the same way
  EXPECT_NEAR(mean_det, mean_leaf, 0.012);   // by about as much
  EXPECT_LT(worst_stems, 0.008);           // with plants that mark their rows, the fit holds
}

// At 1280 x 720 the stems resolve what the leaf mass blurs, for bent rows too: the common curve
// is fitted to the stems each row found up to 4.5 m and to the vote-weighted cells beyond. Field
// 303 (`--seed 303 --views 3 --curvature-per-m 0.03`, one ray a pixel here): the leaf mass leaves
// the line 1.34 cm off on average, the stems 0.28 cm (docs/segmentation.md has the CLI's figures,
// 2 x 2 rays, over 16 fields).
TEST(Rows, CurvedRowsAt1280x720FitTheStems) {
  if (test::kUnderSanitizer) GTEST_SKIP() << "3 renders at 1280 x 720; the release suite runs it";
  synth::RowsOptions o;  // 1280 x 720
  o.supersample = 1;
  o.curvature_per_m = 0.03;
  RowOptions stems, leaves;
  stems.curved = leaves.curved = true;
  leaves.stems = RowStems::Off;
  double mean_stems = 0, mean_leaves = 0;
  Figures f;
  for (const synth::FarmPose& p : bent_views(3, 303, o.plant_spacing_m, o.curvature_per_m)) {
    // The stems' frame is held to all of the figures, every row included.
    RowsResult s;
    cv::Mat mask;
    check_frame(synth::render_rows(o, p, 303), o.camera, p, o.row_spacing_m, o.curvature_per_m, stems, f, 0.02, &s, &mask);
    const RowsResult l = detect_rows(mask, camera_of(o.camera), leaves);
    ASSERT_TRUE(s.found && l.found) << s.reason << " / " << l.reason;
    EXPECT_TRUE(s.used_stems && !l.used_stems);
    const synth::FarmPose truth = synth::pose_from_centre_line(p, o.curvature_per_m, o.row_spacing_m);
    const double es = std::abs(s.ground.lateral_m - truth.lateral_offset_m), el = std::abs(l.ground.lateral_m - truth.lateral_offset_m);
    std::printf("field 303 at 1280 x 720: stems %.2f cm, leaf mass %.2f cm\n", 100 * es, 100 * el);
    EXPECT_LE(es, 0.02);
    EXPECT_LE(std::abs(s.ground.heading_deg - truth.heading_deg), 1.0);
    mean_stems += es / 3;
    mean_leaves += el / 3;
  }
  report("curved maize 1280x720 field 303, stems", f);
  EXPECT_EQ(f.frames, 3);
  EXPECT_LT(mean_stems, 0.006);
  EXPECT_GT(mean_leaves, 0.008);
  EXPECT_LT(mean_stems, 0.6 * mean_leaves);
}

TEST(Rows, RefusesNanOptions) {
  const GroundCamera cam = ground_camera_from_fov(160, 90, 78, 1.0, 25);
  RowOptions o;
  o.spacing_hint_m = std::nan("");
  EXPECT_THROW(detect_rows(cv::Mat::zeros(90, 160, CV_8U), cam, o), Error);
  for (double bad : {std::nan(""), 0.0, -0.1}) {
    RowOptions f;
    f.active_floor().max_footprint_m = bad;
    EXPECT_THROW(detect_rows(cv::Mat::zeros(90, 160, CV_8U), cam, f), Error) << bad;
  }
}

TEST(Rows, CoarseImagesFitOverTheFloorTheirRowsResolve) {
  // From 1 m at 25 degrees, one image row spans more than 1 m of floor about 11.7 m ahead at
  // 160 x 90 and beyond 13 m at 320 x 180, so the straight rows' 12 m deep grid is cut at 160 x 90
  // only (the curved rows' 22 cm limit: about 4.9 and 7 m).
  const RowOptions o;
  const RowsResult small = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), o);
  const RowsResult large = detect_rows(cv::Mat::zeros(180, 320, CV_8U), ground_camera_from_fov(320, 180, 78, 1.0, 25), o);
  EXPECT_LT(small.far_m, small.near_m + o.active_floor().depth_m - 0.5);
  EXPECT_NEAR(large.far_m, large.near_m + o.active_floor().depth_m, 1e-9);
  RowOptions loose = o;
  loose.active_floor().max_footprint_m = 10;  // no cut: the requested depth
  const RowsResult uncut = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), loose);
  EXPECT_NEAR(uncut.far_m, uncut.near_m + o.active_floor().depth_m, 1e-9);
}

TEST(Rows, NoPlantsNoLine) {
  const RowsResult r = detect_rows(cv::Mat::zeros(90, 160, CV_8U), ground_camera_from_fov(160, 90, 78, 1.0, 25), RowOptions{});
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.rows.empty());
}

}  // namespace furrow::seg
