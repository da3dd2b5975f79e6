#include "awefarm/io/orbit_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "plot_util.hpp"

namespace awefarm::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using detail::phase_paths;
using nlohmann::json;

/// A finite number, or null (JSON has no inf/nan).
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

int find_index(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// Column of x component `name` over the grid.
std::vector<double> x_column(const study::OrbitSolution& s, const std::string& name) {
  const int i = find_index(s.x_names, name);
  AWEFARM_DEMAND(i >= 0);
  std::vector<double> v;
  for (const auto& row : s.x) v.push_back(row[i]);
  return v;
}
std::vector<double> output_column(const study::OrbitSolution& s, const std::string& name) {
  const int i = find_index(s.output_names, name);
  AWEFARM_DEMAND(i >= 0);
  std::vector<double> v;
  for (const auto& row : s.outputs) v.push_back(row[i]);
  return v;
}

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
  for (const auto& st : s.homotopy.stages)
    if (!st.succeeded) return &st;
  return nullptr;
}

double range_pad(double lo, double hi, double frac) {
  const double d = hi - lo;
  return d > 0 ? frac * d : std::max(1.0, std::abs(hi) * frac);
}

/// Min and max of several series.
std::pair<double, double> extent(std::initializer_list<const std::vector<double>*> series) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* s : series)
    for (double v : *s) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {lo, hi};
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
                        {"worst_violation", num(f->worst_violation)}};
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
  for (const auto& st : s.homotopy.stages)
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
                      {"attempts", st.attempts}});
  doc["stages"] = stages;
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
  return doc;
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
          "W/m^2, a = {:.3f}\n",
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
  }
  for (const auto& st : s.homotopy.stages)
    o += fmt::format("  stage {:<18} {:<30} {:>5} iterations {:>8.2f} s\n", st.name, st.status_name,
                     st.iterations, st.wall_time);
  o += fmt::format("  build time               {:.2f} s; solve time {:.2f} s\n", s.build_time,
                   s.solve_time);
  return o;
}

