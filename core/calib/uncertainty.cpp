// Covariance, 1-sigma and observability of the reported calibration parameters, shared by the
// mono and stereo solvers. The Jacobian is taken per residual block (tangent space, no loss),
// the board poses are projected out view by view (Schur complement on the Jacobian itself, so
// the conditioning is not squared), and the reduced, column-normalised Jacobian is decomposed by
// SVD: exact null directions and parameters confounded beyond repair are reported, not inverted.
#include "core/calib/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <array>
#include <map>

#include <opencv2/core.hpp>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "core/util/error.h"

namespace furrow::calib {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A null direction that moves a parameter by more than this (unit-normalised) makes it unobservable.
constexpr double kNullShare = 1e-3;

}  // namespace

bool Uncertainty::is_unobservable(const std::string& name) const {
  return std::find(unobservable.begin(), unobservable.end(), name) != unobservable.end();
}

double Uncertainty::sigma_of(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return sigma[i];
  return kNaN;
}

Uncertainty estimate_uncertainty(ceres::Problem& problem, const std::vector<ReportedBlock>& reported,
                                 const std::vector<double*>& eliminated, const UncertaintyOptions& options) {
  Uncertainty out;
  // Column layout of the reported parameters and the index of each eliminated block.
  std::map<const double*, int> column_of;
  std::map<const double*, int> eliminated_index;
  int g = 0;
  for (const ReportedBlock& b : reported) {
    require(problem.HasParameterBlock(b.values) && !problem.IsParameterBlockConstant(b.values),
            "internal: a reported calibration parameter block is not free in the problem");
    const int size = problem.ParameterBlockTangentSize(b.values);
    require(static_cast<int>(b.names.size()) == size, "internal: parameter names do not match the block size");
    require(b.effect_per_unit.empty() || b.effect_per_unit.size() == b.names.size(),
            "internal: pixel effects do not match the block size");
    column_of[b.values] = g;
    g += size;
    out.names.insert(out.names.end(), b.names.begin(), b.names.end());
  }
  int q = 0;  // largest tangent size of an eliminated block
  int eliminated_parameters = 0;
  for (size_t i = 0; i < eliminated.size(); ++i) {
    require(problem.HasParameterBlock(eliminated[i]) && !problem.IsParameterBlockConstant(eliminated[i]),
            "internal: an eliminated calibration parameter block is not free in the problem");
    eliminated_index[eliminated[i]] = static_cast<int>(i);
    const int size = problem.ParameterBlockTangentSize(eliminated[i]);
    q = std::max(q, size);
    eliminated_parameters += size;
  }
  std::vector<double*> all_blocks;
  problem.GetParameterBlocks(&all_blocks);
  for (double* b : all_blocks)
    require(problem.IsParameterBlockConstant(b) || column_of.count(b) || eliminated_index.count(b),
            "internal: a free calibration parameter block is neither reported nor eliminated");
  out.free_parameter_count = g + eliminated_parameters;
  std::vector<double> effect_per_unit;
  for (const ReportedBlock& b : reported)
    for (size_t i = 0; i < b.names.size(); ++i) effect_per_unit.push_back(b.effect_per_unit.empty() ? 0.0 : b.effect_per_unit[i]);
  out.sigma.assign(static_cast<size_t>(g), kNaN);
  out.sigma_inflation.assign(static_cast<size_t>(g), kNaN);
  out.covariance = Eigen::MatrixXd::Constant(g, g, kNaN);
  if (g == 0) return out;

  // Weighted Jacobian rows: A = sqrt(w) J (reported columns), P = sqrt(w) J (the eliminated
  // block of the row), e = sqrt(w) r, w = rho'(|r|^2) of the block's loss (1 without one).
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  const int m = problem.NumResiduals();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, g);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(m, std::max(1, q));
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  std::vector<int> row_group(static_cast<size_t>(m), -1);
  std::vector<int> block_start;
  bool robust = false;
  int row = 0;
  for (const ceres::ResidualBlockId id : ids) {
    std::vector<double*> params;
    problem.GetParameterBlocksForResidualBlock(id, &params);
    const int k = problem.GetCostFunctionForResidualBlock(id)->num_residuals();
    std::vector<std::vector<double>> jac(params.size());
    std::vector<double*> jac_ptr(params.size(), nullptr);
    int group = -1;
    for (size_t p = 0; p < params.size(); ++p) {
      if (problem.IsParameterBlockConstant(params[p])) continue;
      jac[p].assign(static_cast<size_t>(k * problem.ParameterBlockTangentSize(params[p])), 0.0);
      jac_ptr[p] = jac[p].data();
      if (const auto it = eliminated_index.find(params[p]); it != eliminated_index.end()) {
        require(group < 0, "internal: a residual touches two eliminated parameter blocks");
        group = it->second;
      }
    }
    std::vector<double> r(static_cast<size_t>(k));
    double cost = 0;
    if (!problem.EvaluateResidualBlock(id, /*apply_loss_function=*/false, &cost, r.data(), jac_ptr.data())) return out;
    double s2 = 0;
    for (double v : r) s2 += v * v;
    double weight = 1;
    if (const ceres::LossFunction* loss = problem.GetLossFunctionForResidualBlock(id)) {
      robust = true;
      double rho[3];
      loss->Evaluate(s2, rho);
      weight = rho[1];
    }
    const double sw = std::sqrt(std::max(0.0, weight));
    block_start.push_back(row);
    for (int i = 0; i < k; ++i, ++row) {
      e(row) = sw * r[static_cast<size_t>(i)];
      row_group[static_cast<size_t>(row)] = group;
      for (size_t p = 0; p < params.size(); ++p) {
        if (!jac_ptr[p]) continue;
        const int size = problem.ParameterBlockTangentSize(params[p]);
        const double* jrow = jac_ptr[p] + i * size;
        if (const auto it = column_of.find(params[p]); it != column_of.end())
          for (int c = 0; c < size; ++c) A(row, it->second + c) = sw * jrow[c];
        else
          for (int c = 0; c < size; ++c) P(row, c) = sw * jrow[c];
      }
      if (!std::isfinite(e(row)) || !A.row(row).allFinite() || !P.row(row).allFinite()) return out;
    }
  }
  block_start.push_back(row);
  out.residual_count = m;

  // Project each view's pose columns out of its rows: A_g - P (P^T P)^-1 P^T A_g. The reduced
  // A^T A is the Schur complement, i.e. the information of the reported parameters with the
  // poses unknown; the projected rows also give the sandwich's per-residual scores.
  Eigen::VectorXd leverage = Eigen::VectorXd::Zero(m);  // diagonal of the hat matrix, for the sandwich
  std::vector<std::vector<int>> rows_of(eliminated.size());
  for (int i = 0; i < m; ++i)
    if (row_group[static_cast<size_t>(i)] >= 0) rows_of[static_cast<size_t>(row_group[static_cast<size_t>(i)])].push_back(i);
  for (size_t v = 0; v < eliminated.size(); ++v) {
    const std::vector<int>& rows = rows_of[v];
    if (rows.empty()) continue;
    const int size = problem.ParameterBlockTangentSize(eliminated[v]);
    Eigen::MatrixXd Pv(static_cast<int>(rows.size()), size), Av(static_cast<int>(rows.size()), g);
    for (size_t i = 0; i < rows.size(); ++i) {
      Pv.row(static_cast<int>(i)) = P.row(rows[i]).head(size);
      Av.row(static_cast<int>(i)) = A.row(rows[i]);
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Pv);
    const Eigen::MatrixXd reduced = Av - Pv * qr.solve(Av);
    // Hat-matrix diagonal of the pose columns: squared row norms of an orthonormal basis of Pv.
    const Eigen::MatrixXd Q = (qr.householderQ() * Eigen::MatrixXd::Identity(Pv.rows(), Pv.cols())).leftCols(qr.rank());
    for (size_t i = 0; i < rows.size(); ++i) {
      A.row(rows[i]) = reduced.row(static_cast<int>(i));
      leverage(rows[i]) = Q.row(static_cast<int>(i)).squaredNorm();
    }
  }

  // Normalise the columns so the singular values compare parameters of different units.
  Eigen::VectorXd scale(g);
  for (int j = 0; j < g; ++j) {
    const double n = A.col(j).norm();
    scale(j) = n > 0 ? n : 1.0;  // a column of zeros: the parameter has no effect, a null direction
    A.col(j) /= scale(j);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const Eigen::MatrixXd& V = svd.matrixV();
  const double s_max = s.size() > 0 ? s(0) : 0;
  Eigen::MatrixXd Cn = Eigen::MatrixXd::Zero(g, g);  // pseudo-inverse of A^T A (observable part)
  Eigen::VectorXd null_share = Eigen::VectorXd::Zero(g);
  for (int k = 0; k < s.size(); ++k) {
    if (s(k) > options.rank_tolerance * s_max)
      Cn += V.col(k) * V.col(k).transpose() / (s(k) * s(k));
    else
      null_share += V.col(k).cwiseAbs2();
  }

  // Degrees of freedom with the rank actually determined (a null direction fits nothing).
  int rank = 0;
  for (int k = 0; k < s.size(); ++k) rank += s(k) > options.rank_tolerance * s_max ? 1 : 0;
  const int dof_used = m - rank - eliminated_parameters;
  if (dof_used <= 0) return out;
  const double ssr = e.squaredNorm();
  out.residual_variance_px2 = ssr / dof_used;
  Eigen::MatrixXd cov_n;
  if (!robust) {
    out.method = "least squares: s^2 (J^T J)^-1, s^2 = SSR / (2N - p), poses marginalised";
    cov_n = out.residual_variance_px2 * Cn;
  } else {
    out.method = "robust loss: sandwich H^-1 M H^-1, H from the IRLS-weighted Jacobian, M from the weighted residuals";
    // Residuals shrink by their leverage h (fitted points pull the fit towards them), so each
    // block's weighted residual is divided by sqrt(1 - mean h) (the "HC2" correction; on
    // average this is the m / (m - p) of the plain estimate).
    for (int i = 0; i < m; ++i) leverage(i) += A.row(i) * Cn * A.row(i).transpose();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(g, g);
    for (size_t b = 0; b + 1 < block_start.size(); ++b) {
      const int r0 = block_start[b], k = block_start[b + 1] - r0;
      const double h = std::clamp(leverage.segment(r0, k).mean(), 0.0, 0.99);
      const Eigen::VectorXd u = A.middleRows(r0, k).transpose() * e.segment(r0, k) / std::sqrt(1 - h);
      M.noalias() += u * u.transpose();
    }
    cov_n = Cn * M * Cn;
  }
  out.covariance = scale.cwiseInverse().asDiagonal() * cov_n * scale.cwiseInverse().asDiagonal();
  for (int j = 0; j < g; ++j) {
    const bool in_null = std::sqrt(null_share(j)) > kNullShare;
    const double inflation = in_null ? std::numeric_limits<double>::infinity() : std::sqrt(Cn(j, j));
    out.sigma_inflation[static_cast<size_t>(j)] = inflation;
    if (in_null) {
      out.covariance.row(j).setConstant(kNaN);
      out.covariance.col(j).setConstant(kNaN);
    }
  }
  for (int j = 0; j < g; ++j) {
    const double var = out.covariance(j, j);
    // A parameter confounded beyond repair keeps its (huge, honest) sigma; only null directions are NaN.
    out.sigma[static_cast<size_t>(j)] = std::isfinite(var) && var >= 0 ? std::sqrt(var) : kNaN;
    const double effect = out.sigma[static_cast<size_t>(j)] * effect_per_unit[static_cast<size_t>(j)];
    if (!std::isfinite(out.sigma[static_cast<size_t>(j)]) || !(out.sigma_inflation[static_cast<size_t>(j)] <= options.max_sigma_inflation) ||
        effect > options.max_corner_effect)
      out.unobservable.push_back(out.names[static_cast<size_t>(j)]);
  }
  out.computed = true;
  return out;
}

