#pragma once
/// @file continuation.hpp
/// The continuation strategy of an orbit solve: the homotopy (docs/ocp-formulation.md §5) and
/// the mesh continuation (docs/solver.md).
///
/// Homotopy: tracking of the initial guess with fictitious inputs (γ = 1) → fictitious inputs
/// driven out (γ = 0) → power objective with the tracking term faded out → the problem's
/// objective → final accurate solve. Every stage warm-starts from the previous primal-dual
/// point; a stage that does not succeed stops the schedule and is reported as failed
/// (Maximum_Iterations_Exceeded is a failure, unlike in awebox).
///
/// The stages know the flight cylinder (StageSettings::freeze_cylinder) and the paper's
/// objective, so they live here, above the generic IPOPT adapter (solver/).

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "awefarm/ocp/periodic_ocp.hpp"
#include "awefarm/solver/ipopt_solver.hpp"

namespace awefarm::study {

/// The stages of the homotopy, in schedule order, the tracking stage of the mesh continuation on
/// the fine grid (`resampled`) and the stage before `tracking` with dynamics slacks (`slacks`,
/// OcpOptions::dynamics_slacks only).
enum class StageId { tracking, fictitious, power, objective, final_solve, resampled, slacks };
/// The stage's name in reports: "tracking", "fictitious", "power", "objective", "final",
/// "resampled", "slacks".
std::string_view to_string(StageId id);

/// When the homotopy solves with the dynamics slacks (scenario key `solver.dynamics_slacks`,
/// OrbitProblem::dynamics_slacks; docs/solver.md, "Dynamics slacks"):
enum class DynamicsSlacks {
  /// The default: the homotopy without them; when its first stage (`tracking`, on the coarse
  /// grid of a mesh continuation or on the problem's) does not succeed within the tracking
  /// budget (OrbitProblem::tracking_budget), the continuation runs again from the same guess as
  /// with `always`. A solve from a start point never falls back.
  fallback,
  /// The `slacks` stage first, then the schedule on the transcription with slacks.
  always,
  /// Never (the homotopy without them; a failed tracking stage fails the solve).
  off
};
/// "fallback", "always", "off".
std::string_view to_string(DynamicsSlacks mode);
/// The mode named `s`. @throws InputError(field, "\"s\"", "must be one of …").
DynamicsSlacks dynamics_slacks_from_string(std::string_view s, std::string_view field);

/// The default tracking budget (OrbitProblem::tracking_budget, `solver.tracking_budget`): the
/// iterations after which the `fallback` mode abandons the tracking stage. Measured
/// (docs/solver.md, "Dynamics slacks"): the paper cases' and example scenarios' coarse tracking
/// takes 12–39 iterations, 61 of the 64 guesses of bench/guess_robustness 15–224; the other
/// three run away (885, 931, and more than 1000 iterations) and reach verified optima with the
/// fallback.
inline constexpr int kTrackingBudget = 300;

/// Where a stage runs: on the problem's grid, on the coarse grid of a mesh continuation
/// (reported with the prefix "coarse "), or on one of its intermediate grids
/// (OrbitProblem::intermediate_intervals; reported with the prefix "grid N ", N its intervals).
enum class StageGrid { problem, coarse, intermediate };

struct HomotopyStage {
  StageId id = StageId::tracking;
  StageGrid grid = StageGrid::problem;
  ocp::StageSettings settings;
  solver::IpoptSettings ipopt;
  bool allow_acceptable = true;  ///< intermediate stages may end at the acceptable level
  /// If set, a stage that does not succeed is solved once more from the same start with these
  /// settings (a fast first attempt, e.g. a looser MUMPS pivot tolerance, and the safe settings
  /// on failure); the report sums both attempts (StageReport::attempts = 2).
  std::optional<solver::IpoptSettings> fallback;
  /// Warm-start this stage's multipliers from the schedule's start point (solve_homotopy's
  /// `start`, e.g. the coarse optimum's multipliers resampled onto the fine grid) instead of
  /// the previous stage's; the primal point is still the previous stage's. Needs
  /// ipopt.warm_start and a start with multipliers (else the previous stage's are used).
  bool start_duals = false;
  int intervals = 0;  ///< the intervals of an intermediate grid (StageGrid::intermediate)
  /// A stage of the fine grid's retry (retry_grid_stages; reported with the prefix "retry ").
  bool retry = false;
  /// The name in reports and progress: to_string(id), prefixed "coarse " on the coarse grid and
  /// "grid N " on an intermediate grid of N intervals.
  std::string name() const;
};

using solver::StageReport;

struct HomotopyResult {
  bool succeeded = false;  ///< every stage succeeded, the last one with Solve_Succeeded
  std::vector<StageReport> stages;
  solver::SolveResult last;  ///< the last solve (failed or not)
  /// The last stage was stopped at the degenerate orbit (HomotopyRun::watch_lost_orbit).
  bool stopped_lost = false;
  int total_iterations() const;
  double total_time() const;
  /// The first stage that did not succeed, of the continuation that ran last: after an
  /// abandoned tracking stage (the fallback, stages prefixed "fallback "), the fallback's.
  /// nullptr if none failed.
  const StageReport* failed_stage() const;
};

/// IPOPT options by type, applied to every stage on top of the schedule's settings.
struct IpoptOverrides {
  std::optional<int> print_level;  ///< IPOPT's console output (0: none)
  /// The linear solver of every stage (scenario key solver.linear_solver; unset: MUMPS, the
  /// schedule's) and its HSL library (solver.hsl_library; empty: the standard search).
  std::optional<solver::LinearSolver> linear_solver;
  std::string hsl_library;
  std::map<std::string, int> int_options;
  std::map<std::string, double> double_options;
  std::map<std::string, std::string> string_options;
  /// No IPOPT option beyond the scenario's keys (linear_solver and hsl_library are scenario keys,
  /// solver.linear_solver and solver.hsl_library, and do not count).
  bool empty() const {
    return !print_level && int_options.empty() && double_options.empty() && string_options.empty();
  }
  void apply(solver::IpoptSettings& s) const;
  /// Applies to the stage's settings and to its fallback settings.
  void apply(HomotopyStage& st) const;
};

/// Default schedule: tracking, fictitious inputs out, average power at fixed R, the problem's
/// objective, final accurate solve. With `dynamics_slacks` (the transcription's
/// OcpOptions::dynamics_slacks) a `slacks` stage comes first: the tracking of the guess with
/// the fictitious inputs and the DAE rows' slacks free and penalised, which any guess within the
/// bounds satisfies; `tracking` then starts from its optimum with the slacks fixed at 0. For the
/// average-power objective the fictitious and power stages use IPOPT's monotone μ (the AP2 orbit:
/// 266 → 165 iterations, the same optimum; docs/solver.md); the power-density problems keep the
/// adaptive μ everywhere (monotone on the power stage made case B infeasible).
std::vector<HomotopyStage> default_schedule(
    int max_iter = 1000, ocp::ObjectiveKind objective = ocp::ObjectiveKind::power_density,
    bool dynamics_slacks = false);

/// Called for every IPOPT iteration with the stage name; return false to stop the solve (the
/// stage ends with status User_Requested_Stop).
using StageProgress = std::function<bool(const std::string& stage, const solver::IterationInfo&)>;

/// Runs the schedule on `ocp` from its initial point (the tracking reference is that point).
/// `start` (optional) warm-starts the first stage with its primal-dual point (the first stage
/// must have ipopt.warm_start set for the multipliers to be used).
HomotopyResult solve_homotopy(ocp::PeriodicOcp& ocp, const std::vector<HomotopyStage>& schedule,
                              StageProgress progress = {},
                              const solver::WarmStart* start = nullptr);

/// A schedule that runs in pieces: the stages so far, a pause after a given stage, the rest
/// later. HomotopyRun on a transcription; the tests of solve_fine_attempts mock it.
class StageSequence {
 public:
  virtual ~StageSequence() = default;
  /// Runs the next stages up to and including the next one with id `until` (every remaining
  /// stage if none has it, or if `until` is empty); stops at a stage that fails.
  virtual void run_through(std::optional<StageId> until) = 0;
  /// The stages run so far and the last solve; `succeeded` once every stage succeeded.
  virtual const HomotopyResult& result() const = 0;
  bool failed() const;    ///< a stage failed (the sequence stopped there)
  bool finished() const;  ///< every stage ran, or one failed
  /// The number of stages in the schedule.
  virtual std::size_t size() const = 0;
};

/// solve_homotopy in pieces on one transcription. Each piece first restores this run's tracking
/// reference and current point on the transcription, so that runs on the same transcription
/// may alternate (the fine grid's first attempt, its retry, the first attempt resumed); they
/// must share the transcription's fixings (bounds). Run through to the end in one piece, it is
/// solve_homotopy, iterate for iterate.
class HomotopyRun : public StageSequence {
 public:
  HomotopyRun(ocp::PeriodicOcp& ocp, std::vector<HomotopyStage> schedule,
              StageProgress progress = {}, const solver::WarmStart* start = nullptr);
  void run_through(std::optional<StageId> until) override;
  const HomotopyResult& result() const override { return result_; }
  std::size_t size() const override { return schedule_.size(); }
  /// The objective stage stops once its iterates have reached the degenerate orbit of
  /// `coarse_objective`'s problem (DegenerateOrbitWatch):
  /// it ends with User_Requested_Stop and HomotopyResult::stopped_lost set.
  void watch_lost_orbit(double coarse_objective) { lost_reference_ = coarse_objective; }
  /// The same watch with the objective of the objective stage's own start (its first iterate,
  /// IPOPT's iteration 0) as the reference: for a solve warm-started from a point near a
  /// power-producing orbit (the power curve's predicted step, docs/powercurve.md), which has no
  /// coarse optimum. No watch if that objective is ≥ 0 (no orbit to lose).
  void watch_lost_orbit_from_start() { watch_from_start_ = true; }