Figure orbit_figure(const study::OrbitSolution& s, const study::OrbitProblem& p) {
  AWEFARM_DEMAND(!s.time.empty());
  const bool cylinder = p.system.options.flight_cylinder;
  const auto labels = p.tree().node_labels();
  AWEFARM_DEMAND(!labels.empty());
  std::map<std::string, std::array<std::vector<double>, 3>> q;
  for (const auto& l : labels)
    for (int i = 0; i < 3; ++i) q[l][i] = x_column(s, fmt::format("q{}[{}]", l, i));
  const std::size_t last = s.time.size() - 1;  // x(T) = x(0)
  const double zmin = p.system.options.bounds.z_min;

  Figure fig(kTextWidthIn, cylinder ? 3.4 : 3.6, 1, cylinder ? 3 : 2);
  // Side-view extents over every node and the ground station.
  std::vector<double> ax{0}, az{0};
  for (const auto& [l, c] : q) {
    ax.insert(ax.end(), c[0].begin(), c[0].end());
    az.insert(az.end(), c[2].begin(), c[2].end());
  }
  const auto [x0, x1] = extent({&ax});
  const auto [z0, z1] = extent({&az});

  auto tether = [&](Panel& pan, int a, int b, bool legend) {
    bool first = legend;
    for (const auto& l : labels) {
      const std::string parent = l.substr(1);
      const double pa = parent == "0" ? 0.0 : q[parent + "0"][a][last];
      const double pb = parent == "0" ? 0.0 : q[parent + "0"][b][last];
      // For M-AWES the parent of kites 2 and 3 is node 1 (label "10").
      pan.line({pa, q[l][a][last]}, {pb, q[l][b][last]}, colors::kBlack, 1.2, LineStyle::kSolid,
               first ? "tether at t = 0" : "");
      first = false;
    }
    std::vector<double> ma, mb;
    for (const auto& l : labels) {
      ma.push_back(q[l][a][last]);
      mb.push_back(q[l][b][last]);
    }
    pan.markers(ma, mb, colors::kBlack);
  };

  // Side view x–z: ground station, tether and orbit (no legend: the front view has it).
  {
    auto& side = fig.panel(0, 0);
    const double pad = range_pad(x0, x1, 0.08), top = z1 + range_pad(0, z1, 0.12);
    const double left = std::min(0.0, x0) - pad;
    side.set_limits(left, x1 + pad, 0, top, true);
    side.set_labels("x (downwind) [m]", "z (altitude) [m]", "side view");
    side.line({left, x1 + pad}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed);
    side.text(left + 0.03 * (x1 + pad - left), zmin + 0.08 * top, "z_min", colors::kGrey, 0.0);
    for (const auto& l : labels) phase_paths(side, s.phase, q[l][0], q[l][2], false);
    tether(side, 0, 2, false);
  }
  // Front view y–z (looking upwind), zoomed to the orbit (the legend is drawn above the axes).
  {
    auto& front = fig.panel(0, 1);
    std::vector<double> ny, nz;  // the flying nodes only (not the ground station)
    for (const auto& [l, c] : q) {
      ny.insert(ny.end(), c[1].begin(), c[1].end());
      nz.insert(nz.end(), c[2].begin(), c[2].end());
    }
    const auto [fy0, fy1] = extent({&ny});
    const auto [fz0, fz1] = extent({&nz});
    const double span = std::max(fy1 - fy0, fz1 - fz0), pad = 0.08 * span + 1.0;
    const double y0 = fy0, y1 = fy1, z0 = fz0, z1 = fz1;
    // Not narrower than 0.8 × its height (legible ticks).
    const double zlo = z0 - pad, zhi = z1 + pad, yc = 0.5 * (y0 + y1);
    const double yhalf = std::max(0.5 * (y1 - y0) + pad, 0.5 * (zhi - zlo));
    front.set_limits(yc - yhalf, yc + yhalf, zlo, zhi, true);
    front.set_labels("y [m]", "z (altitude) [m]", "front view (orbit)");
    if (zmin > z0 - pad)
      front.line({y0 - pad, y1 + pad}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed,
                 fmt::format("z_min = {:g} m", zmin));
    bool legend = true;
    for (const auto& l : labels) {
      phase_paths(front, s.phase, q[l][1], q[l][2], legend);
      legend = false;
    }
    tether(front, 1, 2, true);
  }
  // Ellipse frame ŷ = q_y, ẑ = q_z cos θe − q_x sin θe (paper eqs. (8)–(12)).
  if (cylinder) {
    auto& ell = fig.panel(0, 2);
    const double te = s.elevation, R = s.radius, b = study::problem_aircraft(p).b_ref;
    const auto [ry, rz] = model::ellipse_axes(R, te, b, p.system.options.ellipse_margin);
    const double lim = 1.25 * std::max({R, std::abs(ry), std::abs(rz)});
    ell.set_limits(-lim, lim, -lim, lim, true);
    ell.set_labels("y^ [m]", "z^ [m]",
                   fmt::format("ellipse frame, theta_e = {:.1f} deg", te / kDeg));
    ell.ellipse(0, 0, R, R * std::sin(te), 0, colors::kGrey, false, 1.0);
    // Zero-length lines carry the legend entries of the two ellipses.
    ell.line({0, 0}, {0, 0}, colors::kGrey, 1.0, LineStyle::kSolid,
             fmt::format("cylinder R = {:.1f} m", R));
    if (ry > 0 && rz > 0) {
      ell.ellipse(0, 0, ry, rz, 0, colors::kRed, false, 1.8);
      ell.line({0, 0}, {0, 0}, colors::kRed, 1.8, LineStyle::kSolid,
               fmt::format("boundary ({} margin)", to_string(p.system.options.ellipse_margin)));
    }
    bool legend = false;
    for (const auto& l : labels) {
      std::vector<double> yh(s.time.size()), zh(s.time.size());
      for (std::size_t k = 0; k < zh.size(); ++k) {
        const auto c = model::cylinder_point(q[l][0][k], q[l][1][k], q[l][2][k], te);
        yh[k] = c.y;
        zh[k] = c.z;
      }
      phase_paths(ell, s.phase, yh, zh, legend);
    }
  }
  return fig;
}