std::vector<double> corner_effect(const camera::Intrinsics& in, bool estimate_k3) {
  const double intr[4] = {in.fx, in.fy, in.cx, in.cy};
  std::vector<int> free_index;
  for (int i = 0; i < 5; ++i)
    if (in.model == camera::Model::Pinhole ? (i < 4 || estimate_k3) : i < 4) free_index.push_back(i);
  std::vector<double> effect(4 + free_index.size(), 0.0);
  for (const cv::Point2d corner : {cv::Point2d(0, 0), cv::Point2d(in.width - 1, 0), cv::Point2d(0, in.height - 1),
                                   cv::Point2d(in.width - 1, in.height - 1)}) {
    // The corner's ray without distortion: a scale, not an exact back-projection (which a badly
    // determined distortion could not provide).
    const double ray[3] = {(corner.x - in.cx) / in.fx, (corner.y - in.cy) / in.fy, 1.0};
    auto pixel_with = [&](const double* intrinsics, const double* dist) {
      double px[2];
      camera::project_point(in.model, intrinsics, dist, ray, px);
      return cv::Point2d(px[0], px[1]);
    };
    const cv::Point2d base = pixel_with(intr, in.dist.data());
    for (int j = 0; j < 4; ++j) {  // the projection is linear in fx fy cx cy
      double changed[4] = {intr[0], intr[1], intr[2], intr[3]};
      changed[j] += 1.0;
      effect[static_cast<size_t>(j)] = std::max(effect[static_cast<size_t>(j)], cv::norm(pixel_with(changed, in.dist.data()) - base));
    }
    for (size_t f = 0; f < free_index.size(); ++f) {  // central difference (pinhole: linear in each coefficient)
      const double h = 1e-4;
      std::array<double, 5> up = in.dist, down = in.dist;
      up[static_cast<size_t>(free_index[f])] += h;
      down[static_cast<size_t>(free_index[f])] -= h;
      const double d = cv::norm(pixel_with(intr, up.data()) - pixel_with(intr, down.data())) / (2 * h);
      effect[4 + f] = std::max(effect[4 + f], d);
    }
  }
  const double diagonal = std::hypot(in.width, in.height);
  for (double& v : effect) v /= diagonal;
  return effect;
}

std::string unobservable_warning(const std::vector<std::string>& names) {
  if (names.empty()) return {};
  std::string list;
  bool focal = false, centre = false, distortion = false, extrinsic = false;
  for (const std::string& n : names) {
    list += (list.empty() ? "" : ", ") + n;
    const std::string base = n.substr(n.rfind(' ') == std::string::npos ? 0 : n.rfind(' ') + 1);
    if (base == "fx" || base == "fy") focal = true;
    else if (base == "cx" || base == "cy") centre = true;
    else if (base[0] == 'k' || base[0] == 'p') distortion = true;
    else extrinsic = true;
  }
  std::string advice;
  if (focal) advice += "; tilt the board 30-45 deg about both axes and vary its distance (focal length trades off against distance)";
  if (centre) advice += "; add views tilted about both image axes";
  if (distortion && !focal)
    advice += "; put the board into the image corners and along the edges, or estimate fewer distortion terms (k3 off)";
  if (extrinsic) advice += "; add pairs at several distances and positions seen by both cameras";
  return "not observable from these views: " + list +
         " (inseparable from other parameters, or pinned only where the board was: sigma NaN or too large to use)" + advice;
}

}  // namespace furrow::calib
