// Targetless refinement: the edge score, its coarse-to-fine maximisation and the drift verdict.
// An extrinsic is searched as a 6-vector d applied to the given one: camera_from_lidar(d) =
// [exp(d_rot) R | t + d_t], so d_t is the shift of the LiDAR origin in the camera frame.
#include "core/calib/lidar_refine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "core/cloud/projection.h"
#include "core/util/error.h"

namespace furrow::calib {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct FrameData {
  std::vector<float> xyz;             // edge points, interleaved
  std::vector<float> weight;
  std::vector<cv::Mat> maps;          // per edge scale: exp(-distance to an edge / scale), CV_32F
  double weight_in_view = 0;          // at the given extrinsic
  LidarRefineFrameReport report;
};

camera::Pose apply(const camera::Pose& given, const Vec6& d) {
  const Eigen::Vector3d r = d.head<3>();
  const double angle = r.norm();
  const Eigen::Matrix3d rot = angle < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
  return {rot * given.rotation, given.translation + d.tail<3>()};
}

float sample(const cv::Mat& m, float u, float v) {
  if (!(u >= 0 && v >= 0 && u <= static_cast<float>(m.cols - 1) && v <= static_cast<float>(m.rows - 1))) return 0;
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const float fx = u - static_cast<float>(x0), fy = v - static_cast<float>(y0);
  const float* r0 = m.ptr<float>(y0);
  const float* r1 = m.ptr<float>(y1);
  return (r0[x0] * (1 - fx) + r0[x1] * fx) * (1 - fy) + (r1[x0] * (1 - fx) + r1[x1] * fx) * fy;
}

class Scorer {
 public:
  Scorer(const camera::Intrinsics& k, const camera::Pose& given, std::vector<FrameData>& frames, const LidarRefineOptions& o,
         const Progress& progress)
      : k_(k), given_(given), frames_(frames), o_(o), progress_(progress) {
    projection_.threads = 1;  // a few thousand points: threads cost more than they save
  }

  // Sum over frames of the weighted edge attraction, over the weight in view at the given extrinsic.
  double frame_score(FrameData& f, const camera::Pose& pose, size_t level) {
    const size_t n = f.weight.size();
    if (n == 0 || f.weight_in_view <= 0) return 0;
    uv_.resize(2 * n);
    valid_.resize(n);
    cloud::project_points(f.xyz.data(), n, k_, pose, uv_.data(), valid_.data(), projection_);
    const cv::Mat& map = f.maps[level];
    double s = 0;
    for (size_t i = 0; i < n; ++i)
      if (valid_[i]) s += f.weight[i] * sample(map, uv_[2 * i], uv_[2 * i + 1]);
    return s;
  }

  double operator()(const Vec6& d, size_t level) {
    if (++evaluations_ % 64 == 0) progress_.check();
    const camera::Pose pose = apply(given_, d);
    double s = 0, w = 0;
    for (FrameData& f : frames_) {
      s += frame_score(f, pose, level);
      w += f.weight_in_view;
    }
    return w > 0 ? s / w : 0;
  }

  bool inside(const Vec6& d) const {
    return d.head<3>().norm() <= o_.search_rotation_deg * kDeg && d.tail<3>().norm() <= o_.search_translation_m;
  }
  bool budget_left() const { return evaluations_ < o_.max_evaluations; }
  int evaluations() const { return evaluations_; }

