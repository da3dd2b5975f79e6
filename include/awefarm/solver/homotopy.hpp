#pragma once
/// @file homotopy.hpp
/// The solve schedule (docs/formulation-ocp.md §5): tracking of the initial guess with fictitious inputs
/// (γ = 1) → fictitious inputs driven out (γ = 0) → power objective with the tracking term
/// faded out → final accurate solve. Every stage warm-starts from the previous primal-dual
/// point; a stage that does not succeed stops the schedule and is reported as failed
/// (Maximum_Iterations_Exceeded is a failure, unlike in awebox).

#include <functional>
#include <string>
#include <vector>

#include "awefarm/ocp/periodic_ocp.hpp"
#include "awefarm/solver/ipopt_solver.hpp"

namespace awefarm::solver {

struct HomotopyStage {
  std::string name;
  ocp::StageSettings settings;
  IpoptSettings ipopt;
  bool allow_acceptable = true;  ///< intermediate stages may end at the acceptable level
};

struct StageReport {
  std::string name;
  SolveStatus status = SolveStatus::kInternalError;
  std::string status_name;
  bool succeeded = false;
  int iterations = 0;
  double wall_time = 0, callback_time = 0;
  int factorizations = 0;           ///< MUMPS factorisations (SolveResult::factorizations)
  double factorization_time = 0;    ///< their wall time [s]
  int linear_solves = 0;            ///< MUMPS triangular solves
  double linear_solve_time = 0;     ///< their wall time [s]
  double objective = 0, primal_infeasibility = 0, dual_infeasibility = 0;
  std::string worst_constraint;  ///< where it failed (if it failed)
  double worst_violation = 0;
};

struct HomotopyResult {
  bool succeeded = false;          ///< every stage succeeded, the last one with Solve_Succeeded
  std::vector<StageReport> stages;
  SolveResult last;                ///< the last solve (failed or not)
  int total_iterations() const;
  double total_time() const;
};

/// Default schedule: tracking, fictitious inputs out, average power at fixed R, the problem's
/// objective, final accurate solve.
std::vector<HomotopyStage> default_schedule(int max_iter = 1000);

/// Called for every IPOPT iteration with the stage name; return false to stop.
using StageProgress = std::function<bool(const std::string& stage, const IterationInfo&)>;

/// Runs the schedule on `ocp` from its initial point (the tracking reference is that point);
/// `equilibrate` scales the constraint rows at that point first (PeriodicOcp::equilibrate_rows;
/// off by default: on case B it stalled the tracking stage at max_iter, IPOPT's own
/// gradient-based scaling works better here).
/// `start` (optional) warm-starts the first stage with its primal-dual point (the first stage
/// must have ipopt.warm_start set for the multipliers to be used).
HomotopyResult solve_homotopy(ocp::PeriodicOcp& ocp, const std::vector<HomotopyStage>& schedule,
                              StageProgress progress = {}, bool equilibrate = false,
                              const WarmStart* start = nullptr);

}  // namespace awefarm::solver
