#include "awefarm/io/orbit_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <string_view>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/study/envelope.hpp"

namespace awefarm::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using nlohmann::json;

/// A finite number, or null (JSON has no inf/nan).
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json opt_num(const std::optional<double>& v) { return v ? num(*v) : json(nullptr); }

json named_columns(const std::vector<std::string>& names, const std::vector<std::string>& units,
                   const std::vector<std::vector<double>>& rows) {
  json out = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) {
    json values = json::array();
    for (const auto& r : rows) values.push_back(num(r[i]));
    out[names[i]] = {{"unit", units[i]}, {"values", values}};
  }
  return out;
}

const solver::StageReport* failed_stage(const study::OrbitSolution& s) {
  return s.homotopy.failed_stage();
}

}  // namespace

json verification_to_json(const study::OrbitVerification& v) {
  json defects = json::array();
  for (double e : v.interval_defects) defects.push_back(num(e));
  const auto& t = v.tolerances;
  return {{"method",
           "each collocation interval integrated by SUNDIALS IDAS from the solution's state at "
           "its start with the interval's (zero-order-hold) control; docs/simulation.md"},
          {"ran", v.ran},
          {"passed", v.passed},
          {"note", v.note},
          {"intervals", v.intervals},
          {"max_state_defect", num(v.max_state_defect)},
          {"worst_interval", v.worst_interval},
          {"worst_state", v.worst_state},
          {"interval_state_defects", defects},
          {"max_invariant_drift", num(v.max_invariant_drift)},
          {"worst_invariant", v.worst_invariant},
          {"max_start_invariant", num(v.max_start_invariant)},
          {"average_power_sim_W", num(v.average_power_sim)},
          {"average_power_opt_W", num(v.average_power_opt)},
          {"average_power_rel_diff", num(v.average_power_rel_diff)},
          {"peak_tension_sim_at_points_N", num(v.peak_tension_sim_at_points)},
          {"peak_tension_sim_N", num(v.peak_tension_sim)},
          {"peak_tension_opt_N", num(v.peak_tension_opt)},
          {"peak_tension_rel_diff", num(v.peak_tension_rel_diff)},
          {"peak_tension_excess_between_points", num(v.peak_tension_excess)},
          {"tolerances",
           {{"max_state_defect", t.state_defect},
            {"max_invariant_drift", t.invariant_drift},
            {"average_power_rel_diff", t.average_power},
            {"peak_tension_rel_diff", t.peak_tension}}},
          {"idas_steps", v.steps},
          {"wall_time_s", v.wall_time}};
}