 private:
  const camera::Intrinsics& k_;
  camera::Pose given_;
  std::vector<FrameData>& frames_;
  const LidarRefineOptions& o_;
  const Progress& progress_;
  cloud::ProjectionOptions projection_;
  std::vector<float> uv_;
  std::vector<uint8_t> valid_;
  int evaluations_ = 0;
};

// Search directions: +-1 on each axis, and every rotation axis paired with every translation
// axis (+-1, +-1), because a tilt and a shift of the LiDAR trade off against each other (for
// objects at depth z, pitch by a and a vertical shift by a z look alike): a valley along the
// diagonal that axis moves alone would stall in.
std::vector<Vec6> search_directions() {
  std::vector<Vec6> dirs;
  for (int axis = 0; axis < 6; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Vec6 d = Vec6::Zero();
      d(axis) = sign;
      dirs.push_back(d);
    }
  for (int r = 0; r < 3; ++r)
    for (int t = 3; t < 6; ++t)
      for (double sr : {-1.0, 1.0})
        for (double st : {-1.0, 1.0}) {
          Vec6 d = Vec6::Zero();
          d(r) = sr;
          d(t) = st;
          dirs.push_back(d);
        }
  return dirs;
}

// Compass search: try a step along each direction, move to the best improvement, halve the
// steps when none improves, stop at a quarter of the first steps.
Vec6 pattern_search(Scorer& f, Vec6 x, size_t level, double rot_step_rad, double trans_step_m) {
  const std::vector<Vec6> directions = search_directions();
  double best = f(x, level);
  const double min_rot = rot_step_rad / 4;
  while (rot_step_rad >= min_rot && f.budget_left()) {
    Vec6 candidate = x;
    bool improved = false;
    for (const Vec6& dir : directions) {
      Vec6 y = x;
      y.head<3>() += dir.head<3>() * rot_step_rad;
      y.tail<3>() += dir.tail<3>() * trans_step_m;
      if (!f.inside(y)) continue;
      const double s = f(y, level);
      if (s > best + 1e-12) {
        best = s;
        candidate = y;
        improved = true;
      }
    }
    if (improved) {
      x = candidate;
    } else {
      rot_step_rad /= 2;
      trans_step_m /= 2;
    }
  }
  return x;
}

// Nelder-Mead maximisation around x in units of size_scale x (0.1 deg, 5 mm), after each
// pattern search: the simplex follows curved valleys that fixed directions cut across.
Vec6 nelder_mead(Scorer& f, const Vec6& x0, size_t level, double size_scale, int max_iterations) {
  Vec6 unit;
  unit << 0.1 * kDeg, 0.1 * kDeg, 0.1 * kDeg, 0.005, 0.005, 0.005;
  unit *= size_scale;
  auto value = [&](const Vec6& z) {
    const Vec6 d = x0 + z.cwiseProduct(unit);
    return f.inside(d) ? -f(d, level) : std::numeric_limits<double>::infinity();
  };
  std::array<Vec6, 7> p;
  std::array<double, 7> v;
  for (int i = 0; i < 7; ++i) {
    p[i] = Vec6::Zero();
    if (i > 0) p[i](i - 1) = 1.0;
    v[i] = value(p[i]);
  }
  for (int it = 0; it < max_iterations && f.budget_left(); ++it) {
    std::array<int, 7> order{0, 1, 2, 3, 4, 5, 6};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
    const int best = order[0], worst = order[6], second = order[5];
    double size = 0;
    for (int i = 0; i < 7; ++i) size = std::max(size, (p[i] - p[best]).cwiseAbs().maxCoeff());
    if (size * size_scale < 0.02) break;  // 0.002 deg, 0.1 mm
    Vec6 centroid = Vec6::Zero();
    for (int i = 0; i < 7; ++i)
      if (i != worst) centroid += p[i] / 6.0;
    const Vec6 xr = centroid + (centroid - p[worst]);
    const double vr = value(xr);
    if (vr < v[best]) {
      const Vec6 xe = centroid + 2.0 * (centroid - p[worst]);
      const double ve = value(xe);
      if (ve < vr) {
        p[worst] = xe;
        v[worst] = ve;
      } else {
        p[worst] = xr;
        v[worst] = vr;
      }
    } else if (vr < v[second]) {
      p[worst] = xr;
      v[worst] = vr;
    } else {
      const Vec6 xc = centroid + 0.5 * (p[worst] - centroid);
      const double vc = value(xc);
      if (vc < v[worst]) {
        p[worst] = xc;
        v[worst] = vc;
      } else {
        for (int i = 0; i < 7; ++i)
          if (i != best) {
            p[i] = p[best] + 0.5 * (p[i] - p[best]);
            v[i] = value(p[i]);
          }
      }
    }
  }
  const int best = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
  return x0 + p[best].cwiseProduct(unit);
}

struct Neighbourhood {
  double fraction_lower = 0;
  double mean_score = 0;
};

// Levinson & Thrun's F_c: the share of the 728 neighbours (0, +-step on every axis) scoring lower.
Neighbourhood neighbourhood(Scorer& f, const Vec6& x, size_t level, double rot_step_rad, double trans_step_m) {
  const double centre = f(x, level);
  int lower = 0, count = 0;
  double sum = 0;
  for (int code = 0; code < 729; ++code) {
    if (code == 364) continue;  // all zero: the centre itself
    Vec6 y = x;
    int c = code;
    for (int axis = 0; axis < 6; ++axis, c /= 3) y(axis) += (c % 3 - 1) * (axis < 3 ? rot_step_rad : trans_step_m);
    const double s = f(y, level);
    sum += s;
    lower += s < centre;
    ++count;
  }
  return {static_cast<double>(lower) / count, sum / count};
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

void LidarRefineOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  require(positive(search_rotation_deg) && search_rotation_deg <= 30, "refinement search rotation must lie in (0, 30] degrees");
  require(positive(search_translation_m) && search_translation_m <= 1, "refinement search translation must lie in (0, 1] m");
  require(positive(min_range_jump_m) && positive(max_range_jump_m) && min_range_jump_m <= max_range_jump_m,
          "LiDAR edge range jumps must satisfy 0 < min <= max");
  require(std::isfinite(image_blur_sigma_px) && image_blur_sigma_px >= 0 && image_blur_sigma_px <= 20, "image blur must lie in [0, 20] px");
  require(std::isfinite(canny_low) && std::isfinite(canny_high) && canny_low > 0 && canny_low <= canny_high,
          "Canny thresholds must satisfy 0 < low <= high");
  require(!edge_scales_px.empty() && edge_scales_px.size() <= 8, "give 1..8 edge scales");
  for (size_t i = 0; i < edge_scales_px.size(); ++i)
    require(positive(edge_scales_px[i]) && edge_scales_px[i] <= 500 && (i == 0 || edge_scales_px[i] < edge_scales_px[i - 1]),
            "edge scales must be positive, at most 500 px and decreasing (coarse to fine)");
  require(positive(first_rotation_step_deg) && positive(first_translation_step_m), "first search steps must be positive");
  require(positive(drift_step_deg) && positive(drift_step_m), "drift-check steps must be positive");
  require(still_right_fraction > 0 && still_right_fraction <= 1, "still-right fraction must lie in (0, 1]");
  require(positive(still_right_rotation_deg) && positive(still_right_translation_m), "still-right tolerances must be positive");
  require(min_edge_points >= 1, "minimum edge points must be at least 1");
  require(std::isfinite(min_peak_contrast) && min_peak_contrast >= 0 && min_peak_contrast < 1, "peak contrast must lie in [0, 1)");
  require(max_evaluations >= 100, "allow at least 100 score evaluations");
}

std::string to_string(RefineVerdict v) {
  switch (v) {
    case RefineVerdict::StillRight: return "still_right";
    case RefineVerdict::Drifted: return "drifted";
    case RefineVerdict::Insufficient: return "insufficient";
  }
  return "insufficient";
}

LidarRefineResult refine_camera_lidar(const camera::Intrinsics& k, const camera::Pose& given, const std::vector<LidarRefineFrame>& frames,
                                      const LidarRefineOptions& o, const Progress& progress) {
  o.validate();
  require(!frames.empty(), "targetless refinement needs at least one image and cloud");
  require(k.width > 0 && k.height > 0 && std::isfinite(k.fx) && k.fx > 0 && std::isfinite(k.fy) && k.fy > 0,
          "the intrinsics have no valid image size or focal length");
  require(given.rotation.allFinite() && given.translation.allFinite(), "the given camera_from_lidar has NaN or infinite entries");
  LidarRefineResult result;
  result.given_camera_from_lidar = given;
  result.refined_camera_from_lidar = given;

  std::vector<FrameData> data(frames.size());
  int edges_in_view = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    progress.check();
    progress.report(0.1 * static_cast<double>(i) / static_cast<double>(frames.size()), "edges of " + frames[i].name);
    const LidarRefineFrame& fr = frames[i];
    FrameData& d = data[i];
    d.report.name = fr.name;
    require(!fr.image.empty(), fr.name + ": the image is empty");
    require(fr.image.cols == k.width && fr.image.rows == k.height,
            fr.name + ": the image is " + std::to_string(fr.image.cols) + "x" + std::to_string(fr.image.rows) +
                " but the intrinsics are for " + std::to_string(k.width) + "x" + std::to_string(k.height) +
                ": wrong camera, or a resized image?");
    size_t bad = 0;
    for (const cloud::LidarPoint& p : fr.cloud.points) bad += !(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    require(bad == 0, fr.name + ": the cloud has " + std::to_string(bad) +
                          " points with NaN or infinite coordinates: drop them first (furrow cloud convert --skip-nan)");
    const cloud::ProjectionResult all = cloud::project_cloud(fr.cloud, k, given);
    require(!all.points.empty(), fr.name + ": none of the cloud's " + std::to_string(fr.cloud.size()) +
                                     " points falls in the image at the given camera_from_lidar: wrong extrinsic (inverted? "
                                     "another LiDAR frame?) or the image and cloud are not a pair");

    const std::vector<LidarEdgePoint> edges = lidar_edge_points(fr.cloud, o);
    d.report.lidar_edge_points = static_cast<int>(edges.size());
    for (const LidarEdgePoint& e : edges) {
      d.xyz.insert(d.xyz.end(), {e.x, e.y, e.z});
      d.weight.push_back(e.weight);
    }
    const cv::Mat canny = image_edges(fr.image, o);
    d.report.image_edge_fraction = static_cast<double>(cv::countNonZero(canny)) / static_cast<double>(canny.total());
    cv::Mat inverted = canny == 0, distance;
    cv::distanceTransform(inverted, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    for (double scale : o.edge_scales_px) {
      cv::Mat m;
      cv::exp(distance * (-1.0 / scale), m);
      if (d.report.image_edge_fraction == 0) m.setTo(0);  // no edge at all: distanceTransform leaves a huge constant
      d.maps.push_back(m);
    }
    if (!edges.empty()) {
      std::vector<float> uv(2 * edges.size());
      std::vector<uint8_t> valid(edges.size());
      cloud::project_points(d.xyz.data(), edges.size(), k, given, uv.data(), valid.data());
      for (size_t j = 0; j < edges.size(); ++j)
        if (valid[j] && uv[2 * j] >= 0 && uv[2 * j + 1] >= 0 && uv[2 * j] <= k.width - 1 && uv[2 * j + 1] <= k.height - 1) {
          d.weight_in_view += d.weight[j];
          ++d.report.edge_points_in_view;
        }
    }
    edges_in_view += d.report.edge_points_in_view;
  }

  Scorer score(k, given, data, o, progress);
  const size_t finest = o.edge_scales_px.size() - 1;
  auto per_frame = [&](const camera::Pose& pose, bool refined) {
    for (FrameData& d : data) {
      const double s = d.weight_in_view > 0 ? score.frame_score(d, pose, finest) / d.weight_in_view : 0;
      (refined ? d.report.score_refined : d.report.score_given) = s;
    }
  };
  auto finish = [&]() {
    for (FrameData& d : data) result.frames.push_back(d.report);
    result.evaluations = score.evaluations();
    progress.report(1, "done");
    return result;
  };
  result.score_given = score(Vec6::Zero(), finest);
  per_frame(given, false);
  if (edges_in_view < o.min_edge_points) {
    result.score_refined = result.score_given;
    per_frame(given, true);
    result.verdict = RefineVerdict::Insufficient;
    result.reason = "only " + std::to_string(edges_in_view) + " LiDAR edge points (range jumps of " + fixed(o.min_range_jump_m, 2) +
                    " m or more) fall in the image" + (frames.size() > 1 ? " over " + std::to_string(frames.size()) + " frames" : "") +
                    ", " + std::to_string(o.min_edge_points) +
                    " needed: the scene lacks structure; record where posts, trunks, boxes or wall ends stand at several distances";
    return finish();
  }

  // Coarse to fine: each scale's search starts where the coarser one ended.
  Vec6 x = Vec6::Zero();
  const double coarsest = o.edge_scales_px.front();
  for (size_t level = 0; level < o.edge_scales_px.size(); ++level) {
    progress.report(0.1 + 0.65 * static_cast<double>(level) / static_cast<double>(o.edge_scales_px.size()),
                    "searching at edge scale " + fixed(o.edge_scales_px[level], 1) + " px");
    const double f = o.edge_scales_px[level] / coarsest;
    x = pattern_search(score, x, level, o.first_rotation_step_deg * kDeg * f, o.first_translation_step_m * f);
    x = nelder_mead(score, x, level, f, 400);
  }
  progress.report(0.75, "polishing");
  x = nelder_mead(score, x, finest, 0.5, 400);  // a restart: a fresh simplex leaves a premature collapse
  const camera::Pose refined = apply(given, x);
  result.refined_camera_from_lidar = refined;
  result.score_refined = score(x, finest);
  result.rotation_change_deg = given.rotation_angle_deg_to(refined);
  result.translation_change_m = x.tail<3>().norm();
  result.reached_search_limit =
      x.head<3>().norm() >= 0.95 * o.search_rotation_deg * kDeg || x.tail<3>().norm() >= 0.95 * o.search_translation_m;
  per_frame(refined, true);

  progress.report(0.8, "drift check");
  const Neighbourhood at_given = neighbourhood(score, Vec6::Zero(), finest, o.drift_step_deg * kDeg, o.drift_step_m);
  progress.report(0.9, "drift check at the refined extrinsic");
  const Neighbourhood at_refined = neighbourhood(score, x, finest, o.drift_step_deg * kDeg, o.drift_step_m);
  result.fraction_lower_given = at_given.fraction_lower;
  result.fraction_lower_refined = at_refined.fraction_lower;
  result.peak_contrast = result.score_refined > 0 ? 1 - at_refined.mean_score / result.score_refined : 0;

  const std::string moved = fixed(result.rotation_change_deg, 2) + " deg and " + fixed(result.translation_change_m * 100, 1) + " cm";
  const std::string share = fixed(100 * result.fraction_lower_given, 1) + "% of the 728 neighbours (+-" + fixed(o.drift_step_deg, 2) +
                            " deg, +-" + fixed(o.drift_step_m * 100, 1) + " cm) score lower at the given extrinsic";
  if (result.peak_contrast < o.min_peak_contrast) {
    result.verdict = RefineVerdict::Insufficient;
    result.reason = "the edge score has no clear peak (contrast " + fixed(result.peak_contrast, 3) + ", " + fixed(o.min_peak_contrast, 3) +
                    " needed): the edges in view do not pin the extrinsic down; record a scene with more structure";
    result.refined_camera_from_lidar = given;
    result.score_refined = result.score_given;
    result.rotation_change_deg = result.translation_change_m = 0;
    per_frame(given, true);
  } else if (result.reached_search_limit) {
    result.verdict = RefineVerdict::Drifted;
    result.reason = "the best match lies at the search limit (" + fixed(o.search_rotation_deg, 1) + " deg, " +
                    fixed(o.search_translation_m * 100, 0) + " cm), moved by " + moved +
                    ": the extrinsic is off by more than the refinement covers; recalibrate with a board";
  } else if (result.fraction_lower_given >= o.still_right_fraction && result.rotation_change_deg <= o.still_right_rotation_deg &&
             result.translation_change_m <= o.still_right_translation_m) {
    result.verdict = RefineVerdict::StillRight;
    result.reason = share + " and refinement moves it only " + moved;
  } else {
    result.verdict = RefineVerdict::Drifted;
    result.reason = share + " (still right needs " + fixed(100 * o.still_right_fraction, 0) + "%); refinement moves it by " + moved +
                    " and raises the score from " + fixed(result.score_given, 3) + " to " + fixed(result.score_refined, 3);
  }
  return finish();
}

}  // namespace furrow::calib