 private:
  std::optional<double> lost_reference_;
  bool watch_from_start_ = false;
  ocp::PeriodicOcp& ocp_;
  std::vector<HomotopyStage> schedule_;
  StageProgress progress_;
  std::optional<solver::WarmStart> start_;
  std::vector<double> reference_, point_;
  solver::WarmStart warm_;
  bool have_warm_ = false;
  std::size_t next_ = 0;
  HomotopyResult result_;
};

/// The criterion of the mesh continuation's retry: a fine-grid objective (−P̄ or −PD, negative
/// at a power-producing orbit) above half the coarse optimum's has left the coarse orbit for the
/// degenerate one (R → ∞, P̄ → 0), which is a KKT point too. Never true for a coarse objective
/// ≥ 0 (no power-producing reference to lose).
bool lost_orbit(double coarse_objective, double fine_objective);

/// The in-stage form of lost_orbit: an iterate whose objective is within 5 % of the coarse
/// optimum's magnitude from zero is at the degenerate orbit, feasible or not (case D's lost
/// attempt reaches it at inf_pr 0.07–2.5, 67 iterations before a nearly feasible one). Never
/// true for a coarse objective ≥ 0.
bool near_degenerate_orbit(double coarse_objective, const solver::IterationInfo& it);
/// Iterations at the degenerate orbit (not necessarily consecutive) after which a watched stage
/// stops. Measured (docs/solver.md, "Lost orbit and retry"): the attempts that kept their orbit
/// had none (none of their iterates came nearer zero than 47 % of the coarse objective); the
/// lost ones reached 5 at their iterations 17–91 (case D 17, the awebox-HEAD scenario 26).
inline constexpr int kDegenerateIterations = 5;

/// The watch of one stage: fed every iterate in order, it says when the stage has lost the
/// orbit of `coarse_objective`'s problem (the kDegenerateIterations-th iterate with
/// near_degenerate_orbit).
class DegenerateOrbitWatch {
 public:
  explicit DegenerateOrbitWatch(double coarse_objective) : reference_(coarse_objective) {}
  /// True from the kDegenerateIterations-th iterate at the degenerate orbit on.
  bool lost(const solver::IterationInfo& it) {
    if (near_degenerate_orbit(reference_, it)) ++count_;
    return count_ >= kDegenerateIterations;
  }

