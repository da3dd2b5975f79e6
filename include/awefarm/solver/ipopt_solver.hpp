#pragma once
/// @file ipopt_solver.hpp
/// Solves an ocp::Nlp with IPOPT (exact Jacobian and Lagrangian Hessian, MUMPS by default).
/// No IPOPT header is included here: the adapter lives in src/solver/ipopt_adapter.cpp.
/// Contract, options and status mapping: docs/solver.md.

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "awefarm/ocp/nlp.hpp"

namespace awefarm::solver {

/// IPOPT's choice options as types; to_string gives IPOPT's name, *_from_string reads one
/// (@throws InputError(field, "\"s\"", "must be one of …") naming the caller's key).
enum class LinearSolver { mumps, ma27, ma57, ma77, ma86, ma97, pardiso, wsmp };
enum class MuStrategy { monotone, adaptive };
enum class NlpScalingMethod { none, gradient_based, equilibration_based, user_scaling };
std::string_view to_string(LinearSolver v);
std::string_view to_string(MuStrategy v);
std::string_view to_string(NlpScalingMethod v);
LinearSolver linear_solver_from_string(std::string_view s, std::string_view field);
MuStrategy mu_strategy_from_string(std::string_view s, std::string_view field);
NlpScalingMethod nlp_scaling_method_from_string(std::string_view s, std::string_view field);

/// IPOPT options used by solve(). Defaults are IPOPT's, except print_level (0: silent),
/// nlp_scaling_method ("gradient-based", as awebox with autoscale, docs/ocp-formulation.md §5.4)
/// and the warm-start pushes (small, so that a warm start stays at the given point).
struct IpoptSettings {
  int max_iter = 3000;                       ///< max_iter
  double max_cpu_time = 1e6;                 ///< max_cpu_time [s]
  double tol = 1e-8;                         ///< tol (scaled NLP error)
  double constr_viol_tol = 1e-4;             ///< constr_viol_tol (unscaled, absolute)
  double dual_inf_tol = 1.0;                 ///< dual_inf_tol
  double compl_inf_tol = 1e-4;               ///< compl_inf_tol
  double acceptable_tol = 1e-6;              ///< acceptable_tol
  int acceptable_iter = 15;                  ///< acceptable_iter (0 disables the test)
  double acceptable_constr_viol_tol = 1e-2;  ///< acceptable_constr_viol_tol
  double acceptable_dual_inf_tol = 1e10;     ///< acceptable_dual_inf_tol
  double acceptable_compl_inf_tol = 1e-2;    ///< acceptable_compl_inf_tol
  /// linear_solver: mumps (Debian's build), or an HSL solver (ma27, ma57, ma86, ma97) from the
  /// user's HSL library (hsl_library_for; docs/solver.md "HSL linear solvers")
  LinearSolver linear_solver = LinearSolver::mumps;
  /// The HSL library for an HSL linear_solver (a path or a name for dlopen); empty: libhsl.so,
  /// then libcoinhsl.so, by the dynamic loader's search. Unused with mumps.
  std::string hsl_library;
  MuStrategy mu_strategy = MuStrategy::monotone;  ///< mu_strategy
  double mu_init = 0.1;                           ///< mu_init (use ~1e-8 for warm starts)
  double mu_target = 0.0;                         ///< mu_target (awebox's hippo stages use 1e-2)
  int print_level = 0;                            ///< print_level 0..12; 0 prints nothing at all
  /// With a WarmStart that carries multipliers: start IPOPT from them
  /// (warm_start_init_point = yes). false: use only its primal point.
  bool warm_start = true;
  double warm_start_bound_push = 1e-9;        ///< warm_start_bound_push
  double warm_start_bound_frac = 1e-9;        ///< warm_start_bound_frac
  double warm_start_slack_bound_push = 1e-9;  ///< warm_start_slack_bound_push
  double warm_start_slack_bound_frac = 1e-9;  ///< warm_start_slack_bound_frac
  double warm_start_mult_bound_push = 1e-9;   ///< warm_start_mult_bound_push
  NlpScalingMethod nlp_scaling_method = NlpScalingMethod::gradient_based;  ///< nlp_scaling_method
  double bound_relax_factor = 1e-8;  ///< bound_relax_factor (≥ 0)
  /// Any further IPOPT options by name (e.g. {"linear_system_scaling", "none"},
  /// {"mumps_mem_percent", 2000}); they override the fields above. Unknown names or invalid
  /// values make solve() throw InputError.
  std::map<std::string, std::string> string_options;
  std::map<std::string, int> int_options;
  std::map<std::string, double> double_options;

