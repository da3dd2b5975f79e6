#pragma once
/// @file orbit.hpp
/// One periodic-orbit optimisation end to end: system parameters → model → Radau transcription
/// → circular-orbit guess → homotopy → solution sampled on the collocation grid with every
/// variable, output and the solver's statistics. The unit `awefarm solve` and the paper's
/// table are built from.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/model/system_model.hpp"
#include "awefarm/ocp/periodic_ocp.hpp"
#include "awefarm/study/continuation.hpp"
#include "awefarm/study/initial_guess.hpp"
#include "awefarm/study/swept_area.hpp"

namespace awefarm::study {

/// A solved NLP point to start another solve from (Pareto sweeps, `awefarm solve --start`):
/// the primal variables in SI units with the scales they were solved at, and the multipliers.
/// Valid for a problem with the same architecture, grid and constraint set.
struct NlpPoint {
  std::vector<double> w_si;              ///< primal variables × their scales (SI units)
  std::vector<double> scales;            ///< the variable scales of the solve that produced it
  std::vector<double> lambda, z_l, z_u;  ///< IPOPT multipliers (used if the scales agree)
  /// The structure of the problem that produced it ("" / 0: not recorded): a start point of
  /// another architecture, grid or degree is refused (OrbitProblem::validate).
  std::string architecture;
  int n_intervals = 0, degree = 0;
  /// The scaling hints of the solve that produced it (unset: not recorded). An average-power
  /// solve whose own scales differ (another wind speed gives the guess other hints) rebuilds
  /// the point's transcription from them and carries the multipliers into its own scaling
  /// (ocp::PeriodicOcp::rescale_duals_from).
  std::optional<model::ScalingHints> hints;
  bool empty() const { return w_si.empty(); }
};

/// Everything that defines one orbit problem.
struct OrbitProblem {
  std::string name = "orbit";
  model::ArchitectureKind architecture = model::ArchitectureKind::single;  ///< S- or M-AWES
  /// `system.kites`: the number of kites of a "multi" unit (1..model::kMaxKites); 0 (unset) or
  /// 1 / 2 for single / dual (docs/model-formulation.md §1.1).
  int kites = 0;
  /// The tree of nodes: model::Architecture::of(architecture, kites).
  /// @throws InputError("system.kites", ...) for a kite count the architecture does not take.
  model::Architecture tree() const { return model::Architecture::of(architecture, kites); }
  double span = 5.5;  ///< wing span b [m]; mass/inertia upscaled (paper eq. (6))
  double upscaling_exponent = physics::kUpscalingExponent;  ///< κ (paper eq. (7))
  std::optional<double> reference_mass;  ///< m_ref [kg]; default the aircraft file's (36.5)
  /// J = J_ref (b/b_ref)^inertia_exponent; default κ + 2 (paper eq. (7)); see physics::upscale.
  std::optional<double> inertia_exponent;
  model::SystemParams system;  ///< aircraft (reference), tether, atmosphere, wind, options
  model::ScalingHints hints;
  ocp::OcpOptions ocp;
  CircularOrbitParams guess;
  std::optional<double> fixed_radius;     ///< fixes R (case E, Pareto sweeps) [m]
  std::optional<double> fixed_elevation;  ///< fixes θe [rad]
  bool fixed_tether_diameter = false;     ///< keep diam_t at guess.diam_t
  int max_iter = 1000;                    ///< per homotopy stage
  /// When the homotopy solves with dynamics slacks (`solver.dynamics_slacks`): the default
  /// `fallback` restarts a cold homotopy whose tracking stage failed or ran past
  /// `tracking_budget` iterations with them (docs/solver.md, "Dynamics slacks"). It sets the
  /// transcriptions' OcpOptions::dynamics_slacks; `ocp.dynamics_slacks` itself must stay false.
  DynamicsSlacks dynamics_slacks = DynamicsSlacks::fallback;
  /// The tracking stage's iteration budget of the `fallback` mode (`solver.tracking_budget`):
  /// the stage's max_iter is min(max_iter, tracking_budget).
  int tracking_budget = kTrackingBudget;
  /// Mesh continuation: run the homotopy on this many intervals first, then resample its
  /// optimum onto ocp.n_intervals and run only the objective and final stages there.
  /// 0 (or ≥ n_intervals): off.
  int coarse_intervals = 0;
  /// Intermediate grids of the mesh continuation (`solver.intermediate_intervals`): the coarse
  /// optimum is resampled onto the first, the fine-grid stages (with their retry) run there, its
  /// optimum is resampled onto the next, …, and the last one's onto ocp.n_intervals. Strictly
  /// ascending, between coarse_intervals and ocp.n_intervals; needs coarse_intervals.
  /// Empty (the default): the coarse grid's optimum straight onto the problem's grid.
  std::vector<int> intermediate_intervals;
  /// Start from this point (a solution of the same problem structure, e.g. at another fixed R)
  /// instead of the circular guess: only the homotopy's objective and final stages run, warm-
  /// started with its multipliers. Fixed R/θe of this problem override the point's values.
  std::optional<NlpPoint> start;
  /// With `start`: warm-start from the point's multipliers (as they are or carried into this
  /// scaling, docs/solver.md); false: from its primal values alone (μ_init 1e-2). The power
  /// curve's second step (R freed) starts primal only (`solver.start_multipliers`).
  bool start_multipliers = true;
  /// With `start`: the objective stage stops once its iterates sit at the degenerate orbit
  /// (R → ∞, P̄ → 0; HomotopyRun::watch_lost_orbit_from_start, the reference being its own start's
  /// objective), and the solve fails with User_Requested_Stop there (`solver.watch_lost_orbit`).
  /// The power curve's predicted step sets it (docs/powercurve.md).
  bool watch_lost_orbit = false;
  /// Multi-start: solve this many initial guesses (multistart_guess) and keep the best
  /// (start_merit); 1: the guess alone. Not with `start`.
  int starts = 1;
  /// Extra IPOPT options for every stage, by type.
  IpoptOverrides ipopt;
  /// Called on every list of homotopy stages just before it runs (the homotopy on the coarse or
  /// the problem's grid, the fine-grid stages of the mesh continuation, the stages from a start
  /// point; HomotopyStage::grid and id tell which): benchmarks and experiments change a stage's
  /// settings or drop stages here. Not a scenario key; empty: the default schedule.
  std::function<void(std::vector<HomotopyStage>&)> schedule_hook;
  /// Every rule of the problem, with the scenario's key names (docs/solve.md): the parts
  /// (system, ocp, guess), the physical range of every number, the guess and the fixed values
  /// inside their bounds, and the cross-field rules. The one check of a problem, whichever way it
  /// was made (scenario file, CLI flags, paper case, a library caller's own).
  /// @throws InputError naming the scenario key.
  void validate() const;
};

/// An OrbitProblem that passed OrbitProblem::validate(): the constructor runs the check and the
/// problem cannot change afterwards. solve_orbit takes one, so a problem is checked once at the
/// point it is complete (after CLI flags, before anything is built or written).
class ValidatedProblem {
 public:
  /// @throws InputError naming the scenario key of the first rule `problem` breaks.
  explicit ValidatedProblem(OrbitProblem problem);
  const OrbitProblem& get() const { return problem_; }
  const OrbitProblem* operator->() const { return &problem_; }
  /// The same problem without its start point (no rule needs one, so it is still valid; the
  /// echo of a solved problem keeps no copy of the point it started from).
  ValidatedProblem without_start() const;

