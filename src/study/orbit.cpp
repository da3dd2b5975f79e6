#include "awefarm/study/orbit.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/ocp/intervals.hpp"
#include "orbit_build.hpp"

namespace awefarm::study {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

/// `field = v` must be finite and > 0.
void positive(const char* field, double v, const char* unit) {
  require(std::isfinite(v) && v > 0, field, v, fmt::format("must be > 0 [{}]", unit));
}
/// `field = v` must be finite and in [lo, hi] (a physical range; bounds stated in the message).
void in_range(const char* field, double v, double lo, double hi, const char* unit) {
  require(
      std::isfinite(v) && v >= lo && v <= hi, field, v,
      fmt::format("must be in [{:g}, {:g}]{}", lo, hi, *unit ? fmt::format(" [{}]", unit) : ""));
}
/// Every number of the problem finite and in a physical range, whichever way it was set
/// (scenario file, CLI override, paper case): checked before any model or NLP is built.
void check_physical_ranges(const OrbitProblem& p) {
  const auto& W = p.system.wind;
  const auto& T = p.system.tether;
  const auto& O = p.system.options;
  const auto& B = O.bounds;
  const auto& G = p.guess;
  const auto& C = p.ocp;
  const double deg = kDeg;
  in_range("aircraft.span", p.span, 0.1, 200, "m");
  if (p.reference_mass) in_range("aircraft.reference_mass", *p.reference_mass, 1e-3, 1e6, "kg");
  in_range("wind.u_ref", W.u_ref, 0.1, 100, "m/s");
  in_range("wind.z_ref", W.z_ref, 0.1, 1e4, "m");
  in_range("wind.z0", W.z0, 1e-6, 100, "m");
  in_range("tether.density", T.rho, 1, 1e5, "kg/m^3");
  in_range("tether.cd", T.cd, 0, 10, "");
  in_range("tether.safety_factor", T.stress_safety_factor, 1, 1000, "");
  in_range("tether.max_stress", T.max_stress, 1e3, 1e12, "Pa");
  in_range("tether.diameter_min", T.diameter_min, 1e-6, 1, "m");
  in_range("tether.diameter_max", T.diameter_max, 1e-6, 1, "m");
  in_range("model.kappa", O.kappa, 1e-6, 1e4, "1/s");
  in_range("model.kappa_r", O.kappa_r, 0, 1e4, "1/s");
  in_range("model.winch_mass", O.winch_mass, 0, 1e6, "kg");
  in_range("bounds.z_min", B.z_min, 0, 1e4, "m");
  in_range("bounds.l_t_min", B.l_t_min, 0.1, 1e5, "m");
  in_range("bounds.l_t_max", B.l_t_max, B.l_t_min, 1e5, "m");
  in_range("bounds.dl_t_min", B.dl_t_min, -100, 0, "m/s");
  in_range("bounds.dl_t_max", B.dl_t_max, 0, 100, "m/s");
  in_range("bounds.ddl_t_max", B.ddl_t_max, 1e-3, 1e4, "m/s^2");
  in_range("bounds.omega_max_deg", B.omega_max / deg, 0.1, 36000, "deg/s");
  in_range("bounds.l_s_min", B.l_s_min, 1e-3, 1e4, "m");
  in_range("bounds.l_s_max", B.l_s_max, B.l_s_min, 1e4, "m");
  in_range("bounds.a_min", B.a_min, 0, 0.5, "");
  in_range("bounds.a_max", B.a_max, B.a_min, 0.5, "");
  in_range("bounds.radius_min", B.radius_min, 0, 1e5, "m");
  in_range("bounds.acceleration_max", B.acceleration_max, 1e-2, 1e5, "m/s^2");
  in_range("bounds.airspeed_min", B.airspeed_min, 0, 500, "m/s");
  in_range("bounds.airspeed_max", B.airspeed_max, std::max(B.airspeed_min, 0.1), 500, "m/s");
  in_range("bounds.anticollision_factor", B.anticollision_factor, 0, 1000, "");
  in_range("bounds.tether_force_min", B.tether_force_min, 0, 1e9, "N");
  in_range("bounds.tether_force_max", B.tether_force_max, std::max(B.tether_force_min, 1e-3), 1e9,
           "N");
  if (B.rated_power != 0) in_range("bounds.rated_power", B.rated_power, 1, 1e10, "W");
  in_range("ocp.packing_density", C.packing_density, 1e-3, 1, "");
  in_range("ocp.phase_time_min", C.phase_time_min, 1e-3, 1e4, "s");
  in_range("ocp.phase_time_max", C.phase_time_max, C.phase_time_min, 1e4, "s");
  if (p.fixed_radius) in_range("ocp.fixed_radius", *p.fixed_radius, 0.1, 1e5, "m");
  in_range("guess.l_t", G.l_t, 0.1, 1e5, "m");
  in_range("guess.l_s", G.l_s, 1e-3, 1e4, "m");
  in_range("guess.groundspeed", G.groundspeed, 0.1, 500, "m/s");
  in_range("guess.radius", G.radius, 0, 1e5, "m");
  in_range("guess.induction", G.induction, 0, 0.5, "");
  in_range("guess.diam_t", G.diam_t, 1e-6, 1, "m");
  in_range("guess.diam_s", G.diam_s, 1e-6, 1, "m");
}
}  // namespace

