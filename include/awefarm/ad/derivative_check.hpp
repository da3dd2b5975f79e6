#pragma once
/// @file derivative_check.hpp
/// Checks the derivatives of a recorded Function against central finite differences of the
/// same function written in plain double arithmetic: the Jacobian, the Lagrangian Hessian
/// sum_i w_i d²F_i/dx² and the completeness of both sparsity patterns.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/ad/function.hpp"

namespace awefarm::ad {

/// Reference implementation of F in double arithmetic: f = F(x) (sizes n_in and n_out).
using ReferenceFunction = std::function<void(const double* x, double* f)>;

/// Perturbation of structured inputs: writes to x_out the point reached from x by a step h
/// along generalised direction i (for example a rotation matrix R stored in 9 entries moved to
/// R exp(h skew(e_i)), the other entries unchanged). Must satisfy x_out = x for h = 0.
using PerturbFunction = std::function<void(std::span<const double> x, std::size_t i, double h,
                                           std::span<double> x_out)>;

/// Options of check_derivatives().
struct DerivativeCheckOptions {
  /// Step of the first differences, relative to max(1, |x_i|) (absolute with `perturb`).
  double jacobian_step = 6.0555e-6;  // ~ eps^(1/3)
  /// Step of the second differences, relative to max(1, |x_i|) (absolute with `perturb`).
  double hessian_step = 1.2207e-4;  // ~ eps^(1/4)
  /// The tolerances are tolerance_factor times the expected finite-difference error,
  /// step² + eps/step for the Jacobian and step² + eps/step² for the Hessian ...
  double tolerance_factor = 1000.0;
  /// ... unless given here explicitly (> 0).
  double jacobian_tolerance = 0.0;
  double hessian_tolerance = 0.0;
  /// Compare the Lagrangian Hessian too (costs 2 n² reference evaluations).
  bool check_hessian = true;
  /// If set, compare directional derivatives along its `n_directions` directions instead of
  /// Jacobian columns (J dx/dh) and Hessian entries (d²L/dh_i dh_j, including the curvature of
  /// the perturbation); pattern completeness is then not checked.
  PerturbFunction perturb;
  std::size_t n_directions = 0;
};

/// The comparison of one derivative (Jacobian or Hessian) entry by entry. An entry passes if
/// |ad - fd| <= tolerance * (|fd| + scale), scale from the magnitudes of F and x.
struct DerivativeComparison {
  std::size_t n_compared = 0;
  std::size_t n_failed = 0;
  double tolerance = 0.0;
  double max_abs_error = 0.0;
  double max_rel_error = 0.0;  ///< max |ad - fd| / max(|ad|, |fd|, scale)
  double worst_ratio = 0.0;    ///< max of error / allowed error (passes iff <= 1)
  std::size_t worst_row = 0;   ///< worst entry (for directional checks: row/direction)
  std::size_t worst_col = 0;
  double worst_ad = 0.0;
  double worst_fd = 0.0;

  bool passed() const { return n_failed == 0; }
};

/// Result of check_derivatives().
struct DerivativeCheckReport {
  bool directional = false;  ///< perturb mode: columns are directions
  bool hessian_checked = false;
  DerivativeComparison values;  ///< AD values F(x) against the reference
  DerivativeComparison jacobian;
  DerivativeComparison hessian;  ///< lower triangle of the Lagrangian Hessian
  /// Entries outside the sparsity pattern whose finite difference is significantly non-zero.
  std::size_t jacobian_pattern_missing = 0;
  std::size_t hessian_pattern_missing = 0;
  /// The first few of those (row, col).
  std::vector<std::pair<std::size_t, std::size_t>> jacobian_missing_entries;
  std::vector<std::pair<std::size_t, std::size_t>> hessian_missing_entries;

  bool passed() const;
  /// A readable multi-line summary.
  std::string to_string() const;
};

/// Compares the Jacobian and the Lagrangian Hessian sum_i w_i d²F_i/dx² of `f` at `x` with
/// central differences of `reference`. Throws InputError on size mismatches.
DerivativeCheckReport check_derivatives(const Function& f, const ReferenceFunction& reference,
                                        std::span<const double> x, std::span<const double> w,
                                        const DerivativeCheckOptions& options = {});

}  // namespace awefarm::ad
