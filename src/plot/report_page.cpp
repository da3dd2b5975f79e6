// The interactive results page (docs/figures.md, "The results page"): every number the page
// shows is computed here from the result files; the page's script (src/plot/report.js) only
// draws them with plotly.js.
#include "awefarm/plot/report_page.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "report_assets.hpp"  // kReportJs, kReportCss: src/plot/report.{js,css}, by CMake

namespace awefarm::plot {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = 180.0 / std::numbers::pi;

json member(const json& o, const char* key) {
  if (!o.is_object()) return json();
  const auto it = o.find(key);
  return it == o.end() ? json() : *it;
}
std::optional<double> number(const json& o, const char* key) {
  const json v = member(o, key);
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}
json opt(std::optional<double> v) { return v ? json(*v) : json(nullptr); }

/// A grid column by name (scalar blocks may be written "name" or "name[0]"), null if absent.
const json* grid_column(const json& grid, const std::string& name) {
  for (const char* block : {"x", "z", "u", "outputs"}) {
    const auto b = grid.find(block);
    if (b == grid.end() || !b->is_object()) continue;
    for (const auto& n : {name, name + "[0]"})
      if (auto it = b->find(n); it != b->end() && it->is_object() && it->contains("values"))
        return &it->at("values");
  }
  return nullptr;
}

std::vector<double> values(const json& column, double scale = 1.0) {
  std::vector<double> v;
  v.reserve(column.size());
  for (const auto& e : column)
    v.push_back(e.is_number() ? e.get<double>() * scale : std::numeric_limits<double>::quiet_NaN());
  return v;
}

/// NaN as null in the page's data.
json series_json(const std::vector<double>& v) {
  json a = json::array();
  for (double e : v) a.push_back(std::isfinite(e) ? json(e) : json(nullptr));
  return a;
}

/// One time-series panel: its traces (per kite or segment) and its limit, if any.
struct Panel {
  Panel(std::string g, std::string q, std::string t, std::string u)
      : group(std::move(g)), quantity(std::move(q)), title(std::move(t)), unit(std::move(u)) {}
  std::string group, quantity, title, unit;
  json traces = json::array();
  std::optional<double> lower, upper;
  bool imposed = false;        ///< the limit was a constraint of the solved problem
  std::string limit_source;    ///< where the limit comes from
  std::optional<double> mean;  ///< a mean drawn as a dotted line (the power's P̄)
};

/// The envelope entry of `quantity` (first one recorded, any "where"), null if none.
json envelope_entry(const json& sol, const std::string& quantity) {
  const json env = member(sol, "envelope");
  if (!env.is_array()) return json();
  for (const auto& e : env)
    if (member(e, "quantity") == json(quantity)) return e;
  return json();
}

/// The panel's limit from the recorded envelope (its values times `envelope_scale` give the
/// panel's unit: the envelope gives angles in degrees, forces in N, stresses in MPa), else
/// (`lower`, `upper`, `imposed`) as the problem states it.
void set_limit(Panel& p, const json& sol, std::optional<double> lower, std::optional<double> upper,
               bool imposed, const std::string& source, double envelope_scale = 1.0) {
  if (const json e = envelope_entry(sol, p.quantity); e.is_object()) {
    if (auto v = number(e, "lower")) p.lower = *v * envelope_scale;
    if (auto v = number(e, "upper")) p.upper = *v * envelope_scale;
    p.imposed = member(e, "imposed") == json(true);
    p.limit_source =
        member(e, "limit_source").is_string() ? e["limit_source"].get<std::string>() : source;
    return;
  }
  p.lower = lower;
  p.upper = upper;
  p.imposed = imposed;
  p.limit_source = source;
}

/// The limit of one trace (a tether segment: `where` = "tether <label>") from the envelope entry
/// of `quantity` at `where`, as the trace's own "lower", "upper", "imposed", "limit_source"
/// (values times `scale`); nothing without such an entry. Segments have limits of their own
/// (the main tether's and the secondary tethers' differ).
void trace_limit(json& t, const json& sol, const std::string& quantity, const std::string& where,
                 double scale) {
  const json env = member(sol, "envelope");
  if (!env.is_array()) return;
  for (const auto& e : env)
    if (member(e, "quantity") == json(quantity) && member(e, "where") == json(where)) {
      const auto lo = number(e, "lower"), hi = number(e, "upper");
      t["lower"] = lo ? json(*lo * scale) : json();
      t["upper"] = hi ? json(*hi * scale) : json();
      t["imposed"] = member(e, "imposed") == json(true);
      t["limit_source"] = member(e, "limit_source").is_string() ? e["limit_source"] : json("");
      return;
    }
}

json panel_json(const Panel& p) {
  return {{"group", p.group},      {"quantity", p.quantity}, {"title", p.title},
          {"unit", p.unit},        {"traces", p.traces},     {"lower", opt(p.lower)},
          {"upper", opt(p.upper)}, {"imposed", p.imposed},   {"limit_source", p.limit_source},
          {"mean", opt(p.mean)}};
}

json trace(const std::string& name, const std::string& node, const std::vector<double>& v) {
  return {{"name", name}, {"node", node}, {"y", series_json(v)}};
}

}  // namespace

