#include "awefarm/study/continuation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::study {

namespace {
/// The `slacks` stage's weight of the dynamics slacks' penalty (OcpOptions::dynamics_slacks),
/// against the tracking weight 1 and the fictitious inputs' 1e-2. With 1e3 the stage ended in
/// IPOPT's restoration phase (Restoration_Failed) from 2 of the first 16 guesses of
/// bench/guess_robustness; with 10 those solve (docs/notes/guess-robustness.md).
constexpr double kSlackWeight = 10;
/// The five warm-start pushes of `s` (bounds, slacks, multipliers) set to `push`.
void set_warm_start_push(solver::IpoptSettings& s, double push) {
  s.warm_start_bound_push = s.warm_start_bound_frac = push;
  s.warm_start_slack_bound_push = s.warm_start_slack_bound_frac = push;
  s.warm_start_mult_bound_push = push;
}
constexpr EnumNames<StageId, 7> kStageNames{{{StageId::tracking, "tracking"},
                                             {StageId::fictitious, "fictitious"},
                                             {StageId::power, "power"},
                                             {StageId::objective, "objective"},
                                             {StageId::final_solve, "final"},
                                             {StageId::resampled, "resampled"},
                                             {StageId::slacks, "slacks"}}};
constexpr EnumNames<DynamicsSlacks, 3> kSlackModes{{{DynamicsSlacks::fallback, "fallback"},
                                                    {DynamicsSlacks::always, "always"},
                                                    {DynamicsSlacks::off, "off"}}};
}  // namespace

std::string_view to_string(StageId id) { return enum_name(kStageNames, id); }
std::string_view to_string(DynamicsSlacks mode) { return enum_name(kSlackModes, mode); }
DynamicsSlacks dynamics_slacks_from_string(std::string_view s, std::string_view field) {
  return enum_from_name(kSlackModes, s, field);
}

std::string HomotopyStage::name() const {
  const std::string n(to_string(id));
  if (grid == StageGrid::intermediate) return "grid " + std::to_string(intervals) + " " + n;
  return grid == StageGrid::coarse ? "coarse " + n : n;
}

int HomotopyResult::total_iterations() const {
  int n = 0;
  for (const auto& s : stages) n += s.iterations;
  return n;
}
double HomotopyResult::total_time() const {
  double t = 0;
  for (const auto& s : stages) t += s.wall_time;
  return t;
}

const StageReport* HomotopyResult::failed_stage() const {
  const bool fell_back = std::any_of(stages.begin(), stages.end(), [](const StageReport& s) {
    return s.name.starts_with("fallback ");
  });
  for (const auto& s : stages)
    if (!s.succeeded && (!fell_back || s.name.starts_with("fallback "))) return &s;
  return nullptr;
}

void IpoptOverrides::apply(solver::IpoptSettings& s) const {
  if (print_level) s.print_level = *print_level;
  if (linear_solver) s.linear_solver = *linear_solver;
  if (!hsl_library.empty()) s.hsl_library = hsl_library;
  for (const auto& [k, v] : int_options) s.int_options[k] = v;
  for (const auto& [k, v] : double_options) s.double_options[k] = v;
  for (const auto& [k, v] : string_options) s.string_options[k] = v;
}
void IpoptOverrides::apply(HomotopyStage& st) const {
  apply(st.ipopt);
  if (st.fallback) apply(*st.fallback);
}