 private:
  double reference_;
  int count_ = 0;
};

/// The fine grid of the mesh continuation with its retry (docs/solver.md, "Lost orbit and retry"):
/// `first` runs through its objective stage; if that kept the orbit (lost_orbit against
/// `coarse_objective`), it runs to its end. If its objective stage lost the orbit (or was
/// stopped at the degenerate orbit, HomotopyResult::stopped_lost), or its end did, `retry`
/// (the other fine start, from the same resampled point) runs through its objective stage, and
/// of the two the attempt with the better (lower) objective so far is run to its end, so a lost
/// attempt does not spend its final stage; if the retry then fails, the first attempt is
/// finished instead (unless it was stopped: then the retry's failure is the result). Reported: the
/// stages in the order they ran, the retry's prefixed "retry "; `last` and `succeeded` are the
/// finished attempt's.
HomotopyResult solve_fine_attempts(StageSequence& first, StageSequence& retry,
                                   double coarse_objective);

/// The schedule on the coarse grid of the mesh continuation: `schedule` with grid `coarse`, the
/// power and objective stages warm-started 1e-3 off their bounds (IPOPT's default 1e-9).
std::vector<HomotopyStage> coarse_grid_stages(std::vector<HomotopyStage> schedule);

/// The schedule of a solve started from a solution: the objective and final stages only.
std::vector<HomotopyStage> final_stages(const std::vector<HomotopyStage>& schedule);

/// The schedule of a solve started from a solution on the problem's grid (`awefarm solve
/// --start`: the steps of power curves and Pareto fronts): final_stages. With the start's
/// multipliers (`with_multipliers`) the objective stage's barrier starts at 1e-4 and the stages
/// keep the schedule's settings. From its primal values alone the start is what the fine grid's
/// objective stage starts from in the mesh continuation (a primal point, μ_init 1e-2), and the
/// stages get that stage's settings (fine_grid_stages: MUMPS pivot tolerance 1e-3 with the
/// stage's settings before it as the fallback, workspace 80 %, mu_max = mu_init). Case B's
/// free-cylinder power curve (primal starts): 1,543 → 993 iterations; its Pareto front
/// (multiplier starts) measured worse with them (docs/solver.md, "Warm starts from a solution").
std::vector<HomotopyStage> start_point_stages(const std::vector<HomotopyStage>& schedule,
                                              bool with_multipliers);

/// How the fine grid of the mesh continuation starts.
enum class FineStart {
  /// First the feasible fine-grid orbit nearest to the resampled coarse optimum (the
  /// `fictitious` stage's tracking with phase fixing on, primal start), then the objective
  /// stage from the tracked orbit alone (primal warm start). The power-density problems: with
  /// `multipliers` case B's fine objective stage reached another optimum (PD −1.6 %).
  tracked,
  /// The objective stage directly from the resampled coarse optimum with its multipliers
  /// carried to the fine grid (PeriodicOcp::resample_duals_from, warm start). The
  /// average-power problems: AP2 fine stages 66 → 35 iterations, the same optimum.
  multipliers
};

/// The fine-grid schedule of the mesh continuation: the start of `start`, then the objective
/// and final stages (the tracking stage of `tracked` converged to 1e-8); on every fine stage
/// MUMPS's workspace 80 % above its estimate (the schedule's 20 % made IPOPT repeat two
/// factorisations per stage; identical iterates) and its pivot tolerance 1e-3, with the
/// stage's settings before that as the fallback if the stage fails; on the stage and its
/// fallback IPOPT's barrier parameter capped at their mu_init (mu_max = mu_init). The objective
/// stage of `multipliers` is warm-started 1e-2 off its bounds (docs/solver.md, "Fine-grid
/// settings").
std::vector<HomotopyStage> fine_grid_stages(const std::vector<HomotopyStage>& schedule,
                                            FineStart start = FineStart::tracked);

/// The fine-grid schedule of the retry after a lost first attempt that started with `first`
/// (solve_fine_attempts): fine_grid_stages of the other start, except that the multiplier
/// start's objective stage keeps IPOPT's warm-start pushes (1e-9) as the retry. With the pushes
/// of 1e-3 case D at tether safety factor 3 (its first attempt loses the orbit) needed 1103 +
/// 157 retry iterations (Solved_To_Acceptable_Level, PD 9.14372); with 1e-9, 21 + 1 (PD
/// 9.15142; docs/solver.md, "Lost orbit and retry").
std::vector<HomotopyStage> retry_grid_stages(const std::vector<HomotopyStage>& schedule,
                                             FineStart first);

/// `stages` (fine_grid_stages, retry_grid_stages) on an intermediate grid of `intervals`
/// intervals of the mesh continuation (StageGrid::intermediate).
std::vector<HomotopyStage> intermediate_grid_stages(std::vector<HomotopyStage> stages,
                                                    int intervals);

}  // namespace awefarm::study
