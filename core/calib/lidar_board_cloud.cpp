// Board detection in a LiDAR cloud by ring runs (see lidar_board_cloud.h). Rings are what a
// spinning LiDAR gives: along a ring neighbouring returns are centimetres apart, across rings
// they are 2 degrees apart (21 cm at 6 m), so clustering by plain Euclidean distance either
// splits a far board into rings or merges it with a wall behind it; runs on rings do neither.
#include "core/calib/lidar_board_cloud.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "core/util/error.h"

namespace furrow::calib {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Sample {
  Eigen::Vector3d p;
  double az_deg;
  uint32_t index;  // into the input cloud
};

struct Run {
  int ring = 0;
  std::vector<Eigen::Vector3d> pts;  // azimuth order
  std::vector<uint32_t> index;       // pts[k] is input point index[k]
  double az_gap_sum_deg = 0;         // sum of the azimuth steps between neighbouring points
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double length = 0;
  double step_deg = 0;               // the ring's azimuth step (its median gap)
};

std::string mm(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", m * 1000);
  return b;
}
std::string m2(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", m);
  return b;
}

// Ring index per point: the cloud's own when present, else from the elevation angle (beams are
// at least ~0.3 degrees apart on every spinning LiDAR Furrow reads).
std::vector<int> ring_of(const cloud::PointCloud& cloud) {
  std::vector<int> ring(cloud.size());
  if (cloud.has_ring) {
    for (size_t i = 0; i < cloud.size(); ++i) ring[i] = cloud.points[i].ring;
    return ring;
  }
  std::vector<double> el(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& q = cloud.points[i];
    el[i] = std::atan2(q.z, std::hypot(q.x, q.y)) * 180 / kPi;
  }
  std::vector<size_t> order(cloud.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return el[a] < el[b]; });
  int r = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && el[order[k]] - el[order[k - 1]] > 0.25) ++r;
    ring[order[k]] = r;
  }
  return ring;
}

