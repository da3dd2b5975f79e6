#pragma once
/// @file simulator.hpp
/// Time integration of the model's index-1 DAE F(ẋ, x, u, z, θ, p) = 0 (docs/model-formulation.md
/// §5.7) with the variable-order BDF method of SUNDIALS IDAS. Independent of the OCP: it is the
/// reference that checks the model's physics (energy, invariants, pendulum) and turns an initial
/// state and a control history into a trajectory. Design, tolerances and measurements:
/// docs/simulation.md.
///
/// IDAS sees y = [x, z] and y' = [ẋ, ż]; F does not depend on ż, so the z components are
/// marked algebraic (IDASetId). The Newton matrix ∂F/∂y + c_j ∂F/∂y' is assembled from the
/// recorded residual's exact sparse Jacobian (ModelFunctions::residual), never from finite
/// differences.

#include <Eigen/Core>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"

namespace awefarm::sim {

/// The control history u(t) (layout().u order, SI units).
class Controls {
 public:
  /// u(t) written into `u` (size n_u) for the time t [s].
  using Callback = std::function<void(double t, std::span<double> u)>;

  /// The controls of the initial point held constant (the default).
  Controls() = default;
  /// u(t) = u for all t.
  static Controls constant(std::vector<double> u);
  /// Piecewise constant: u(t) = values[i] for times[i] ≤ t < times[i+1] (the last row holds to
  /// the end; times[0] must not be after the start time). Each switching time is a breakpoint:
  /// the integrator stops there and restarts from a consistent (ẋ, z).
  static Controls piecewise_constant(std::vector<double> times,
                                     std::vector<std::vector<double>> values);
  /// u(t) from a callback (it should be smooth between the given breakpoints [s]).
  static Controls function(Callback fn, std::vector<double> breakpoints = {});

  bool from_point() const { return kind_ == Kind::from_point; }
  /// Switching times strictly inside (t0, t1).
  std::vector<double> breakpoints(double t0, double t1) const;
  /// u at time t on the segment [seg_begin, seg_end] between two breakpoints: the table row of
  /// seg_begin, or the callback at t clamped to [seg_begin, seg_end) (so the integrator's last
  /// evaluation at a switch still sees the control before the switch).
  void eval(double t, double seg_begin, double seg_end, std::span<double> u) const;
  /// @throws InputError for wrong sizes, unsorted times or non-finite values.
  void validate(int n_u, double t0) const;