void OrbitProblem::validate() const {
  // The rules of the problem's own fields and of its parts first, then the physical ranges,
  // then the rules across parts (their messages name both fields).
  (void)tree();  // system.kites against system.architecture
  require(span > 0, "aircraft.span", span, "must be > 0 [m]");
  require(span <= 200, "aircraft.span", span, "must be <= 200 [m]");
  require(upscaling_exponent > 0 && upscaling_exponent < 10, "aircraft.upscaling_exponent",
          upscaling_exponent, "must be in (0, 10)");
  if (reference_mass)
    require(*reference_mass > 0, "aircraft.reference_mass", *reference_mass, "must be > 0 [kg]");
  if (inertia_exponent)
    require(*inertia_exponent > 0 && *inertia_exponent < 10, "aircraft.inertia_exponent",
            *inertia_exponent, "must be in (0, 10)");
  // The scenario's own rules of the system's keys, in the scenario's words (before the layers'
  // checks of the same values, whose messages do not name units).
  const auto& W0 = system.wind;
  const auto& T0 = system.tether;
  const auto& B0 = system.options.bounds;
  require(W0.u_ref > 0, "wind.u_ref", W0.u_ref, "must be > 0 [m/s]");
  positive("wind.z_ref", W0.z_ref, "m");
  positive("wind.z0", W0.z0, "m");
  positive("tether.density", T0.rho, "kg/m^3");
  require(T0.stress_safety_factor >= 1, "tether.safety_factor", T0.stress_safety_factor,
          "must be >= 1");
  positive("tether.max_stress", T0.max_stress, "Pa");
  require(T0.n_elements >= 1 && T0.n_elements <= 100, "tether.n_elements", T0.n_elements,
          "must be in [1, 100]");
  positive("tether.diameter_min", T0.diameter_min, "m");
  require(T0.diameter_max > T0.diameter_min, "tether.diameter_max", T0.diameter_max,
          fmt::format("must be > tether.diameter_min ({:g} m)", T0.diameter_min));
  positive("tether.diameter", T0.diameter, "m");
  require(B0.elevation_max > B0.elevation_min, "bounds.elevation_max_deg", B0.elevation_max / kDeg,
          fmt::format("must be > bounds.elevation_min_deg ({:g})", B0.elevation_min / kDeg));
  require(B0.dl_t_min <= 0, "bounds.dl_t_min", B0.dl_t_min,
          "must be <= 0 [m/s] (the reel-in phase needs dl_t <= 0)");
  require(B0.dl_t_max >= 0, "bounds.dl_t_max", B0.dl_t_max,
          "must be >= 0 [m/s] (the reel-out phase needs dl_t >= 0)");
  system.validate();
  ocp.validate();
  guess.validate();
  if (fixed_radius)
    require(*fixed_radius > 0, "ocp.fixed_radius", *fixed_radius, "must be > 0 [m]");
  if (fixed_elevation)
    require(*fixed_elevation > 0 && *fixed_elevation < std::numbers::pi / 2,
            "ocp.fixed_elevation_deg", *fixed_elevation * 180 / std::numbers::pi,
            "must be in (0, 90)");
  require(max_iter >= 1, "solver.max_iter", max_iter, "must be >= 1");
  require(tracking_budget >= 1 && tracking_budget <= 100000, "solver.tracking_budget",
          tracking_budget, "must be in [1, 100000]");
  // The transcriptions' slacks follow the mode (OrbitBuild): one switch, not two.
  if (ocp.dynamics_slacks)
    throw InputError("ocp.dynamics_slacks", "true",
                     "must be false: the dynamics slacks are chosen by solver.dynamics_slacks "
                     "(OrbitProblem::dynamics_slacks)");
  require(coarse_intervals == 0 ||
              (coarse_intervals >= ocp::kMinIntervals && coarse_intervals <= ocp::kMaxIntervals),
          "solver.coarse_intervals", coarse_intervals,
          fmt::format("must be 0 (off) or in [{}, {}]", ocp::kMinIntervals, ocp::kMaxIntervals));
  if (!intermediate_intervals.empty()) {
    const std::string key = "solver.intermediate_intervals";
    const std::string list = fmt::format("[{}]", fmt::join(intermediate_intervals, ", "));
    if (!(coarse_intervals > 0 && coarse_intervals < ocp.n_intervals))
      throw InputError(key, list,
                       fmt::format("needs the mesh continuation: solver.coarse_intervals in "
                                   "[{}, {}] (here {})",
                                   ocp::kMinIntervals, ocp.n_intervals - 1, coarse_intervals));
    int below = coarse_intervals;
    for (const int n : intermediate_intervals) {
      if (!(n > below && n < ocp.n_intervals))
        throw InputError(key, list,
                         fmt::format("must ascend strictly between solver.coarse_intervals ({}) "
                                     "and ocp.n_intervals ({}); {} does not",
                                     coarse_intervals, ocp.n_intervals, n));
      below = n;
    }
  }
  require(starts >= 1 && starts <= 16, "solver.starts", starts, "must be in [1, 16]");
  if (start) {
    // The point's structure, where recorded (nlp_point.json, a solve's final point).
    const auto refuse = [](const char* what, const std::string& got, const std::string& want) {
      throw InputError(
          "start", fmt::format("{} {}", what, got),
          fmt::format("must be the problem's {} {} (a point of the same structure)", what, want));
    };
    const std::string arch(model::to_string(architecture));
    if (!start->architecture.empty() && start->architecture != arch)
      refuse("architecture", start->architecture, arch);
    if (start->n_intervals != 0 && start->n_intervals != ocp.n_intervals)
      refuse("n_intervals", std::to_string(start->n_intervals), std::to_string(ocp.n_intervals));
    if (start->degree != 0 && start->degree != ocp.degree)
      refuse("degree", std::to_string(start->degree), std::to_string(ocp.degree));
  }
  if (start && starts > 1)
    throw InputError("solver.starts", std::to_string(starts),
                     "must be 1 when the solve starts from a given solution point");
  // Every start's guess (multistart_guess widens the cone and the speed and doubles windings).
  for (int i = 1; i < starts; ++i) {
    try {
      multistart_guess(guess, i).validate();
    } catch (const InputError& e) {
      throw InputError(
          "solver.starts", std::to_string(starts),
          fmt::format("start {} gives {} = {}: {}", i + 1, e.field(), e.value(), e.rule()));
    }
  }
  check_physical_ranges(*this);
  // The guess and the fixed values inside their bounds.
  const auto& B = system.options.bounds;
  const auto& G = guess;
  const auto& T = system.tether;
  const auto& O = system.options;
  const bool dual = tree().has_secondary_tethers();  // also checks system.kites
  require(G.l_t >= B.l_t_min && G.l_t <= B.l_t_max, "guess.l_t", G.l_t,
          fmt::format("must be in [bounds.l_t_min, bounds.l_t_max] = [{:g}, {:g}] [m]", B.l_t_min,
                      B.l_t_max));
  if (dual)
    require(G.l_s >= B.l_s_min && G.l_s <= B.l_s_max, "guess.l_s", G.l_s,
            fmt::format("must be in [bounds.l_s_min, bounds.l_s_max] = [{:g}, {:g}] [m]", B.l_s_min,
                        B.l_s_max));
  if (O.flight_cylinder && !fixed_elevation)
    require(G.elevation >= B.elevation_min && G.elevation <= B.elevation_max, "guess.elevation_deg",
            G.elevation / kDeg,
            fmt::format("must be in [bounds.elevation_min_deg, bounds.elevation_max_deg] = "
                        "[{:g}, {:g}]",
                        B.elevation_min / kDeg, B.elevation_max / kDeg));
  if (O.averaged_induction)
    require(
        G.induction >= B.a_min && G.induction <= B.a_max, "guess.induction", G.induction,
        fmt::format("must be in [bounds.a_min, bounds.a_max] = [{:g}, {:g}]", B.a_min, B.a_max));
  const auto in_diam = [&](double d, const char* key) {
    require(d >= T.diameter_min && d <= T.diameter_max, key, d,
            fmt::format("must be in [tether.diameter_min, tether.diameter_max] = [{:g}, {:g}] [m]",
                        T.diameter_min, T.diameter_max));
  };
  in_diam(T.diameter, "tether.diameter");
  in_diam(G.diam_t, "guess.diam_t");
  if (dual) in_diam(G.diam_s, "guess.diam_s");
  if (G.radius > 0)
    require(G.radius >= B.radius_min, "guess.radius", G.radius,
            fmt::format("must be 0 (automatic) or >= bounds.radius_min ({:g} m)", B.radius_min));
  if (fixed_radius) {
    require(*fixed_radius >= B.radius_min, "ocp.fixed_radius", *fixed_radius,
            fmt::format("must be >= bounds.radius_min ({:g} m)", B.radius_min));
    require(O.flight_cylinder, "ocp.fixed_radius", *fixed_radius,
            "needs the flight cylinder (model.flight_cylinder = true)");
  }
  if (fixed_elevation)
    require(*fixed_elevation >= B.elevation_min && *fixed_elevation <= B.elevation_max,
            "ocp.fixed_elevation_deg", *fixed_elevation / kDeg,
            fmt::format("must be in [bounds.elevation_min_deg, bounds.elevation_max_deg] = "
                        "[{:g}, {:g}]",
                        B.elevation_min / kDeg, B.elevation_max / kDeg));
  // Both phases on every grid the continuation solves on (the problem's, and the coarse and
  // intermediate grids of the mesh continuation; a grid between two that pass passes too).
  std::vector<int> grids{ocp.n_intervals, coarse_intervals};
  grids.insert(grids.end(), intermediate_intervals.begin(), intermediate_intervals.end());
  for (const int n : grids) {
    if (n == 0 || n > ocp.n_intervals) continue;  // coarse_intervals: 0 or ≥ N is off
    const int n_ro = static_cast<int>(std::lround(n * ocp.reel_out_fraction));
    require(n_ro >= 1 && n_ro <= n - 1, "ocp.reel_out_fraction", ocp.reel_out_fraction,
            fmt::format("must leave at least one interval to each phase (round({} * f) = {})", n,
                        n_ro));
  }
  require(ocp.threads <= 256, "ocp.threads", ocp.threads, "must be <= 256 (0: default)");
  require(max_iter <= 100000, "solver.max_iter", max_iter, "must be <= 100000");
  // The linear solver's library, found and its routines looked up now (docs/solver.md, "HSL
  // linear solvers"), so that a missing HSL is rejected before anything is built or written.
  const auto linear_solver = ipopt.linear_solver.value_or(solver::LinearSolver::mumps);
  if (!ipopt.hsl_library.empty() && !solver::is_hsl_solver(linear_solver))
    throw InputError("solver.hsl_library", "\"" + ipopt.hsl_library + "\"",
                     "needs an HSL solver.linear_solver (ma27, ma57, ma86 or ma97)");
  solver::hsl_library_for(linear_solver, ipopt.hsl_library, "solver.linear_solver",
                          "solver.hsl_library");
}

