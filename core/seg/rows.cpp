// Crop-row detection on a bird's-eye grid of the floor; see rows.h for the method.
#include "core/seg/rows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/seg/row_curve.h"
#include "core/seg/row_stems.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::seg {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The bird's-eye grid: column j at x[j], row i at y[i] (metres, robot frame: X right, Y forward),
// each cell's plant share (0..1) and whether the image sees it. Read in place rather than copied
// into a list of cells: a deep grid's list would be megabytes, touched afresh every frame.
struct Grid {
  cv::Mat share;  // CV_32F
  cv::Mat seen;   // CV_8U, nonzero where the cell's centre maps inside the mask
  std::vector<float> x, y;
};

// Floor point (X, Y) in the robot frame -> undistorted pixel; false behind the camera.
struct FloorToImage {
  cv::Matx33d K;
  double h, st, ct;
  bool operator()(double X, double Y, cv::Point2d& px) const {
    const double yc = -Y * st + h * ct, zc = Y * ct + h * st;
    if (zc <= 1e-6) return false;
    const cv::Vec3d p = K * cv::Vec3d(X, yc, zc);
    px = {p[0] / p[2], p[1] / p[2]};
    return true;
  }
};

// Perpendicular projection of the cells at heading psi: plant weight and cell count per bin.
struct Profile {
  double lo = 0, bin = 0.01;
  std::vector<double> plant, cells;
};

// Every `stride`-th cell in x and in y the image sees (stride 2: the coarse heading search), in
// the grid's first `rows` rows.
Profile project(const Grid& g, int rows, int stride, double psi, double lo, double hi, double bin) {
  Profile p;
  p.lo = lo;
  p.bin = bin;
  const int n = static_cast<int>(std::ceil((hi - lo) / bin)) + 1;
  p.plant.assign(n, 0);
  p.cells.assign(n, 0);
  const double c = std::cos(psi), s = std::sin(psi);
  for (int i = 0; i < std::min(rows, g.share.rows); i += stride) {
    const float* w = g.share.ptr<float>(i);
    const uchar* seen = g.seen.ptr<uchar>(i);
    const double ys = g.y[i] * s;
    for (int j = 0; j < g.share.cols; j += stride) {
      if (!seen[j]) continue;
      const int b = static_cast<int>((g.x[j] * c + ys - lo) / bin);
      if (b < 0 || b >= n) continue;
      p.plant[b] += w[j];
      p.cells[b] += 1;
    }
  }
  return p;
}

double sharpness(const Profile& p) {
  double score = 0;
  for (size_t i = 0; i < p.plant.size(); ++i)
    if (p.cells[i] > 0) score += p.plant[i] * p.plant[i] / p.cells[i];
  return score;
}

// Rows are sown a fixed pitch apart, so their offsets lie on a comb a_k = a0 + k d, k counted
// from the row `base`; rows more than a quarter spacing off it (false or displaced rows) are left
// out. n: the rows on it; fitted: a0 and d were fitted (two teeth or more).
struct Comb {
  int n = 0;
  bool fitted = false;
  double a0 = 0, d = 0;
};
Comb fit_comb(const std::vector<CropRow>& rows, double base, double spacing) {
  double n = 0, sk = 0, skk = 0, sa = 0, ska = 0;
  for (const CropRow& r : rows) {
    const double kf = (r.a - base) / spacing, k = std::round(kf);
    if (std::abs(kf - k) > 0.25) continue;
    n += 1;
    sk += k;
    skk += k * k;
    sa += r.a;
    ska += k * r.a;
  }
  Comb c;
  c.n = static_cast<int>(n);
  const double det = n * skk - sk * sk;
  if (n < 2 || det < 1e-9) return c;
  c.d = (n * ska - sk * sa) / det;
  c.a0 = (sa - c.d * sk) / n;
  c.fitted = std::isfinite(c.d) && std::isfinite(c.a0);
  return c;
}

// Offset of the navigation line between rows `left` and `right` from all rows at once: the plants
// of every row steady the centre line through the comb, not only those of the two rows beside it.
double comb_centre(const std::vector<CropRow>& rows, int left, int right, double spacing) {
  const double base = rows[left].a;
  const Comb c = fit_comb(rows, base, spacing);
  if (c.n < 3 || !c.fitted) return 0.5 * (rows[left].a + rows[right].a);
  return c.a0 + 0.5 * std::round((rows[right].a - base) / spacing) * c.d;
}

// Plant cells (share >= 0.5) over those with a 4-neighbour that is not a plant, times the cell,
// in the grid's first `rows` rows where `seen(i, j)`: about half a blade's width for maize, a
// head's radius for lettuce; 0 without plants. Beyond the grid counts as plant, so a row that
// leaves it is not cut there.
template <typename Seen>
double plant_thickness_m(const cv::Mat& share, int rows, double cell_m, const Seen& seen) {
  const auto plant = [&](int i, int j) {
    return i < 0 || j < 0 || i >= share.rows || j >= share.cols || share.at<float>(i, j) >= 0.5f;
  };
  double area = 0, boundary = 0;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < share.cols; ++j) {
      if (!seen(i, j) || !plant(i, j)) continue;
      area += 1;
      if (!plant(i - 1, j) || !plant(i + 1, j) || !plant(i, j - 1) || !plant(i, j + 1)) boundary += 1;
    }
  return boundary > 0 ? area / boundary * cell_m : 0.0;
}

}  // namespace