std::vector<HomotopyStage> default_schedule(int max_iter, ocp::ObjectiveKind objective,
                                            bool dynamics_slacks) {
  std::vector<HomotopyStage> s;
  solver::IpoptSettings loose;
  loose.max_iter = max_iter;
  loose.tol = 1e-4;
  loose.mu_init = 1.0;
  loose.mu_target = 0.0;
  loose.warm_start = false;
  loose.acceptable_iter = 5;
  loose.mu_strategy = solver::MuStrategy::adaptive;
  // MUMPS ordering AMD: case B on 10 intervals solved in 38 s against 87 s with MUMPS's automatic
  // choice (same iterates, ~2x less time per factorisation; docs/solver.md).
  loose.int_options["mumps_pivot_order"] = 0;
  // MUMPS workspace: IPOPT's default mumps_mem_percent = 1000 makes MUMPS allocate (and the
  // kernel zero) 10x its estimated workspace at every factorisation: a third of the CPU time was
  // system time. 20 % headroom: case B on 10 intervals 41 s -> 19 s, the AP2 power orbit
  // 20.6 s -> 12.4 s, same iterates (docs/solver.md). IPOPT enlarges it if MUMPS asks for more.
  loose.int_options["mumps_mem_percent"] = 20;
  // 1. Tracking of the initial guess; fictitious inputs carry what the guess lacks (γ = 1).
  HomotopyStage track{StageId::tracking, StageGrid::problem, {}, loose};
  track.settings.gamma = 1.0;
  track.settings.power_weight = 0.0;
  track.settings.tracking_weight = 1.0;
  track.settings.fictitious_weight = 1e-2;
  track.settings.phase_fix = false;
  track.settings.freeze_cylinder = true;
  if (dynamics_slacks) {
    // 0. The DAE rows' slacks carry what the fictitious inputs cannot (the guess's residual at
    // each collocation point, the nodes without fictitious inputs): this stage starts feasible,
    // and `tracking` starts from its optimum (docs/solver.md, "Dynamics slacks").
    HomotopyStage slacks = track;
    slacks.id = StageId::slacks;
    slacks.settings.slack_weight = kSlackWeight;
    s.push_back(slacks);
  }
  s.push_back(track);
  // 2. Fictitious inputs removed: the true model (γ = 0), still tracking.
  HomotopyStage fict = track;
  fict.id = StageId::fictitious;
  fict.settings.gamma = 0.0;
  fict.ipopt.warm_start = true;
  fict.ipopt.mu_init = 1e-2;
  s.push_back(fict);
  // 3. Power objective (average power at the current R), tracking faded out, phase fixing on.
  HomotopyStage power = fict;
  power.id = StageId::power;
  power.settings.power_weight = 1.0;
  power.settings.tracking_weight = 1e-3;
  power.settings.phase_fix = true;
  power.settings.power_instead_of_density = true;
  s.push_back(power);
  // 4. The problem's objective (power density with R free, or average power).
  HomotopyStage dens = power;
  dens.id = StageId::objective;
  dens.settings.tracking_weight = 0.0;
  dens.settings.power_instead_of_density = false;
  dens.settings.freeze_cylinder = false;
  s.push_back(dens);
  // 5. Final: same problem, full accuracy.
  HomotopyStage fin = dens;
  fin.id = StageId::final_solve;
  fin.ipopt.tol = 1e-8;
  fin.ipopt.mu_init = 1e-4;
  fin.allow_acceptable = false;
  // The final stage must reach tol: no stop at IPOPT's "acceptable" level (the intermediate
  // stages' acceptable_iter = 5 ended case C's final stage after 5 iterations at 1e-5).
  fin.ipopt.acceptable_iter = 0;
  s.push_back(fin);
  if (objective == ocp::ObjectiveKind::average_power) {
    // Monotone μ on the stages with R frozen: AP2 (10 → 40 intervals) coarse fictitious 75 → 29
    // and power 105 → 46 iterations, the same optimum (4728.776 W to 1e-9). Not for the power
    // density: case B's power stage then ended infeasible, and with monotone μ on the objective
    // stage (R free) B ran away to R → 5e6 m (docs/solver.md).
    for (auto& st : s)
      if (st.id == StageId::fictitious || st.id == StageId::power)
        st.ipopt.mu_strategy = solver::MuStrategy::monotone;
  }
  return s;
}