json to_json(const study::OrbitSolution& s, const study::OrbitProblem& problem,
             const study::OrbitVerification* verification) {
  const bool cylinder = problem.system.options.flight_cylinder;
  const bool dual = problem.tree().has_secondary_tethers();
  json doc{{"schema", "awefarm.solution/1"},
           {"source", "awefarm solve: power-optimal periodic orbit (paper Sec. III-IV)"},
           {"name", s.name},
           {"succeeded", s.succeeded}};
  const bool has_grid = !s.time.empty();
  if (!s.succeeded) {
    const auto* f = failed_stage(s);
    doc["note"] = fmt::format(
        "The solve FAILED{}. This file is a failure report: the summary and the grid below are the "
        "last iterate of the failed stage{}, not an optimal orbit; no figures were written.",
        f ? fmt::format(" in homotopy stage '{}' with IPOPT status {}", f->name, f->status_name)
          : "",
        has_grid ? "" : " (none was available)");
    if (f)
      doc["failure"] = {{"stage", f->name},
                        {"ipopt_status", f->status_name},
                        {"worst_constraint", f->worst_constraint},
                        {"worst_violation", num(f->worst_violation)},
                        // Stopped by the watch for the degenerate orbit (solver.watch_lost_orbit,
                        // docs/solver.md "Lost orbit and retry").
                        {"stopped_at_degenerate_orbit", s.homotopy.stopped_lost}};
  }
  doc["problem"] = problem_to_json(problem);

  if (has_grid) {
    json sum{{"average_power_W", num(s.average_power)},
             {"period_s", num(s.period)},
             {"t_ro_s", num(s.t_ro)},
             {"t_ri_s", num(s.t_ri)},
             {"induction_factor", num(s.induction)},
             {"diam_t_m", num(s.diam_t)},
             {"power_per_wing_area_W_per_m2", num(s.power_per_wing_area)},
             {"l_t_min_m", num(s.l_t_min)},
             {"l_t_max_m", num(s.l_t_max)},
             {"max_tension_N", num(s.max_tension)},
             {"max_airspeed_m_per_s", num(s.max_airspeed)},
             {"wing_area_m2", num(s.wing_area)},
             {"kite_mass_kg", num(s.kite_mass)}};
    // Without the flight cylinder R and θe are not design variables (held at their guesses):
    // reported as null, and so is the power density πR² refers to.
    sum["power_density_W_per_m2"] = cylinder ? num(s.power_density) : json(nullptr);
    sum["radius_m"] = cylinder ? num(s.radius) : json(nullptr);
    sum["elevation_deg"] = cylinder ? num(s.elevation / kDeg) : json(nullptr);
    sum["phi0_deg"] =
        dual && problem.system.options.no_overlap ? num(s.phi0 / kDeg) : json(nullptr);
    sum["l_s_m"] = dual ? num(s.l_s) : json(nullptr);
    sum["diam_s_m"] = dual ? num(s.diam_s) : json(nullptr);
    doc["summary"] = sum;
  } else {
    doc["summary"] = nullptr;
  }

  json stages = json::array();
  for (const auto& st : s.homotopy.stages) {
    // MUMPS's factorisations and solves, counted where the process serialises MUMPS's calls
    // (the CLI); every iteration factorises at least once, so none with iterations means "not
    // counted here": null.
    const bool counted = st.factorizations > 0 || st.iterations == 0;
    auto counted_or_null = [counted](auto v) { return counted ? json(v) : json(nullptr); };
    stages.push_back({{"name", st.name},
                      {"succeeded", st.succeeded},
                      {"ipopt_status", st.status_name},
                      {"iterations", st.iterations},
                      {"wall_time_s", st.wall_time},
                      {"callback_time_s", st.callback_time},
                      {"objective", num(st.objective)},
                      {"primal_infeasibility", num(st.primal_infeasibility)},
                      {"dual_infeasibility", num(st.dual_infeasibility)},
                      {"worst_constraint", st.worst_constraint},
                      {"worst_violation", num(st.worst_violation)},
                      {"attempts", st.attempts},
                      {"factorizations", counted_or_null(st.factorizations)},
                      {"factorization_time_s", counted_or_null(st.factorization_time)},
                      {"linear_solves", counted_or_null(st.linear_solves)},
                      {"linear_solve_time_s", counted_or_null(st.linear_solve_time)}});
  }
  doc["stages"] = stages;
  // Every IPOPT iteration per stage (docs/solve.md "solution.json"): the stage's name, the grid it
  // ran on (the homotopy's coarse grid, an intermediate grid or the problem's) and its status.
  json convergence = json::array();
  for (const auto& st : s.homotopy.stages) {
    std::string_view base = st.name;
    for (const std::string_view prefix : {"fallback ", "retry "})
      if (base.starts_with(prefix)) base.remove_prefix(prefix.size());
    json its = json::array();
    for (const auto& it : st.history)
      its.push_back({{"iter", it.iter},
                     {"objective", num(it.objective)},
                     {"inf_pr", num(it.inf_pr)},
                     {"inf_du", num(it.inf_du)},
                     {"mu", num(it.mu)},
                     {"alpha_pr", num(it.alpha_pr)},
                     {"restoration", it.restoration}});
    convergence.push_back({{"stage", st.name},
                           {"grid", base.starts_with("coarse ") ? "coarse"
                                    : base.starts_with("grid ") ? "intermediate"
                                                                : "problem"},
                           {"status", st.status_name},
                           {"attempts", st.attempts},
                           {"iterations", its}});
  }
  doc["convergence"] = convergence;
  doc["total_iterations"] = s.homotopy.total_iterations();
  doc["build_time_s"] = s.build_time;
  doc["solve_time_s"] = s.solve_time;
  if (has_grid) {
    doc["checks"] = {
        {"max_dae_residual", num(s.max_dae_residual)},
        {"max_path_violation", num(s.max_path_violation)},
        {"worst_path_constraint", s.worst_path_constraint},
        {"max_bound_violation", num(s.max_bound_violation)},
        {"max_ellipse_ratio", num(s.max_ellipse_ratio)},
        {"swept_area_m2", num(s.swept_area)},
        {"average_power_from_grid_W", num(s.check_average_power)},
        {"power_density_from_grid_W_per_m2", num(s.check_power_density)},
        {"induction_relation_residual", num(s.induction_residual)},
        {"swept_area_overlap_fraction", num(s.swept_overlap_fraction)},
        {"active_constraints", s.active_constraints},
        {"evaluated_at", "every collocation point, from the solution (not the solver)"}};
    if (verification) {
      doc["checks"]["verification"] = verification_to_json(*verification);
      doc["checks"]["verified"] = verification->ran ? json(verification->passed) : json(nullptr);
    }
    // How much of the flight ellipse the wings sweep on reel-out (docs/model-formulation.md
    // §9.4); null without the cylinder or when the bounded check was not computed.
    const auto& eu = s.ellipse_use;
    doc["ellipse_use"] =
        cylinder && eu.computed
            ? json{{"swept_share", num(eu.swept_share)},
                   {"swept_more_than_once_share", num(eu.overlap_share)},
                   {"ellipse_area_m2", num(eu.ellipse_area)},
                   {"description",
                    "shares of the flight ellipse's area (semi-axes R, R sin theta_e) swept by the "
                    "wings (bands of width b) during reel-out: at least once, and more than once"}}
            : json(nullptr);
    json theta = json::object();
    for (std::size_t i = 0; i < s.theta_names.size(); ++i)
      theta[s.theta_names[i]] = {{"unit", s.theta_units[i]}, {"value", num(s.theta[i])}};
    doc["grid"] = {{"points", s.time.size()},
                   {"description",
                    "collocation points (k, j = 1..d) in time order; the last one is the "
                    "periodic node x(T) = x(0)"},
                   {"time", {{"unit", "s"}, {"values", s.time}}},
                   {"phase", {{"unit", "0 reel-out, 1 reel-in"}, {"values", s.phase}}},
                   {"x", named_columns(s.x_names, s.x_units, s.x)},
                   {"z", named_columns(s.z_names, s.z_units, s.z)},
                   {"u", named_columns(s.u_names, s.u_units, s.u)},
                   {"outputs", named_columns(s.output_names, s.output_units, s.outputs)},
                   {"theta", theta}};
  } else {
    doc["checks"] = nullptr;
    doc["ellipse_use"] = nullptr;
    doc["grid"] = nullptr;
  }
  if (!s.starts.empty()) {  // multi-start (docs/solve.md): every start, the best marked
    auto& js = doc["starts"] = json::array();
    for (const auto& st : s.starts)
      js.push_back({{"index", st.index},
                    {"best", st.best},
                    {"succeeded", st.succeeded},
                    {"ipopt_status", st.status},
                    {"iterations", st.iterations},
                    {"solve_time_s", st.solve_time},
                    {"average_power_W", st.average_power},
                    {"power_density_W_per_m2", st.power_density},
                    {"merit", st.merit},
                    {"guess",
                     {{"cone_deg", st.guess.cone * 180 / std::numbers::pi},
                      {"groundspeed_m_per_s", st.guess.groundspeed},
                      {"windings", st.guess.windings}}}});
  }
  const auto [entries, warnings] = envelope_to_json(s, problem);
  doc["envelope"] = entries;
  doc["warnings"] = warnings;
  return doc;
}