json settings_rows(const json& problem) {
  json reference;
  std::string reference_name = "library defaults (docs/solve.md)";
  const std::string name = member(member(problem, "system"), "name").is_string()
                               ? problem["system"]["name"].get<std::string>()
                               : "";
  if (name.size() == 6 && name.starts_with("case_") && name[5] >= 'A' && name[5] <= 'E') {
    reference = io::problem_to_json(study::paper_case(name[5]));
    reference_name = fmt::format("paper case {} (docs/paper.md)", name[5]);
  } else {
    reference = io::problem_to_json(io::read_orbit_scenario(""));
  }
  json rows = json::array();
  if (!problem.is_object()) return {{"reference", reference_name}, {"rows", rows}};
  for (const auto& [section, keys] : problem.items()) {
    if (!keys.is_object()) continue;
    for (const auto& [key, value] : keys.items()) {
      const json ref = member(member(reference, section.c_str()), key.c_str());
      bool differs = ref != value;
      // Numbers written through different paths (degrees, products) differ in the last bits.
      if (differs && ref.is_number() && value.is_number()) {
        const double a = ref.get<double>(), b = value.get<double>();
        differs = std::abs(a - b) > 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
      }
      rows.push_back({{"key", section + "." + key},
                      {"value", value},
                      {"reference", ref},
                      {"differs", differs}});
    }
  }
  return {{"reference", reference_name}, {"rows", rows}};
}

json table_verdicts(const json& row) {
  // docs/paper.md ("Table I under both readings") judges Table I by "within 10 % (a: 0.03)".
  constexpr double kRelative = 0.10, kInductionAbsolute = 0.03;
  const std::string label = member(row, "case").is_string() ? row["case"].get<std::string>() : "";
  // The bullet of docs/paper.md "What the default reading leaves, and why" that gives the measured
  // reason of a number outside the tolerance (tests/docs/check_docs.py checks that each exists).
  const auto reason = [&](const std::string& q) -> std::string {
    const std::string k = label + ":" + q;
    if (k == "C:P_kW" || k == "D:P_kW" || k == "C:PD_MW_per_km2") return "The large systems' power";
    if (q == "P_kW" || q == "PD_MW_per_km2") {
      if (label == "A" || label == "B" || label == "E") return "The small systems' power";
    }
    if (k == "B:a") return "B's induction factor";
    if (k == "D:a" || k == "D:R_m") return "D's a and R";
    if (k == "C:R_m") return "C's radius";
    if (k == "A:R_m") return "A's radius";
    return "";
  };
  const json ours = member(row, "ours"), paper = member(row, "paper");
  json out = json::array();
  for (const auto& [q, symbol] :
       {std::pair{"a", "a"}, std::pair{"R_m", "R [m]"}, std::pair{"PD_MW_per_km2", "PD [MW/km²]"},
        std::pair{"P_kW", "P̄ [kW]"}}) {
    const auto o = number(ours, q), p = number(paper, q);
    json v = {{"quantity", q}, {"symbol", symbol}, {"ours", opt(o)}, {"paper", opt(p)}};
    if (o && p) {
      const bool absolute = std::string(q) == "a";
      const double diff = absolute ? *o - *p : (*p != 0 ? (*o - *p) / *p : NAN);
      const bool within = std::isfinite(diff) &&
                          std::abs(diff) <= (absolute ? kInductionAbsolute : kRelative) + 1e-12;
      v["difference"] = std::isfinite(diff) ? json(diff) : json(nullptr);
      v["relative"] = !absolute;
      v["tolerance"] = absolute ? kInductionAbsolute : kRelative;
      v["within"] = within;
      const std::string r = within ? "" : reason(q);
      v["reason"] = r.empty() ? json(nullptr) : json(r);
    }
    out.push_back(v);
  }
  return out;
}