std::vector<HomotopyStage> coarse_grid_stages(std::vector<HomotopyStage> schedule) {
  for (auto& st : schedule) {
    st.grid = StageGrid::coarse;
    // The power and objective stages start from the optimum of another problem (the tracking,
    // then the power at a frozen cylinder) and leave its active bounds. Their warm start is
    // pushed 1e-3 off the bounds: with IPOPT's 1e-9 the iterates stay on them and the stages
    // crawl with steps cut by the fraction-to-the-boundary rule. Case B: power 118 → 51,
    // objective 181 → 67 iterations at the same coarse optimum (docs/solver.md, "Coarse-grid
    // settings"). Not on the single-grid homotopy: there the objective stage of a small case A
    // ran away to R → 7e6 m with it.
    if (st.id == StageId::power || st.id == StageId::objective) set_warm_start_push(st.ipopt, 1e-3);
  }
  return schedule;
}

std::vector<HomotopyStage> final_stages(const std::vector<HomotopyStage>& schedule) {
  auto out = schedule;
  std::erase_if(out, [](const HomotopyStage& s) {
    return s.id != StageId::objective && s.id != StageId::final_solve;
  });
  return out;
}

namespace {
/// MUMPS workspace on the fine grid: 80 % above MUMPS's estimate instead of the schedule's 20 %
/// (IPOPT had to double the 20 % twice in every fine stage, repeating a factorisation each
/// time). Measured on the paper grids: identical iterates, fine factorisations A 80 → 77,
/// C 81 → 78 per solve (docs/solver.md, "Fine-grid settings"). An override of the problem's
/// (IpoptOverrides) is applied after this.
void fine_grid_workspace(std::vector<HomotopyStage>& fine) {
  for (auto& st : fine) {
    st.ipopt.int_options["mumps_mem_percent"] = 80;
    if (st.fallback) st.fallback->int_options["mumps_mem_percent"] = 80;
  }
}

/// The fine grid's stages start at the resampled coarse optimum: IPOPT's adaptive barrier
/// parameter capped at each stage's mu_init (mu_max = mu_init, on the stage and its fallback;
/// the problem's IPOPT overrides are applied after this and win). Without the cap, case A's
/// tracking stage (mu_init 1e-2, bound multipliers started at IPOPT's 1) ran at μ ≈ 1.25 for 35
/// iterations and left its start (inf_pr 0.2 → 50): 79 iterations, 22 with it; case E's
/// objective stage reached μ = 0.5 (63 → 48 iterations). Same optima on the paper cases and the
/// awebox-HEAD scenario (docs/solver.md, "Fine-grid settings"). Not on the coarse stages: the cap
/// also narrows the adaptive rule's search for μ, which changed case A's fictitious stage and sent
/// its objective stage to R → 4e6 m, and moved the awebox-HEAD scenario's coarse orbit (PD −0.8 %).
void fine_grid_barrier(std::vector<HomotopyStage>& fine) {
  for (auto& st : fine) {
    st.ipopt.double_options["mu_max"] = st.ipopt.mu_init;
    if (st.fallback) st.fallback->double_options["mu_max"] = st.fallback->mu_init;
  }
}

/// MUMPS pivot tolerance 1e-3 (IPOPT's default 1e-6) on every fine stage, with the stage's own
/// settings as the fallback if a stage fails. Larger pivots give fewer inertia corrections
/// (against 1e-6: case D's fine objective stage 206 → 40 iterations, 3.6 → 1.25 factorisations
/// per iteration) and more accurate factors, so fewer refinement solves (against 1e-4: case B's
/// fine objective stage 6.5 → 3.2 solves per iteration at the same iterations); the same optima
/// on the paper cases, AP2, M-AWES AP2 and the awebox-HEAD scenario (docs/solver.md, "Fine-grid
/// settings"). On the coarse grid 1e-4 sent case A's objective stage to its iteration limit,
/// 1e-3 and 1e-2 to R → 5e6 m.
void fine_grid_pivots(std::vector<HomotopyStage>& fine) {
  for (auto& st : fine) {
    st.fallback = st.ipopt;
    st.ipopt.double_options["mumps_pivtol"] = 1e-3;
  }
}

/// The settings every fine-grid stage gets, whichever the start: the pivots (whose fallback is
/// the stage's settings so far), then the workspace and the barrier cap on both.
void fine_grid_settings(std::vector<HomotopyStage>& fine) {
  fine_grid_pivots(fine);
  fine_grid_workspace(fine);
  fine_grid_barrier(fine);
}
}  // namespace