 private:
  struct Checked {};
  ValidatedProblem(OrbitProblem problem, Checked) : problem_(std::move(problem)) {}
  OrbitProblem problem_;
};

/// One start of a multi-start solve.
struct StartReport {
  int index = 0;              ///< 0 .. starts − 1 (0: the problem's guess)
  CircularOrbitParams guess;  ///< the guess it started from
  bool succeeded = false;
  std::string status;  ///< IPOPT status of the failing stage, else of the last stage
  int iterations = 0;  ///< all stages
  double build_time = 0, solve_time = 0;        ///< [s]
  double average_power = 0, power_density = 0;  ///< P̄ [W], PD [W/m²] (0 without cylinder)
  double merit = 0;                             ///< start_merit: what the best start maximises
  bool best = false;                            ///< the start whose solution is returned
};

/// The solution on the collocation grid (SI units), plus summary and solver report.
struct OrbitSolution {
  std::string name;
  bool succeeded = false;
  HomotopyResult homotopy;
  double build_time = 0;  ///< model + tape recording + transcription [s]
  double solve_time = 0;  ///< all homotopy stages [s]
  // Summary.
  double average_power = 0, period = 0, t_ro = 0, t_ri = 0, power_density = 0;
  double radius = 0, elevation = 0, phi0 = 0, induction = 0, l_s = 0, diam_t = 0, diam_s = 0;
  double power_per_wing_area = 0;  ///< P̄/(|K| S) [W/m²] (paper Sec. V-B)
  double l_t_min = 0, l_t_max = 0, max_tension = 0, max_airspeed = 0;
  double wing_area = 0, kite_mass = 0;
  // Grid: one entry per collocation point in time order (k, j = 1..d), plus the start node.
  std::vector<double> time;
  std::vector<std::string> x_names, z_names, u_names, theta_names, output_names;
  std::vector<std::string> x_units, z_units, u_units, theta_units, output_units;
  std::vector<std::vector<double>> x, z, u, outputs;  ///< [point][component]
  std::vector<std::vector<double>> xdot;              ///< ẋ at each point [point][component of x]
  std::vector<double> theta;
  std::vector<int> phase;  ///< 0 reel-out, 1 reel-in
  /// Max violation of the model constraints at the grid points (re-evaluated from the
  /// solution, not taken from the solver): DAE residual, path constraints, bounds.
  double max_dae_residual = 0, max_path_violation = 0, max_bound_violation = 0;
  std::string worst_path_constraint;
  /// Largest ellipse ratio ẑ²/R̂z² + ŷ²/R̂y² over every constrained node and grid point (paper
  /// eq. (12)); < 1 means the flight cylinder is inactive. 0 without the cylinder.
  double max_ellipse_ratio = 0;
  /// Reel-out swept area of all aircraft in the plane ⟂ wind [m²] and the fraction of it swept
  /// twice (between aircraft or by one aircraft twice; study/swept_area.hpp). The averaged
  /// induction model assumes 0 (paper Sec. III-B).
  double swept_area = 0, swept_overlap_fraction = 0;
  /// How much of the flight ellipse (the cylinder's cross-section, semi-axes R and R sin θe) the
  /// wings sweep during reel-out (study::ellipse_use; docs/model-formulation.md §9.4): computed
  /// with the flight cylinder only (else computed = false, NaN shares).
  EllipseUse ellipse_use;
  /// The constraints active somewhere on the grid: path rows by name ("ellipse21",
  /// "sector_hi31", …) and bounds of x, u, θ ("l_t upper", "omega21[0] lower", …), in model
  /// order. Active: within 1e-5 (× max(1, |bound|) for bounds) of a finite bound that applies
  /// at that point (the phase's bounds of the path rows; the phase fixing of dl_t not counted).
  std::vector<std::string> active_constraints;
  /// The objective and the induction relation re-evaluated from the grid by Radau quadrature of
  /// the model's integrands (not from the solver's integral variables): P̄ [W], PD [W/m²], and
  /// |F̄ − 4a(1 − a) ΣA_s| / F̄ (0 without the induction model).
  double check_average_power = 0, check_power_density = 0, induction_residual = 0;
  /// The final NLP point (empty for a failed solve), to start other solves from.
  NlpPoint final_point;
  /// Every start of a multi-start solve (OrbitProblem::starts > 1), in order; empty otherwise.
  /// The fields above are those of the best start.
  std::vector<StartReport> starts;
};

/// Called for every IPOPT iteration with the stage name; return false to stop the solve (the
/// stage ends with status User_Requested_Stop and the solve fails).
using OrbitProgress = std::function<bool(const std::string& stage, const solver::IterationInfo&)>;

/// Builds and solves the problem. A failed homotopy stage gives succeeded = false with the
/// failing stage's report in `homotopy`; it never throws for a solver failure.
/// With problem.starts > 1 every start is solved in turn (progress stage names prefixed
/// "start i/N: ") and the best succeeded one is returned (start 0's if none succeeded), with
/// all starts in OrbitSolution::starts.
OrbitSolution solve_orbit(const ValidatedProblem& problem, OrbitProgress progress = {});
/// solve_orbit(ValidatedProblem(problem), progress): for a problem not checked yet.
/// @throws InputError for an invalid problem.
OrbitSolution solve_orbit(const OrbitProblem& problem, OrbitProgress progress = {});

/// The guess of start i of a multi-start (deterministic): start 0 is `base`; starts 1, 2, …
/// run through rounds of six patterns of (cone, groundspeed, windings):
/// (−, +, 1), (+, −, 1), (0, 0, 2), (−, −, 2), (+, +, 2), (+, +, 1), where for round
/// r = 1, 2, … (starts 1–6, 7–12, …) "−"/"+" scale the cone (and with it the loop radius
/// r0 = L sin(cone)) by 1 ∓ 0.25 r and the groundspeed by 1 ∓ 0.2 r, the cone clamped to
/// [1°, 80°], and windings multiplies base.windings. Everything else is base's.
CircularOrbitParams multistart_guess(const CircularOrbitParams& base, int i);

/// What the multi-start maximises: the power density when the problem's objective is the power
/// density with the flight cylinder, else the average power.
double start_merit(const OrbitProblem& problem, const OrbitSolution& solution);

/// The aircraft of the problem (reference data upscaled to `span`).
physics::AircraftParams problem_aircraft(const OrbitProblem& problem);

/// The scaling hints of the problem's model, from the guess: tether lengths, the circular
/// orbit's loop period and airspeed, the wind speed u_ref.
model::ScalingHints problem_scaling_hints(const OrbitProblem& problem);

}  // namespace awefarm::study