json solution_page_data(const json& sol, const std::string& label) {
  const json problem = member(sol, "problem");
  const json grid = member(sol, "grid");
  json d = {{"label", label},
            {"name", member(sol, "name")},
            {"succeeded", member(sol, "succeeded")},
            {"summary", member(sol, "summary")},
            {"stages", member(sol, "stages")},
            {"convergence", member(sol, "convergence")},
            {"verification", member(member(sol, "checks"), "verification")},
            {"checks", member(sol, "checks")},
            {"envelope", member(sol, "envelope")},
            {"warnings", member(sol, "warnings")},
            {"settings", settings_rows(problem)}};
  if (!grid.is_object()) return d;  // a failed solve without a grid: stages and settings only
  const json sys = member(problem, "system");
  const auto arch = model::Architecture::of(
      model::architecture_kind_from_string(
          member(sys, "architecture").is_string() ? sys["architecture"].get<std::string>() : "",
          "solution.problem.system.architecture"),
      member(sys, "kites").is_number_integer() ? sys["kites"].get<int>()
                                               : 0);  // absent before N-kite units
  const std::vector<double> time = values(grid.at("time").at("values"));
  d["time"] = series_json(time);
  d["phase"] = grid.at("phase").at("values");
  d["period"] = time.empty() ? 0.0 : time.back();

  // ---- nodes: positions over the cycle, the tree ----
  json nodes = json::array();
  for (int n = 1; n < arch.num_nodes(); ++n) {
    const std::string l = arch.label(n);
    json q = json::array();
    for (int i = 0; i < 3; ++i) {
      const json* c = grid_column(grid, fmt::format("q{}[{}]", l, i));
      if (!c)
        throw InputError("solution", fmt::format("q{}[{}]", l, i), "is missing from the grid");
      q.push_back(series_json(values(*c)));
    }
    nodes.push_back(
        {{"label", l},
         {"kite", arch.is_kite(n)},
         {"parent", arch.parent(n) == 0 ? std::string("ground") : arch.label(arch.parent(n))},
         {"q", q}});
  }
  d["nodes"] = nodes;
  const json model_opts = member(problem, "model");
  const json theta = member(grid, "theta");
  const auto theta_value = [&](const char* n) { return number(member(theta, n), "value"); };
  // ---- the flight cylinder: axis along the elevation θe, the ellipse of the constraint ----
  if (model_opts.value("flight_cylinder", false)) {
    const double radius = theta_value("ell_radius").value_or(NAN);
    const double elevation = theta_value("ell_elevation").value_or(NAN);
    const double span = number(member(problem, "aircraft"), "span").value_or(0.0);
    const auto margin = model::ellipse_margin_from_string(
        model_opts.value("ellipse_margin", "paper"), "solution.problem.model.ellipse_margin");
    const auto axes = model::ellipse_axes(radius, elevation, span, margin);
    // Drawn: the cylinder over the nodes' extent along its axis e = (cos θe, 0, sin θe)
    // (padded by R/4), and the constraint's ellipse (semi-axes R̂_y, R̂_z across the axis) at the
    // kites' mean distance along it; ŷ along y, ẑ along n = (−sin θe, 0, cos θe).
    const double ce = std::cos(elevation), se = std::sin(elevation);
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, amid = 0;
    int kite_points = 0;
    for (int n = 1; n < arch.num_nodes(); ++n) {
      const std::string l = arch.label(n);
      const auto qx = values(*grid_column(grid, fmt::format("q{}[0]", l)));
      const auto qz = values(*grid_column(grid, fmt::format("q{}[2]", l)));
      for (std::size_t j = 0; j < qx.size(); ++j) {
        const double along = qx[j] * ce + qz[j] * se;
        a0 = std::min(a0, along);
        a1 = std::max(a1, along);
        if (arch.is_kite(n)) amid += along, ++kite_points;
      }
    }
    amid /= std::max(kite_points, 1);
    a0 = std::max(0.0, a0 - 0.25 * radius);
    a1 += 0.25 * radius;
    const auto across = [&](double along, double yh, double zh) {
      return std::array<double, 3>{along * ce - zh * se, yh, along * se + zh * ce};
    };
    json sx = json::array(), sy = json::array(), sz = json::array();
    constexpr int kRing = 48;
    for (double along : {a0, a1}) {
      json rx = json::array(), ry = json::array(), rz = json::array();
      for (int k = 0; k <= kRing; ++k) {
        const double t = 2 * std::numbers::pi * k / kRing;
        const auto p = across(along, radius * std::cos(t), radius * se * std::sin(t));
        rx.push_back(p[0]);
        ry.push_back(p[1]);
        rz.push_back(p[2]);
      }
      sx.push_back(rx);
      sy.push_back(ry);
      sz.push_back(rz);
    }
    json ex = json::array(), ey = json::array(), ez = json::array();
    for (int k = 0; k <= 2 * kRing; ++k) {
      const double t = std::numbers::pi * k / kRing;
      const auto p = across(amid, axes.y * std::cos(t), axes.z * std::sin(t));
      ex.push_back(p[0]);
      ey.push_back(p[1]);
      ez.push_back(p[2]);
    }
    d["cylinder"] = {{"radius", radius},
                     {"surface", {{"x", sx}, {"y", sy}, {"z", sz}}},
                     {"ellipse", {{"x", ex}, {"y", ey}, {"z", ez}}},
                     {"elevation", elevation},
                     {"elevation_deg", elevation * kDeg},
                     {"ellipse_y", axes.y},
                     {"ellipse_z", axes.z},
                     {"phi0", opt(theta_value("ell_theta"))},
                     {"no_overlap", arch.num_kites() > 1 && model_opts.value("no_overlap", false)}};
  } else {
    d["cylinder"] = nullptr;
  }
  d["wind"] = {{"direction", {1.0, 0.0, 0.0}},
               {"u_ref", member(member(problem, "wind"), "u_ref")},
               {"z_ref", member(member(problem, "wind"), "z_ref")}};

  // ---- time-series panels ----
  const json bounds = member(problem, "bounds"), tether = member(problem, "tether");
  std::vector<Panel> panels;
  const auto per_kite = [&](Panel p, const std::string& column, double scale) {
    for (int k : arch.kites()) {
      const std::string l = arch.label(k);
      if (const json* c = grid_column(grid, fmt::format(fmt::runtime(column), l)))
        p.traces.push_back(trace("kite " + l, l, values(*c, scale)));
    }
    if (!p.traces.empty()) panels.push_back(std::move(p));
  };
  const auto limit = [&](const char* key, double scale = 1.0) -> std::optional<double> {
    if (auto v = number(bounds, key)) return *v * scale;
    return std::nullopt;
  };
  const bool airspeed_limits = model_opts.value("airspeed_limits", false);
  {
    Panel p{"Aerodynamics", "airspeed", "airspeed", "m/s"};
    set_limit(p, sol, limit("airspeed_min"), limit("airspeed_max"), airspeed_limits,
              "scenario bounds");
    per_kite(p, "airspeed{}", 1.0);
  }
  for (const auto& [q, title, col] : {std::tuple{"alpha", "angle of attack α", "alpha{}"},
                                      std::tuple{"beta", "side slip β", "beta{}"}}) {
    Panel p{"Aerodynamics", q, title, "°"};
    set_limit(p, sol, std::nullopt, std::nullopt, true, "aircraft data");
    per_kite(p, col, kDeg);
  }
  per_kite(Panel{"Aerodynamics", "CL", "lift coefficient C_L", "-"}, "CL{}", 1.0);
  per_kite(Panel{"Aerodynamics", "CD", "drag coefficient C_D", "-"}, "CD{}", 1.0);
  per_kite(Panel{"Aerodynamics", "q_dyn", "dynamic pressure", "kPa"}, "q_dyn{}", 1e-3);

  // Attitude: roll and pitch of the body axes (columns of R, vec(R) column-major) against the
  // earth frame (ZYX Euler angles), and the angle between the tether and the up axis e3.
  {
    Panel roll{"Attitude", "roll", "roll φ (ZYX Euler angle)", "°"};
    Panel pitch{"Attitude", "pitch", "pitch θ (ZYX Euler angle)", "°"};
    Panel tilt{"Attitude", "roll_pitch", "angle between tether and up axis e3", "°"};
    set_limit(tilt, sol, std::nullopt, limit("rotation_max_angle_deg"), true, "scenario bounds");
    for (int k : arch.kites()) {
      const std::string l = arch.label(k);
      std::vector<std::vector<double>> r;
      for (int i = 0; i < 9; ++i) {
        const json* c = grid_column(grid, fmt::format("r{}[{}]", l, i));
        if (!c) break;
        r.push_back(values(*c));
      }
      if (r.size() != 9) continue;
      std::vector<std::vector<double>> q(3), qp(3);
      for (int i = 0; i < 3; ++i) {
        q[i] = values(*grid_column(grid, fmt::format("q{}[{}]", l, i)));
        const int par = arch.parent(k);
        qp[i] = par == 0 ? std::vector<double>(q[i].size(), 0.0)
                         : values(*grid_column(grid, fmt::format("q{}[{}]", arch.label(par), i)));
      }
      std::vector<double> ph, th, an;
      for (std::size_t j = 0; j < r[0].size(); ++j) {
        // R(row, col) = r[3 col + row]; e1 = column 0, e2 = column 1, e3 = column 2.
        ph.push_back(std::atan2(r[5][j], r[8][j]) * kDeg);
        th.push_back(-std::asin(std::clamp(r[2][j], -1.0, 1.0)) * kDeg);
        const double dx = q[0][j] - qp[0][j], dy = q[1][j] - qp[1][j], dz = q[2][j] - qp[2][j];
        const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double c = (dx * r[6][j] + dy * r[7][j] + dz * r[8][j]) / len;
        an.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * kDeg);
      }
      roll.traces.push_back(trace("kite " + l, l, ph));
      pitch.traces.push_back(trace("kite " + l, l, th));
      tilt.traces.push_back(trace("kite " + l, l, an));
    }
    for (auto* p : {&roll, &pitch, &tilt})
      if (!p->traces.empty()) panels.push_back(std::move(*p));
  }
  const char* axis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    Panel p{"Body rates", fmt::format("omega_{}", axis[i]), fmt::format("body rate ω_{}", axis[i]),
            "°/s"};
    const auto w = limit("omega_max_deg");
    set_limit(p, sol, w ? std::optional(-*w) : std::nullopt, w, true, "scenario bounds");
    per_kite(p, fmt::format("omega{{}}[{}]", i), kDeg);
  }
  const char* surface[] = {"aileron", "elevator", "rudder"};
  for (int i = 0; i < 3; ++i) {
    Panel p{"Control surfaces", surface[i], fmt::format("{} deflection", surface[i]), "°"};
    set_limit(p, sol, std::nullopt, std::nullopt, true, "aircraft data");
    per_kite(p, fmt::format("delta{{}}[{}]", i), kDeg);
  }
  for (int i = 0; i < 3; ++i) {
    Panel p{"Control surfaces", fmt::format("{}_rate", surface[i]),
            fmt::format("{} rate", surface[i]), "°/s"};
    set_limit(p, sol, std::nullopt, std::nullopt, true, "aircraft data");
    per_kite(p, fmt::format("ddelta{{}}[{}]", i), kDeg);
  }
  // Tether: tension and stress of every segment, length, speed, acceleration.
  {
    Panel force{"Tether", "tether_force", "tension per tether segment", "kN"};
    set_limit(force, sol, limit("tether_force_min", 1e-3), limit("tether_force_max", 1e-3),
              model_opts.value("tether_force_limits", false), "scenario bounds", 1e-3);
    Panel stress{"Tether", "tether_stress", "tether stress per segment", "MPa"};
    const auto smax = number(tether, "max_stress"), sf = number(tether, "safety_factor");
    set_limit(stress, sol, std::nullopt,
              smax && sf ? std::optional(*smax / *sf * 1e-6) : std::nullopt,
              model_opts.value("tether_stress", false), "tether data");
    for (int n = 1; n < arch.num_nodes(); ++n) {
      const std::string l = arch.label(n);
      const json* t = grid_column(grid, "tension" + l);
      if (!t) continue;
      const std::string name = arch.parent(n) == 0 ? "main tether " + l : "tether " + l;
      const auto tension = values(*t);
      std::vector<double> kn;
      for (double v : tension) kn.push_back(v * 1e-3);
      force.traces.push_back(trace(name, l, kn));
      trace_limit(force.traces.back(), sol, "tether_force", "tether " + l, 1e-3);
      const auto diameter = theta_value(arch.parent(n) == 0 ? "diam_t" : "diam_s");
      if (diameter && *diameter > 0) {
        const double area = std::numbers::pi * *diameter * *diameter / 4;
        std::vector<double> s;
        for (double v : tension) s.push_back(v / area * 1e-6);
        stress.traces.push_back(trace(name, l, s));
        trace_limit(stress.traces.back(), sol, "tether_stress", "tether " + l, 1.0);
      }
    }
    // With a limit per segment, none for the panel as a whole.
    for (auto* p : {&force, &stress})
      if (!p->traces.empty() && p->traces[0].contains("imposed"))
        p->lower = p->upper = std::nullopt;
    for (auto* p : {&force, &stress})
      if (!p->traces.empty()) panels.push_back(std::move(*p));
  }
  for (const auto& [q, title, unit, col, lo, hi, sym] :
       {std::tuple{"tether_length", "main tether length l_t", "m", "l_t", "l_t_min", "l_t_max",
                   false},
        std::tuple{"tether_speed", "reel speed l̇_t", "m/s", "dl_t", "dl_t_min", "dl_t_max", false},
        std::tuple{"tether_acceleration", "reel acceleration l̈_t", "m/s²", "ddl_t", "", "ddl_t_max",
                   true}}) {
    const json* c = grid_column(grid, col);
    if (!c) continue;
    Panel p{"Tether", q, title, unit};
    const auto upper = limit(hi);
    set_limit(p, sol, sym ? (upper ? std::optional(-*upper) : std::nullopt) : limit(lo), upper,
              true, "scenario bounds");
    // The name of the main tether's segment in the force and stress panels: one legend entry.
    p.traces.push_back(trace("main tether " + arch.label(1), arch.label(1), values(*c)));
    panels.push_back(std::move(p));
  }
  // Power and induction.
  if (const json* c = grid_column(grid, "power")) {
    Panel p{"Power and induction", "power", "power (mean dotted)", "kW"};
    p.upper = std::nullopt;
    if (auto rated = number(bounds, "rated_power")) {
      p.upper = *rated * 1e-3;
      p.imposed = true;
      p.limit_source = "scenario bounds (rated power, reel-out)";
    }
    p.traces.push_back(trace("unit", "", values(*c, 1e-3)));
    if (auto mean = number(member(sol, "summary"), "average_power_W")) p.mean = *mean * 1e-3;
    panels.push_back(std::move(p));
  }
  if (auto a = theta_value("a")) {
    Panel p{"Power and induction", "induction_a", "induction factor a (a cycle constant)", "-"};
    set_limit(p, sol, limit("a_min"), limit("a_max"), true, "scenario bounds");
    p.traces.push_back(trace("unit", "", std::vector<double>(time.size(), *a)));
    panels.push_back(std::move(p));
  }
  json pj = json::array();
  for (const auto& p : panels) pj.push_back(panel_json(p));
  d["panels"] = pj;
  return d;
}