std::pair<json, json> envelope_to_json(const study::OrbitSolution& s,
                                       const study::OrbitProblem& problem) {
  const auto env = study::flight_envelope(problem, s);
  json entries = json::array();
  for (const auto& e : env.entries)
    entries.push_back({{"quantity", e.quantity},
                       {"label", e.label},
                       {"unit", e.unit},
                       {"where", e.where},
                       {"min", opt_num(e.min)},
                       {"max", opt_num(e.max)},
                       {"lower", opt_num(e.lower)},
                       {"upper", opt_num(e.upper)},
                       {"limit_source", e.limit_source},
                       {"imposed", e.imposed},
                       {"active_share", num(e.active_share)},
                       {"exceeded", e.exceeded}});
  return {entries, warnings_to_json(env.warnings)};
}

json solution_warnings(const json& solution) {
  if (!solution.is_object()) return json::array();
  const auto it = solution.find("warnings");
  if (it == solution.end() || !it->is_array()) return json::array();
  json out = json::array();
  for (const auto& w : *it)
    if (w.is_object() && w.contains("message") && w["message"].is_string()) out.push_back(w);
  return out;
}

std::vector<study::EnvelopeWarning> warnings_from_json(const json& warnings) {
  std::vector<study::EnvelopeWarning> out;
  if (!warnings.is_array()) return out;
  for (const auto& w : warnings)
    if (w.is_object() && w.contains("message") && w["message"].is_string())
      out.push_back({w.value("quantity", ""), w.value("where", ""), w["message"]});
  return out;
}

json warnings_to_json(const std::vector<study::EnvelopeWarning>& warnings) {
  json out = json::array();
  for (const auto& w : warnings)
    out.push_back({{"quantity", w.quantity}, {"where", w.where}, {"message", w.message}});
  return out;
}