std::string to_string(RowStems stems) {
  switch (stems) {
    case RowStems::Off:
      return "off";
    case RowStems::On:
      return "on";
    case RowStems::Auto:
      return "auto";
  }
  return "auto";
}

RowStems row_stems_from_string(const std::string& text) {
  if (text == "off") return RowStems::Off;
  if (text == "on") return RowStems::On;
  if (text == "auto") return RowStems::Auto;
  throw Error("unknown stem mode '" + text + "': use auto, on or off");
}

GroundCamera ground_camera_from_fov(int width, int height, double diagonal_fov_deg, double height_m, double tilt_deg) {
  require(width > 0 && height > 0, "camera image size must be positive");
  require(diagonal_fov_deg > 1 && diagonal_fov_deg < 179, "diagonal field of view must be between 1 and 179 degrees");
  GroundCamera cam;
  const double f = 0.5 * std::hypot(width, height) / std::tan(0.5 * diagonal_fov_deg * kPi / 180.0);
  cam.camera_matrix = {f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1};
  cam.height_m = height_m;
  cam.tilt_deg = tilt_deg;
  return cam;
}

bool polyline_u_at(const std::vector<cv::Point2d>& poly, double v, double& u) {
  for (size_t i = 1; i < poly.size(); ++i) {
    const cv::Point2d &p = poly[i - 1], &q = poly[i];
    if ((v - p.y) * (v - q.y) > 0) continue;
    const double dv = q.y - p.y;
    u = std::abs(dv) < 1e-12 ? 0.5 * (p.x + q.x) : p.x + (q.x - p.x) * (v - p.y) / dv;
    return true;
  }
  return false;
}