 private:
  enum class Kind { from_point, constant, table, callback };
  Kind kind_ = Kind::from_point;
  std::vector<double> times_;
  std::vector<std::vector<double>> values_;
  Callback fn_;
};

/// What to do when the given (ẋ, z) do not satisfy F = 0 at the start (and after a switch).
enum class InitialConditions {
  check,    ///< require ‖F‖∞ ≤ SimulationOptions::residual_tol, else InputError
  correct,  ///< recompute (ẋ, z) for the given x with IDACalcIC (IDA_YA_YDP_INIT); the default
};

/// Integration settings (Ceres-style options with validate()).
struct SimulationOptions {
  double t_start = 0.0;      ///< [s]
  double t_end = 10.0;       ///< [s], > t_start
  double output_step = 0.1;  ///< spacing of the stored samples [s] (t_end is always stored)
  double rtol = 1e-6;        ///< IDAS relative tolerance [-]
  /// IDAS absolute tolerance, per component atol · s_i with s_i the variable's default scale
  /// (VarBlock::scale, e.g. 400 m for positions at l_t ≈ 400 m) [-].
  double atol = 1e-6;
  long max_steps = 200000;  ///< total IDAS steps over the whole horizon
  double max_step = 0.0;    ///< largest step [s] (0: no limit)
  InitialConditions initial_conditions = InitialConditions::correct;
  /// Admissible invariants of the initial state (docs/model-formulation.md §5.6): per segment
  /// |c_j|/ℓ_j² ≤ tol and |ċ_j|/(ℓ_j v_ref) ≤ tol (v_ref = ScalingHints::airspeed), per kite
  /// |(RᵀR − I)_ik| ≤ tol.
  double invariant_tol = 1e-6;
  double residual_tol = 1e-6;  ///< ‖F‖∞ accepted for the initial point in `check` mode
  /// @throws InputError ("simulation.<field>") for a non-positive horizon, step or tolerance.
  void validate() const;
};

/// Counters of one simulation (IDAS statistics summed over all restarts) and its wall time.
struct SimulationStats {
  long steps = 0, residual_evals = 0, jacobian_evals = 0, nonlinear_iters = 0, nonlinear_fails = 0,
       error_test_fails = 0;
  int restarts = 0;      ///< re-initialisations at control switches
  double wall_time = 0;  ///< [s]
  double last_step = 0;  ///< last step size [s]
  int last_order = 0;    ///< last BDF order
  std::string brief_report() const;
};

/// Samples of a simulation: row i of every matrix belongs to times[i].
struct Trajectory {
  std::vector<double> times;      ///< [s]
  Eigen::MatrixXd x, xdot, u, z;  ///< states, their derivatives, controls, algebraic variables
  Eigen::MatrixXd outputs;        ///< SystemModel::outputs() (tensions, airspeeds, ..., power)
  Eigen::MatrixXd invariants;     ///< SystemModel::invariants() (c_j, ċ_j, RᵀR − I)
  std::vector<double> energy;     ///< SystemModel::mechanical_energy() [J]
  Eigen::VectorXd theta, p;       ///< the fixed parameters of the run
  SimulationStats stats;

  int size() const { return static_cast<int>(times.size()); }
  /// The full point [ẋ, x, u, z, θ, p] of sample i (for further model evaluations).
  std::vector<double> point(const model::SystemModel& model, int i) const;
};

/// Checks the invariants C(x) of docs/model-formulation.md §5.6 at `point` against `tol` (see
/// SimulationOptions::invariant_tol).
/// @throws InputError naming the worst invariant, e.g.
///   "initial_state.c10 = 0.031: tether constraint ½(‖q_n − q_p‖² − ℓ²)/ℓ² must be ≈ 0 ...".
void check_invariants(const model::SystemModel& model, std::span<const double> point, double tol);

/// Memory the stored samples of a run take, with the files written from them [bytes] (an
/// upper estimate: every sample of every stored quantity, as numbers and as text).
double output_bytes(const model::SystemModel& model, const SimulationOptions& options);
/// Largest output_bytes() a simulation accepts (1 GB).
inline constexpr double kMaxOutputBytes = 1e9;
/// @throws InputError naming simulation.output_step (and t_end) if output_bytes() exceeds
///         kMaxOutputBytes; simulate() calls it before it allocates anything.
void check_output_memory(const model::SystemModel& model, const SimulationOptions& options);

/// Integrates the DAE from `initial_point` ([ẋ, x, u, z, θ, p], layout().point_size()) over
/// [options.t_start, options.t_end]. θ and p are held fixed; u follows `controls`.
/// @param model         the system (its parameters were validated on construction)
/// @param fns           the model's recorded functions (ModelFunctions::record(model))
/// @param initial_point start point; x must satisfy the invariants, (ẋ, z) are checked or
///                      corrected per options.initial_conditions
/// @throws InputError for a wrong size, non-finite entries, non-physical θ (tether diameters,
///   l_s, induction factor), an inconsistent initial state, bad controls or options.
/// @throws SolverError with IDAS's flag name (e.g. "IDA_CONV_FAIL") and the time of failure,
///   or "non_finite" if a stored sample is not finite.
Trajectory simulate(const model::SystemModel& model, const model::ModelFunctions& fns,
                    std::span<const double> initial_point, const Controls& controls = {},
                    const SimulationOptions& options = {});

}  // namespace awefarm::sim
