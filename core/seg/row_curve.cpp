// The common curve of parallel crop rows; see row_curve.h for the method.
#include "core/seg/row_curve.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/core.hpp>

namespace furrow::seg {

// See row_curve.h; t is scaled by its weighted mean magnitude.
bool fit_row(const std::vector<cv::Vec3d>& pts, bool quadratic, CropRow& row) {
  const int n = quadratic ? 3 : 2;
  cv::Matx33d A = cv::Matx33d::zeros();
  cv::Vec3d rhs(0, 0, 0);
  double t_scale = 0, wsum = 0;
  for (const cv::Vec3d& p : pts) {
    t_scale += p[2] * std::abs(p[0]);
    wsum += p[2];
  }
  if (wsum <= 0) return false;
  t_scale = std::max(1e-3, t_scale / wsum);
  for (const cv::Vec3d& p : pts) {
    const double t = p[0] / t_scale;
    const double f[3] = {1, t, t * t};
    for (int i = 0; i < n; ++i) {
      rhs[i] += p[2] * f[i] * p[1];
      for (int j = 0; j < n; ++j) A(i, j) += p[2] * f[i] * f[j];
    }
  }
  if (!quadratic) A(2, 2) = 1;
  cv::Vec3d x;
  if (!cv::solve(A, rhs, x, cv::DECOMP_CHOLESKY) && !cv::solve(A, rhs, x, cv::DECOMP_SVD)) return false;
  row.a = x[0];
  row.b = x[1] / t_scale;
  row.c = quadratic ? x[2] / (t_scale * t_scale) : 0.0;
  return std::isfinite(row.a) && std::isfinite(row.b) && std::isfinite(row.c);
}

namespace {

// Weighted raw moments of one row's cells: all the common fit and the row's offset need.
struct Moments {
  double w = 0, t = 0, t2 = 0, t3 = 0, t4 = 0, s = 0, st = 0, st2 = 0;
  int n = 0;
  void add(double ti, double si, double wi) {
    const double wt = wi * ti, wt2 = wt * ti;
    w += wi;
    t += wt;
    t2 += wt2;
    t3 += wt2 * ti;
    t4 += wt2 * ti * ti;
    s += wi * si;
    st += wt * si;
    st2 += wt2 * si;
    ++n;
  }
  void add(const Moments& o) {
    w += o.w;
    t += o.t;
    t2 += o.t2;
    t3 += o.t3;
    t4 += o.t4;
    s += o.s;
    st += o.st;
    st2 += o.st2;
    n += o.n;
  }
};

// The row in a frame turned `delta` further: (s, t) -> (s cos + t sin, -s sin + t cos), sampled
// over the floor and fitted again. A turned parabola is not quite one; the turns here are the
// small corrections of one pass, so the refit is within a fraction of a millimetre.
CropRow turned(const CropRow& row, double delta, double near_m, double far_m, bool bend) {
  const double c = std::cos(delta), s = std::sin(delta);
  constexpr int kSamples = 41;
  std::vector<cv::Vec3d> samples;
  for (int q = 0; q < kSamples; ++q) {
    const double t0 = near_m + (far_m - near_m) * q / (kSamples - 1), s0 = row.s_at(t0);
    samples.emplace_back(-s0 * s + t0 * c, s0 * c + t0 * s, 1.0);
  }
  CropRow out = row;
  return fit_row(samples, bend, out) ? out : row;
}

}  // namespace

CommonCurveResult fit_common_curve(const std::vector<FloorPlant>& plants, const std::vector<CropRow>& rows_in, double psi_rad,
                                   const std::function<bool(double, double)>& seen, const CommonCurveOptions& o) {
  CommonCurveResult out;
  out.psi_rad = psi_rad;
  out.rows = rows_in;
  const size_t R = rows_in.size();
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (R < 2 || plants.empty() || !positive(o.spacing_m) || !positive(o.check_step_m) || !positive(o.window) ||
      !positive(o.kernel) || !std::isfinite(o.near_m) || !std::isfinite(o.far_m) || !(o.far_m > o.near_m))
    return out;
  const double window_m = o.window * o.spacing_m, kernel_m = o.kernel * o.spacing_m;
  // Cells that are no numbers, or weigh nothing or less, take no part (checked in place: a deep
  // floor holds some 200 000 cells, not worth a second copy each frame).
  const auto usable = [](const FloorPlant& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.w) && p.w > 0; };
  // Rows' t spans the floor ahead, widened by the farthest cell across (the frame is turned).
  double reach = 0;
  size_t n_usable = 0;
  for (const FloorPlant& p : plants)
    if (usable(p)) {
      reach = std::max(reach, static_cast<double>(std::abs(p.x)));
      ++n_usable;
    }
  const double t_lo = o.near_m - reach - 1, t_hi = o.far_m + reach + 1;
  // Nothing allocated blindly: a window check of more than a million steps (1 cm over 10 km) is
  // not a floor in view.
  const double steps = std::ceil((t_hi - t_lo) / o.check_step_m) + 1;
  if (!std::isfinite(steps) || steps > 1e6) return out;
  const int nt = static_cast<int>(steps);
  constexpr int kChunks = 16;  // fixed, and summed in order: the same result on any thread count