json farm_page_data(const json& farm, const std::string& label) {
  const json& L = farm.at("layout");
  const double d = L.at("unit_diameter_m").get<double>(), radius = d / 2;
  const double te = L.at("elevation_deg").get<double>() / kDeg;
  const double psi = L.value("wind_direction_deg", 0.0) / kDeg;
  // Across the unit's axis e = (cos θe cos ψ, cos θe sin ψ, sin θe): ŷ horizontal, ẑ = e × ŷ.
  const std::array<double, 3> ey{-std::sin(psi), std::cos(psi), 0.0};
  const std::array<double, 3> ez{-std::sin(te) * std::cos(psi), -std::sin(te) * std::sin(psi),
                                 std::cos(te)};
  json units = json::array();
  constexpr int kRing = 48;
  for (const auto& u : L.at("units")) {
    const auto g = u.at("ground_m").get<std::vector<double>>();
    const auto c = u.at("aircraft_m").get<std::vector<double>>();
    json ex = json::array(), eyv = json::array(), ezv = json::array();
    json gx = json::array(), gy = json::array();
    for (int k = 0; k <= kRing; ++k) {
      const double t = 2 * std::numbers::pi * k / kRing;
      const double yh = radius * std::cos(t), zh = radius * std::sin(te) * std::sin(t);
      ex.push_back(c[0] + yh * ey[0] + zh * ez[0]);
      eyv.push_back(c[1] + yh * ey[1] + zh * ez[1]);
      ezv.push_back(c[2] + yh * ey[2] + zh * ez[2]);
      gx.push_back(g[0] + radius * std::cos(t));
      gy.push_back(g[1] + radius * std::sin(t));
    }
    units.push_back({{"ground", {g[0], g[1], 0.0}},
                     {"centre", c},
                     {"ellipse", {{"x", ex}, {"y", eyv}, {"z", ezv}}},
                     {"circle", {{"x", gx}, {"y", gy}}}});
  }
  json park_x = json::array(), park_y = json::array();
  const double park_r = L.at("park_diameter_m").get<double>() / 2;
  for (int k = 0; k <= 2 * kRing; ++k) {
    const double t = std::numbers::pi * k / kRing;
    park_x.push_back(park_r * std::cos(t));
    park_y.push_back(park_r * std::sin(t));
  }
  const json bound = member(farm, "bound_layout");
  return {{"label", label.empty() || label == "." ? std::string("farm") : label},
          {"units", units},
          {"park", {{"x", park_x}, {"y", park_y}}},
          {"unit_radius", radius},
          {"elevation_deg", te * kDeg},
          {"wind_direction", {std::cos(psi), std::sin(psi), 0.0}},
          {"summary",
           fmt::format("{} units of d = {:.1f} m on a park of D = {:.0f} m, θe = {:.1f}°; PD_max "
                       "{:.1f} MW/km² (η_tot {:.3f}), park bound {:.2f} MW.",
                       L.at("units").size(), d, 2 * park_r, te * kDeg,
                       number(bound, "pd_max_MW_per_km2").value_or(NAN),
                       number(bound, "eta_total").value_or(NAN),
                       number(farm, "park_power_bound_MW").value_or(NAN))}};
}