std::vector<Run> ring_runs(const cloud::PointCloud& cloud, const LidarBoardOptions& o) {
  const std::vector<int> ring = ring_of(cloud);
  std::map<int, std::vector<Sample>> by_ring;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& q = cloud.points[i];
    const Eigen::Vector3d p(q.x, q.y, q.z);
    if (!p.allFinite() || p.norm() < 1e-3) continue;
    if (o.roi && !o.roi->contains(q)) continue;
    double az = cloud.has_azimuth ? q.azimuth_deg : std::atan2(q.y, q.x) * 180 / kPi;
    if (az < 0) az += 360;
    by_ring[ring[i]].push_back({p, az, static_cast<uint32_t>(i)});
  }
  std::vector<Run> runs;
  for (auto& [r, s] : by_ring) {
    std::sort(s.begin(), s.end(), [](const Sample& a, const Sample& b) { return a.az_deg < b.az_deg; });
    // The ring's azimuth step: the median gap between neighbouring returns (one column).
    std::vector<double> gaps;
    for (size_t k = 1; k < s.size(); ++k)
      if (s[k].az_deg - s[k - 1].az_deg > 1e-6) gaps.push_back(s[k].az_deg - s[k - 1].az_deg);
    double step_deg = 0;
    if (!gaps.empty()) {
      std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
      step_deg = gaps[gaps.size() / 2];
    }
    std::vector<Run> ring_runs;
    Run cur;
    cur.ring = r;
    for (size_t k = 0; k < s.size(); ++k) {
      if (!cur.pts.empty()) {
        const Eigen::Vector3d& prev = cur.pts.back();
        const double spacing = prev.norm() * (s[k].az_deg - s[k - 1].az_deg) * kPi / 180;
        const double limit = std::max(o.jump_m, 5 * std::max(spacing, 1e-3));
        if ((s[k].p - prev).norm() > limit || s[k].az_deg - s[k - 1].az_deg > 2.0) {
          ring_runs.push_back(std::move(cur));
          cur = Run{};
          cur.ring = r;
        }
      }
      if (!cur.pts.empty()) cur.az_gap_sum_deg += s[k].az_deg - s[k - 1].az_deg;
      cur.pts.push_back(s[k].p);
      cur.index.push_back(s[k].index);
    }
    if (!cur.pts.empty()) ring_runs.push_back(std::move(cur));
    // A run across the 0/360 seam is one run.
    if (ring_runs.size() > 1 && s.front().az_deg < 1.0 && s.back().az_deg > 359.0 &&
        (ring_runs.front().pts.front() - ring_runs.back().pts.back()).norm() < o.jump_m) {
      Run& last = ring_runs.back();
      last.pts.insert(last.pts.end(), ring_runs.front().pts.begin(), ring_runs.front().pts.end());
      last.index.insert(last.index.end(), ring_runs.front().index.begin(), ring_runs.front().index.end());
      ring_runs.erase(ring_runs.begin());
    }
    for (Run& run : ring_runs) {
      run.step_deg = step_deg;
      if (static_cast<int>(run.pts.size()) < o.min_run_points) continue;
      for (const auto& p : run.pts) run.centroid += p;
      run.centroid /= static_cast<double>(run.pts.size());
      run.length = (run.pts.back() - run.pts.front()).norm();
      if (run.length < o.min_run_length_m) continue;
      // A solid surface returns on (nearly) every column; a row of stems or a fence seen along
      // its length gives a few returns with sky between them, which can line up like a board.
      const double mean_gap = run.az_gap_sum_deg / static_cast<double>(run.pts.size() - 1);
      if (step_deg > 0 && mean_gap > o.max_column_gap * step_deg) continue;
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

double min_distance(const Run& a, const Run& b) {
  double best = 1e300;
  const size_t sa = std::max<size_t>(1, a.pts.size() / 12), sb = std::max<size_t>(1, b.pts.size() / 12);
  for (size_t i = 0; i < a.pts.size(); i += sa)
    for (size_t j = 0; j < b.pts.size(); j += sb) best = std::min(best, (a.pts[i] - b.pts[j]).squaredNorm());
  for (const auto* p : {&a.pts.front(), &a.pts.back()})
    for (const auto* q : {&b.pts.front(), &b.pts.back()}) best = std::min(best, (*p - *q).squaredNorm());
  return std::sqrt(best);
}

int find(std::vector<int>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
  return i;
}

// Groups runs that touch: on rings at most two apart, nearer than the beam gap allows.
std::vector<std::vector<const Run*>> touching_groups(const std::vector<const Run*>& runs) {
  std::vector<int> parent(runs.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t a = 0; a < runs.size(); ++a)
    for (size_t b = a + 1; b < runs.size(); ++b) {
      const Run& ra = *runs[a];
      const Run& rb = *runs[b];
      const int dr = std::abs(ra.ring - rb.ring);
      if (dr > 2) continue;
      // Neighbouring rings on one surface are about range x beam gap apart (2 degrees on a VLP-16).
      const double range = std::min(ra.centroid.norm(), rb.centroid.norm());
      const double link = 0.1 + 1.6 * std::max(1, dr) * range * std::tan(2.2 * kPi / 180);
      if ((ra.centroid - rb.centroid).norm() > (ra.length + rb.length) / 2 + link) continue;
      if (min_distance(ra, rb) > link) continue;
      parent[static_cast<size_t>(find(parent, static_cast<int>(a)))] = find(parent, static_cast<int>(b));
    }
  std::map<int, std::vector<const Run*>> groups;
  for (size_t i = 0; i < runs.size(); ++i) groups[find(parent, static_cast<int>(i))].push_back(runs[i]);
  std::vector<std::vector<const Run*>> out;
  for (auto& [root, g] : groups) out.push_back(std::move(g));
  return out;
}

struct Candidate {
  LidarBoardDetection det;
  double score = 0;
};

// The board's outline in its plane. Returns are taken where their beams meet the fitted plane:
// range noise moves a return along its beam, which on a board turned 35 degrees is a centimetre
// along the board, while the beam's direction is exact. The rectangle's orientation is that of
// the minimum-area box of those points over every in-plane angle, so the board may be rolled up
// to a diamond. Each side is then placed from the ring end points that leave the board through it
// (each lies on average half a column spacing, along its ring, inside the edge) or, for a side the
// rings run along (a level board's top and bottom), from the board's extreme corner, on average
// half a ring gap beyond the outermost ring (below).
struct Outline {
  Eigen::Vector3d a1, a2;             // the rectangle's in-plane axes
  Eigen::Vector3d centre;
  std::array<double, 2> extent{};     // measured along a1, a2
  std::array<bool, 2> from_ends{};    // both sides across that axis placed from ring end points
  std::array<bool, 2> open{};         // a side across that axis is bounded only by the points (extent a lower bound)
  bool beyond_beams = false;          // the board's top or bottom ring is the outermost with returns
  double ring_gap = 0;                // between neighbouring rings on the board
};

// ring_lo, ring_hi: the outermost rings of the cloud's runs (after the ROI and the run filters;
// ring ids are taken to follow elevation, as Velodyne's and the simulator's do).
Outline fit_outline(const LidarBoardDetection& d, int ring_lo, int ring_hi) {
  const Eigen::Vector3d& n = d.normal;
  const Eigen::Vector3d& c = d.centroid;
  auto on_plane = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const double np = n.dot(p);
    if (std::abs(np) < 0.2 * p.norm()) return p - n * n.dot(p - c);  // grazing beam: the foot of the point
    return p * (n.dot(c) / np);
  };
  // e1 along the longest chord (the rings' direction on the board), e2 across the rings.
  const RingChord* longest = &d.chords.front();
  for (const RingChord& ch : d.chords)
    if ((ch.last - ch.first).norm() > (longest->last - longest->first).norm()) longest = &ch;
  Eigen::Vector3d e1 = longest->last - longest->first;
  e1 -= n * n.dot(e1);
  e1.normalize();
  const Eigen::Vector3d e2 = n.cross(e1);
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(d.points.size());
  for (const auto& p : d.points) {
    const Eigen::Vector3d q = on_plane(p) - c;
    uv.emplace_back(e1.dot(q), e2.dot(q));
  }
  auto box_at = [&](double th_deg) {
    const double ct = std::cos(th_deg * kPi / 180), st = std::sin(th_deg * kPi / 180);
    Eigen::Vector4d b(1e300, -1e300, 1e300, -1e300);
    for (const auto& q : uv) {
      const double u = ct * q.x() + st * q.y(), v = -st * q.x() + ct * q.y();
      b(0) = std::min(b(0), u), b(1) = std::max(b(1), u), b(2) = std::min(b(2), v), b(3) = std::max(b(3), v);
    }
    return b;
  };
  auto area = [](const Eigen::Vector4d& b) { return (b(1) - b(0)) * (b(3) - b(2)); };
  double th = 0, best = area(box_at(0));
  for (double t = 0.5; t < 90; t += 0.5)
    if (const double a = area(box_at(t)); a < best) th = t, best = a;
  const double coarse = th;
  for (double t = coarse - 0.5; t <= coarse + 0.5; t += 0.05)
    if (const double a = area(box_at(t)); a < best) th = t, best = a;
  const Eigen::Vector4d box = box_at(th);
  const double ct = std::cos(th * kPi / 180), st = std::sin(th * kPi / 180);
  Outline ol;
  ol.a1 = ct * e1 + st * e2;
  ol.a2 = -st * e1 + ct * e2;
  // The outermost rings across the board (their chord centres along e2) and the gap between rings.
  double top = -1e300, bottom = 1e300;
  int top_ring = 0, bottom_ring = 0;
  for (const RingChord& ch : d.chords) {
    const double v = e2.dot((ch.first + ch.last) / 2 - c);
    if (v > top) top = v, top_ring = ch.ring;
    if (v < bottom) bottom = v, bottom_ring = ch.ring;
  }
  if (d.chords.size() > 1) ol.ring_gap = (top - bottom) / static_cast<double>(d.chords.size() - 1);
  // End points by the side they leave through: side 2a + (sign > 0) across axis a.
  const Eigen::Vector2d mid((box(0) + box(1)) / 2, (box(2) + box(3)) / 2), half((box(1) - box(0)) / 2, (box(3) - box(2)) / 2);
  std::array<std::vector<double>, 4> side;
  for (const RingChord& ch : d.chords) {
    const Eigen::Vector3d f = on_plane(ch.first) - c, l = on_plane(ch.last) - c;
    const Eigen::Vector2d qf(ol.a1.dot(f), ol.a2.dot(f)), ql(ol.a1.dot(l), ol.a2.dot(l));
    if ((ql - qf).norm() < 0.1) continue;
    const Eigen::Vector2d dd = (ql - qf).normalized();
    for (int end = 0; end < 2; ++end) {
      const Eigen::Vector2d q = end ? ql : qf, dir = end ? dd : Eigen::Vector2d(-dd);
      const std::optional<BoardExit> ex = board_exit(q - mid, dir, half);
      if (!ex) continue;
      side[static_cast<size_t>(2 * ex->axis + (ex->sign > 0))].push_back(q(ex->axis) + ex->sign * 0.5 * ch.spacing_m *
                                                                                        std::abs(dir(ex->axis)));
    }
  }
  std::array<double, 4> pos{};
  for (int a = 0; a < 2; ++a) {
    ol.from_ends[static_cast<size_t>(a)] = side[static_cast<size_t>(2 * a)].size() >= 2 && side[static_cast<size_t>(2 * a + 1)].size() >= 2;
    for (int up = 0; up < 2; ++up) {
      const std::vector<double>& s = side[static_cast<size_t>(2 * a + up)];
      pos[static_cast<size_t>(2 * a + up)] =
          s.size() >= 2 ? std::accumulate(s.begin(), s.end(), 0.0) / static_cast<double>(s.size()) : box(2 * a + up);
    }
  }
  // A side the rings run along: the board's highest corner (along e2) lies between the top ring
  // and the next, which missed the board, so on average half a ring gap above the top ring (and
  // the lowest corner as far below the bottom ring). With the other axis's sides placed from end
  // points, that corner fixes the side. (Half a gap beyond the outermost point instead read a
  // board rolled 10 degrees up to 14 cm tall: on a slanted side that point is near the edge.)
  // A board reaching beyond the LiDAR's outermost beam has no ring that missed it there; whether
  // a ring beyond exists is not in the cloud when it hit nothing else (sky), so this only words
  // the refusal of a board that then reads too small.
  auto outermost = [&](int r) { return r == ring_lo || r == ring_hi; };
  for (int k = 0; k < 2; ++k) {
    const int j = 1 - k;
    if (ol.from_ends[static_cast<size_t>(k)]) continue;
    const double mk = (k == 0 ? ol.a1 : ol.a2).dot(e2), mj = (j == 0 ? ol.a1 : ol.a2).dot(e2);
    for (int up = 0; up < 2; ++up) {
      const double sg = up ? 1 : -1;
      const bool is_top = sg * mk > 0;
      const double corner_v = is_top ? top + ol.ring_gap / 2 : bottom - ol.ring_gap / 2;
      double& p = pos[static_cast<size_t>(2 * k + up)];
      ol.beyond_beams = ol.beyond_beams || outermost(is_top ? top_ring : bottom_ring);
      if (ol.from_ends[static_cast<size_t>(j)] && std::abs(mk) > 0.5) {
        // The extreme corner: the other axis's side that is further along e2 (or -e2).
        const double sj = (mj > 0) == is_top ? pos[static_cast<size_t>(2 * j + 1)] : pos[static_cast<size_t>(2 * j)];
        const double corner_p = (corner_v - sj * mj) / mk;
        // Inside the points: the ring beyond the top one did not reach (a chord near a sharp
        // corner too short to keep, a dark patch); the points then only bound the side.
        if (sg * (corner_p - p) >= 0) p = corner_p;
        else ol.open[static_cast<size_t>(k)] = true;
      } else {
        p += sg * 0.5 * ol.ring_gap * std::abs(mk);
      }
    }
  }
  for (size_t a = 0; a < 2; ++a) ol.extent[a] = pos[2 * a + 1] - pos[2 * a];
  ol.centre = c + ol.a1 * (pos[0] + pos[1]) / 2 + ol.a2 * (pos[2] + pos[3]) / 2;
  return ol;
}

// Fits the plane, chords, size and rectangle for one group of runs.
Candidate evaluate(std::vector<const Run*> runs, const LidarTarget& target, const LidarBoardOptions& o, int ring_lo, int ring_hi) {
  Candidate c;
  LidarBoardDetection& d = c.det;
  std::vector<Eigen::Vector3d> pts;
  for (const Run* r : runs) pts.insert(pts.end(), r->pts.begin(), r->pts.end());
  PlaneFit plane = fit_plane_least_squares(pts);
  // Drop runs that lie off the plane (a pole, a box, a wall joined through a touching point)
  // one at a time, worst first, so that outliers cannot hide behind the RMS they inflate.
  for (int iter = 0; iter < 50 && runs.size() > 2; ++iter) {
    size_t worst = 0;
    double worst_mean = 0;
    for (size_t k = 0; k < runs.size(); ++k) {
      double mean = 0;
      for (const auto& p : runs[k]->pts) mean += std::abs(plane.normal.dot(p - plane.centroid));
      mean /= static_cast<double>(runs[k]->pts.size());
      if (mean > worst_mean) worst_mean = mean, worst = k;
    }
    if (worst_mean < o.max_plane_rms_m) break;
    runs.erase(runs.begin() + static_cast<std::ptrdiff_t>(worst));
    pts.clear();
    for (const Run* r : runs) pts.insert(pts.end(), r->pts.begin(), r->pts.end());
    plane = fit_plane_least_squares(pts);
  }
  if (plane.normal.dot(plane.centroid) > 0) plane.normal = -plane.normal;
  d.normal = plane.normal;
  d.centroid = plane.centroid;
  const double n = static_cast<double>(pts.size());
  d.plane_rms_m = n > 3 ? plane.rms_m * std::sqrt(n / (n - 3)) : plane.rms_m;
  // One chord per ring: the ring's runs merged in azimuth order.
  std::map<int, std::vector<const Run*>> by_ring;
  for (const Run* r : runs) by_ring[r->ring].push_back(r);
  for (auto& [ring, rs] : by_ring) {
    RingChord ch;
    ch.ring = ring;
    std::vector<Eigen::Vector3d> all;
    for (const Run* r : rs) all.insert(all.end(), r->pts.begin(), r->pts.end());
    ch.first = rs.front()->pts.front();
    ch.last = rs.back()->pts.back();
    ch.points = static_cast<int>(all.size());
    // From each run's two ends, not the sum of its steps: range noise lengthens every step
    // (2 cm of noise on a 1 cm column spacing makes each step about 3 cm), so a path length
    // would triple the spacing, and with it the half spacing the edges are corrected by.
    double len = 0;
    for (const Run* r : rs) len += (r->pts.back() - r->pts.front()).norm();
    ch.spacing_m = len / std::max(1, ch.points - static_cast<int>(rs.size()));
    ch.azimuth_step_deg = rs.front()->step_deg;
    d.chords.push_back(ch);
  }
  d.rings = static_cast<int>(d.chords.size());
  d.points = pts;
  for (const Run* r : runs) d.point_indices.insert(d.point_indices.end(), r->index.begin(), r->index.end());
  double spacing = 0;
  for (const RingChord& ch : d.chords) spacing += ch.spacing_m;
  spacing /= static_cast<double>(d.chords.size());
  const Outline ol = fit_outline(d, ring_lo, ring_hi);
  d.ring_spacing_m = ol.ring_gap;
  const double e0 = ol.extent[0], e1 = ol.extent[1];
  const bool width_a1 = std::abs(e0 - target.width_m) + std::abs(e1 - target.height_m) <=
                        std::abs(e0 - target.height_m) + std::abs(e1 - target.width_m);
  d.measured_width_m = width_a1 ? e0 : e1;
  d.measured_height_m = width_a1 ? e1 : e0;
  d.width_error_mm = (d.measured_width_m - target.width_m) * 1000;
  d.height_error_mm = (d.measured_height_m - target.height_m) * 1000;
  d.centre = ol.centre;
  const double hu = (width_a1 ? target.width_m : target.height_m) / 2, hv = (width_a1 ? target.height_m : target.width_m) / 2;
  d.outline = {d.centre - ol.a1 * hu - ol.a2 * hv, d.centre + ol.a1 * hu - ol.a2 * hv, d.centre + ol.a1 * hu + ol.a2 * hv,
               d.centre - ol.a1 * hu + ol.a2 * hv};
  // Checks, most specific first. A side placed from ring end points is known to about a column
  // spacing; one placed from the outermost ring to a ring gap, and a ring grazing the edge may
  // have been too short to keep, hence the wider allowance below.
  bool size_ok = true, short_across_rings = false;
  double size_err = 0;
  for (size_t a = 0; a < 2; ++a) {
    const double err = ol.extent[a] - (a == 0 ? 2 * hu : 2 * hv);
    const bool ok = ol.from_ends[a] ? std::abs(err) <= o.size_tolerance_m + spacing
                                    : err <= o.size_tolerance_m + ol.ring_gap && (ol.open[a] || err >= -(o.size_tolerance_m + 3 * ol.ring_gap));
    size_ok = size_ok && ok;
    short_across_rings = short_across_rings || (!ok && !ol.from_ends[a] && err < 0);
    size_err += ol.from_ends[a] ? std::abs(err) : std::max(0.0, err);
  }
  if (d.rings < o.min_rings) {
    d.reason = "only " + std::to_string(d.rings) + " ring" + (d.rings == 1 ? "" : "s") + " cross the board (need " +
               std::to_string(o.min_rings) + "): bring it closer or use a taller board";
  } else if (d.plane_rms_m > o.max_plane_rms_m) {
    d.reason = "the board's points are not flat (plane RMS " + mm(d.plane_rms_m) + " mm, limit " + mm(o.max_plane_rms_m) +
               " mm): is it bent, or something touching it?";
  } else if (!size_ok) {
    d.reason = "the board measures " + m2(d.measured_width_m) + " x " + m2(d.measured_height_m) + " m in the cloud but the target is " +
               m2(target.width_m) + " x " + m2(target.height_m) + " m (width error " + mm(d.measured_width_m - target.width_m) +
               " mm): check --target (board size and margin), or something covers the board" +
               (short_across_rings && ol.beyond_beams ? std::string(", or it reaches beyond the LiDAR's outermost beam") : std::string());
  }
  d.found = d.reason.empty();
  if (d.found && d.rings < o.warn_rings)
    d.warnings.push_back("only " + std::to_string(d.rings) + " rings on the board (7 or more recommended): bring it closer");
  c.score = (d.found ? 1e6 : 0) + d.rings * 1000 + static_cast<double>(d.points.size()) / 1000 -
            size_err * 100;
  return c;
}

// Splits a group of touching runs into planes: the plane through a pair of runs on different
// rings that the most runs lie on is taken out first, then the next. A board touching a wall,
// a box or a pole comes out on its own.
std::vector<std::vector<const Run*>> planar_subgroups(std::vector<const Run*> runs, double tol) {
  std::vector<std::vector<const Run*>> out;
  auto mean_dist = [](const Run* r, const PlaneFit& f) {
    double m = 0;
    for (const auto& p : r->pts) m += std::abs(f.normal.dot(p - f.centroid));
    return m / static_cast<double>(r->pts.size());
  };
  while (runs.size() >= 2) {
    std::vector<const Run*> best;
    for (size_t a = 0; a < runs.size(); ++a)
      for (size_t b = a + 1; b < runs.size(); ++b) {
        if (runs[a]->ring == runs[b]->ring) continue;
        std::vector<Eigen::Vector3d> pts = runs[a]->pts;
        pts.insert(pts.end(), runs[b]->pts.begin(), runs[b]->pts.end());
        const PlaneFit f = fit_plane_least_squares(pts);
        if (f.rms_m > tol) continue;
        std::vector<const Run*> in;
        size_t n = 0, best_n = 0;
        for (const Run* r : runs)
          if (mean_dist(r, f) < tol) in.push_back(r), n += r->pts.size();
        for (const Run* r : best) best_n += r->pts.size();
        if (n > best_n) best = in;
      }
    if (best.empty()) break;
    std::vector<const Run*> rest;
    for (const Run* r : runs)
      if (std::find(best.begin(), best.end(), r) == best.end()) rest.push_back(r);
    out.push_back(std::move(best));
    runs = std::move(rest);
  }
  if (out.empty() && !runs.empty()) out.push_back(runs);  // one ring only: reported as too few rings
  return out;
}

}  // namespace

