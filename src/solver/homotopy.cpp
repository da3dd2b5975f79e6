#include "awefarm/solver/homotopy.hpp"

#include <vector>

namespace awefarm::solver {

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

std::vector<HomotopyStage> default_schedule(int max_iter) {
  std::vector<HomotopyStage> s;
  IpoptSettings loose;
  loose.max_iter = max_iter;
  loose.tol = 1e-4;
  loose.mu_init = 1.0;
  loose.mu_target = 0.0;
  loose.warm_start = false;
  loose.acceptable_iter = 5;
  loose.mu_strategy = "adaptive";
  // MUMPS ordering AMD: case B on 10 intervals solved in 38 s against 87 s with MUMPS's automatic
  // choice (same iterates, ~2x less time per factorisation; docs/solver.md).
  loose.int_options["mumps_pivot_order"] = 0;
  // MUMPS workspace: IPOPT's default mumps_mem_percent = 1000 makes MUMPS allocate (and the
  // kernel zero) 10x its estimated workspace at every factorisation: a third of the CPU time was
  // system time. 20 % headroom: case B on 10 intervals 41 s -> 19 s, the AP2 power orbit
  // 20.6 s -> 12.4 s, same iterates (docs/solver.md). IPOPT enlarges it if MUMPS asks for more.
  loose.int_options["mumps_mem_percent"] = 20;
  // 1. Tracking of the initial guess; fictitious inputs carry what the guess lacks (γ = 1).
  HomotopyStage track{"tracking", {}, loose};
  track.settings.gamma = 1.0;
  track.settings.power_weight = 0.0;
  track.settings.tracking_weight = 1.0;
  track.settings.fictitious_weight = 1e-2;
  track.settings.phase_fix = false;
  track.settings.freeze_cylinder = true;
  s.push_back(track);
  // 2. Fictitious inputs removed: the true model (γ = 0), still tracking.
  HomotopyStage fict = track;
  fict.name = "fictitious";
  fict.settings.gamma = 0.0;
  fict.ipopt.warm_start = true;
  fict.ipopt.mu_init = 1e-2;
  s.push_back(fict);
  // 3. Power objective (average power at the current R), tracking faded out, phase fixing on.
  HomotopyStage power = fict;
  power.name = "power";
  power.settings.power_weight = 1.0;
  power.settings.tracking_weight = 1e-3;
  power.settings.phase_fix = true;
  power.settings.power_instead_of_density = true;
  s.push_back(power);
  // 4. The problem's objective (power density with R free, or average power).
  HomotopyStage dens = power;
  dens.name = "objective";
  dens.settings.tracking_weight = 0.0;
  dens.settings.power_instead_of_density = false;
  dens.settings.freeze_cylinder = false;
  s.push_back(dens);
  // 5. Final: same problem, full accuracy.
  HomotopyStage fin = dens;
  fin.name = "final";
  fin.ipopt.tol = 1e-8;
  fin.ipopt.mu_init = 1e-4;
  fin.allow_acceptable = false;
  // The final stage must reach tol: no stop at IPOPT's "acceptable" level (the intermediate
  // stages' acceptable_iter = 5 ended case C's final stage after 5 iterations at 1e-5).
  fin.ipopt.acceptable_iter = 0;
  s.push_back(fin);
  return s;
}

HomotopyResult solve_homotopy(ocp::PeriodicOcp& ocp, const std::vector<HomotopyStage>& schedule,
                              StageProgress progress, bool equilibrate, const WarmStart* start) {
  HomotopyResult out;
  ocp.set_reference(ocp.initial_point_ref());
  if (equilibrate) ocp.equilibrate_rows(ocp.initial_point_ref());
  WarmStart warm;
  bool have_warm = false;
  if (start) {
    warm = *start;
    have_warm = true;
  }
  for (const auto& st : schedule) {
    ocp.set_stage(st.settings);
    ProgressCallback cb;
    if (progress) cb = [&](const IterationInfo& it) { return progress(st.name, it); };
    SolveResult r = solve(ocp, st.ipopt, have_warm && st.ipopt.warm_start ? &warm : nullptr, cb);
    StageReport rep;
    rep.name = st.name;
    rep.status = r.status;
    rep.status_name = r.status_name;
    rep.succeeded = r.succeeded(st.allow_acceptable);
    rep.iterations = r.iterations;
    rep.wall_time = r.wall_time;
    rep.callback_time = r.callback_times.total();
    rep.factorizations = r.factorizations;
    rep.factorization_time = r.factorization_time;
    rep.linear_solves = r.linear_solves;
    rep.linear_solve_time = r.linear_solve_time;
    rep.objective = r.objective;
    rep.primal_infeasibility = r.primal_infeasibility;
    rep.dual_infeasibility = r.dual_infeasibility;
    rep.worst_constraint = r.worst_constraint_name;
    rep.worst_violation = r.worst_constraint_violation;
    out.stages.push_back(rep);
    const bool ok = rep.succeeded;
    if (ok) {
      warm = warm_start_from(r);
      have_warm = true;
      ocp.set_initial_point(r.w);
    }
    out.last = std::move(r);
    if (!ok) return out;
  }
  out.succeeded = true;
  return out;
}

}  // namespace awefarm::solver