RowsResult detect_rows(const cv::Mat& mask_in, const GroundCamera& camera, const RowOptions& o) {
  require(!mask_in.empty() && mask_in.type() == CV_8UC1, "crop rows need an 8-bit single-channel mask");
  const RowFloor& fl = o.active_floor();
  for (double v : {o.min_spacing_m, o.max_spacing_m, o.spacing_hint_m, fl.half_width_m, fl.depth_m, fl.max_range_m, o.cell_m,
                   o.curved_seed_depth_m, o.curved_footprint_m,
                   o.max_heading_deg, o.min_row_support, o.min_row_length, fl.max_footprint_m, o.stem_depth_m,
                   o.stem_weight_cells, o.stem_trim_mad, o.stem_max_pixel_m, o.stem_max_thickness_m, camera.height_m, camera.tilt_deg})
    require(std::isfinite(v), "crop-row options and camera must be finite numbers (got NaN or infinity)");
  require(o.spacing_hint_m == 0 || (o.spacing_hint_m > 0.05 && o.spacing_hint_m < 2 * fl.half_width_m),
          "row spacing hint must be 0 (estimate) or between 0.05 m and the grid width");
  require(fl.half_width_m <= 20 && fl.max_range_m <= 100, "bird's-eye grid limited to +-20 m across and 100 m ahead");
  require(o.min_spacing_m > 0.05 && o.max_spacing_m > o.min_spacing_m, "row spacing range must be 0.05 m < min < max");
  require(o.cell_m >= 0.002 && o.cell_m <= 0.1, "bird's-eye cell must be 2 mm to 10 cm");
  require(o.curved_seed_depth_m > 0 && o.curved_seed_depth_m <= 100 && o.curved_footprint_m > 0,
          "curved rows' seed depth must be in (0, 100] m and their footprint positive");
  require(fl.half_width_m > 0 && fl.depth_m > 0 && fl.max_range_m > 0 && fl.max_footprint_m > 0, "bird's-eye extent must be positive");
  require(camera.height_m > 0, "camera height must be positive (metres above the floor)");
  require(o.stem_depth_m > 0 && o.stem_depth_m <= 100 && o.stem_weight_cells > 0 && o.stem_weight_cells <= 1e6 &&
              o.stem_trim_mad > 0 && o.stem_max_pixel_m >= 0 && o.stem_max_thickness_m >= 0,
          "stem depth must be in (0, 100] m, stem weight in (0, 1e6] cells, the trim positive and the auto limits not negative");
  Stopwatch total, stage;
  RowsResult out;

  cv::Mat mask = mask_in;
  if (!camera.distortion.empty()) cv::undistort(mask_in, mask, cv::Mat(camera.camera_matrix), camera.distortion);
  const double tilt = camera.tilt_deg * kPi / 180.0;
  const FloorToImage to_image{camera.camera_matrix, camera.height_m, std::sin(tilt), std::cos(tilt)};
  GroundCamera undistorted = camera;
  undistorted.distortion = cv::Mat();
  const cv::Matx33d& K = camera.camera_matrix;
  cv::Point2d near_pt;
  require(pixel_to_ground(undistorted, {K(0, 2), mask.rows - 1.0}, near_pt),
          "the bottom image row is above the horizon: the camera must look down at the floor (check --tilt-deg)");
  out.near_m = near_pt.y;
  out.far_m = std::min(out.near_m + fl.depth_m, fl.max_range_m);
  cv::Point2d top_pt;
  if (pixel_to_ground(undistorted, {K(0, 2), 0.0}, top_pt)) out.far_m = std::min(out.far_m, top_pt.y);
  // Up the principal column until one image row spans more floor than max_footprint_m (or the
  // far end is reached): farther floor is smeared over too few pixels to place a plant.
  cv::Point2d p = near_pt;
  for (double v = mask.rows - 1.0; v >= 1 && p.y < out.far_m; v -= 1) {
    cv::Point2d q;
    if (!pixel_to_ground(undistorted, {K(0, 2), v - 1}, q) || q.y - p.y > fl.max_footprint_m) {
      out.far_m = std::min(out.far_m, p.y);
      break;
    }
    p = q;
  }
  {
    // The floor one pixel spans across the view at stem_depth_m: 10 cm either side of the
    // principal column, measured in the image.
    cv::Point2d a, b;
    const double Y = std::max(o.stem_depth_m, out.near_m);
    if (to_image(-0.1, Y, a) && to_image(0.1, Y, b) && b.x - a.x > 1e-9) out.stem_pixel_m = 0.2 / (b.x - a.x);
  }
  if (out.far_m <= out.near_m + 5 * o.cell_m) {
    out.reason = "the image shows too little floor within the range";
    out.total_ms = total.elapsed_ms();
    return out;
  }

  // Bird's-eye grid: row i at Y = near + (i + 0.5) cell, column j at X = -hw + (j + 0.5) cell.
  const int nx = static_cast<int>(std::ceil(2 * fl.half_width_m / o.cell_m));
  const int ny = static_cast<int>(std::ceil((out.far_m - out.near_m) / o.cell_m));
  // Mapped a strip of grid rows at a time: the maps of a deep grid would be megabytes, and
  // first-touch page faults cost more than the mapping itself.
  cv::Mat plant_f, binary = mask != 0;
  binary.convertTo(plant_f, CV_32F, 1.0 / 255.0);
  cv::Mat bird(ny, nx, CV_32F), seen(ny, nx, CV_8U);  // seen: the cell's map lands inside the mask
  {
    constexpr int kStrip = 64;
    cv::Mat map_u(kStrip, nx, CV_32F), map_v(kStrip, nx, CV_32F);
    for (int i0 = 0; i0 < ny; i0 += kStrip) {
      const int n = std::min(kStrip, ny - i0);
      for (int di = 0; di < n; ++di) {
        const double Y = out.near_m + (i0 + di + 0.5) * o.cell_m;
        float* mu = map_u.ptr<float>(di);
        float* mv = map_v.ptr<float>(di);
        uchar* sn = seen.ptr<uchar>(i0 + di);
        for (int j = 0; j < nx; ++j) {
          cv::Point2d px;
          if (!to_image(-fl.half_width_m + (j + 0.5) * o.cell_m, Y, px)) px = {-1e6, -1e6};
          mu[j] = static_cast<float>(px.x);
          mv[j] = static_cast<float>(px.y);
          sn[j] = mu[j] >= 0 && mv[j] >= 0 && mu[j] <= mask.cols - 1 && mv[j] <= mask.rows - 1;
        }
      }
      cv::Mat rows = bird.rowRange(i0, i0 + n);
      cv::remap(plant_f, rows, map_u.rowRange(0, n), map_v.rowRange(0, n), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    }
  }
  // A grid cell the image sees; used by the cells and the stems.
  const auto in_image = [&](int i, int j) { return seen.at<uchar>(i, j) != 0; };
  Grid grid{bird, seen, std::vector<float>(nx), std::vector<float>(ny)};
  for (int j = 0; j < nx; ++j) grid.x[j] = static_cast<float>(-fl.half_width_m + (j + 0.5) * o.cell_m);
  for (int i = 0; i < ny; ++i) grid.y[i] = static_cast<float>(out.near_m + (i + 0.5) * o.cell_m);
  double plant_total = 0, seen_cells = 0;
  for (int i = 0; i < ny; ++i) {
    const float* b = bird.ptr<float>(i);
    const uchar* sn = seen.ptr<uchar>(i);
    for (int j = 0; j < nx; ++j)
      if (sn[j]) {
        plant_total += b[j];
        seen_cells += 1;
      }
  }
  // Auto stems: only where the image resolves blades and the plants are blades, thin regions
  // whose area is mostly boundary (maize), not solid heads (lettuce), measured on the floor the
  // stems would be read from.
  if (o.stems == RowStems::Auto && out.stem_pixel_m > 0 && out.stem_pixel_m <= o.stem_max_pixel_m) {
    const int stem_rows = std::clamp(static_cast<int>((o.stem_depth_m - out.near_m) / o.cell_m), 0, ny);
    out.plant_thickness_m = plant_thickness_m(bird, stem_rows, o.cell_m, in_image);
  }
  out.used_stems = o.stems == RowStems::On ||
                   (o.stems == RowStems::Auto && out.stem_pixel_m > 0 && out.stem_pixel_m <= o.stem_max_pixel_m &&
                    out.plant_thickness_m > 0 && out.plant_thickness_m <= o.stem_max_thickness_m);
  out.timings.push_back({"bird's-eye grid", stage.elapsed_ms()});
  stage.restart();
  if (seen_cells < 100 || plant_total < 20 || plant_total > 0.9 * seen_cells) {
    out.reason = plant_total < 20 ? "the mask has (almost) no plants on the floor in view"
                                  : "the mask is (almost) all plants: no rows to tell apart";
    out.total_ms = total.elapsed_ms();
    return out;
  }

  // Curved rows: heading, spacing and each row's own fit over the near floor only (a straight
  // projection of bent rows blurs farther off); the common curve then uses all of it.
  const double seed_far_m = o.curved ? out.near_m + o.curved_seed_depth_m : std::numeric_limits<double>::infinity();
  const int seed_rows = o.curved ? static_cast<int>(std::min<double>(ny, std::ceil(o.curved_seed_depth_m / o.cell_m))) : ny;

  // 1. Heading: sharpest perpendicular projection, coarse then fine.
  const double reach = fl.half_width_m + out.far_m;
  const double max_psi = std::clamp(o.max_heading_deg, 0.0, 60.0) * kPi / 180.0;
  double best_psi = 0, best_score = -1;
  // Each angle's profile is independent: scored in parallel, picked in order (the first best wins,
  // as a serial scan would pick it).
  const auto search = [&](double from, double to, double step) {
    std::vector<double> angles;
    for (double psi = from; psi <= to + 1e-12; psi += step) angles.push_back(psi);
    std::vector<double> scores(angles.size());
    cv::parallel_for_(cv::Range(0, static_cast<int>(angles.size())), [&](const cv::Range& range) {
      for (int a = range.start; a < range.end; ++a) scores[a] = sharpness(project(grid, seed_rows, 2, angles[a], -reach, reach, 0.02));
    });
    for (size_t a = 0; a < angles.size(); ++a)
      if (scores[a] > best_score) {
        best_score = scores[a];
        best_psi = angles[a];
      }
  };
  search(-max_psi, max_psi, kPi / 180.0);
  const double centre = best_psi;
  search(centre - kPi / 180.0, centre + kPi / 180.0, 0.1 * kPi / 180.0);
  out.rows_heading_deg = best_psi * 180.0 / kPi;
  out.timings.push_back({"heading", stage.elapsed_ms()});
  stage.restart();

  // 2. Spacing from the autocorrelation of the plant density across the rows.
  const Profile prof = project(grid, seed_rows, 1, best_psi, -reach, reach, o.cell_m);
  const int nb = static_cast<int>(prof.plant.size());
  const double max_cells = *std::max_element(prof.cells.begin(), prof.cells.end());
  std::vector<double> density(nb, 0);
  std::vector<char> valid(nb, 0);
  double mean = 0;
  int nvalid = 0;
  for (int i = 0; i < nb; ++i)
    if (prof.cells[i] >= std::max(5.0, o.min_row_length * max_cells)) {
      valid[i] = 1;
      density[i] = prof.plant[i] / prof.cells[i];
      mean += density[i];
      ++nvalid;
    }
  if (nvalid < 10) {
    out.reason = "too little floor seen across the rows";
    out.total_ms = total.elapsed_ms();
    return out;
  }
  mean /= nvalid;
  for (int i = 0; i < nb; ++i)
    if (!valid[i]) density[i] = mean;
  double spacing = o.spacing_hint_m;
  if (spacing <= 0) {
    const int lag0 = static_cast<int>(std::floor(o.min_spacing_m / o.cell_m));
    const int lag1 = static_cast<int>(std::ceil(o.max_spacing_m / o.cell_m));
    std::vector<double> r(lag1 + 2, 0);
    for (int lag = std::max(1, lag0 - 1); lag <= lag1 + 1 && lag < nb; ++lag) {
      double sum = 0;
      int n = 0;
      for (int i = 0; i + lag < nb; ++i)
        if (valid[i] && valid[i + lag]) {
          sum += (density[i] - mean) * (density[i + lag] - mean);
          ++n;
        }
      r[lag] = n > 10 ? sum / n : 0;
    }
    double rmax = 0;
    for (int lag = lag0; lag <= lag1 && lag < nb; ++lag) rmax = std::max(rmax, r[lag]);
    if (rmax <= 0) {
      out.reason = "no periodic pattern across the rows within the spacing range";
      out.total_ms = total.elapsed_ms();
      return out;
    }
    // The first local maximum that comes close to the strongest: the fundamental, not a harmonic.
    int pick = -1;
    for (int lag = std::max(lag0, 1); lag <= lag1 && lag + 1 < static_cast<int>(r.size()); ++lag)
      if (r[lag] >= r[lag - 1] && r[lag] >= r[lag + 1] && r[lag] >= 0.7 * rmax) {
        pick = lag;
        break;
      }
    if (pick < 0) {
      out.reason = "no clear row spacing within the search range";
      out.total_ms = total.elapsed_ms();
      return out;
    }
    const double den = r[pick - 1] - 2 * r[pick] + r[pick + 1];
    const double shift = std::abs(den) > 1e-12 ? std::clamp(0.5 * (r[pick - 1] - r[pick + 1]) / den, -0.5, 0.5) : 0.0;
    spacing = (pick + shift) * o.cell_m;
  }
  out.spacing_m = spacing;
  out.timings.push_back({"spacing", stage.elapsed_ms()});
  stage.restart();

  // 3. Comb phase on the smoothed density, then rows with enough support.
  std::vector<double> smooth;
  {
    const double sigma = std::max(1.0, spacing / 8 / o.cell_m);
    const cv::Mat src(1, nb, CV_64F, density.data());
    cv::Mat dst;
    const int k = 2 * static_cast<int>(std::ceil(3 * sigma)) + 1;
    cv::GaussianBlur(src, dst, {k, 1}, sigma, 0, cv::BORDER_REPLICATE);
    smooth.assign(dst.ptr<double>(0), dst.ptr<double>(0) + nb);
  }
  const double sp_bins = spacing / o.cell_m;
  double best_phase = 0, best_comb = -1e300;
  for (double ph = 0; ph < sp_bins; ph += 1) {
    double sum = 0;
    for (double x = ph; x < nb; x += sp_bins) sum += smooth[static_cast<int>(x)] - mean;
    if (sum > best_comb) {
      best_comb = sum;
      best_phase = ph;
    }
  }
  struct Tooth {
    double s, support;
  };
  std::vector<Tooth> teeth;
  double max_support = 0;
  for (double x = best_phase; x < nb; x += sp_bins) {
    const int half = static_cast<int>(sp_bins / 4);
    const int c = static_cast<int>(std::lround(x));
    double sum = 0, cnt = 0, wx = 0, wsum = 0, floor_level = 1e300;
    for (int i = std::max(0, c - half); i <= std::min(nb - 1, c + half); ++i) floor_level = std::min(floor_level, smooth[i]);
    bool seen = true;
    for (int i = c - half; i <= c + half; ++i) {
      if (i < 0 || i >= nb || !valid[i]) {
        seen = false;
        break;
      }
      sum += density[i];
      cnt += 1;
      const double w = std::max(0.0, density[i] - floor_level);
      wx += w * i;
      wsum += w;
    }
    if (!seen || cnt == 0) continue;  // the row runs off the grid or out of the image
    const double centroid = wsum > 0 ? wx / wsum : x;
    teeth.push_back({prof.lo + (centroid + 0.5) * o.cell_m, sum / cnt});
    max_support = std::max(max_support, sum / cnt);
  }
  double c_psi = std::cos(best_psi), s_psi = std::sin(best_psi);  // turned again by the common curve
  // Stems: votes along the blades; cells beyond stem_depth_m weighted by them (relative to
  // their mean on the plants), so a row's far leaves count the more the nearer they lie to a stem.
  cv::Mat votes;
  double mean_vote = 1;
  if (out.used_stems) {
    votes = blade_axis_votes(bird, o.cell_m, StemVoteOptions{});
    double sum = 0, n = 0;
    for (int i = 0; i < ny; ++i)
      for (int j = 0; j < nx; ++j)
        if (bird.at<float>(i, j) >= 0.5f) {
          sum += votes.at<float>(i, j);
          n += 1;
        }
    if (sum > 0) mean_vote = sum / n;
  }
  const auto grid_index = [&](double X, double Y, int& i, int& j) {
    j = static_cast<int>(std::lround((X + fl.half_width_m) / o.cell_m - 0.5));
    i = static_cast<int>(std::lround((Y - out.near_m) / o.cell_m - 0.5));
    return i >= 0 && j >= 0 && i < ny && j < nx;
  };
  // The vote at (s, t) in the row frame, bilinear; negative outside the stems' floor or the image.
  const auto vote_at = [&](double s, double t) {
    const double X = s * c_psi - t * s_psi, Y = s * s_psi + t * c_psi;
    if (!std::isfinite(X) || !std::isfinite(Y) || Y < out.near_m || Y >= o.stem_depth_m || std::abs(X) > fl.half_width_m) return -1.0;
    const double fj = (X + fl.half_width_m) / o.cell_m - 0.5, fi = (Y - out.near_m) / o.cell_m - 0.5;
    const int j0 = static_cast<int>(std::floor(fj)), i0 = static_cast<int>(std::floor(fi));
    if (i0 < 0 || j0 < 0 || i0 + 1 >= ny || j0 + 1 >= nx || !in_image(i0, j0)) return -1.0;
    const double a = fj - j0, b = fi - i0;
    return (1 - a) * (1 - b) * votes.at<float>(i0, j0) + a * (1 - b) * votes.at<float>(i0, j0 + 1) +
           (1 - a) * b * votes.at<float>(i0 + 1, j0) + a * b * votes.at<float>(i0 + 1, j0 + 1);
  };
  // A cell's stem votes relative to their mean on the plants: the weight of a far leaf with stems.
  const auto vote_weight = [&](float x, float y) {
    int i = 0, j = 0;
    return grid_index(x, y, i, j) ? votes.at<float>(i, j) / mean_vote : 0.0;
  };
  std::vector<std::vector<cv::Vec3d>> row_points;  // (t, s, w) of the cells each row was fitted to
  std::vector<cv::Vec2d> stems_found;              // (t, s) of the stems the rows were fitted to
  // The plant cells in the row frame, once: each row's passes look only at these.
  struct PlantCell {
    double s, t;
    float x, y, w;
  };
  std::vector<PlantCell> plants;
  plants.reserve(static_cast<size_t>(cv::countNonZero((bird > 0) & seen)));
  for (int i = 0; i < ny; ++i) {
    const float* b = bird.ptr<float>(i);
    const uchar* sn = seen.ptr<uchar>(i);
    for (int j = 0; j < nx; ++j) {
      if (!sn[j] || b[j] <= 0) continue;
      const float x = grid.x[j], y = grid.y[i];
      plants.push_back({x * c_psi + y * s_psi, -x * s_psi + y * c_psi, x, y, b[j]});
    }
  }
  // One tooth's row: its curve into `row`, the (t, s, w) it was last fitted to into `last_points`,
  // the (t, s) of the stems among them (with the stems) into `last_stems`.
  const auto fit_tooth = [&](const Tooth& tooth, CropRow& row, std::vector<cv::Vec3d>& last_points,
                             std::vector<cv::Vec2d>& last_stems) {
    row.a = tooth.s;
    row.support = tooth.support;
    // Three passes over the cells within 0.4 spacing of the current curve, weighted by their
    // plant share: a line; the line or a bend; the same model with plant centres counting more
    // than leaf tips, whose spread is random.
    // With stems the last pass runs twice: the second drops the stems the first left far off.
    bool ok = true, bend = false;
    double stem_trim_m = 1e300;
    size_t first_stem = 0;  // the stems follow the cells in the points
    const int passes = out.used_stems ? 4 : 3;
    for (int run = 0; run < passes && ok; ++run) {
      const int pass = std::min(run, 2);
      const bool use_stems = out.used_stems && pass == 2;
      std::vector<cv::Vec3d>& pts = last_points;
      pts.clear();
      double t_min = 1e300, t_max = -1e300;
      for (const PlantCell& k : plants) {
        if ((use_stems && k.y < o.stem_depth_m) || k.y > seed_far_m) continue;
        const double s = k.s, t = k.t;
        const double d = s - row.s_at(t);
        if (std::abs(d) > 0.4 * spacing) continue;
        const double z = d / (0.2 * spacing);
        double w = pass < 2 ? k.w : k.w * std::exp(-0.5 * z * z);
        if (use_stems) {
          w *= vote_weight(k.x, k.y);
          if (w <= 0) continue;
        }
        pts.emplace_back(t, s, w);
        t_min = std::min(t_min, t);
        t_max = std::max(t_max, t);
      }
      first_stem = pts.size();
      if (use_stems) {
        StemPeakOptions peak;
        peak.band_m = 0.15 * spacing;
        const auto s_of_t = [&row](double t) { return row.s_at(t); };
        for (const cv::Point2d& st : stems_along_row(vote_at, s_of_t, out.near_m - fl.half_width_m,
                                                     std::min(o.stem_depth_m, out.far_m) + fl.half_width_m, peak)) {
          // A stem lies within a few cm of its row; 0.25 spacing keeps the neighbours' out.
          const double d = std::abs(st.y - row.s_at(st.x));
          if (d > 0.25 * spacing || d > stem_trim_m) continue;
          pts.emplace_back(st.x, st.y, o.stem_weight_cells);
          t_min = std::min(t_min, st.x);
          t_max = std::max(t_max, st.x);
        }
      }
      ok = pts.size() >= 20 && fit_row(pts, bend, row);
      if (ok && use_stems && run == 2 && pts.size() >= first_stem + 5) {
        // The stems' offsets from the row just fitted to them: their median, scaled as a MAD
        // to a sigma, sets the trim (at least 5 mm, half a cell either way: a median of
        // fewer than 5 stems is no estimate).
        std::vector<double> stem_offsets;
        for (size_t q = first_stem; q < pts.size(); ++q) stem_offsets.push_back(std::abs(pts[q][1] - row.s_at(pts[q][0])));
        std::nth_element(stem_offsets.begin(), stem_offsets.begin() + stem_offsets.size() / 2, stem_offsets.end());
        stem_trim_m = std::max(0.005, o.stem_trim_mad * 1.4826 * stem_offsets[stem_offsets.size() / 2]);
      }
      // A bend is kept only when it is real: its sagitta over the seen length must reach 5 %
      // of the spacing, or the quadratic term would mostly extrapolate noise to the camera.
      if (ok && run == 1 && o.curved && t_max - t_min > 1.5) {
        CropRow bent = row;
        if (fit_row(pts, true, bent) && std::abs(bent.c) * (t_max - t_min) * (t_max - t_min) / 4 >= 0.05 * spacing) {
          row = bent;
          bend = true;
        }
      }
    }
    last_stems.clear();
    if (out.used_stems)
      for (size_t q = first_stem; q < last_points.size(); ++q) last_stems.emplace_back(last_points[q][0], last_points[q][1]);
    return ok;
  };
  // Each tooth's row is fitted on its own (in parallel), then kept in the teeth's order.
  std::vector<CropRow> fitted(teeth.size());
  std::vector<std::vector<cv::Vec3d>> fitted_points(teeth.size());
  std::vector<std::vector<cv::Vec2d>> fitted_stems(teeth.size());
  std::vector<char> fitted_ok(teeth.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(teeth.size())), [&](const cv::Range& range) {
    for (int q = range.start; q < range.end; ++q)
      fitted_ok[q] = teeth[q].support >= o.min_row_support * max_support && fit_tooth(teeth[q], fitted[q], fitted_points[q], fitted_stems[q]);
  });
  for (size_t q = 0; q < teeth.size(); ++q)
    if (fitted_ok[q]) {
      out.rows.push_back(fitted[q]);
      row_points.push_back(std::move(fitted_points[q]));
      stems_found.insert(stems_found.end(), fitted_stems[q].begin(), fitted_stems[q].end());
    }
  // Rows are parallel on the floor: one slope (and, when most rows bend, one bend) for all of
  // them with each row's own offset, so every row's plants set the direction the navigation
  // line depends on.
  if (out.rows.size() >= 2) {
    const auto bent = std::count_if(out.rows.begin(), out.rows.end(), [](const CropRow& r) { return r.c != 0; });
    const bool quad = 2 * bent > static_cast<long>(out.rows.size());
    cv::Matx22d A = cv::Matx22d::zeros();
    cv::Vec2d rhs(0, 0);
    std::vector<cv::Vec3d> means(out.rows.size());  // weighted mean of t, t^2, s per row
    for (size_t k = 0; k < out.rows.size(); ++k) {
      double w = 0;
      cv::Vec3d m(0, 0, 0);
      for (const cv::Vec3d& p : row_points[k]) {
        w += p[2];
        m += p[2] * cv::Vec3d(p[0], p[0] * p[0], p[1]);
      }
      means[k] = m * (1.0 / w);
      for (const cv::Vec3d& p : row_points[k]) {
        const cv::Vec2d f(p[0] - means[k][0], quad ? p[0] * p[0] - means[k][1] : 0.0);
        A += p[2] * f * f.t();
        rhs += p[2] * f * (p[1] - means[k][2]);
      }
    }
    if (!quad) A(1, 1) = 1;
    cv::Vec2d bc;
    if (cv::solve(A, rhs, bc, cv::DECOMP_SVD) && std::isfinite(bc[0]) && std::isfinite(bc[1]))
      for (size_t k = 0; k < out.rows.size(); ++k) {
        out.rows[k].b = bc[0];
        out.rows[k].c = quad ? bc[1] : 0.0;
        out.rows[k].a = means[k][2] - bc[0] * means[k][0] - out.rows[k].c * means[k][1];
      }
  }
  std::sort(out.rows.begin(), out.rows.end(), [](const CropRow& p, const CropRow& q) { return p.a < q.a; });
  out.timings.push_back({"rows", stage.elapsed_ms()});
  stage.restart();

  // Curved rows: one bend for all rows over the whole floor (row_curve.h), kept when it is real
  // (its sagitta over the floor at least 5 % of the spacing, as for a single row); otherwise one
  // slope, over the same floor. The common curve keeps the rows' order.
  if (o.curved && out.rows.size() >= 2) {
    // One image row's floor along the principal column, per grid row: a cell counts in proportion
    // less where that exceeds curved_footprint_m.
    std::vector<float> row_weight(ny, 1.0f);
    for (int i = 0; i < ny; ++i) {
      cv::Point2d p0, p1;
      if (!to_image(0, grid.y[i] - 0.5 * o.cell_m, p0) || !to_image(0, grid.y[i] + 0.5 * o.cell_m, p1)) continue;
      const double footprint_m = o.cell_m / std::max(1e-9, std::abs(p0.y - p1.y));
      row_weight[i] = static_cast<float>(std::min(1.0, o.curved_footprint_m / footprint_m));
    }
    // With the stems, as each row's own fit: the stems it found up to stem_depth_m, and beyond,
    // the cells weighted by their votes.
    std::vector<FloorPlant> floor_plants;
    floor_plants.reserve(plants.size() + stems_found.size());
    for (const cv::Vec2d& st : stems_found)
      floor_plants.push_back({static_cast<float>(st[1] * c_psi - st[0] * s_psi), static_cast<float>(st[1] * s_psi + st[0] * c_psi),
                              static_cast<float>(o.stem_weight_cells)});
    for (const PlantCell& k : plants) {
      if (out.used_stems && k.y < o.stem_depth_m) continue;
      const int i = std::clamp(static_cast<int>((k.y - out.near_m) / o.cell_m), 0, ny - 1);
      float w = k.w * row_weight[i];
      if (out.used_stems) {
        w *= static_cast<float>(vote_weight(k.x, k.y));
        if (w <= 0) continue;
      }
      floor_plants.push_back({k.x, k.y, w});
    }
    const auto on_floor = [&](double X, double Y) {
      int i = 0, j = 0;  // bounded first: grid_index rounds to int
      return std::abs(X) <= fl.half_width_m + 1 && Y >= out.near_m - 1 && Y <= out.far_m + 1 && grid_index(X, Y, i, j) &&
             in_image(i, j);
    };
    CommonCurveOptions co;
    co.spacing_m = spacing;
    co.near_m = out.near_m;
    co.far_m = out.far_m;
    co.check_step_m = o.cell_m;
    CommonCurveResult curve = fit_common_curve(floor_plants, out.rows, best_psi, on_floor, co);
    const double length = out.far_m - out.near_m;
    if (curve.ok && std::abs(curve.rows[0].c) * length * length / 4 < 0.05 * spacing) {
      co.bend = false;  // no bend to keep: one slope, or (if that fails) the rows as they came
      curve = fit_common_curve(floor_plants, curve.rows, curve.psi_rad, on_floor, co);
    }
    if (curve.ok) {
      out.rows = curve.rows;
      // A row the common curve left where it was (too few cells) may now sit out of order.
      std::sort(out.rows.begin(), out.rows.end(), [](const CropRow& p, const CropRow& q) { return p.a < q.a; });
      best_psi = curve.psi_rad;
      c_psi = std::cos(best_psi);
      s_psi = std::sin(best_psi);
      out.rows_heading_deg = best_psi * 180.0 / kPi;
    }
    out.timings.push_back({"common curve", stage.elapsed_ms()});
    stage.restart();
  }

  // Image polylines: the part of each row inside the grid and the image, near to far.
  const auto trace = [&](CropRow& row) {
    row.polyline_px.clear();
    const double step = 0.02;
    for (double t = out.near_m - fl.half_width_m; t <= out.far_m + fl.half_width_m; t += step) {
      const double s = row.s_at(t);
      const double X = s * c_psi - t * s_psi, Y = s * s_psi + t * c_psi;
      if (Y < out.near_m || Y > out.far_m || std::abs(X) > fl.half_width_m) continue;
      cv::Point2d px;
      if (!to_image(X, Y, px) || px.x < 0 || px.y < 0 || px.x > mask.cols - 1 || px.y > mask.rows - 1) continue;
      if (!camera.distortion.empty()) {
        // Back to the distorted image the mask came in.
        std::vector<cv::Point3d> obj{{(px.x - K(0, 2)) / K(0, 0), (px.y - K(1, 2)) / K(1, 1), 1.0}};
        std::vector<cv::Point2d> img;
        cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(K), camera.distortion, img);
        px = img[0];
      }
      row.polyline_px.push_back(px);
    }
    if (!row.polyline_px.empty()) {
      row.bottom_px = row.polyline_px.front();
      row.top_px = row.polyline_px.back();
    }
  };
  for (CropRow& row : out.rows) trace(row);
  out.rows.erase(std::remove_if(out.rows.begin(), out.rows.end(), [](const CropRow& r) { return r.polyline_px.size() < 2; }),
                 out.rows.end());

  // 4. Navigation line.
  if (o.nav == RowNavMode::Straddle) {
    int k = -1;
    for (int i = 0; i < static_cast<int>(out.rows.size()); ++i)
      if (k < 0 || std::abs(out.rows[i].a) < std::abs(out.rows[k].a)) k = i;
    out.left_row = out.right_row = k;
  } else {
    for (int i = 0; i < static_cast<int>(out.rows.size()); ++i) {
      if (out.rows[i].a < 0) out.left_row = i;
      if (out.rows[i].a >= 0 && out.right_row < 0) out.right_row = i;
    }
  }
  // The line's offset, slope and bend on the floor, from the rows either side (or the one
  // straddled); a row the mask misses beside the camera is placed from the others' comb.
  bool have_line = false;
  double nav_a = 0, nav_b = 0, nav_c = 0, nav_support = 0;
  const auto line_between = [&](const CropRow& l, const CropRow& r, double offset) {
    nav_a = offset;
    nav_b = 0.5 * (l.b + r.b);
    nav_c = 0.5 * (l.c + r.c);
    nav_support = std::min(l.support, r.support);
    have_line = true;
  };
  const bool pair_seen = out.left_row >= 0 && out.right_row >= 0;
  const double gap = pair_seen ? out.rows[out.right_row].a - out.rows[out.left_row].a : 0.0;
  if (o.nav == RowNavMode::Straddle) {
    if (out.left_row >= 0) line_between(out.rows[out.left_row], out.rows[out.left_row], out.rows[out.left_row].a);
    else out.reason = "no row found";
  } else if (pair_seen && std::abs(gap - spacing) <= 0.35 * spacing) {
    line_between(out.rows[out.left_row], out.rows[out.right_row], comb_centre(out.rows, out.left_row, out.right_row, spacing));
  } else if (!pair_seen) {
    out.reason = "no row found on one side of the camera";
  } else {
    // The rows seen either side are too far apart: those between are not seen. With three or
    // more rows on the comb and its pitch the spacing, the line goes between the teeth either
    // side of the camera, which must lie between the seen rows (beyond the last row seen on a
    // side may be the field's edge).
    const double base = out.rows[out.left_row].a;
    const Comb c = fit_comb(out.rows, base, spacing);
    const double k = c.fitted ? std::floor(-c.a0 / c.d) : 0.0;  // teeth k and k + 1 lie either side
    const double offset = c.a0 + (k + 0.5) * c.d;
    if (o.fill_missing_rows && gap > spacing && c.fitted && c.n >= 3 && std::abs(c.d - spacing) <= 0.1 * spacing &&
        offset > out.rows[out.left_row].a && offset < out.rows[out.right_row].a) {
      line_between(out.rows[out.left_row], out.rows[out.right_row], offset);
      out.left_row = out.right_row = -1;  // the rows at those teeth, where seen
      for (int i = 0; i < static_cast<int>(out.rows.size()); ++i) {
        const double kf = (out.rows[i].a - base) / spacing, kr = std::round(kf);
        if (std::abs(kf - kr) > 0.25) continue;
        if (kr == k) out.left_row = i;
        if (kr == k + 1) out.right_row = i;
      }
      out.filled_rows = (out.left_row < 0 ? 1 : 0) + (out.right_row < 0 ? 1 : 0);
    } else {
      out.reason = cv::format("the rows either side of the camera are %.2f m apart, not one spacing (%.2f m): a row is missing",
                              gap, spacing);
    }
  }
  if (!have_line) {
    out.left_row = out.right_row = -1;
  } else {
    out.nav.a = nav_a;
    out.nav.b = nav_b;
    out.nav.c = nav_c;
    out.nav.support = nav_support;
    trace(out.nav);
    // At the camera's own floor point (t = 0): the curve extrapolated from the nearest floor seen.
    const double t0 = 0;
    const double s0 = out.nav.s_at(t0), ds = out.nav.b + 2 * out.nav.c * t0;
    const cv::Point2d p0(s0 * c_psi - t0 * s_psi, s0 * s_psi + t0 * c_psi);
    cv::Point2d d(ds * c_psi - s_psi, ds * s_psi + c_psi);
    d *= 1.0 / std::hypot(d.x, d.y);
    out.ground.valid = true;
    out.ground.heading_deg = -std::atan2(d.x, d.y) * 180.0 / kPi;
    out.ground.lateral_m = p0.y * d.x - p0.x * d.y;
    out.ground.near_point_m = p0;
    const double t1 = out.far_m;
    const double s1 = out.nav.s_at(t1);
    out.ground.far_point_m = {s1 * c_psi - t1 * s_psi, s1 * s_psi + t1 * c_psi};
    if (out.nav.polyline_px.size() >= 2) {
      const cv::Point2d b = out.nav.bottom_px, t = out.nav.top_px;
      out.nav_line = {b.x, b.y, std::abs(t.y - b.y) > 1e-9 ? (t.x - b.x) / (t.y - b.y) : 0.0};
    }
    out.found = true;
  }
  out.timings.push_back({"navigation", stage.elapsed_ms()});
  out.total_ms = total.elapsed_ms();
  return out;
}

}  // namespace furrow::seg
