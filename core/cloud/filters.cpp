// Cloud filters, ground plane, clustering; see filters.h.
#include "core/cloud/filters.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::cloud {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d at(const PointCloud& c, uint32_t i) {
  const LidarPoint& p = c.points[i];
  return {p.x, p.y, p.z};
}

// The adaptive RANSAC count for inlier ratio w and sample size n (binocular paper eq. 21–22).
int required_iterations(double w, int n, double confidence, int cap) {
  if (w <= 0) return cap;
  if (w >= 1) return 1;
  const double denom = std::log(1.0 - std::pow(w, n));
  if (denom >= 0) return cap;
  const double k = std::ceil(std::log(1.0 - confidence) / denom);
  return static_cast<int>(std::clamp(k, 1.0, static_cast<double>(cap)));
}

// Least-squares plane through the points: the covariance's smallest eigenvector.
bool refit(const PointCloud& c, const std::vector<uint32_t>& idx, Eigen::Vector3d& n, double& d) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (uint32_t i : idx) mean += at(c, i);
  mean /= static_cast<double>(idx.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (uint32_t i : idx) {
    const Eigen::Vector3d q = at(c, i) - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  if (es.info() != Eigen::Success) return false;
  const Eigen::Vector3d fitted = es.eigenvectors().col(0);
  n = fitted.dot(n) < 0 ? -fitted : fitted;  // keep the RANSAC orientation
  d = -n.dot(mean);
  return true;
}

struct CloudAdaptor {
  const PointCloud& cloud;
  size_t kdtree_get_point_count() const { return cloud.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const {
    const LidarPoint& p = cloud.points[i];
    return dim == 0 ? p.x : dim == 1 ? p.y : p.z;
  }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3>;

}  // namespace

Box parse_box(const std::string& text) {
  std::vector<float> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      size_t used = 0;
      const float f = std::stof(item, &used);
      if (used != item.size() || !std::isfinite(f)) throw std::invalid_argument(item);
      v.push_back(f);
    } catch (const std::exception&) {
      throw Error("ROI '" + text + "': '" + item + "' is not a number (expected x0,x1,y0,y1,z0,z1 in metres)");
    }
  }
  require(v.size() == 6, "ROI '" + text + "' has " + std::to_string(v.size()) + " values, expected 6: x0,x1,y0,y1,z0,z1");
  Box b;
  b.min = {v[0], v[2], v[4]};
  b.max = {v[1], v[3], v[5]};
  require(v[0] < v[1] && v[2] < v[3] && v[4] < v[5], "ROI '" + text + "' is empty: each minimum must be below its maximum");
  return b;
}

PointCloud crop_box(const PointCloud& cloud, const Box& box) {
  PointCloud out = cloud;
  out.points.clear();
  for (const LidarPoint& p : cloud.points)
    if (box.contains(p)) out.points.push_back(p);
  return out;
}

PointCloud crop_sector(const PointCloud& cloud, const SectorOptions& o) {
  require(o.half_angle_deg > 0 && o.half_angle_deg <= 180, "sector half angle must be in (0, 180] degrees");
  require(o.min_range_m >= 0 && o.max_range_m > o.min_range_m, "sector range must satisfy 0 <= min < max");
  PointCloud out = cloud;
  out.points.clear();
  for (const LidarPoint& p : cloud.points) {
    const double r = std::hypot(p.x, p.y);
    if (r < o.min_range_m || r > o.max_range_m) continue;
    double diff = std::atan2(p.y, p.x) * 180.0 / kPi - o.center_azimuth_deg;
    diff = std::remainder(diff, 360.0);
    if (std::abs(diff) <= o.half_angle_deg) out.points.push_back(p);
  }
  return out;
}

double sector_radius_m(double width_m, double camera_fov_deg) {
  require(width_m > 0, "lane width must be positive");
  require(camera_fov_deg > 0 && camera_fov_deg < 180, "camera field of view must be in (0, 180) degrees");
  return 0.5 * width_m / std::sin(0.5 * camera_fov_deg * kPi / 180.0);
}

PointCloud voxel_downsample(const PointCloud& cloud, double leaf_m) {
  require(leaf_m > 0 && std::isfinite(leaf_m), "voxel size must be a positive number of metres");
  struct Acc {
    double x = 0, y = 0, z = 0;
    size_t n = 0;
    size_t first = 0;
  };
  constexpr double kLimit = double(1 << 20);  // keys of 21 bits a side pack into 64
  std::unordered_map<uint64_t, Acc> cells;
  std::vector<uint64_t> order;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    const double k[3] = {std::floor(p.x / leaf_m), std::floor(p.y / leaf_m), std::floor(p.z / leaf_m)};
    for (double v : k)
      require(std::abs(v) < kLimit, "voxel size " + std::to_string(leaf_m) + " m is too small for this cloud's extent");
    const uint64_t key = (static_cast<uint64_t>(k[0] + kLimit) << 42) | (static_cast<uint64_t>(k[1] + kLimit) << 21) |
                         static_cast<uint64_t>(k[2] + kLimit);
    auto [it, inserted] = cells.try_emplace(key);
    if (inserted) {
      it->second.first = i;
      order.push_back(key);
    }
    it->second.x += p.x, it->second.y += p.y, it->second.z += p.z, ++it->second.n;
  }
  PointCloud out = cloud;
  out.points.clear();
  out.points.reserve(order.size());
  for (uint64_t key : order) {  // first-seen order: deterministic output
    const Acc& a = cells[key];
    LidarPoint p = cloud.points[a.first];
    p.x = static_cast<float>(a.x / a.n), p.y = static_cast<float>(a.y / a.n), p.z = static_cast<float>(a.z / a.n);
    out.points.push_back(p);
  }
  return out;
}