  /// Throws InputError("ipopt.<field>", value, rule) for the first invalid field.
  void validate() const;
};

/// True for the HSL solvers awefarm offers through IPOPT's loader: ma27, ma57, ma86, ma97.
bool is_hsl_solver(LinearSolver s);

/// The shared library that provides `solver` (docs/solver.md, "HSL linear solvers"): "" for
/// mumps; for an HSL solver `hsl_library`, or if that is empty the first of libhsl.so and
/// libcoinhsl.so that the dynamic loader finds. The library is opened (dlopen) and every routine
/// IPOPT calls for that solver looked up (dlsym); nothing in it is run. solve() calls this before
/// IPOPT starts; a problem's validate() calls it to reject the input before anything is built.
/// @throws InputError(solver_key, "\"name\"", rule) when no library is found or it lacks a
///   routine (the rule names the library and the routine), or for a solver awefarm does not
///   offer (ma77, pardiso, wsmp); InputError(library_key, path, rule) when the given library
///   cannot be loaded.
std::string hsl_library_for(LinearSolver solver, const std::string& hsl_library,
                            std::string_view solver_key = "ipopt.linear_solver",
                            std::string_view library_key = "ipopt.hsl_library");

/// Outcome of solve(), IPOPT's ApplicationReturnStatus one to one.
enum class SolveStatus {
  kSolveSucceeded,
  kSolvedToAcceptableLevel,
  kInfeasibleProblemDetected,
  kSearchDirectionBecomesTooSmall,
  kDivergingIterates,
  kUserRequestedStop,
  kFeasiblePointFound,
  kMaximumIterationsExceeded,
  kRestorationFailed,
  kErrorInStepComputation,
  kMaximumCpuTimeExceeded,
  kNotEnoughDegreesOfFreedom,
  kInvalidProblemDefinition,
  kInvalidOption,
  kInvalidNumberDetected,
  kUnrecoverableException,
  kNonIpoptExceptionThrown,
  kInsufficientMemory,
  kInternalError,
};

/// IPOPT's name of the status ("Solve_Succeeded", "Maximum_Iterations_Exceeded", …).
std::string to_string(SolveStatus status);

/// One IPOPT iteration as reported to the intermediate callback.
struct IterationInfo {
  int iter = 0;
  double objective = 0.0;       ///< unscaled objective
  double inf_pr = 0.0;          ///< primal infeasibility (max norm, unscaled in IPOPT 3.11)
  double inf_du = 0.0;          ///< dual infeasibility (max norm, scaled)
  double mu = 0.0;              ///< barrier parameter
  double d_norm = 0.0;          ///< max norm of the primal step
  double regularization = 0.0;  ///< Hessian regularisation δ_w (0 if none)
  double alpha_pr = 0.0;        ///< primal step size
  double alpha_du = 0.0;        ///< dual step size
  int ls_trials = 0;            ///< line-search trials
  bool restoration = false;     ///< iteration of the restoration phase
};

/// Called once per iteration; return false to stop (status kUserRequestedStop).
using ProgressCallback = std::function<bool(const IterationInfo&)>;

/// A primal-dual starting point. lambda, z_l, z_u may be empty (primal warm start only);
/// otherwise sizes must match the Nlp. For CasADi-style bound multipliers lam_x:
/// z_l = max(0, −lam_x), z_u = max(0, lam_x) (docs/ocp-formulation.md §5.4).
struct WarmStart {
  std::vector<double> w;       ///< primal variables (num_variables)
  std::vector<double> lambda;  ///< constraint multipliers (num_constraints)
  std::vector<double> z_l;     ///< lower-bound multipliers ≥ 0 (num_variables)
  std::vector<double> z_u;     ///< upper-bound multipliers ≥ 0 (num_variables)
};

/// Wall time spent inside the Nlp callbacks [s].
struct CallbackTimes {
  double objective = 0.0;
  double gradient = 0.0;
  double constraints = 0.0;
  double jacobian = 0.0;
  double hessian = 0.0;
  int n_objective = 0, n_gradient = 0, n_constraints = 0, n_jacobian = 0, n_hessian = 0;
  double total() const { return objective + gradient + constraints + jacobian + hessian; }
};

/// Result of solve().
struct SolveResult {
  SolveStatus status = SolveStatus::kInternalError;
  std::string status_name;  ///< IPOPT's name of status
  int iterations = 0;
  double objective = 0.0;
  double primal_infeasibility = 0.0;  ///< final constraint violation (unscaled, max norm)
  double dual_infeasibility = 0.0;    ///< final dual infeasibility (unscaled, max norm)
  double complementarity = 0.0;       ///< final complementarity (unscaled, max norm)
  std::vector<double> w;              ///< final primal point
  std::vector<double> g;              ///< constraint values g(w)
  std::vector<double> lambda;         ///< constraint multipliers (IPOPT sign convention)
  std::vector<double> z_l, z_u;       ///< bound multipliers
  double wall_time = 0.0;             ///< total wall time of the IPOPT call [s]
  CallbackTimes callback_times;       ///< time in the Nlp callbacks; the rest is IPOPT's
  /// MUMPS numerical factorisations and triangular solves of this solve, and their wall time
  /// [s] (counted by the opt-in awefarm::mumps_serialised; 0 without it, see
  /// mumps_calls_serialised()). More
  /// factorisations than iterations are IPOPT's inertia corrections.
  int factorizations = 0, linear_solves = 0;
  double factorization_time = 0.0, linear_solve_time = 0.0;
  /// Over those factorisations (same source): MUMPS's floating-point operations, its analysis's
  /// estimate of them (which assumes that no pivot is delayed) and the pivots it delayed to a
  /// parent front (docs/solver.md, "The KKT matrices and their factorisation").
  double factorization_flops = 0.0, estimated_factorization_flops = 0.0;
  long delayed_pivots = 0;
  /// Worst violated constraint max(g_lb − g, g − g_ub) at w (index −1 if none is violated).
  int worst_constraint = -1;
  std::string worst_constraint_name;        ///< Nlp::constraint_name(worst_constraint)
  double worst_constraint_value = 0.0;      ///< g at that row
  double worst_constraint_violation = 0.0;  ///< its violation (≥ 0)
  std::vector<IterationInfo> history;       ///< one entry per iteration (including 0)