fs::path plotly_js_path() {
  std::vector<fs::path> tried;
  if (const char* e = std::getenv("AWEFARM_PLOTLY_JS"); e && *e) tried.emplace_back(e);
#ifdef AWEFARM_PLOTLY_JS
  tried.emplace_back(AWEFARM_PLOTLY_JS);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path().parent_path() / "share/awefarm/plotly.min.js");
  for (const auto& p : tried)
    if (fs::is_regular_file(p)) return p;
  std::string where;
  for (const auto& p : tried) where += (where.empty() ? "" : ", ") + p.string();
  throw std::runtime_error("plotly.min.js not found (looked at: " + where +
                           "); scripts/setup.sh installs it (npm ci), or set AWEFARM_PLOTLY_JS");
}

std::string interactive_page(const std::string& title, const std::string& body, const json& data) {
  const std::string plotly = io::read_text(plotly_js_path());
  // The data as JSON inside <script type="application/json">: "</" would end the element.
  std::string data_text = data.dump(-1, ' ', false, json::error_handler_t::replace);
  for (std::size_t p = 0; (p = data_text.find("</", p)) != std::string::npos; p += 3)
    data_text.replace(p, 2, "<\\/");
  std::string h;
  h.reserve(plotly.size() + data_text.size() + body.size() + 40000);
  h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>";
  h += title;
  h += "</title>\n<style>\n";
  h += kReportCss;
  h += "</style>\n<script>\n";
  h += plotly;
  h += "\n</script>\n</head><body>\n<nav id=\"toc\"><b>Contents</b></nav>\n<main id=\"report\">\n";
  h += body;
  h += "\n</main>\n<script type=\"application/json\" id=\"awefarm-data\">";
  h += data_text;
  h += "</script>\n<script>\n";
  h += kReportJs;
  h += "\n</script>\n</body></html>\n";
  return h;
}

}  // namespace awefarm::plot