PlaneFit fit_plane_ransac(const PointCloud& cloud, const PlaneFitOptions& o) {
  std::vector<uint32_t> all(cloud.size());
  std::iota(all.begin(), all.end(), 0u);
  return fit_plane_ransac(cloud, all, o);
}

PlaneFit fit_plane_ransac(const PointCloud& cloud, const std::vector<uint32_t>& subset, const PlaneFitOptions& o) {
  require(o.distance_threshold_m > 0, "plane distance threshold must be positive");
  require(o.confidence > 0 && o.confidence < 1, "RANSAC confidence must be in (0, 1)");
  require(o.max_iterations >= 1, "RANSAC needs at least one iteration");
  PlaneFit fit;
  fit.inlier.assign(cloud.size(), 0);
  const size_t n = subset.size();
  if (n < 3 || n < static_cast<size_t>(std::max(o.min_inliers, 3))) {
    fit.message = "only " + std::to_string(n) + " points: too few for a plane (need " +
                  std::to_string(std::max(o.min_inliers, 3)) + ")";
    return fit;
  }
  const Eigen::Vector3d expected = o.expected_normal.normalized();
  const double min_cos = o.max_tilt_deg > 0 ? std::cos(o.max_tilt_deg * kPi / 180.0) : -1.0;
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<size_t> pick(0, n - 1);
  size_t best = 0;
  Eigen::Vector3d best_n = expected;
  double best_d = 0;
  int needed = o.max_iterations;
  int it = 0;
  for (; it < needed; ++it) {
    const size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const Eigen::Vector3d pa = at(cloud, subset[a]);
    Eigen::Vector3d nrm = (at(cloud, subset[b]) - pa).cross(at(cloud, subset[c]) - pa);  // eq. 16
    const double len = nrm.norm();
    if (len < 1e-9) continue;  // collinear sample
    nrm /= len;
    if (nrm.dot(expected) < 0) nrm = -nrm;
    if (o.max_tilt_deg > 0 && nrm.dot(expected) < min_cos) continue;
    const double d = -nrm.dot(pa);  // eq. 17
    size_t count = 0;
    for (uint32_t i : subset) {
      const LidarPoint& p = cloud.points[i];
      if (std::abs(nrm.x() * p.x + nrm.y() * p.y + nrm.z() * p.z + d) < o.distance_threshold_m) ++count;  // eq. 18–19
    }
    if (count > best) {
      best = count, best_n = nrm, best_d = d;
      needed = std::max(it + 1, required_iterations(double(best) / double(n), 3, o.confidence, o.max_iterations));
    }
  }
  fit.iterations = it;
  if (best < static_cast<size_t>(std::max(o.min_inliers, 3))) {
    fit.message = best == 0 ? "no plane within " + std::to_string(o.max_tilt_deg) + " degrees of the expected normal"
                            : "the best plane has only " + std::to_string(best) + " inliers (need " +
                                  std::to_string(o.min_inliers) + ")";
    return fit;
  }
  auto collect = [&](const Eigen::Vector3d& nrm, double d) {
    std::vector<uint32_t> in;
    for (uint32_t i : subset) {
      const LidarPoint& p = cloud.points[i];
      if (std::abs(nrm.x() * p.x + nrm.y() * p.y + nrm.z() * p.z + d) < o.distance_threshold_m) in.push_back(i);
    }
    return in;
  };
  std::vector<uint32_t> in = collect(best_n, best_d);
  Eigen::Vector3d nrm = best_n;
  double d = best_d;
  if (refit(cloud, in, nrm, d)) {
    std::vector<uint32_t> again = collect(nrm, d);
    if (again.size() >= in.size()) in = std::move(again);
    else nrm = best_n, d = best_d;  // the refit lost support: keep the sampled plane
  }
  double ss = 0;
  for (uint32_t i : in) {
    fit.inlier[i] = 1;
    const double r = nrm.dot(at(cloud, i)) + d;
    ss += r * r;
  }
  fit.found = true;
  fit.normal = nrm;
  fit.d = d;
  fit.inliers = in.size();
  fit.rms_m = std::sqrt(ss / static_cast<double>(in.size()));
  fit.predicted_iterations = required_iterations(double(in.size()) / double(n), 3, o.confidence, o.max_iterations);
  return fit;
}