  /// True for kSolveSucceeded; also for kSolvedToAcceptableLevel if allow_acceptable. Never
  /// for kMaximumIterationsExceeded or any other status.
  bool succeeded(bool allow_acceptable = false) const;
  /// Time spent in IPOPT itself (mostly linear algebra): wall_time − callback_times.total().
  double solver_time() const { return wall_time - callback_times.total(); }
  /// One line: status, iterations, objective, infeasibilities, time split, worst constraint.
  std::string brief_report() const;
};

/// Report of one named solve (a homotopy stage): status, effort and where it failed.
struct StageReport {
  std::string name;
  SolveStatus status = SolveStatus::kInternalError;
  std::string status_name;
  bool succeeded = false;
  int iterations = 0;
  double wall_time = 0, callback_time = 0;
  int factorizations = 0;                    ///< MUMPS factorisations (SolveResult::factorizations)
  double factorization_time = 0;             ///< their wall time [s]
  int linear_solves = 0;                     ///< MUMPS triangular solves
  double linear_solve_time = 0;              ///< their wall time [s]
  double factorization_flops = 0;            ///< SolveResult::factorization_flops
  double estimated_factorization_flops = 0;  ///< SolveResult::estimated_factorization_flops
  long delayed_pivots = 0;                   ///< SolveResult::delayed_pivots
  double objective = 0, primal_infeasibility = 0, dual_infeasibility = 0;
  std::string worst_constraint;  ///< where it failed (if it failed)
  double worst_violation = 0;
  /// Solves of the stage: 2 if the first attempt failed and the stage was solved again with its
  /// fallback settings (study::HomotopyStage::fallback); iterations, times and MUMPS counts are
  /// then the sums of both attempts, the status the second's.
  int attempts = 1;
  /// Every iteration IPOPT reported to its intermediate callback (SolveResult::history), of both
  /// attempts in the order they ran (each attempt starts again at iteration 0).
  std::vector<IterationInfo> history;
};

/// The report of `result` under `name`; succeeded as SolveResult::succeeded(allow_acceptable).
StageReport stage_report(const std::string& name, const SolveResult& result, bool allow_acceptable);

/// Solves `nlp` with IPOPT. Each call creates its own IpoptApplication: calls from several
/// threads on different Nlp objects may run concurrently; MUMPS is not thread-safe, so either its
/// calls or whole solves are serialised (mumps_calls_serialised()). `warm` (optional) gives the
/// starting point instead of nlp.initial_point(); `progress` (optional) sees every iteration.
/// An exception thrown by an Nlp callback or by `progress` stops IPOPT and is rethrown.
/// @throws InputError for invalid settings (see IpoptSettings::validate), an IPOPT option
///   IPOPT rejects, or a WarmStart of the wrong size.
SolveResult solve(ocp::Nlp& nlp, const IpoptSettings& settings, const WarmStart* warm = nullptr,
                  ProgressCallback progress = {});

/// True if the executable links the opt-in awefarm::mumps_serialised (its dmumps_c runs every
/// MUMPS call under one mutex: concurrent solves wait only for each other's linear algebra, and
/// SolveResult counts factorisations and solves); false otherwise: concurrent solve() calls then
/// run one after the other and the MUMPS counts stay 0. Debian's MUMPS is not thread-safe
/// (docs/solver.md "Threads").
bool mumps_calls_serialised();

/// The primal-dual point of a result, to warm-start the next solve.
WarmStart warm_start_from(const SolveResult& result);

}  // namespace awefarm::solver
