#pragma once
/// @file nlp_check.hpp
/// Derivative check of an ocp::Nlp against central finite differences (STYLE.md "Tests"):
/// the objective gradient and the constraint Jacobian against differences of objective() and
/// constraints(), and the lower triangle of the Lagrangian Hessian ∇²(σ f + λᵀg) against
/// differences of the provided gradient σ∇f + Jᵀλ (which the first two checks validate).
/// Also reports structurally missing entries: finite differences that are clearly non-zero
/// where the pattern has no entry.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "awefarm/ocp/nlp.hpp"

namespace awefarm::ocp {

/// Options of check_nlp_derivatives().
struct NlpCheckOptions {
  /// Central-difference step, relative to max(1, |w_i|) (error ~ step² + eps/step).
  double step = 1e-6;
  /// An entry passes if |provided − fd| ≤ tolerance · max(1, |provided|, |fd|).
  double tolerance = 1e-6;
  /// Check the Lagrangian Hessian (2n gradient + Jacobian evaluations).
  bool check_hessian = true;
  double sigma = 1.0;
  /// Multipliers λ of the Hessian check; empty: seeded uniform in [−1, 1].
  std::vector<double> lambda;
  std::uint32_t seed = 1;
};

/// The worst entry of one comparison.
struct NlpDerivativeComparison {
  int n_compared = 0;
  int n_failed = 0;
  double max_error = 0.0;  ///< max |provided − fd| / max(1, |provided|, |fd|)
  int worst_row = -1, worst_col = -1;
  double worst_provided = 0.0, worst_fd = 0.0;
  /// Entries with |fd| > tolerance·max(1,|fd|) outside the sparsity pattern (counted in
  /// n_failed too).
  int n_missing_in_pattern = 0;
  bool passed() const { return n_failed == 0; }
};

/// Result of check_nlp_derivatives().
struct NlpCheckReport {
  NlpDerivativeComparison gradient;  ///< row 0, column = variable
  NlpDerivativeComparison jacobian;  ///< row = constraint, column = variable
  NlpDerivativeComparison hessian;   ///< lower triangle (row ≥ col)
  bool hessian_checked = false;
  bool passed() const;
  /// Readable summary naming the worst entries with Nlp::variable_name / constraint_name.
  std::string to_string() const;
  std::string worst_jacobian_entry;  ///< "constraint_name / variable_name" of the worst entry
  std::string worst_hessian_entry;   ///< "variable_name / variable_name"
};

/// Checks the derivatives of `nlp` at `w` (size num_variables). Throws InputError on size
/// mismatches. Leaves the Nlp's caches at `w` (last evaluations are at w with new_w = true).
NlpCheckReport check_nlp_derivatives(Nlp& nlp, std::span<const double> w,
                                     const NlpCheckOptions& options = {});

}  // namespace awefarm::ocp