std::vector<Cluster> euclidean_clusters(const PointCloud& cloud, const ClusterOptions& o, const Progress& progress) {
  require(o.tolerance_m > 0 && std::isfinite(o.tolerance_m), "cluster tolerance must be a positive number of metres");
  require(o.min_points >= 1 && o.max_points >= o.min_points, "cluster sizes must satisfy 1 <= min <= max");
  std::vector<Cluster> out;
  if (cloud.empty()) return out;
  require(cloud.size() < (size_t{1} << 32), "clouds of more than 4 billion points cannot be clustered");
  const CloudAdaptor adaptor{cloud};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  const float r2 = static_cast<float>(o.tolerance_m * o.tolerance_m);
  std::vector<uint8_t> seen(cloud.size(), 0);
  std::vector<std::pair<uint32_t, float>> hits;
  const nanoflann::SearchParams params(32, 0.0f, false);
  for (size_t seed = 0; seed < cloud.size(); ++seed) {
    if (seen[seed]) continue;
    if ((seed & 4095) == 0) {
      progress.check();
      progress.report(double(seed) / double(cloud.size()), "clustering");
    }
    std::vector<uint32_t> members{static_cast<uint32_t>(seed)};
    seen[seed] = 1;
    for (size_t k = 0; k < members.size(); ++k) {
      const LidarPoint& p = cloud.points[members[k]];
      const float q[3] = {p.x, p.y, p.z};
      hits.clear();
      tree.radiusSearch(q, r2, hits, params);
      for (const auto& h : hits)
        if (!seen[h.first]) seen[h.first] = 1, members.push_back(h.first);
    }
    if (members.size() < o.min_points || members.size() > o.max_points) continue;
    Cluster c;
    c.indices = std::move(members);
    c.min = c.max = at(cloud, c.indices[0]);
    for (uint32_t i : c.indices) {
      const Eigen::Vector3d v = at(cloud, i);
      c.centroid += v;
      c.min = c.min.cwiseMin(v);
      c.max = c.max.cwiseMax(v);
    }
    c.centroid /= static_cast<double>(c.indices.size());
    out.push_back(std::move(c));
  }
  std::stable_sort(out.begin(), out.end(), [](const Cluster& a, const Cluster& b) { return a.indices.size() > b.indices.size(); });
  return out;
}

ObstacleResult detect_obstacles(const PointCloud& cloud, const ObstacleOptions& o, const Progress& progress) {
  require(o.max_height_m > o.min_height_m, "the height band must satisfy min < max");
  ObstacleResult r;
  Stopwatch sw;
  r.filtered = crop_box(cloud, o.roi);
  if (o.use_sector) r.filtered = crop_sector(r.filtered, o.sector);
  r.timings.push_back({"roi and sector", sw.elapsed_ms()});
  if (o.voxel_m > 0) {
    sw.restart();
    r.filtered = voxel_downsample(r.filtered, o.voxel_m);
    r.timings.push_back({"voxel", sw.elapsed_ms()});
  }
  progress.check();
  sw.restart();
  r.ground = fit_plane_ransac(r.filtered, o.ground);
  r.timings.push_back({"ground plane", sw.elapsed_ms()});
  require(r.ground.found, "no ground plane in the cloud: " + r.ground.message +
                              " (check the ROI, or that the LiDAR's z axis points up)");
  progress.report(0.3, "height filter");
  sw.restart();
  r.point_class.assign(r.filtered.size(), kAbove);
  PointCloud band = r.filtered;
  band.points.clear();
  std::vector<uint32_t> band_index;
  for (size_t i = 0; i < r.filtered.size(); ++i) {
    if (r.ground.inlier[i]) {
      r.point_class[i] = kGround;
      continue;
    }
    const double h = r.ground.signed_distance(r.filtered.points[i]);
    if (h <= o.max_height_m && h >= o.min_height_m) {
      band.points.push_back(r.filtered.points[i]);
      band_index.push_back(static_cast<uint32_t>(i));
      r.point_class[i] = kNoise;
    } else if (h < o.min_height_m) {
      r.point_class[i] = kGround;  // under the plane: ground noise
    }
  }
  r.timings.push_back({"height filter", sw.elapsed_ms()});
  sw.restart();
  std::vector<Cluster> found = euclidean_clusters(band, o.clusters, progress.sub(0.4, 1.0));
  for (Cluster& c : found) {
    for (uint32_t& i : c.indices) {
      i = band_index[i];
      r.point_class[i] = kObstacle;
    }
    r.obstacles.push_back(std::move(c));
  }
  r.timings.push_back({"clustering", sw.elapsed_ms()});
  progress.report(1.0, "done");
  return r;
}

}  // namespace furrow::cloud
