// GA-BP image-to-board mapping (Zhu et al., eq. 13-15) and its honest comparison with the
// pinhole back-projection.
#include "core/calib/learned_mapping.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include "core/calib/solver_detail.h"
#include "core/util/error.h"
#include "core/util/timing.h"

namespace furrow::calib {
namespace {

struct Sample {
  double in[2];   // normalised pixel coordinates
  double out[2];  // normalised board coordinates
  double board_mm[2];
};

// 2-H-2 network, tanh hidden layer, linear output; genes: W1 (H x 2), b1 (H), W2 (2 x H), b2 (2).
struct Net {
  int H;
  std::vector<double> g;
  explicit Net(int hidden) : H(hidden), g(static_cast<size_t>(2 * hidden + hidden + 2 * hidden + 2), 0.0) {}
  double* W1() { return g.data(); }
  double* b1() { return g.data() + 2 * H; }
  double* W2() { return g.data() + 3 * H; }
  double* b2() { return g.data() + 5 * H; }
  void forward(const double* x, double* hidden, double* y) {
    for (int j = 0; j < H; ++j) hidden[j] = std::tanh(W1()[2 * j] * x[0] + W1()[2 * j + 1] * x[1] + b1()[j]);
    for (int k = 0; k < 2; ++k) {
      y[k] = b2()[k];
      for (int j = 0; j < H; ++j) y[k] += W2()[k * H + j] * hidden[j];
    }
  }
};

struct Scale {
  double in_mid[2], in_half[2], out_mid[2], out_half[2];
};

double sse_mm2(Net& net, const std::vector<Sample>& data, const Scale& s) {
  std::vector<double> h(static_cast<size_t>(net.H));
  double sse = 0;
  for (const Sample& p : data) {
    double y[2];
    net.forward(p.in, h.data(), y);
    for (int k = 0; k < 2; ++k) {
      const double e = (y[k] - p.out[k]) * s.out_half[k];
      sse += e * e;
    }
  }
  return sse;
}

void errors_mm(Net& net, const std::vector<Sample>& data, const Scale& s, double& mean, double& worst) {
  std::vector<double> h(static_cast<size_t>(net.H));
  mean = worst = 0;
  for (const Sample& p : data) {
    double y[2];
    net.forward(p.in, h.data(), y);
    const double e = std::hypot((y[0] - p.out[0]) * s.out_half[0], (y[1] - p.out[1]) * s.out_half[1]);
    mean += e;
    worst = std::max(worst, e);
  }
  mean /= static_cast<double>(std::max<size_t>(1, data.size()));
}

// One epoch of online back-propagation (per-sample updates, fixed order).
void bp_epoch(Net& net, const std::vector<Sample>& data, double rate) {
  const int H = net.H;
  std::vector<double> h(static_cast<size_t>(H)), dh(static_cast<size_t>(H));
  for (const Sample& p : data) {
    double y[2];
    net.forward(p.in, h.data(), y);
    const double dy[2] = {y[0] - p.out[0], y[1] - p.out[1]};  // d(0.5 e^2)/dy
    for (int j = 0; j < H; ++j) {
      double back = 0;
      for (int k = 0; k < 2; ++k) back += dy[k] * net.W2()[k * H + j];
      dh[static_cast<size_t>(j)] = back * (1 - h[static_cast<size_t>(j)] * h[static_cast<size_t>(j)]);
    }
    for (int k = 0; k < 2; ++k) {
      for (int j = 0; j < H; ++j) net.W2()[k * H + j] -= rate * dy[k] * h[static_cast<size_t>(j)];
      net.b2()[k] -= rate * dy[k];
    }
    for (int j = 0; j < H; ++j) {
      net.W1()[2 * j] -= rate * dh[static_cast<size_t>(j)] * p.in[0];
      net.W1()[2 * j + 1] -= rate * dh[static_cast<size_t>(j)] * p.in[1];
      net.b1()[j] -= rate * dh[static_cast<size_t>(j)];
    }
  }
}

std::string fmt(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

}  // namespace

GaBpResult compare_learned_mapping(const board::Chessboard& board, const View& view, const camera::Intrinsics& intrinsics,
                                   const GaBpOptions& o, const Progress& progress) {
  const Stopwatch watch;
  const std::vector<cv::Point3f> object = board.object_points();
  require(view.image_points.size() == object.size() && object.size() >= 10,
          "learned mapping needs a full board view with at least 10 corners");
  require(o.hidden_nodes >= 1 && o.population >= 2 && o.generations >= 0 && o.bp_iterations >= 0,
          "learned mapping options out of range");
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  // Deterministic split.
  std::vector<size_t> order(object.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::shuffle(order.begin(), order.end(), rng);
  const size_t n_test = std::clamp<size_t>(static_cast<size_t>(std::lround(o.held_out_fraction * static_cast<double>(order.size()))),
                                           1, order.size() - 6);
  std::vector<size_t> test_idx(order.begin(), order.begin() + static_cast<long>(n_test));
  std::vector<size_t> train_idx(order.begin() + static_cast<long>(n_test), order.end());

  // Normalise inputs and outputs to [-1, 1] over the training corners.
  Scale s{};
  for (int k = 0; k < 2; ++k) {
    double lo_i = 1e300, hi_i = -1e300, lo_o = 1e300, hi_o = -1e300;
    for (size_t i : train_idx) {
      const double pin = k == 0 ? view.image_points[i].x : view.image_points[i].y;
      const double pout = 1000.0 * (k == 0 ? object[i].x : object[i].y);
      lo_i = std::min(lo_i, pin), hi_i = std::max(hi_i, pin), lo_o = std::min(lo_o, pout), hi_o = std::max(hi_o, pout);
    }
    s.in_mid[k] = 0.5 * (lo_i + hi_i), s.in_half[k] = std::max(1e-9, 0.5 * (hi_i - lo_i));
    s.out_mid[k] = 0.5 * (lo_o + hi_o), s.out_half[k] = std::max(1e-9, 0.5 * (hi_o - lo_o));
  }
  auto sample = [&](size_t i) {
    Sample p{};
    p.board_mm[0] = 1000.0 * object[i].x;
    p.board_mm[1] = 1000.0 * object[i].y;
    const double pix[2] = {view.image_points[i].x, view.image_points[i].y};
    for (int k = 0; k < 2; ++k) {
      p.in[k] = (pix[k] - s.in_mid[k]) / s.in_half[k];
      p.out[k] = (p.board_mm[k] - s.out_mid[k]) / s.out_half[k];
    }
    return p;
  };
  std::vector<Sample> train, test;
  for (size_t i : train_idx) train.push_back(sample(i));
  for (size_t i : test_idx) test.push_back(sample(i));
  GaBpResult r;
  r.train_points = static_cast<int>(train.size());
  r.test_points = static_cast<int>(test.size());

  // BP only, from a small random start.
  progress.report(0.0, "BP only");
  Net bp(o.hidden_nodes);
  for (double& w : bp.g) w = unit(rng) - 0.5;
  for (int it = 0; it < o.bp_iterations; ++it) {
    bp_epoch(bp, train, o.learning_rate);
    r.bp_sse_mm2.push_back(sse_mm2(bp, train, s));
  }
  progress.check();

  // GA over the 27 genes (eq. 13), fitness 1/SSE (eq. 14).
  progress.report(0.3, "GA search");
  const double B = o.weight_bound;
  std::vector<Net> pop(static_cast<size_t>(o.population), Net(o.hidden_nodes));
  for (Net& n : pop)
    for (double& w : n.g) w = (2 * unit(rng) - 1) * B;
  std::vector<double> sse(pop.size());
  auto evaluate = [&] {
    for (size_t i = 0; i < pop.size(); ++i) sse[i] = sse_mm2(pop[i], train, s);
  };
  evaluate();
  for (int gen = 0; gen < o.generations; ++gen) {
    const size_t best = static_cast<size_t>(std::min_element(sse.begin(), sse.end()) - sse.begin());
    r.ga_best_sse_mm2.push_back(sse[best]);
    std::vector<double> fitness(pop.size());
    for (size_t i = 0; i < pop.size(); ++i) fitness[i] = 1.0 / std::max(1e-300, sse[i]);
    const double total = std::accumulate(fitness.begin(), fitness.end(), 0.0);
    auto roulette = [&]() -> const Net& {
      double x = unit(rng) * total;
      for (size_t i = 0; i < pop.size(); ++i)
        if ((x -= fitness[i]) <= 0) return pop[i];
      return pop.back();
    };
    std::vector<Net> next;
    next.push_back(pop[best]);  // elitism: the best individual survives unchanged
    const double t_frac = static_cast<double>(gen) / std::max(1, o.generations);
    auto mutate = [&](Net& n) {
      for (double& w : n.g) {
        if (unit(rng) >= o.mutation_rate) continue;
        const double shrink = 1.0 - std::pow(unit(rng), std::pow(1.0 - t_frac, o.mutation_decay_b));
        w = unit(rng) < 0.5 ? w + (B - w) * shrink : w - (w + B) * shrink;
      }
    };
    while (next.size() < pop.size()) {
      Net c1 = roulette(), c2 = roulette();
      if (unit(rng) < o.crossover_rate) {
        const double a = unit(rng);
        for (size_t k = 0; k < c1.g.size(); ++k) {
          const double p1 = c1.g[k], p2 = c2.g[k];
          c1.g[k] = a * p1 + (1 - a) * p2;  // eq. 15
          c2.g[k] = (1 - a) * p1 + a * p2;
        }
      }
      mutate(c1);
      mutate(c2);
      next.push_back(c1);
      if (next.size() < pop.size()) next.push_back(c2);
    }
    pop = std::move(next);
    evaluate();
    if (gen % 10 == 0) progress.check();
  }
  const size_t best = static_cast<size_t>(std::min_element(sse.begin(), sse.end()) - sse.begin());

  // BP from the GA's best.
  progress.report(0.7, "GA-BP");
  Net gabp = pop[best];
  for (int it = 0; it < o.bp_iterations; ++it) {
    bp_epoch(gabp, train, o.learning_rate);
    r.gabp_sse_mm2.push_back(sse_mm2(gabp, train, s));
  }
  r.gabp_genes = gabp.g;
  errors_mm(bp, test, s, r.bp_heldout_mm, r.bp_heldout_max_mm);
  errors_mm(gabp, test, s, r.gabp_heldout_mm, r.gabp_heldout_max_mm);

  // Pinhole: pose from the training corners only, then back-project the held-out ones onto z = 0.
  std::vector<cv::Point3f> obj_train;
  std::vector<cv::Point2f> img_train, img_test;
  for (size_t i : train_idx) obj_train.push_back(object[i]), img_train.push_back(view.image_points[i]);
  for (size_t i : test_idx) img_test.push_back(view.image_points[i]);
  const detail::Pose pose = detail::fit_pose(intrinsics, obj_train, img_train);
  const cv::Matx33d R = detail::rotation_of(pose);
  const cv::Vec3d t(pose[3], pose[4], pose[5]);
  std::vector<cv::Point2f> rays;
  const cv::Matx33d K = camera_matrix_of(intrinsics);
  if (intrinsics.model == camera::Model::Fisheye)
    cv::fisheye::undistortPoints(img_test, rays, K, distortion_of(intrinsics));
  else
    cv::undistortPoints(img_test, rays, K, distortion_of(intrinsics));
  const cv::Vec3d n(R(0, 2), R(1, 2), R(2, 2));
  for (size_t k = 0; k < test_idx.size(); ++k) {
    const cv::Vec3d d(rays[k].x, rays[k].y, 1.0);
    const double depth = n.dot(t) / n.dot(d);
    const cv::Vec3d Pb = R.t() * (depth * d - t);
    const cv::Point3f& truth = object[test_idx[k]];
    const double e = 1000.0 * std::hypot(Pb[0] - truth.x, Pb[1] - truth.y);
    r.pinhole_heldout_mm += e;
    r.pinhole_heldout_max_mm = std::max(r.pinhole_heldout_max_mm, e);
  }
  r.pinhole_heldout_mm /= static_cast<double>(test_idx.size());
  r.ms = watch.elapsed_ms();
  r.summary = "held-out board error (mean/max mm) over " + std::to_string(r.test_points) + " corners: pinhole " +
              fmt(r.pinhole_heldout_mm, 3) + "/" + fmt(r.pinhole_heldout_max_mm, 3) + ", GA-BP " + fmt(r.gabp_heldout_mm, 3) + "/" +
              fmt(r.gabp_heldout_max_mm, 3) + ", BP " + fmt(r.bp_heldout_mm, 3) + "/" + fmt(r.bp_heldout_max_mm, 3);
  progress.report(1.0, "done");
  return r;
}

}  // namespace furrow::calib