std::vector<HomotopyStage> start_point_stages(const std::vector<HomotopyStage>& schedule,
                                              bool with_multipliers) {
  auto stages = final_stages(schedule);
  AWEFARM_DEMAND(!stages.empty());
  stages.front().ipopt.mu_init = with_multipliers ? 1e-4 : 1e-2;
  if (!with_multipliers) fine_grid_settings(stages);
  return stages;
}

std::vector<HomotopyStage> fine_grid_stages(const std::vector<HomotopyStage>& schedule,
                                            FineStart start) {
  if (start == FineStart::multipliers) {
    // The objective stage from the resampled point with the coarse optimum's multipliers
    // (solve_homotopy's start): primal-dual warm start.
    auto fine = final_stages(schedule);
    AWEFARM_DEMAND(!fine.empty());
    fine.front().ipopt.warm_start = true;
    fine.front().ipopt.mu_init = 1e-2;
    // It starts at the optimum of another grid and leaves its active bounds: pushed 1e-2 off
    // them (IPOPT's 1e-9 → 1e-3: M-AWES AP2 167 → 159 iterations; 1e-3 → 1e-2: AP2's objective
    // stage 40 → 18, with 3e-3 20, 3e-2 19, 1e-1 18; M-AWES AP2 18 → 17; the same optima to
    // 2e-9; docs/solver.md, "Fine-grid settings"). The power density's retry keeps IPOPT's
    // pushes (retry_grid_stages).
    set_warm_start_push(fine.front().ipopt, 1e-2);
    fine_grid_settings(fine);
    return fine;
  }
  // Without the tracking stage the fine objective stage of case A (20 → 100 intervals) wandered
  // from the resampled point, which is infeasible by ~1 on the fine grid, to an orbit with
  // P̄ ≈ 0.
  const auto fict = std::find_if(schedule.begin(), schedule.end(),
                                 [](const auto& s) { return s.id == StageId::fictitious; });
  AWEFARM_DEMAND(fict != schedule.end());
  auto track = *fict;
  track.id = StageId::resampled;
  // The adaptive μ of the objective stages (the fine tracking was measured with it).
  const auto obj = std::find_if(schedule.begin(), schedule.end(),
                                [](const auto& s) { return s.id == StageId::objective; });
  if (obj != schedule.end()) track.ipopt.mu_strategy = obj->ipopt.mu_strategy;
  track.grid = StageGrid::problem;
  track.settings.phase_fix = true;
  // Primal start only: the multipliers the start carries (the coarse optimum's) belong to the
  // objective, not to this tracking problem.
  track.ipopt.warm_start = false;
  track.ipopt.mu_init = 1e-2;
  // Converged to the final tolerance: the tracked orbit is the unique start of the objective
  // stage whatever the coarse path (with the loose 1e-4 two coarse paths to the same coarse
  // optimum sent case B's fine objective stage to two optima, PD 9.5382 and 9.5342).
  track.ipopt.tol = 1e-8;
  track.ipopt.acceptable_iter = 0;
  auto fine = final_stages(schedule);
  AWEFARM_DEMAND(!fine.empty());
  // The objective stage starts from the tracked orbit alone: the tracking stage's multipliers
  // belong to another objective (with them case B's fine objective stage took 282 + 149
  // iterations instead of 54 + 21). The coarse optimum's multipliers pushed off their bounds by
  // 1e-3 saved iterations with the tether safety factor 3, but with the reading's 10 they cost B
  // 5 iterations and 4e-4 of its PD and make D lose its orbit: not the default (docs/solver.md,
  // "Mesh continuation"; the measurements in docs/notes/solver-rounds.md).
  fine.front().ipopt.warm_start = false;
  fine.front().ipopt.mu_init = 1e-2;
  fine.insert(fine.begin(), track);
  fine_grid_settings(fine);
  return fine;
}