void print_warnings(const json& warnings, const std::string& prefix) {
  for (const auto& w : warnings)
    if (w.is_object() && w.contains("message") && w["message"].is_string())
      fmt::print(stderr, "warning: {}{}\n", prefix, w["message"].get<std::string>());
}

std::string solution_failure_text(const json& sol, const std::string& otherwise) {
  const json f = sol.is_object() ? sol.value("failure", json()) : json();
  if (!f.is_object()) return otherwise;
  return fmt::format("{} in stage '{}'", f.value("ipopt_status", "?"), f.value("stage", "?"));
}

std::string trajectory_csv(const study::OrbitSolution& s) {
  std::string out = "time [s],phase [-]";
  auto header = [&](const std::vector<std::string>& names, const std::vector<std::string>& units) {
    for (std::size_t i = 0; i < names.size(); ++i)
      out += fmt::format(",{} [{}]", names[i], units[i]);
  };
  header(s.x_names, s.x_units);
  header(s.z_names, s.z_units);
  header(s.u_names, s.u_units);
  header(s.output_names, s.output_units);
  out += "\n";
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    out += fmt::format("{:.10g},{}", s.time[k], s.phase[k]);
    for (const auto* rows : {&s.x, &s.z, &s.u, &s.outputs})
      for (double v : (*rows)[k]) out += fmt::format(",{:.10g}", v);
    out += "\n";
  }
  return out;
}

std::string orbit_summary(const study::OrbitSolution& s, const study::OrbitProblem& p,
                          const study::OrbitVerification* verification) {
  std::string o;
  const auto* f = failed_stage(s);
  o += fmt::format("Periodic orbit '{}' ({}, {} intervals, Radau degree {}, objective {})\n",
                   s.name, p.tree().name(), p.ocp.n_intervals, p.ocp.degree,
                   ocp::to_string(p.ocp.objective));
  if (s.succeeded)
    o += "  status                   converged (every homotopy stage succeeded)\n";
  else
    o += fmt::format(
        "  status                   FAILED{}\n",
        f ? fmt::format(" in stage '{}': {} (worst constraint {}, violation {:.3g})", f->name,
                        f->status_name, f->worst_constraint, f->worst_violation)
          : "");
  if (!s.time.empty()) {
    const char* tag = s.succeeded ? "" : "  [last iterate]";
    o += fmt::format("  average power            {:.3f} kW{}\n", s.average_power / 1e3, tag);
    o += fmt::format("  period                   {:.2f} s (reel-out {:.2f} s, reel-in {:.2f} s)\n",
                     s.period, s.t_ro, s.t_ri);
    o += fmt::format("  tether length            {:.1f} .. {:.1f} m\n", s.l_t_min, s.l_t_max);
    o += fmt::format("  max tether force         {:.2f} kN\n", s.max_tension / 1e3);
    o += fmt::format("  max airspeed             {:.1f} m/s\n", s.max_airspeed);
    if (p.system.options.flight_cylinder)
      o += fmt::format(
          "  flight cylinder          R = {:.1f} m, theta_e = {:.1f} deg, PD = {:.3f} "
          "MW/km^2, a = {:.3f}\n",
          s.radius, s.elevation / kDeg, s.power_density, s.induction);
    o += fmt::format(
        "  checks                   max DAE residual {:.2e}, max path violation {:.2e}"
        "{}, max bound violation {:.2e}\n",
        s.max_dae_residual, s.max_path_violation,
        s.worst_path_constraint.empty() ? "" : " (" + s.worst_path_constraint + ")",
        s.max_bound_violation);
    o += fmt::format(
        "  re-evaluated from grid   P = {:.3f} kW ({:+.1e} relative){}\n",
        s.check_average_power / 1e3,
        s.average_power != 0 ? (s.check_average_power - s.average_power) / s.average_power : 0.0,
        p.system.options.averaged_induction
            ? fmt::format(", induction relation residual {:.1e}", s.induction_residual)
            : std::string());
    if (p.system.options.averaged_induction && !std::isfinite(s.swept_overlap_fraction))
      o += "  swept area (reel-out)    not computed (orbit too large for the bounded check)\n";
    else if (p.system.options.averaged_induction)
      o += fmt::format(
          "  swept area (reel-out)    {:.0f} m^2, {:.1f} % of it swept twice (the "
          "induction model assumes 0)\n",
          s.swept_area, 100 * s.swept_overlap_fraction);
    if (p.system.options.flight_cylinder && s.ellipse_use.computed)
      o += fmt::format(
          "  ellipse use (reel-out)   {:.1f} % of the flight ellipse ({:.0f} m^2) swept, {:.1f} % "
          "more than once\n",
          100 * s.ellipse_use.swept_share, s.ellipse_use.ellipse_area,
          100 * s.ellipse_use.overlap_share);
    if (verification)
      o += fmt::format("  IDAS verification        {}\n", study::verification_brief(*verification));
    const auto env = study::flight_envelope(p, s);
    int imposed = 0, active = 0;
    for (const auto& e : env.entries) {
      imposed += e.imposed;
      active += e.active_share > 0;
    }
    o += fmt::format(
        "  envelope                 {} limits checked ({} imposed, {} of them active), {} "
        "warning(s){}\n",
        env.entries.size(), imposed, active, env.warnings.size(),
        s.succeeded ? "" : " (not stated for a failed solve)");
    for (const auto& w : env.warnings) o += fmt::format("    ! {}\n", w.message);
  }
  for (const auto& st : s.homotopy.stages)
    o += fmt::format("  stage {:<18} {:<30} {:>5} iterations {:>8.2f} s\n", st.name, st.status_name,
                     st.iterations, st.wall_time);
  o += fmt::format("  build time               {:.2f} s; solve time {:.2f} s\n", s.build_time,
                   s.solve_time);
  return o;
}