physics::AircraftParams problem_aircraft(const OrbitProblem& p) {
  return physics::upscale(p.system.aircraft, p.span, p.upscaling_exponent, p.reference_mass,
                          p.inertia_exponent);
}

model::ScalingHints problem_scaling_hints(const OrbitProblem& p) {
  model::ScalingHints hints = p.hints;
  hints.l_t = p.guess.l_t;
  hints.l_s = p.guess.l_s;
  hints.loop_period = orbit_geometry(p.tree(), p.guess).period;
  hints.airspeed = std::hypot(p.guess.groundspeed, p.system.wind.u_ref);
  hints.wind_speed = std::max(1.0, p.system.wind.u_ref);
  return hints;
}

namespace {

/// Summary and grid of the solution w of `onlp` (SI units).
void sample_solution(const detail::OrbitBuild& build, const ocp::PeriodicOcp& onlp,
                     std::span<const double> w, OrbitSolution& sol) {
  const auto& model = build.model();
  const auto& params = build.params();
  const auto& arch = build.architecture();
  const auto sm = onlp.summary(w);
  const auto& L = model.layout();
  const auto& o = model.offsets();
  auto theta_si = [&](int i) { return i < 0 ? 0.0 : onlp.theta_si(w, i); };
  sol.average_power = sm.average_power;
  sol.period = sm.period;
  sol.t_ro = sm.t_ro;
  sol.t_ri = sm.t_ri;
  sol.power_density = sm.power_density;
  sol.radius = theta_si(o.radius);
  sol.elevation = theta_si(o.elevation);
  sol.phi0 = theta_si(o.phi0);
  sol.induction = theta_si(o.a);
  sol.l_s = theta_si(o.l_s);
  sol.diam_t = theta_si(o.diam_t);
  sol.diam_s = theta_si(o.diam_s);
  sol.wing_area = params.aircraft.s_ref;
  sol.kite_mass = params.aircraft.m_k;
  sol.power_per_wing_area = sm.average_power / (arch.num_kites() * params.aircraft.s_ref);
  if (!params.options.flight_cylinder) sol.power_density = 0.0;  // R is not a design variable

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
  sol.output_units = model.output_units();
  for (int i = 0; i < L.theta.size(); ++i) sol.theta.push_back(onlp.theta_si(w, i));
  const int N = onlp.options().n_intervals, d = onlp.options().degree;
  std::vector<double> out(model.output_names().size());
  sol.l_t_min = std::numeric_limits<double>::infinity();
  sol.l_t_max = -sol.l_t_min;
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      const auto pt = onlp.point(w, k, j);
      sol.time.push_back(onlp.time(k, j, sm.t_ro, sm.t_ri));
      sol.phase.push_back(k < onlp.n_reel_out() ? 0 : 1);
      sol.x.emplace_back(pt.begin() + L.off_x(), pt.begin() + L.off_x() + L.x.size());
      sol.xdot.emplace_back(pt.begin() + L.off_xdot(), pt.begin() + L.off_xdot() + L.x.size());
      sol.z.emplace_back(pt.begin() + L.off_z(), pt.begin() + L.off_z() + L.z.size());
      sol.u.emplace_back(pt.begin() + L.off_u(), pt.begin() + L.off_u() + L.u.size());
      model.outputs(pt.data(), out.data());
      sol.outputs.push_back(out);
      const double* x = pt.data() + L.off_x();
      sol.l_t_min = std::min(sol.l_t_min, x[o.l_t]);
      sol.l_t_max = std::max(sol.l_t_max, x[o.l_t]);
      for (int n = 1; n < arch.num_nodes(); ++n)
        sol.max_tension = std::max(sol.max_tension, out[n - 1]);
      for (std::size_t kk = 0; kk < arch.kites().size(); ++kk)
        sol.max_airspeed = std::max(sol.max_airspeed, out[arch.num_nodes() - 1 + 6 * kk]);
    }
}