std::vector<HomotopyStage> retry_grid_stages(const std::vector<HomotopyStage>& schedule,
                                             FineStart first) {
  if (first == FineStart::multipliers) {
    auto retry = fine_grid_stages(schedule, FineStart::tracked);
    for (auto& st : retry) st.retry = true;
    return retry;
  }
  auto retry = fine_grid_stages(schedule, FineStart::multipliers);
  const solver::IpoptSettings ipopt_default;
  for (auto& st : retry) {
    st.retry = true;
    if (st.id != StageId::objective) continue;
    set_warm_start_push(st.ipopt, ipopt_default.warm_start_bound_push);
    if (st.fallback) set_warm_start_push(*st.fallback, ipopt_default.warm_start_bound_push);
  }
  return retry;
}

std::vector<HomotopyStage> intermediate_grid_stages(std::vector<HomotopyStage> stages,
                                                    int intervals) {
  for (auto& st : stages) {
    st.grid = StageGrid::intermediate;
    st.intervals = intervals;
  }
  return stages;
}

HomotopyResult solve_homotopy(ocp::PeriodicOcp& ocp, const std::vector<HomotopyStage>& schedule,
                              StageProgress progress, const solver::WarmStart* start) {
  HomotopyRun run(ocp, schedule, std::move(progress), start);
  run.run_through(std::nullopt);
  return run.result();
}

bool StageSequence::failed() const {
  const auto& st = result().stages;
  return !st.empty() && !st.back().succeeded;
}

bool StageSequence::finished() const { return failed() || result().stages.size() == size(); }

HomotopyRun::HomotopyRun(ocp::PeriodicOcp& ocp, std::vector<HomotopyStage> schedule,
                         StageProgress progress, const solver::WarmStart* start)
    : ocp_(ocp),
      schedule_(std::move(schedule)),
      progress_(std::move(progress)),
      reference_(ocp.initial_point_ref()),
      point_(ocp.initial_point_ref()) {
  if (start) {
    start_ = *start;
    warm_ = *start;
    have_warm_ = true;
  }
}