json nlp_point_to_json(const study::NlpPoint& p, const study::OrbitProblem& problem) {
  return json{{"schema", "awefarm.nlp_point/1"},
              {"name", problem.name},
              {"architecture", to_string(problem.architecture)},
              {"n_intervals", problem.ocp.n_intervals},
              {"degree", problem.ocp.degree},
              {"w_si", p.w_si},
              {"scales", p.scales},
              {"lambda", p.lambda},
              {"z_l", p.z_l},
              {"z_u", p.z_u},
              {"scaling", p.hints ? json{{"l_t_m", p.hints->l_t},
                                         {"l_s_m", p.hints->l_s},
                                         {"airspeed_m_per_s", p.hints->airspeed},
                                         {"loop_period_s", p.hints->loop_period},
                                         {"wind_speed_m_per_s", p.hints->wind_speed}}
                                  : json(nullptr)}};
}

study::NlpPoint load_nlp_point(const std::filesystem::path& path) {
  const json doc = json::parse(read_input_file(path, "start"), nullptr, false);
  if (!doc.is_object() || !doc.contains("schema") || !doc["schema"].is_string() ||
      doc["schema"].get<std::string>() != "awefarm.nlp_point/1")
    throw InputError("start", path.string(),
                     "must be an nlp_point.json written by awefarm (schema awefarm.nlp_point/1)");
  study::NlpPoint p;
  try {
    p.w_si = doc.at("w_si").get<std::vector<double>>();
    p.scales = doc.at("scales").get<std::vector<double>>();
    p.lambda = doc.at("lambda").get<std::vector<double>>();
    p.z_l = doc.at("z_l").get<std::vector<double>>();
    p.z_u = doc.at("z_u").get<std::vector<double>>();
    p.architecture = doc.at("architecture").get<std::string>();
    p.n_intervals = doc.at("n_intervals").get<int>();
    p.degree = doc.at("degree").get<int>();
    if (doc.contains("scaling") && !doc["scaling"].is_null()) {
      const json& s = doc["scaling"];
      model::ScalingHints h;
      h.l_t = s.at("l_t_m").get<double>();
      h.l_s = s.at("l_s_m").get<double>();
      h.airspeed = s.at("airspeed_m_per_s").get<double>();
      h.loop_period = s.at("loop_period_s").get<double>();
      h.wind_speed = s.at("wind_speed_m_per_s").get<double>();
      for (double v : {h.l_t, h.l_s, h.airspeed, h.loop_period, h.wind_speed})
        if (!(v > 0) || !std::isfinite(v))
          throw InputError("start", path.string(), "has a scaling hint that is not > 0");
      p.hints = h;
    }
  } catch (const json::exception& e) {
    throw InputError("start", path.string(),
                     std::string("has a missing or malformed vector: ") + e.what());
  }
  if (p.w_si.empty() || p.scales.size() != p.w_si.size() || p.z_l.size() != p.w_si.size() ||
      p.z_u.size() != p.w_si.size())
    throw InputError("start", path.string(), "must have w_si, scales, z_l and z_u of one size > 0");
  if (p.architecture.empty() || p.n_intervals < 1 || p.degree < 1)
    throw InputError("start", path.string(),
                     "must name its architecture and have n_intervals and degree >= 1");
  for (double v : p.scales)
    if (!(v > 0) || !std::isfinite(v))
      throw InputError("start", path.string(), "has a scale that is not > 0");
  return p;
}

}  // namespace awefarm::io
