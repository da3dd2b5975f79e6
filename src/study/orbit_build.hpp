#pragma once
// The parts of study::solve_orbit (internal to the study layer): the problem builder, the
// continuation strategy that runs on it, and the checks of its solution.

#include <memory>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"
#include "awefarm/ocp/periodic_ocp.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::study::detail {

/// Problem builder: the model, its tapes and the problem's transcription of one validated
/// OrbitProblem (their own construction checks are invariants here), the guess it starts from, and
/// how every transcription of it is prepared (initial point and fixed θ).
class OrbitBuild {
 public:
  explicit OrbitBuild(const OrbitProblem& problem);
  OrbitBuild(const OrbitBuild&) = delete;
  OrbitBuild& operator=(const OrbitBuild&) = delete;

  const OrbitProblem& problem() const { return problem_; }
  const model::SystemParams& params() const { return params_; }
  const model::Architecture& architecture() const { return model_->architecture(); }
  const model::SystemModel& model() const { return *model_; }
  /// The transcription on the problem's grid.
  ocp::PeriodicOcp& nlp() { return *nlp_; }
  const ocp::PeriodicOcp& nlp() const { return *nlp_; }
  /// The circular-orbit guess with the problem's fixed values (R, θe, a = 0 without induction).
  const CircularOrbitParams& guess() const { return guess_; }

  /// Another transcription of the same model (the coarse grid of the mesh continuation).
  std::unique_ptr<ocp::PeriodicOcp> transcription(int n_intervals) const;
  /// The circular-orbit guess (guess()) on transcription `o`.
  std::vector<double> circular_guess(const ocp::PeriodicOcp& o) const;
  /// Sets the initial point w0 (scaled) of `o` and fixes the θ that the problem holds.
  void prepare(ocp::PeriodicOcp& o, std::vector<double> w0) const;

 private:
  const OrbitProblem& problem_;
  model::SystemParams params_;
  std::unique_ptr<model::SystemModel> model_;
  std::unique_ptr<model::ModelFunctions> fns_;
  std::unique_ptr<ocp::PeriodicOcp> nlp_;
  CircularOrbitParams guess_;
};

/// The outcome of the continuation strategy.
struct ContinuationOutcome {
  HomotopyResult homotopy;
  /// The transcription the last solve ran on (the coarse one if the coarse homotopy failed).
  const ocp::PeriodicOcp* solved_on = nullptr;
  double build_time = 0;  ///< transcriptions and guesses built during the strategy [s]
  /// The builder of `solved_on` (run_continuation_with_fallback: the fallback's after one).
  const OrbitBuild* build = nullptr;
};

/// Continuation strategy: the homotopy on the problem's grid from the circular guess; or, with
/// the mesh continuation, the homotopy on the coarse grid and the fine-grid stages from its
/// resampled optimum; or, from a given start point, the objective and final stages only.
/// `coarse` receives the coarse transcription (it must outlive the outcome).
ContinuationOutcome run_continuation(OrbitBuild& build, const StageProgress& progress,
                                     std::unique_ptr<ocp::PeriodicOcp>& coarse);

/// The fallback of the tracking stage (DynamicsSlacks::fallback; docs/solver.md, "Dynamics
/// slacks"): a cold homotopy of a `fallback` problem that stopped in its first stage, `tracking`
/// (coarse or not), with any status but a stop the caller asked for (User_Requested_Stop):
/// failed, or past the tracking budget (its iteration limit).
bool tracking_abandoned(const OrbitProblem& problem, const HomotopyResult& homotopy);

/// What the fallback builds: the problem with DynamicsSlacks::always, its builder and its coarse
/// transcription (they must outlive the outcome).
struct TrackingFallback {
  std::unique_ptr<OrbitProblem> problem;
  std::unique_ptr<OrbitBuild> build;
  std::unique_ptr<ocp::PeriodicOcp> coarse;
};

/// run_continuation, and if its tracking stage was abandoned (tracking_abandoned) the whole
/// continuation once more from the same guess with DynamicsSlacks::always, on transcriptions with
/// the slacks (`fallback`). Reported: the abandoned stage, then the fallback's stages with the
/// prefix "fallback " (also in `progress`); the result, `solved_on` and `build` are the
/// fallback's.
ContinuationOutcome run_continuation_with_fallback(OrbitBuild& build, const StageProgress& progress,
                                                   std::unique_ptr<ocp::PeriodicOcp>& coarse,
                                                   TrackingFallback& fallback);

/// Solution checks: every model constraint, the objective and the induction relation
/// re-evaluated from the sampled grid of `sol` (not taken from the solver), and the swept-area
/// overlap of the reel-out paths. Needs sol.x, sol.phase, sol.radius, sol.induction.
void check_solution(const OrbitBuild& build, const ocp::PeriodicOcp& onlp,
                    std::span<const double> w, OrbitSolution& sol);

}  // namespace awefarm::study::detail