/// One start: the problem as given (validated).
OrbitSolution solve_one(const OrbitProblem& problem, const OrbitProgress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  detail::OrbitBuild build(problem);
  OrbitSolution sol;
  sol.name = problem.name;
  sol.build_time = std::chrono::duration<double>(Clock::now() - t0).count();
  const StageProgress report = [&](const std::string& st, const solver::IterationInfo& it) {
    return progress ? progress(st, it) : true;
  };
  std::unique_ptr<ocp::PeriodicOcp> coarse;
  detail::TrackingFallback fallback;
  auto run = detail::run_continuation_with_fallback(build, report, coarse, fallback);
  const detail::OrbitBuild& solved_by = *run.build;  // the fallback's builder after a fallback
  sol.build_time += run.build_time;
  sol.homotopy = std::move(run.homotopy);
  const ocp::PeriodicOcp& onlp = *run.solved_on;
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
    fp.architecture = std::string(model::to_string(problem.architecture));
    fp.n_intervals = onlp.options().n_intervals;
    fp.degree = onlp.options().degree;
    fp.hints = build.model().hints();
    if (problem.dynamics_slacks != DynamicsSlacks::always && onlp.num_slacks() > 0) {
      // Solved by the fallback: the point of the problem without slacks (they are the last
      // variables, at 0 in the final stage, and have no rows), which is what a start from it
      // (Pareto, power curve, --start) transcribes.
      const auto n = fp.w_si.size() - static_cast<std::size_t>(onlp.num_slacks());
      for (auto* v : {&fp.w_si, &fp.scales, &fp.z_l, &fp.z_u})
        if (v->size() > n) v->resize(n);
    }
  }
  sample_solution(solved_by, onlp, w, sol);
  detail::check_solution(solved_by, onlp, w, sol);
  return sol;
}

}  // namespace