Figure timeseries_figure(const study::OrbitSolution& s, int degree) {
  AWEFARM_DEMAND(!s.time.empty());
  // One column wide, four stacked panels with 1 in high data boxes (docs/figures.md).
  Figure fig(kColumnWidthIn, 5.6, 4, 1);
  // The grid starts at the first collocation point: prepend t = 0 from the periodic node.
  std::vector<double> t{0.0};
  t.insert(t.end(), s.time.begin(), s.time.end());
  auto periodic = [](std::vector<double> v) {
    v.insert(v.begin(), v.back());
    return v;
  };
  const double T = s.period > 0 ? s.period : s.time.back();
  const double t_ro = s.t_ro;
  const int d = degree > 0 && s.time.size() % degree == 0 ? degree : 0;

  // `per_interval`: the series is algebraic (λ-based: power, tensions); with the controls held
  // per interval it jumps at every interval start, so it is drawn as one line per collocation
  // interval through its d points (no line across a boundary), with the points marked.
  // Otherwise (states) one line through the periodic node and every point.
  auto panel = [&](int row, const std::vector<std::vector<double>>& ys,
                   const std::vector<std::string>& names, const std::string& ylabel,
                   const std::string& title, bool per_interval) {
    auto& p = fig.panel(row, 0);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& y : ys)
      for (double v : y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    const double pad = range_pad(lo, hi, 0.08);
    lo -= pad;
    hi += pad;
    p.set_limits(0, T, lo, hi);
    p.set_labels(row == 3 ? "time [s] (reel-out shaded)" : "", ylabel, title);
    if (row != 3) p.hide_x_tick_labels();  // one time axis, numbered on the bottom panel
    p.polygon({0, t_ro, t_ro, 0}, {lo, lo, hi, hi}, Color{160, 200, 235, 0.35});
    const Color palette[] = {colors::kBlue, colors::kOrange, colors::kGreen, colors::kPurple};
    for (std::size_t i = 0; i < ys.size(); ++i) {
      const Color c = palette[i % 4];
      // A legend only to tell several series apart (one series: the y label names it).
      const std::string name = ys.size() > 1 ? names[i] : "";
      if (per_interval && d > 0) {
        // ys[i] is on the grid (no periodic node prepended): interval k is points k d .. k d + d
        // − 1.
        for (std::size_t k = 0; k * d < s.time.size(); ++k) {
          const auto b = static_cast<std::ptrdiff_t>(k * d), e = b + d;
          p.line({s.time.begin() + b, s.time.begin() + e}, {ys[i].begin() + b, ys[i].begin() + e},
                 c, 1.6, LineStyle::kSolid, k == 0 ? name : "");
        }
      } else {
        p.line(per_interval ? s.time : t, ys[i], c, 1.6, LineStyle::kSolid, name);
      }
    }
    if (lo < 0 && hi > 0) p.line({0, T}, {0, 0}, colors::kGrey, 0.8, LineStyle::kDotted);
  };

  std::vector<double> power;
  for (double v : output_column(s, "power")) power.push_back(v / 1e3);
  // Titles fit the column at kFontPt (docs/figures.md); the legend says how a series is drawn.
  const std::string per = d > 0 ? ", per interval" : "";
  panel(0, {power}, {"P"}, "power [kW]",
        fmt::format("power (mean {:.2f} kW){}", s.average_power / 1e3, per), true);
  std::vector<std::vector<double>> tensions;
  std::vector<std::string> tnames;
  for (const auto& n : s.output_names)
    if (starts_with(n, "tension")) {
      std::vector<double> v;
      for (double x : output_column(s, n)) v.push_back(x / 1e3);
      tensions.push_back(v);
      tnames.push_back("segment " + n.substr(7));
    }
  panel(1, tensions, tnames, "force [kN]", "tether forces" + per, true);
  // One state per panel: its y label names it, no legend.
  panel(2, {periodic(x_column(s, "l_t"))}, {""}, "l_t [m]", "main-tether length", false);
  panel(3, {periodic(x_column(s, "dl_t"))}, {""}, "dl_t/dt [m/s]", "reel speed", false);
  return fig;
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
              {"z_u", p.z_u}};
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
  } catch (const json::exception& e) {
    throw InputError("start", path.string(),
                     std::string("has a missing or malformed vector: ") + e.what());
  }
  if (p.w_si.empty() || p.scales.size() != p.w_si.size() || p.z_l.size() != p.w_si.size() ||
      p.z_u.size() != p.w_si.size())
    throw InputError("start", path.string(), "must have w_si, scales, z_l and z_u of one size > 0");
  for (double v : p.scales)
    if (!(v > 0) || !std::isfinite(v))
      throw InputError("start", path.string(), "has a scale that is not > 0");
  return p;
}

}  // namespace awefarm::io
