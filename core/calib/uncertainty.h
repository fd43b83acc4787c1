// The one uncertainty policy of the mono and stereo solvers: the covariance of the reported
// parameters (intrinsics, right_from_left) of a solved Ceres problem with the per-view board
// poses eliminated, 1-sigma values, and the list of parameters the data cannot determine.
// See docs/calibration.md, "Uncertainty".
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "core/camera/camera_model.h"

namespace furrow::calib {

struct UncertaintyOptions {
  // Singular values of the column-normalised reduced Jacobian below this fraction of the largest
  // are treated as exact rank deficiency (a symmetry of the problem, e.g. focal length against
  // board distance when every board is fronto-parallel). Round-off gives ~1e-15 there.
  double rank_tolerance = 1e-9;
  // A parameter whose sigma is inflated more than this by its correlation with the others
  // (sqrt of the variance inflation factor) is reported unobservable although the problem has
  // full rank: the data cannot tell it from a combination of the other parameters.
  double max_sigma_inflation = 1000;
  // A parameter whose 1-sigma alone moves the worst image corner by more than this fraction of
  // the image diagonal (ReportedBlock::effect_per_unit) is reported unobservable: the views pin
  // it only where they have corners (e.g. k3 from boards in the image centre only). 0.04 is
  // 32 px on 640x480; OpenCV's left samples reach 0.019 (k3), boards in the centre 0.08-0.24.
  double max_corner_effect = 0.04;
};

// One parameter block whose uncertainty is reported; `names` has one entry per coordinate of
// the block's tangent space (a SubsetManifold drops the fixed coordinates).
struct ReportedBlock {
  double* values = nullptr;
  std::vector<std::string> names;
  // Optional, one per name: how far the worst image corner moves per unit change of the
  // coordinate, in image diagonals (see corner_effect); empty = no such test (extrinsics).
  std::vector<double> effect_per_unit;
};

struct Uncertainty {
  bool computed = false;            // false: the Jacobian could not be evaluated at the solution
  std::string method;               // how the covariance was formed (shown in reports)
  std::vector<std::string> names;   // the reported parameters, in block order
  Eigen::MatrixXd covariance;       // rows and columns of unobservable parameters are NaN
  std::vector<double> sigma;        // 1-sigma per reported parameter, NaN when unobservable
  std::vector<double> sigma_inflation;    // sqrt(VIF) per parameter (1 = uncorrelated), +inf in a null direction
  std::vector<std::string> unobservable;  // names of the parameters the data do not determine
  double residual_variance_px2 = 0;       // s^2 per residual coordinate
  int residual_count = 0;                 // scalar residuals
  int free_parameter_count = 0;           // reported + eliminated (poses)

  bool is_unobservable(const std::string& name) const;
  double sigma_of(const std::string& name) const;  // NaN when unknown or unobservable
};

// Covariance of `reported` at the current parameter values of a solved problem. `eliminated`
// are the nuisance blocks (board poses): each residual block may touch at most one of them.
// Every non-constant parameter block of the problem must be in one of the two lists.
//   No loss function:  C = s^2 (J^T J)^-1, s^2 = SSR / (m - p), p = determined rank + eliminated.
//   Robust loss:       C = H^-1 M H^-1 (sandwich), H = J^T W J with the IRLS weights
//                      W = rho'(|r|^2), M = m/(m-p) * sum_b J_b^T (w_b r_b)(w_b r_b)^T J_b.
// Both use the marginal (Schur complement) over the eliminated blocks.
Uncertainty estimate_uncertainty(ceres::Problem& problem, const std::vector<ReportedBlock>& reported,
                                 const std::vector<double*>& eliminated, const UncertaintyOptions& options = {});

// Image-corner movement per unit change of fx fy cx cy and the free distortion coefficients
// (tangent order of the distortion block), the worst of the four corners, in image diagonals:
// the scale of UncertaintyOptions::max_corner_effect. Needs the image size in `intrinsics`.
std::vector<double> corner_effect(const camera::Intrinsics& intrinsics, bool estimate_k3);

// A warning a technician can act on for the unobservable parameters (empty when there are none).
std::string unobservable_warning(const std::vector<std::string>& names);

}  // namespace furrow::calib
