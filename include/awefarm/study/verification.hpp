#pragma once
/// @file verification.hpp
/// A-posteriori check of an optimal orbit by simulation (docs/simulation.md, "Verification of an
/// optimum"): every collocation interval is integrated with the SUNDIALS IDAS simulator (sim/)
/// from the solution's state at the interval start with the interval's control held constant
/// (the transcription's zero-order hold, include/awefarm/ocp/periodic_ocp.hpp), and compared
/// with the solution: the state at the interval end, the invariants of docs/model-formulation.md
/// §5.6 along the way, the cycle-average power and the peak tether force. Independent of the
/// collocation equations: a wrong transcription, control or scaling shows as a defect.

#include <string>
#include <vector>

#include "awefarm/study/orbit.hpp"

namespace awefarm::study {

/// What a verified result must meet (the reasoning: docs/simulation.md).
struct VerificationTolerances {
  /// Largest relative state defect at an interval end (see OrbitVerification::max_state_defect).
  double state_defect = 5e-2;
  /// Largest change of a normalised invariant along an interval (c/ℓ², ċ/(ℓ v_ref), RᵀR − I).
  double invariant_drift = 1e-4;
  /// |P̄_sim − P̄_opt| / |P̄_opt|.
  double average_power = 1e-2;
  /// |max F_sim − max F_opt| / max F_opt, both maxima over the collocation points.
  double peak_tension = 2e-2;
};

struct VerificationOptions {
  double rtol = 1e-8;  ///< IDAS relative tolerance (integration error ≪ the defects measured)
  double atol = 1e-8;  ///< IDAS absolute tolerance (× the variables' scales)
  int samples_per_interval = 32;  ///< output samples per interval (power quadrature, peak force)
  VerificationTolerances tolerances;
  /// @throws InputError ("verification.<field>") for non-positive values.
  void validate() const;
};

/// The result of verify_orbit. All relative numbers are dimensionless.
struct OrbitVerification {
  bool ran = false;     ///< false: not run (failed solve, no grid); `note` says why
  bool passed = false;  ///< ran, every interval integrated and every number within tolerance
  std::string note;     ///< why it did not run or did not pass ("" when passed)
  VerificationTolerances tolerances;
  int intervals = 0;
  /// max over intervals k and states i of |x_sim,i(t_{k+1}) − X_{k,d,i}| / n_i, with n_i the
  /// largest |x_i| over the solution's grid, at least the variable's layout scale.
  double max_state_defect = 0;
  int worst_interval = -1;
  std::string worst_state;
  std::vector<double> interval_defects;  ///< the largest relative defect of each interval
  /// max over intervals, samples and invariants of |C_n(t)| − |C_n(t_k)| (growth; ≥ 0), C_n the
  /// invariants normalised as in sim::check_invariants.
  double max_invariant_drift = 0;
  std::string worst_invariant;
  /// Largest normalised invariant of the solution at an interval start (what the collocation
  /// orbit itself satisfies; not part of the pass test).
  double max_start_invariant = 0;
  double average_power_sim = 0, average_power_opt = 0;  ///< [W]
  /// Peak segment tension [N]: simulated at the collocation times, simulated over the whole
  /// cycle (between the points too), and the optimiser's (at the collocation points, where the
  /// transcription imposes the path constraints).
  double peak_tension_sim_at_points = 0, peak_tension_sim = 0, peak_tension_opt = 0;
  /// |P̄_sim − P̄_opt|/|P̄_opt| and |peak_sim_at_points − peak_opt|/peak_opt (the pass tests).
  double average_power_rel_diff = 0, peak_tension_rel_diff = 0;
  /// peak_tension_sim/peak_tension_opt − 1: how much more force the zero-order-hold controls
  /// produce between the collocation points (reported, not tested: docs/simulation.md).
  double peak_tension_excess = 0;
  long steps = 0;        ///< IDAS steps over all intervals
  double wall_time = 0;  ///< [s], including the model's tape recording
};

/// Verifies `solution` (a succeeded solve of `problem`) by simulating every interval.
/// Never throws for a bad or absurd solution: an interval IDAS cannot integrate makes the
/// result fail with the integrator's message in `note`. A failed solve or one without a grid is
/// not verified (ran = false).
/// @throws InputError for invalid options.
OrbitVerification verify_orbit(const OrbitProblem& problem, const OrbitSolution& solution,
                               const VerificationOptions& options = {});

/// One line for the console summary, e.g. "PASSED: state defect 3.1e-3 (tol 5e-2), ...".
std::string verification_brief(const OrbitVerification& v);

}  // namespace awefarm::study