  if (n_usable == 0) return out;
  std::vector<CropRow> rows = rows_in;
  double psi = psi_rad;
  for (int pass = 0; pass < o.max_passes; ++pass) {
    double turn = 0;
    if (pass > 0) {
      turn = -std::atan(rows[0].b);  // the common slope at t = 0 becomes 0
      for (CropRow& r : rows) r = turned(r, turn, o.near_m, o.far_m, o.bend);
      psi += turn;
    }
    const double cp = std::cos(psi), sp = std::sin(psi);
    // Where each row's whole window lies on the floor the image sees.
    std::vector<std::vector<char>> window_seen(R, std::vector<char>(nt, 0));
    cv::parallel_for_(cv::Range(0, static_cast<int>(R)), [&](const cv::Range& range) {
      for (int k = range.start; k < range.end; ++k)
        for (int q = 0; q < nt; ++q) {
          const double t = t_lo + q * o.check_step_m;
          bool ok = true;
          for (const double side : {-window_m, window_m}) {
            const double s = rows[k].s_at(t) + side;
            ok = ok && seen(s * cp - t * sp, s * sp + t * cp);
          }
          window_seen[k][q] = ok;
        }
    });
    // Each cell to the row nearest it (rows do not cross: ordered by their offsets).
    std::vector<int> order(R);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int p, int q) { return rows[p].a < rows[q].a; });
    std::vector<Moments> chunk_moments(kChunks * R);
    const size_t N = plants.size();
    cv::parallel_for_(cv::Range(0, kChunks), [&](const cv::Range& range) {
      for (int ch = range.start; ch < range.end; ++ch) {
        Moments* m = &chunk_moments[ch * R];
        for (size_t i = N * ch / kChunks; i < N * (ch + 1) / kChunks; ++i) {
          const FloorPlant& p = plants[i];
          if (!usable(p)) continue;
          const double s = p.x * cp + p.y * sp, t = -p.x * sp + p.y * cp;
          if (!(t >= t_lo && t <= t_hi)) continue;  // before rounding to an index
          const int q = static_cast<int>(std::lround((t - t_lo) / o.check_step_m));
          if (q < 0 || q >= nt) continue;
          const auto above = std::lower_bound(order.begin(), order.end(), s,
                                              [&](int k, double v) { return rows[k].s_at(t) < v; });
          int best = -1;
          double best_d = window_m;
          for (auto it = above == order.begin() ? above : above - 1; it != order.end() && it <= above; ++it) {
            const double d = s - rows[*it].s_at(t);
            if (std::abs(d) <= best_d) {
              best_d = std::abs(d);
              best = *it;
            }
          }
          if (best < 0 || !window_seen[best][q]) continue;
          const double z = (s - rows[best].s_at(t)) / kernel_m;
          m[best].add(t, s, p.w * std::exp(-0.5 * z * z));
        }
      }
    });
    std::vector<Moments> moments(R);
    for (int ch = 0; ch < kChunks; ++ch)
      for (size_t k = 0; k < R; ++k) moments[k].add(chunk_moments[ch * R + k]);
    // Common b, c from every row's cells about the row's own weighted mean, then each row's a.
    cv::Matx22d A = cv::Matx22d::zeros();
    cv::Vec2d rhs(0, 0);
    int used = 0;
    for (const Moments& m : moments) {
      if (m.n < o.min_cells || m.w <= 0) continue;
      ++used;
      A(0, 0) += m.t2 - m.t * m.t / m.w;
      A(0, 1) += m.t3 - m.t * m.t2 / m.w;
      A(1, 1) += m.t4 - m.t2 * m.t2 / m.w;
      rhs[0] += m.st - m.t * m.s / m.w;
      rhs[1] += m.st2 - m.t2 * m.s / m.w;
    }
    A(1, 0) = A(0, 1);
    if (!o.bend) {
      A(0, 1) = A(1, 0) = 0;
      A(1, 1) = 1;
      rhs[1] = 0;
    }
    cv::Vec2d bc;
    if (used < 2 || !cv::solve(A, rhs, bc, cv::DECOMP_SVD) || !std::isfinite(bc[0]) || !std::isfinite(bc[1])) break;
    double move = 0;
    for (size_t k = 0; k < R; ++k) {
      CropRow next = rows[k];
      next.b = bc[0];
      next.c = o.bend ? bc[1] : 0.0;
      const Moments& m = moments[k];
      if (m.n >= o.min_cells && m.w > 0) next.a = (m.s - next.b * m.t - next.c * m.t2) / m.w;
      for (const double t : {o.near_m, o.far_m}) move = std::max(move, std::abs(next.s_at(t) - rows[k].s_at(t)));
      rows[k] = next;
    }
    out.ok = true;
    out.rows = rows;
    out.psi_rad = psi;
    out.passes = pass + 1;
    if (pass > 0 && move < o.tolerance_m && std::abs(turn) * o.far_m < o.tolerance_m) break;
  }
  return out;
}

}  // namespace furrow::seg