void HomotopyRun::run_through(std::optional<StageId> until) {
  if (failed()) return;
  if (next_ == schedule_.size()) {
    result_.succeeded = true;  // an empty schedule, or one run to its end before
    return;
  }
  // This run's state on the shared transcription (another run may have used it since).
  ocp_.set_reference(reference_);
  ocp_.set_initial_point(point_);
  while (next_ < schedule_.size()) {
    const auto& st = schedule_[next_++];
    ocp_.set_stage(st.settings);
    if (ocp_.num_slacks() > 0) {
      // A cold stage with dynamics slacks starts where every DAE row holds; a stage without
      // them starts with them at 0 (their bounds).
      if (st.settings.slack_weight > 0 && !have_warm_) {
        point_ = ocp_.with_residuals_in_slacks(point_);
      } else if (st.settings.slack_weight == 0) {
        point_ = ocp_.with_residuals_in_slacks(point_, /*zero=*/true);
        if (have_warm_) warm_.w = ocp_.with_residuals_in_slacks(warm_.w, /*zero=*/true);
      }
      ocp_.set_initial_point(point_);
    }
    const std::string name = st.name();
    solver::ProgressCallback cb;
    if (progress_) cb = [&](const solver::IterationInfo& it) { return progress_(name, it); };
    // One watch for the stage and its fallback.
    std::optional<DegenerateOrbitWatch> watch;
    if ((lost_reference_ || watch_from_start_) && st.id == StageId::objective) {
      cb = [&](const solver::IterationInfo& it) {
        if (!lost_reference_ && it.iter == 0) lost_reference_ = it.objective;
        if (lost_reference_ && !watch) watch.emplace(*lost_reference_);
        if (watch && watch->lost(it)) {
          result_.stopped_lost = true;
          return false;
        }
        return progress_ ? progress_(name, it) : true;
      };
    }
    // The multipliers of the schedule's start (with the current primal point), if asked for.
    solver::WarmStart mixed;
    const bool use_start_duals = st.start_duals && start_ && !start_->lambda.empty() && have_warm_;
    if (use_start_duals) {
      mixed = *start_;
      mixed.w = warm_.w;
    }
    const solver::WarmStart* stage_warm = use_start_duals ? &mixed : &warm_;
    solver::SolveResult r =
        solver::solve(ocp_, st.ipopt, have_warm_ && st.ipopt.warm_start ? stage_warm : nullptr, cb);
    StageReport rep = solver::stage_report(name, r, st.allow_acceptable);
    if (!rep.succeeded && st.fallback && r.status != solver::SolveStatus::kUserRequestedStop) {
      // The fast attempt failed: the same stage from the same start with the safe settings.
      const StageReport first = rep;
      r = solver::solve(ocp_, *st.fallback,
                        have_warm_ && st.fallback->warm_start ? stage_warm : nullptr, cb);
      rep = solver::stage_report(name, r, st.allow_acceptable);
      rep.attempts = 2;
      rep.iterations += first.iterations;
      rep.wall_time += first.wall_time;
      rep.callback_time += first.callback_time;
      rep.factorizations += first.factorizations;
      rep.factorization_time += first.factorization_time;
      rep.linear_solves += first.linear_solves;
      rep.linear_solve_time += first.linear_solve_time;
      rep.factorization_flops += first.factorization_flops;
      rep.estimated_factorization_flops += first.estimated_factorization_flops;
      rep.delayed_pivots += first.delayed_pivots;
      rep.history.insert(rep.history.begin(), first.history.begin(), first.history.end());
    }
    result_.stages.push_back(rep);
    const bool ok = rep.succeeded;
    if (ok) {
      warm_ = solver::warm_start_from(r);
      have_warm_ = true;
      point_ = r.w;
      ocp_.set_initial_point(r.w);
    }
    result_.last = std::move(r);
    if (!ok) return;
    if (until && st.id == *until) break;
  }
  result_.succeeded = next_ == schedule_.size();
}

bool lost_orbit(double coarse_objective, double fine_objective) {
  return coarse_objective < 0 && fine_objective > 0.5 * coarse_objective;
}

bool near_degenerate_orbit(double coarse_objective, const solver::IterationInfo& it) {
  return coarse_objective < 0 && std::abs(it.objective) <= 0.05 * std::abs(coarse_objective);
}

HomotopyResult solve_fine_attempts(StageSequence& first, StageSequence& retry,
                                   double coarse_objective) {
  HomotopyResult out;
  // Runs `s` on and appends the stages it ran to the report.
  auto run = [&](StageSequence& s, std::optional<StageId> until) {
    const std::size_t n0 = s.result().stages.size();
    s.run_through(until);
    const auto& st = s.result().stages;
    for (std::size_t i = n0; i < st.size(); ++i) {
      out.stages.push_back(st[i]);
      if (&s == &retry) out.stages.back().name = "retry " + st[i].name;
    }
  };
  auto lost = [&](const StageSequence& s) {
    if (s.result().stopped_lost) return true;
    return !s.result().stages.empty() && !s.failed() &&
           lost_orbit(coarse_objective, s.result().last.objective);
  };
  run(first, StageId::objective);
  if (!lost(first)) run(first, std::nullopt);
  StageSequence* kept = &first;
  if (lost(first)) {
    run(retry, StageId::objective);
    // A first attempt stopped at the degenerate orbit cannot be resumed.
    const bool first_resumable = !first.failed();
    if (!first_resumable ||
        (!retry.failed() && retry.result().last.objective < first.result().last.objective))
      kept = &retry;
    run(*kept, std::nullopt);
    if (kept == &retry && retry.failed() && first_resumable) {
      kept = &first;
      run(first, std::nullopt);
    }
  }
  out.last = kept->result().last;
  out.succeeded = kept->result().succeeded;
  return out;
}

}  // namespace awefarm::study