std::optional<BoardExit> board_exit(const Eigen::Vector2d& q, const Eigen::Vector2d& dir, const Eigen::Vector2d& half) {
  double best_t = 1e300;
  BoardExit ex{-1, 0};
  for (int a = 0; a < 2; ++a) {
    if (std::abs(dir(a)) < 1e-6) continue;
    const double sg = dir(a) > 0 ? 1 : -1;
    const double t = (sg * half(a) - q(a)) / dir(a);
    if (t > -0.05 && t < best_t) best_t = t, ex = {a, sg};
  }
  if (ex.axis < 0 || std::abs(dir(ex.axis)) < 0.5) return std::nullopt;
  const int other = 1 - ex.axis;
  if (std::abs(q(other) + best_t * dir(other)) > half(other) - 0.05) return std::nullopt;
  return ex;
}

PlaneFit fit_plane_least_squares(const std::vector<Eigen::Vector3d>& points) {
  require(points.size() >= 3, "a plane needs at least 3 points");
  PlaneFit f;
  for (const auto& p : points) f.centroid += p;
  f.centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : points) c += (p - f.centroid) * (p - f.centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(c);
  f.normal = es.eigenvectors().col(0);
  f.rms_m = std::sqrt(std::max(0.0, es.eigenvalues()(0)) / static_cast<double>(points.size()));
  return f;
}

