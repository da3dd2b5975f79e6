#include "awefarm/study/orbit.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <memory>
#include <numbers>

#include <fmt/format.h>

#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/study/swept_area.hpp"

namespace awefarm::study {

void OrbitProblem::validate() const {
  if (architecture != "single" && architecture != "dual")
    throw InputError("system.architecture", "\"" + architecture + "\"",
                     "must be \"single\" (S-AWES) or \"dual\" (M-AWES)");
  require(span > 0, "aircraft.span", span, "must be > 0 [m]");
  require(upscaling_exponent > 0 && upscaling_exponent < 10, "aircraft.upscaling_exponent",
          upscaling_exponent, "must be in (0, 10)");
  if (reference_mass) require(*reference_mass > 0, "aircraft.reference_mass", *reference_mass, "must be > 0 [kg]");
  system.validate();
  ocp.validate();
  guess.validate();
  if (fixed_radius) require(*fixed_radius > 0, "ocp.fixed_radius", *fixed_radius, "must be > 0 [m]");
  if (fixed_elevation)
    require(*fixed_elevation > 0 && *fixed_elevation < std::numbers::pi / 2, "ocp.fixed_elevation_deg",
            *fixed_elevation * 180 / std::numbers::pi, "must be in (0, 90)");
  require(max_iter >= 1, "solver.max_iter", max_iter, "must be >= 1");
  require(coarse_intervals == 0 || (coarse_intervals >= 4 && coarse_intervals <= 2000),
          "solver.coarse_intervals", coarse_intervals, "must be 0 (off) or in [4, 2000]");
}

physics::AircraftParams problem_aircraft(const OrbitProblem& p) {
  return physics::upscale(p.system.aircraft, p.span, p.upscaling_exponent, p.reference_mass);
}

OrbitSolution solve_orbit(const OrbitProblem& problem, OrbitProgress progress) {
  using Clock = std::chrono::steady_clock;
  problem.validate();
  const auto t0 = Clock::now();
  model::SystemParams params = problem.system;
  params.aircraft = problem_aircraft(problem);
  const auto arch =
      problem.architecture == "dual" ? model::Architecture::dual() : model::Architecture::single();
  model::ScalingHints hints = problem.hints;
  const auto geo = solver::orbit_geometry(arch, problem.guess);
  hints.l_t = problem.guess.l_t;
  hints.l_s = problem.guess.l_s;
  hints.loop_period = geo.period;
  hints.airspeed = std::hypot(problem.guess.groundspeed, params.wind.u_ref);
  const model::SystemModel model(arch, params, hints);
  const auto fns = model::ModelFunctions::record(model);
  ocp::PeriodicOcp nlp(model, fns, problem.ocp);
  auto guess = problem.guess;
  if (!params.options.averaged_induction) guess.induction = 0.0;
  if (problem.fixed_radius) guess.radius = *problem.fixed_radius;
  if (problem.fixed_elevation) guess.elevation = *problem.fixed_elevation;
  // Initial point and fixed θ of one transcription.
  const auto prepare = [&](ocp::PeriodicOcp& o, std::vector<double> w0) {
    o.set_initial_point(std::move(w0));
    if (problem.fixed_radius) o.fix_theta("ell_radius", *problem.fixed_radius);
    if (problem.fixed_elevation) o.fix_theta("ell_elevation", *problem.fixed_elevation);
    if (problem.fixed_tether_diameter) o.fix_theta("diam_t", guess.diam_t);
    if (!params.options.averaged_induction) o.fix_theta("a", 0.0);
    if (!params.options.flight_cylinder) {
      // Without the cylinder R and θe do not enter; keep them at their guess values.
      o.fix_theta("ell_radius", o.initial_point_ref()[o.idx_theta("ell_radius")] *
                                    o.scales()[o.idx_theta("ell_radius")]);
      o.fix_theta("ell_elevation", guess.elevation);
    }
    if (!(params.options.no_overlap && arch.num_kites() == 2))
      o.fix_theta("ell_theta", o.initial_point_ref()[o.idx_theta("ell_theta")]);
  };
  const int coarse_n = problem.coarse_intervals;
  const bool continuation = !problem.start && coarse_n > 0 && coarse_n < problem.ocp.n_intervals;
  std::unique_ptr<ocp::PeriodicOcp> coarse;
  if (problem.start) {
    // A previous solution of the same structure (Pareto sweeps): its SI values in this
    // problem's scales; the fixings then move R/θe to this problem's values.
    const auto& st = *problem.start;
    const auto& sc = nlp.scales();
    if (static_cast<int>(st.w_si.size()) != nlp.num_variables() || st.scales.size() != sc.size())
      throw InputError("start", fmt::format("{} variables", st.w_si.size()),
                       fmt::format("must match this problem's {} NLP variables (same architecture, "
                                   "intervals, degree and options)",
                                   nlp.num_variables()));
    std::vector<double> w0(sc.size());
    for (std::size_t i = 0; i < sc.size(); ++i) w0[i] = st.w_si[i] / sc[i];
    prepare(nlp, std::move(w0));
  } else if (continuation) {
    auto copt = problem.ocp;
    copt.n_intervals = coarse_n;
    coarse = std::make_unique<ocp::PeriodicOcp>(model, fns, copt);
    prepare(*coarse, solver::circular_orbit_guess(*coarse, guess));
  } else {
    prepare(nlp, solver::circular_orbit_guess(nlp, guess));
  }
  const double build = std::chrono::duration<double>(Clock::now() - t0).count();

  auto schedule = solver::default_schedule(problem.max_iter);
  for (auto& s : schedule) {
    s.settings.induction = params.options.averaged_induction;
    for (const auto& [k, v] : problem.ipopt_options) {
      char* end = nullptr;
      const long iv = std::strtol(v.c_str(), &end, 10);
      if (end && *end == '\0' && !v.empty()) {
        if (k == "print_level") s.ipopt.print_level = static_cast<int>(iv);  // opens IPOPT's console
        else s.ipopt.int_options[k] = static_cast<int>(iv);
        continue;
      }
      const double dv = std::strtod(v.c_str(), &end);
      if (end && *end == '\0' && !v.empty()) s.ipopt.double_options[k] = dv;
      else s.ipopt.string_options[k] = v;
    }
  }
  // From a solution: only the problem's objective and the final solve.
  auto final_stages = schedule;
  std::erase_if(final_stages, [](const solver::HomotopyStage& s) {
    return s.name != "objective" && s.name != "final";
  });
  OrbitSolution sol;
  sol.name = problem.name;
  sol.build_time = build;
  const auto report = [&](const std::string& st, const solver::IterationInfo& it) {
    return progress ? progress(st, it) : true;
  };
  bool fine_ran = !continuation;  // false while only the coarse transcription has been solved
  if (continuation) {
    // Mesh continuation: the whole homotopy on the coarse grid, then on the fine grid from the
    // resampled coarse optimum (primal warm start): first the feasible fine-grid orbit nearest
    // to it (tracking, the true model, phase fixing on, cylinder frozen), then the objective and
    // final stages. Without the tracking stage the fine objective stage of case A (20 → 100
    // intervals) wandered from the resampled point, which is infeasible by ~1 on the fine grid,
    // to an orbit with P̄ ≈ 0.
    const auto fict = std::find_if(schedule.begin(), schedule.end(),
                                   [](const auto& s) { return s.name == "fictitious"; });
    AWEFARM_DEMAND(fict != schedule.end());
    auto track = *fict;
    track.name = "resampled";
    track.settings.phase_fix = true;
    track.ipopt.warm_start = true;
    track.ipopt.mu_init = 1e-2;
    auto fine_stages = final_stages;
    // The objective stage starts from the tracked orbit alone: the tracking stage's multipliers
    // belong to another objective (with them case B's fine objective stage took 282 + 149
    // iterations instead of 54 + 21).
    fine_stages.front().ipopt.warm_start = false;
    fine_stages.front().ipopt.mu_init = 1e-2;
    fine_stages.insert(fine_stages.begin(), track);
    for (auto& s : schedule) s.name = fmt::format("coarse {}", s.name);
    auto coarse_result = solver::solve_homotopy(*coarse, schedule, report);
    sol.homotopy = coarse_result;
    if (coarse_result.succeeded) {
      const auto t1 = Clock::now();
      prepare(nlp, nlp.resample_from(*coarse, coarse_result.last.w));
      sol.build_time += std::chrono::duration<double>(Clock::now() - t1).count();
      solver::WarmStart warm;
      warm.w = nlp.initial_point_ref();
      auto fine = solver::solve_homotopy(nlp, fine_stages, report, false, &warm);
      fine_ran = true;
      sol.homotopy.stages.insert(sol.homotopy.stages.end(), fine.stages.begin(), fine.stages.end());
      sol.homotopy.last = std::move(fine.last);
      sol.homotopy.succeeded = fine.succeeded;
    }
  } else if (problem.start) {
    // Warm-started with the point's multipliers when they belong to the same scaling
    // (otherwise primal only).
    const auto& st = *problem.start;
    solver::WarmStart warm;
    warm.w = nlp.initial_point_ref();
    bool same_scales = st.lambda.size() == static_cast<std::size_t>(nlp.num_constraints());
    for (std::size_t i = 0; same_scales && i < st.scales.size(); ++i)
      same_scales = std::abs(st.scales[i] - nlp.scales()[i]) <= 1e-12 * std::abs(nlp.scales()[i]);
    if (same_scales) {
      warm.lambda = st.lambda;
      warm.z_l = st.z_l;
      warm.z_u = st.z_u;
    }
    final_stages.front().ipopt.mu_init = same_scales ? 1e-4 : 1e-2;
    sol.homotopy = solver::solve_homotopy(nlp, final_stages, report, false, &warm);
  } else {
    sol.homotopy = solver::solve_homotopy(nlp, schedule, report);
  }
  // The transcription the last solve ran on (the coarse one if the coarse homotopy failed).
  const ocp::PeriodicOcp& onlp = fine_ran ? nlp : *coarse;
  sol.solve_time = sol.homotopy.total_time();
  sol.succeeded = sol.homotopy.succeeded;
  const auto& w = sol.homotopy.last.w;
  if (w.empty()) return sol;
  if (sol.succeeded) {
    auto& fp = sol.final_point;
    fp.scales = onlp.scales();
    fp.w_si.resize(w.size());
    for (std::size_t i = 0; i < w.size(); ++i) fp.w_si[i] = w[i] * fp.scales[i];
    fp.lambda = sol.homotopy.last.lambda;
    fp.z_l = sol.homotopy.last.z_l;
    fp.z_u = sol.homotopy.last.z_u;
  }

  // ---- summary ----
  const auto sm = onlp.summary(w);
  const auto& L = model.layout();
  const auto& o = model.offsets();
  auto theta_si = [&](const std::string& n) {
    if (!L.theta.contains(n)) return 0.0;
    return w[onlp.idx_theta(n)] * onlp.scales()[onlp.idx_theta(n)];
  };
  sol.average_power = sm.average_power;
  sol.period = sm.period;
  sol.t_ro = sm.t_ro;
  sol.t_ri = sm.t_ri;
  sol.power_density = sm.power_density;
  sol.radius = theta_si("ell_radius");
  sol.elevation = theta_si("ell_elevation");
  sol.phi0 = theta_si("ell_theta");
  sol.induction = theta_si("a");
  sol.l_s = theta_si("l_s");
  sol.diam_t = theta_si("diam_t");
  sol.diam_s = theta_si("diam_s");
  sol.wing_area = params.aircraft.s_ref;
  sol.kite_mass = params.aircraft.m_k;
  sol.power_per_wing_area = sm.average_power / (arch.num_kites() * params.aircraft.s_ref);
  if (!params.options.flight_cylinder) sol.power_density = 0.0;  // R is not a design variable

  // ---- grid ----
  for (int i = 0; i < L.x.size(); ++i) sol.x_names.push_back(L.x.component_name(i));
  for (int i = 0; i < L.z.size(); ++i) sol.z_names.push_back(L.z.component_name(i));
  for (int i = 0; i < L.u.size(); ++i) sol.u_names.push_back(L.u.component_name(i));
  for (int i = 0; i < L.theta.size(); ++i) sol.theta_names.push_back(L.theta.component_name(i));
  auto units = [](const model::VariableSet& s) {
    std::vector<std::string> u;
    for (const auto& b : s.blocks()) u.insert(u.end(), b.size, b.unit);
    return u;
  };
  sol.x_units = units(L.x);
  sol.z_units = units(L.z);
  sol.u_units = units(L.u);
  sol.theta_units = units(L.theta);
  sol.output_names = model.output_names();
  for (int i = 0; i < L.theta.size(); ++i)
    sol.theta.push_back(w[onlp.idx_theta(i)] * onlp.scales()[onlp.idx_theta(i)]);
  const int N = onlp.options().n_intervals, d = onlp.options().degree;
  const auto& cons = model.path_constraints();
  std::vector<double> r(model.num_residuals()), g(cons.size()), out(model.output_names().size());
  const auto xl = L.x.lower(), xu = L.x.upper(), zl = L.z.lower();
  sol.l_t_min = std::numeric_limits<double>::infinity();
  sol.l_t_max = -sol.l_t_min;
  const bool reversed = params.options.no_overlap_reel_in == model::NoOverlapReelIn::reversed;
  double q_energy = 0, q_force = 0, q_area = 0;
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      const auto pt = onlp.point(w, k, j);
      sol.time.push_back(onlp.time(k, j, sm.t_ro, sm.t_ri));
      sol.phase.push_back(k < onlp.n_reel_out() ? 0 : 1);
      sol.x.emplace_back(pt.begin() + L.off_x(), pt.begin() + L.off_x() + L.x.size());
      sol.z.emplace_back(pt.begin() + L.off_z(), pt.begin() + L.off_z() + L.z.size());
      sol.u.emplace_back(pt.begin() + L.off_u(), pt.begin() + L.off_u() + L.u.size());
      model.outputs(pt.data(), out.data());
      sol.outputs.push_back(out);
      {
        // Quadrature of the integrands from the grid (Radau weights × interval length).
        double iq[model::kNumIntegrands];
        model.integrands(pt.data(), iq);
        const bool ro = k < onlp.n_reel_out();
        const double h = ro ? sm.t_ro / onlp.n_reel_out() : sm.t_ri / (N - onlp.n_reel_out());
        const double wq = h * onlp.collocation().quadrature_weights()(j - 1);
        q_energy += wq * iq[model::kPower];
        if (ro) {
          q_force += wq * iq[model::kInductionForce];
          q_area += wq * iq[model::kSweptArea];
        }
      }
      // Independent re-evaluation of the model constraints at this point.
      model.residual(pt.data(), r.data());
      for (double v : r) sol.max_dae_residual = std::max(sol.max_dae_residual, std::abs(v));
      model.path_constraint_values(pt.data(), g.data());
      for (std::size_t c = 0; c < cons.size(); ++c) {
        double lb = cons[c].lb, ub = cons[c].ub;
        if (cons[c].phase == model::ConstraintPhase::no_overlap && k >= onlp.n_reel_out()) {
          lb = -std::numeric_limits<double>::infinity();
          ub = reversed ? 0.0 : std::numeric_limits<double>::infinity();
        }
        if (cons[c].name.starts_with("ellipse"))
          sol.max_ellipse_ratio = std::max(sol.max_ellipse_ratio, g[c] + 1.0);
        const double viol = std::max({0.0, lb - g[c], g[c] - ub});
        if (viol > sol.max_path_violation) {
          sol.max_path_violation = viol;
          sol.worst_path_constraint = cons[c].name;
        }
      }
      const double* x = pt.data() + L.off_x();
      for (int i = 0; i < L.x.size(); ++i)
        sol.max_bound_violation = std::max({sol.max_bound_violation, xl[i] - x[i], x[i] - xu[i]});
      const double* z = pt.data() + L.off_z();
      for (int i = 0; i < L.z.size(); ++i)
        sol.max_bound_violation = std::max(sol.max_bound_violation, zl[i] - z[i]);
      sol.l_t_min = std::min(sol.l_t_min, x[o.l_t]);
      sol.l_t_max = std::max(sol.l_t_max, x[o.l_t]);
      for (int n = 1; n < arch.num_nodes(); ++n) sol.max_tension = std::max(sol.max_tension, out[n - 1]);
      for (std::size_t kk = 0; kk < arch.kites().size(); ++kk)
        sol.max_airspeed = std::max(sol.max_airspeed, out[arch.num_nodes() - 1 + 6 * kk]);
    }
  // Independent re-evaluation of the objective and the induction relation from the grid
  // (paper eq. (15) and Sec. III-B): P̄ = (1/T)∫P, PD = ρ_c P̄/(πR²), F̄ − 4a(1 − a)ΣA_s.
  sol.check_average_power = q_energy / sm.period;
  if (params.options.flight_cylinder && sol.radius > 0)
    sol.check_power_density = problem.ocp.packing_density * sol.check_average_power /
                              (std::numbers::pi * sol.radius * sol.radius);
  if (params.options.averaged_induction) {
    const double fbar = q_force / sm.period;
    const double rhs = 4 * sol.induction * (1 - sol.induction) * q_area;
    sol.induction_residual = std::abs(fbar - rhs) / std::max(std::abs(fbar), 1e-12);
  }
  // A-posteriori check of the induction model (paper Sec. III-B): the reel-out swept areas in
  // the plane perpendicular to the wind do not overlap (between aircraft, or with themselves).
  {
    std::vector<std::vector<PlanePoint>> paths;
    for (int kite : arch.kites()) {
      std::vector<PlanePoint> p;
      const auto add = [&](std::size_t i) {
        p.push_back({sol.x[i][o.q[kite] + 1], sol.x[i][o.q[kite] + 2]});
      };
      add(sol.x.size() - 1);  // the periodic node x(T) = x(0) starts the reel-out phase
      for (std::size_t i = 0; i < sol.x.size() && sol.phase[i] == 0; ++i) add(i);
      paths.push_back(std::move(p));
    }
    const auto ov = swept_area_overlap(paths, params.aircraft.b_ref);
    sol.swept_area = ov.swept_area;
    sol.swept_overlap_fraction = ov.fraction();
  }
  return sol;
}

}  // namespace awefarm::study