CircularOrbitParams multistart_guess(const CircularOrbitParams& base, int i) {
  if (i <= 0) return base;
  // (cone, groundspeed, windings) of each group of six starts: the sign of the cone and of the
  // groundspeed change, and the loops per cycle.
  struct Pattern {
    int cone, speed, windings;
  };
  constexpr Pattern kPatterns[6] = {{-1, +1, 1}, {+1, -1, 1}, {0, 0, 2},
                                    {-1, -1, 2}, {+1, +1, 2}, {+1, +1, 1}};
  const auto& pat = kPatterns[(i - 1) % 6];
  const double amplitude = 1 + (i - 1) / 6;  // starts 1–6, 7–12, 13–16: wider steps
  auto g = base;
  g.cone = std::clamp(base.cone * (1 + 0.25 * amplitude * pat.cone), 1 * kDeg, 80 * kDeg);
  g.groundspeed = base.groundspeed * (1 + 0.2 * amplitude * pat.speed);
  g.windings = base.windings * pat.windings;
  return g;
}

double start_merit(const OrbitProblem& problem, const OrbitSolution& sol) {
  return problem.ocp.objective == ocp::ObjectiveKind::power_density &&
                 problem.system.options.flight_cylinder
             ? sol.power_density
             : sol.average_power;
}

