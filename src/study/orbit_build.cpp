// Problem builder and continuation strategy of study::solve_orbit (src/study/orbit_build.hpp).
#include "orbit_build.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "awefarm/core/error.hpp"

namespace awefarm::study::detail {

namespace {

/// The model, the transcriptions and the guesses are built from a problem that passed
/// OrbitProblem::validate, which holds every rule that their own construction checks test
/// (physics::upscale's arguments, SystemModel's parameters and scaling hints, PeriodicOcp's
/// options and phases on each grid, circular_orbit_guess's guess for every start). Here those
/// checks are invariants: one that fails is a rule missing from the problem check, an internal
/// fault, not bad input.
template <class F>
auto part_of_checked_problem(F&& build) -> decltype(build()) {
  try {
    return build();
  } catch (const InputError& e) {
    throw InternalError(std::string("a rule missing from OrbitProblem::validate: ") + e.what());
  }
}

}  // namespace

OrbitBuild::OrbitBuild(const OrbitProblem& problem) : problem_(problem), params_(problem.system) {
  params_.aircraft = part_of_checked_problem([&] { return problem_aircraft(problem); });
  const auto arch = problem.tree();
  // Scaling hints from the guess: tether lengths, loop period and airspeed of the circular
  // orbit, the wind speed (problem_scaling_hints).
  const model::ScalingHints hints = problem_scaling_hints(problem);
  model_ = part_of_checked_problem(
      [&] { return std::make_unique<model::SystemModel>(arch, params_, hints); });
  fns_ = std::make_unique<model::ModelFunctions>(model::ModelFunctions::record(*model_));
  nlp_ = transcription(problem.ocp.n_intervals);
  guess_ = problem.guess;
  if (!params_.options.averaged_induction) guess_.induction = 0.0;
  if (problem.fixed_radius) guess_.radius = *problem.fixed_radius;
  if (problem.fixed_elevation) guess_.elevation = *problem.fixed_elevation;
}

std::unique_ptr<ocp::PeriodicOcp> OrbitBuild::transcription(int n_intervals) const {
  auto opt = problem_.ocp;
  opt.n_intervals = n_intervals;
  opt.dynamics_slacks = problem_.dynamics_slacks == DynamicsSlacks::always;
  return part_of_checked_problem(
      [&] { return std::make_unique<ocp::PeriodicOcp>(*model_, *fns_, opt); });
}

std::vector<double> OrbitBuild::circular_guess(const ocp::PeriodicOcp& o) const {
  return part_of_checked_problem([&] { return circular_orbit_guess(o, guess_); });
}

void OrbitBuild::prepare(ocp::PeriodicOcp& o, std::vector<double> w0) const {
  const auto& off = model_->offsets();
  const auto& opts = params_.options;
  o.set_initial_point(std::move(w0));
  if (problem_.fixed_radius) o.fix_theta(off.radius, *problem_.fixed_radius);
  if (problem_.fixed_elevation) o.fix_theta(off.elevation, *problem_.fixed_elevation);
  if (problem_.fixed_tether_diameter) o.fix_theta(off.diam_t, guess_.diam_t);
  if (!opts.averaged_induction) o.fix_theta(off.a, 0.0);
  if (!opts.flight_cylinder) {
    // Without the cylinder R and θe do not enter; keep them at their guess values.
    o.fix_theta(off.radius, o.theta_si(o.initial_point_ref(), off.radius));
    o.fix_theta(off.elevation, guess_.elevation);
  }
  if (!(opts.no_overlap && architecture().num_kites() >= 2))  // φ0: half plane or sectors
    o.fix_theta(off.phi0, o.theta_si(o.initial_point_ref(), off.phi0));
}

ContinuationOutcome run_continuation(OrbitBuild& build, const StageProgress& progress,
                                     std::unique_ptr<ocp::PeriodicOcp>& coarse) {
  using Clock = std::chrono::steady_clock;
  const auto& problem = build.problem();
  auto& nlp = build.nlp();
  ContinuationOutcome out;
  out.solved_on = &nlp;
  auto schedule = default_schedule(problem.max_iter, problem.ocp.objective,
                                   problem.dynamics_slacks == DynamicsSlacks::always);
  for (auto& s : schedule) {
    s.settings.induction = build.params().options.averaged_induction;
    problem.ipopt.apply(s);
  }
  // The fallback's budget (tracking_abandoned): IPOPT's iteration limit changes no iterate
  // before it, so a tracking stage within the budget is the stage of `off`, bit for bit.
  if (problem.dynamics_slacks == DynamicsSlacks::fallback &&
      schedule.front().id == StageId::tracking)
    schedule.front().ipopt.max_iter = std::min(problem.max_iter, problem.tracking_budget);

  if (problem.start) {
    // A previous solution of the same structure (Pareto sweeps): its SI values in this
    // problem's scales; the fixings then move R/θe to this problem's values. Warm-started with
    // the point's multipliers: as they are in the same scaling, carried into this one when the
    // point records its scaling hints (otherwise primal only).
    const auto& st = *problem.start;
    const auto& sc = nlp.scales();
    if (static_cast<int>(st.w_si.size()) != nlp.num_variables() || st.scales.size() != sc.size())
      throw InputError("start", fmt::format("{} variables", st.w_si.size()),
                       fmt::format("must match this problem's {} NLP variables (same architecture, "
                                   "intervals, degree and options)",
                                   nlp.num_variables()));
    if (!st.lambda.empty() && st.lambda.size() != static_cast<std::size_t>(nlp.num_constraints()))
      throw InputError("start", fmt::format("{} constraint multipliers (lambda)", st.lambda.size()),
                       fmt::format("must match this problem's {} NLP constraints (same "
                                   "architecture, intervals, degree and options)",
                                   nlp.num_constraints()));
    std::vector<double> w0(sc.size());
    for (std::size_t i = 0; i < sc.size(); ++i) w0[i] = st.w_si[i] / sc[i];
    build.prepare(nlp, std::move(w0));
    solver::WarmStart warm;
    warm.w = nlp.initial_point_ref();
    bool same_scales = problem.start_multipliers &&
                       st.lambda.size() == static_cast<std::size_t>(nlp.num_constraints());
    for (std::size_t i = 0; same_scales && i < st.scales.size(); ++i)
      same_scales = std::abs(st.scales[i] - nlp.scales()[i]) <= 1e-12 * std::abs(nlp.scales()[i]);
    if (same_scales) {
      warm.lambda = st.lambda;
      warm.z_l = st.z_l;
      warm.z_u = st.z_u;
    } else if (problem.start_multipliers && st.hints &&
               st.lambda.size() == static_cast<std::size_t>(nlp.num_constraints()) &&
               problem.ocp.objective == ocp::ObjectiveKind::average_power) {
      // Other scales (a neighbouring wind speed): the point's own transcription, rebuilt from
      // its scaling hints, gives the ratios that carry its multipliers into this scaling.
      // Average power only, as on the fine grid (run_continuation's FineStart): case E's power
      // density at 6 m/s from the 7 m/s optimum's rescaled multipliers ended on another
      // optimum, PD 1 % lower than from the primal point (docs/solver.md).
      const model::SystemModel m(build.model().architecture(), build.params(), *st.hints);
      const auto fns = model::ModelFunctions::record(m);
      ocp::PeriodicOcp from(m, fns, nlp.options());
      bool reproduced = from.scales().size() == st.scales.size();
      for (std::size_t i = 0; reproduced && i < st.scales.size(); ++i)
        reproduced = std::abs(st.scales[i] - from.scales()[i]) <= 1e-12 * std::abs(st.scales[i]);
      if (reproduced) {
        auto duals = nlp.rescale_duals_from(from, st.w_si, st.lambda, st.z_l, st.z_u);
        warm.lambda = std::move(duals.lambda);
        warm.z_l = std::move(duals.z_l);
        warm.z_u = std::move(duals.z_u);
        same_scales = true;  // multipliers of this scaling: the small barrier start below
      }
    }
    auto stages = start_point_stages(schedule, same_scales);
    for (auto& s : stages) problem.ipopt.apply(s);  // the problem's overrides win, as on the grids
    if (problem.schedule_hook) problem.schedule_hook(stages);
    HomotopyRun run(nlp, stages, progress, &warm);
    if (problem.watch_lost_orbit) run.watch_lost_orbit_from_start();
    run.run_through(std::nullopt);
    out.homotopy = run.result();
    return out;
  }

  const int coarse_n = problem.coarse_intervals;
  if (!(coarse_n > 0 && coarse_n < problem.ocp.n_intervals)) {
    build.prepare(nlp, build.circular_guess(nlp));
    if (problem.schedule_hook) problem.schedule_hook(schedule);
    out.homotopy = solve_homotopy(nlp, schedule, progress);
    return out;
  }

  // Mesh continuation: the whole homotopy on the coarse grid, then on the fine grid from the
  // resampled coarse optimum (primal warm start): first the feasible fine-grid orbit nearest
  // to it (tracking, the true model, phase fixing on, cylinder frozen), then the objective and
  // final stages (fine_grid_stages).
  coarse = build.transcription(coarse_n);
  build.prepare(*coarse, build.circular_guess(*coarse));
  // Average power: the fine objective stage from the coarse optimum's multipliers (AP2 fine
  // stages 66 → 35 iterations, the M-AWES AP2 scenario 55 → 36, the same optima); the power
  // density (R free, several local optima) keeps the tracked start (case B reached another
  // optimum from the multipliers; docs/solver.md).
  // The other start is the retry when the first loses the orbit (below).
  const FineStart start = problem.ocp.objective == ocp::ObjectiveKind::average_power
                              ? FineStart::multipliers
                              : FineStart::tracked;
  // One level per intermediate grid (OrbitProblem::intermediate_intervals), then the problem's
  // grid; each runs the fine-grid stages and their retry from the previous level's resampled
  // optimum.
  struct Level {
    int intervals = 0;
    std::vector<HomotopyStage> stages, retry;
  };
  std::vector<Level> levels;
  for (const int n : problem.intermediate_intervals)
    levels.push_back({n, intermediate_grid_stages(fine_grid_stages(schedule, start), n),
                      intermediate_grid_stages(retry_grid_stages(schedule, start), n)});
  levels.push_back({problem.ocp.n_intervals, fine_grid_stages(schedule, start),
                    retry_grid_stages(schedule, start)});
  schedule = coarse_grid_stages(std::move(schedule));
  // The problem's IPOPT overrides win over the fine grid's own settings too.
  for (auto& level : levels) {
    for (auto& s : level.stages) problem.ipopt.apply(s);
    for (auto& s : level.retry) problem.ipopt.apply(s);
  }
  if (problem.schedule_hook) {
    problem.schedule_hook(schedule);
    for (auto& level : levels) {
      problem.schedule_hook(level.stages);
      problem.schedule_hook(level.retry);
    }
  }
  out.solved_on = coarse.get();
  out.homotopy = solve_homotopy(*coarse, schedule, progress);
  if (!out.homotopy.succeeded) return out;
  for (auto& level : levels) {
    // The previous level's optimum (on `coarse`) resampled onto this level's grid.
    const bool last_level = &level == &levels.back();
    const auto t1 = Clock::now();
    std::unique_ptr<ocp::PeriodicOcp> grid =
        last_level ? nullptr : build.transcription(level.intervals);
    ocp::PeriodicOcp& target = last_level ? nlp : *grid;
    build.prepare(target, target.resample_from(*coarse, out.homotopy.last.w));
    solver::WarmStart warm;
    warm.w = target.initial_point_ref();
    {
      // The previous optimum's multipliers on this grid, for the stages that ask for them
      // (HomotopyStage::start_duals, or a first stage with ipopt.warm_start).
      const auto& last = out.homotopy.last;
      if (!last.lambda.empty() && !last.z_l.empty() && !last.z_u.empty()) {
        auto duals = target.resample_duals_from(*coarse, last.lambda, last.z_l, last.z_u);
        warm.lambda = std::move(duals.lambda);
        warm.z_l = std::move(duals.z_l);
        warm.z_u = std::move(duals.z_u);
      }
    }
    out.build_time += std::chrono::duration<double>(Clock::now() - t1).count();
    // A fine-grid attempt that loses the previous grid's orbit (study::lost_orbit) is not
    // finished: the check runs after its objective stage, before its final stage (and once more
    // at its end). Measured: case D with the anticollision distance 3.3 b, 10 → 40 intervals,
    // left the coarse orbit (PD 9.1) within ten iterations of the tracked start's objective stage
    // and converged to R = 2056 m, PD 0.00 (248 iterations; its final stage then took 275 more);
    // from the coarse optimum's multipliers the same stages reach PD 9.15 (docs/solver.md, "Lost
    // orbit and retry"). The retry is the other start from the same resampled point and
    // multipliers.
    HomotopyRun first(target, level.stages, progress, &warm);
    HomotopyRun retry(target, level.retry, progress, &warm);
    // The first attempt's objective stage stops at the degenerate orbit (DegenerateOrbitWatch:
    // the awebox-HEAD scenario's spent 272 iterations there unwatched, now 26; docs/solver.md,
    // "Lost orbit and retry"); the retry runs to its end.
    const double reference = out.homotopy.last.objective;
    first.watch_lost_orbit(reference);
    auto fine = solve_fine_attempts(first, retry, reference);
    if (!fine.last.w.empty()) target.set_initial_point(fine.last.w);  // the kept attempt's point
    out.homotopy.stages.insert(out.homotopy.stages.end(), fine.stages.begin(), fine.stages.end());
    out.homotopy.last = std::move(fine.last);
    out.homotopy.succeeded = fine.succeeded;
    // The next level resamples from this one (and a failed level is the one solved on).
    if (grid) coarse = std::move(grid);
    out.solved_on = &target;
    if (!fine.succeeded) return out;
  }
  return out;
}

bool tracking_abandoned(const OrbitProblem& problem, const HomotopyResult& homotopy) {
  if (problem.dynamics_slacks != DynamicsSlacks::fallback || problem.start) return false;
  if (homotopy.stages.size() != 1) return false;  // it got past its first stage, or never ran
  const auto& st = homotopy.stages.front();
  // A stop asked for by the caller (an interrupted run) is not the tracking's failure.
  return !st.succeeded && st.status != solver::SolveStatus::kUserRequestedStop &&
         (st.name == "tracking" || st.name == "coarse tracking");
}

ContinuationOutcome run_continuation_with_fallback(OrbitBuild& build, const StageProgress& progress,
                                                   std::unique_ptr<ocp::PeriodicOcp>& coarse,
                                                   TrackingFallback& fallback) {
  auto out = run_continuation(build, progress, coarse);
  out.build = &build;
  if (!tracking_abandoned(build.problem(), out.homotopy)) return out;
  // The same problem and guess with the dynamics slacks, from the start (docs/solver.md,
  // "Dynamics slacks"); its stages are reported with the prefix "fallback ".
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  fallback.problem = std::make_unique<OrbitProblem>(build.problem());
  fallback.problem->dynamics_slacks = DynamicsSlacks::always;
  fallback.build = std::make_unique<OrbitBuild>(*fallback.problem);
  const double build_time = std::chrono::duration<double>(Clock::now() - t0).count();
  StageProgress prefixed;
  if (progress)
    prefixed = [&progress](const std::string& stage, const solver::IterationInfo& it) {
      return progress("fallback " + stage, it);
    };
  auto again = run_continuation(*fallback.build, prefixed, fallback.coarse);
  for (auto& st : again.homotopy.stages) {
    st.name = "fallback " + st.name;
    out.homotopy.stages.push_back(std::move(st));
  }
  out.homotopy.last = std::move(again.homotopy.last);
  out.homotopy.succeeded = again.homotopy.succeeded;
  out.homotopy.stopped_lost = again.homotopy.stopped_lost;
  out.solved_on = again.solved_on;
  out.build_time += build_time + again.build_time;
  out.build = fallback.build.get();
  return out;
}

}  // namespace awefarm::study::detail