LidarBoardDetection detect_lidar_board(const cloud::PointCloud& cloud, const LidarTarget& target, const LidarBoardOptions& o) {
  const std::vector<Run> runs = ring_runs(cloud, o);
  int ring_lo = 1 << 30, ring_hi = -(1 << 30);
  for (const Run& r : runs) ring_lo = std::min(ring_lo, r.ring), ring_hi = std::max(ring_hi, r.ring);
  const double diag = std::hypot(target.width_m, target.height_m);
  // Runs longer than a board several times the entered size are ground, walls, fences.
  std::vector<int> keep;
  for (size_t i = 0; i < runs.size(); ++i)
    if (runs[i].length < std::max(2.5 * diag, 2.0)) keep.push_back(static_cast<int>(i));
  std::vector<const Run*> kept;
  for (int i : keep) kept.push_back(&runs[static_cast<size_t>(i)]);
  Candidate best;
  best.score = -1e300;
  int considered = 0;
  for (const std::vector<const Run*>& g : touching_groups(kept)) {
    size_t n = 0;
    for (const Run* r : g) n += r->pts.size();
    if (n < 10) continue;
    // A plane of the group may hold separate objects (a box face in line with the board).
    for (const std::vector<const Run*>& plane : planar_subgroups(g, o.max_plane_rms_m))
      for (const std::vector<const Run*>& sub : touching_groups(plane)) {
        Candidate c = evaluate(sub, target, o, ring_lo, ring_hi);
        if (c.det.rings >= o.min_rings) ++considered;
        if (c.score > best.score) best = std::move(c);
      }
  }
  if (best.score == -1e300) {
    LidarBoardDetection none;
    none.reason = "no flat object with ring returns in the cloud" + std::string(o.roi ? " inside the --roi box" : "") +
                  ": is the board in front of the LiDAR?";
    return none;
  }
  best.det.candidates = considered;
  if (!best.det.found) {
    best.det.points.clear();
    best.det.chords.clear();
  }
  return best.det;
}

}  // namespace furrow::calib