ValidatedProblem::ValidatedProblem(OrbitProblem problem) : problem_(std::move(problem)) {
  problem_.validate();
}

ValidatedProblem ValidatedProblem::without_start() const {
  OrbitProblem p = problem_;
  p.start.reset();
  return ValidatedProblem(std::move(p), Checked{});
}

OrbitSolution solve_orbit(const OrbitProblem& problem, OrbitProgress progress) {
  return solve_orbit(ValidatedProblem(problem), std::move(progress));
}

OrbitSolution solve_orbit(const ValidatedProblem& checked, OrbitProgress progress) {
  const OrbitProblem& problem = checked.get();
  if (problem.starts == 1) return solve_one(problem, progress);
  OrbitSolution best;
  std::vector<StartReport> reports;
  int best_index = -1;
  double best_merit = 0;
  bool stopped = false;
  for (int i = 0; i < problem.starts && !stopped; ++i) {
    auto p = problem;
    p.starts = 1;
    p.guess = multistart_guess(problem.guess, i);
    const std::string prefix = fmt::format("start {}/{}: ", i + 1, problem.starts);
    OrbitProgress prog = [&](const std::string& st, const solver::IterationInfo& it) {
      if (!progress) return true;
      const bool go = progress(prefix + st, it);
      stopped = stopped || !go;
      return go;
    };
    auto sol = solve_one(p, prog);
    StartReport r;
    r.index = i;
    r.guess = p.guess;
    r.succeeded = sol.succeeded;
    r.iterations = sol.homotopy.total_iterations();
    // A succeeded start's status is its last stage's, whatever stages it abandoned on the way
    // (a tracking stage before the fallback, a fine attempt before its retry).
    if (const auto* failed = sol.succeeded ? nullptr : sol.homotopy.failed_stage())
      r.status = failed->status_name;
    if (r.status.empty() && !sol.homotopy.stages.empty())
      r.status = sol.homotopy.stages.back().status_name;
    r.solve_time = sol.solve_time;
    r.build_time = sol.build_time;
    r.average_power = sol.average_power;
    r.power_density = sol.power_density;
    r.merit = start_merit(problem, sol);
    reports.push_back(r);
    // Best: the largest merit among the succeeded starts (ties: the first); start 0's solution
    // while none has succeeded.
    const bool better = sol.succeeded && (!best.succeeded || r.merit > best_merit);
    if (i == 0 || better) {
      best_merit = r.merit;
      best = std::move(sol);
      best_index = i;
    }
  }
  for (auto& r : reports) r.best = r.index == best_index;
  best.starts = std::move(reports);
  return best;
}

}  // namespace awefarm::study
