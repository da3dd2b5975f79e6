#include "awefarm/io/simulate_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <utility>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/physics/params.hpp"
#include "toml_reader.hpp"

namespace awefarm::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

}  // namespace

SimulateScenario::SimulateScenario() {
  initial.tether_length = 400;
  initial.elevation = 30 * kDeg;
  initial.ground_speed = 0;
  initial.angle_of_attack = 5 * kDeg;
  initial.cone_angle = 70 * kDeg;
  initial.loop_rate = 1.0;
  options.max_steps = 20000;
}

void SimulateScenario::validate() const {
  require(std::isfinite(span) && span > 0, "system.span", span, "must be > 0 [m]");
  require(span <= 100, "system.span", span, "must be <= 100 [m]");
  require(std::isfinite(u_ref) && u_ref >= 0 && u_ref <= 100, "wind.u_ref", u_ref,
          "must be in [0, 100] [m/s]");
  const auto& i = initial;
  // Physical ranges of every number, checked before any model is built (field names as in the
  // scenario file).
  const auto in_range = [](const char* field, double v, double lo, double hi, const char* unit) {
    require(
        std::isfinite(v) && v >= lo && v <= hi, field, v,
        fmt::format("must be in [{:g}, {:g}]{}", lo, hi, *unit ? fmt::format(" [{}]", unit) : ""));
  };
  require(i.elevation > 0 && i.elevation < std::numbers::pi / 2, "initial.elevation_deg",
          i.elevation / kDeg, "must be in (0, 90) (the kite starts above the ground)");
  in_range("initial.tether_length", i.tether_length, 1, 1e5, "m");
  in_range("initial.ground_speed", i.ground_speed, 0, 500, "m/s");
  in_range("initial.reel_speed", i.reel_speed, -100, 100, "m/s");
  in_range("initial.loop_rate", i.loop_rate, -100, 100, "rad/s");
  in_range("initial.azimuth_deg", i.azimuth / kDeg, -360, 360, "deg");
  in_range("initial.heading_deg", i.heading / kDeg, -360, 360, "deg");
  in_range("initial.phase_deg", i.phase / kDeg, -360, 360, "deg");
  in_range("tether.secondary_length", i.secondary_length, 1e-3, 1e4, "m");
  in_range("tether.diameter", i.diam_t, 1e-6, 1, "m");
  in_range("tether.secondary_diameter", i.diam_s, 1e-6, 1, "m");
  in_range("simulation.t_start", options.t_start, -1e6, 1e6, "s");
  in_range("simulation.t_end", options.t_end, options.t_start + 1e-6, 1e6, "s");
  in_range("simulation.output_step", options.output_step, 1e-9, 1e6, "s");
  in_range("simulation.rtol", options.rtol, 1e-14, 0.1, "");
  in_range("simulation.atol", options.atol, 1e-16, 1, "");
  in_range("simulation.max_step", options.max_step, 0, 1e6, "s");
  require(std::abs(i.angle_of_attack) < std::numbers::pi / 4, "initial.angle_of_attack_deg",
          i.angle_of_attack / kDeg, "must be in (-45, 45)");
  require(i.cone_angle > 0 && i.cone_angle <= std::numbers::pi / 2, "initial.cone_angle_deg",
          i.cone_angle / kDeg, "must be in (0, 90]");
  require(std::isfinite(i.secondary_length) && i.secondary_length > 0, "tether.secondary_length",
          i.secondary_length, "must be > 0 [m]");
  i.validate();
  options.validate();
  const auto& c = controls;
  if (c.tabulated) {
    if (c.times.empty())
      throw InputError("controls.times", "[]", "a \"table\" needs at least one switching time [s]");
    require(c.times[0] <= options.t_start, "controls.times[0]", c.times[0],
            fmt::format("must be <= simulation start {:g} [s]", options.t_start));
    for (std::size_t k = 1; k < c.times.size(); ++k)
      require(c.times[k] > c.times[k - 1], fmt::format("controls.times[{}]", k), c.times[k],
              "must be > the previous time (strictly increasing) [s]");
  }
  const std::pair<const char*, const std::vector<double>*> rows[] = {{"ddl_t", &c.ddl_t},
                                                                     {"ddelta_a", &c.ddelta_a},
                                                                     {"ddelta_e", &c.ddelta_e},
                                                                     {"ddelta_r", &c.ddelta_r}};
  for (const auto& [name, v] : rows) {
    const std::size_t want = c.tabulated ? c.times.size() : 1;
    if (!v->empty() && v->size() != want)
      throw InputError(fmt::format("controls.{}", name), fmt::format("{} entries", v->size()),
                       fmt::format("must have {} entries (one per controls.times entry)", want));
    for (double x : *v)
      require(std::isfinite(x), fmt::format("controls.{}", name), x, "must be finite");
  }
  const auto bd = model::ModelOptions{}.bounds;
  for (double a : c.ddl_t)
    require(std::abs(a) <= bd.ddl_t_max, "controls.ddl_t", a,
            fmt::format("must be in [-{0:g}, {0:g}] [m/s^2] (docs/model-formulation.md §10)",
                        bd.ddl_t_max));
}

ValidatedSimulateScenario::ValidatedSimulateScenario(SimulateScenario scenario)
    : scenario_(std::move(scenario)) {
  scenario_.validate();
}

ValidatedSimulateScenario parse_simulate_scenario(const std::string& toml_text,
                                                  const std::string& source) {
  const auto doc = detail::parse_toml(toml_text, source);
  detail::TomlReader root(doc, "");
  SimulateScenario s;

  auto sys = root.table("system");
  s.architecture = model::architecture_kind_from_string(
      sys.get_string("architecture", std::string(to_string(s.architecture))),
      "system.architecture");
  s.kites = sys.get_int("kites", 0);
  (void)model::Architecture::of(s.architecture, s.kites);  // system.kites against the architecture
  s.profile = model::profile_from_string(
      sys.get_string("profile", std::string(to_string(s.profile))), sys.path_of("profile"));
  s.span = sys.get_double("span", s.span);
  s.aerodynamics = sys.get_bool("aerodynamics", s.aerodynamics);
  s.tether_drag = sys.get_bool("tether_drag", s.tether_drag);
  s.gravity = sys.get_bool("gravity", s.gravity);
  sys.finish();
  const bool dual = model::Architecture::of(s.architecture, s.kites).has_secondary_tethers();

  auto wind = root.table("wind");
  s.u_ref = wind.get_double("u_ref", s.u_ref);
  wind.finish();

  auto& in = s.initial;
  auto teth = root.table("tether");
  in.diam_t = teth.get_double("diameter", in.diam_t);
  if (dual) {  // secondary-tether keys only for M-AWES: elsewhere they are unknown keys
    in.diam_s = teth.get_double("secondary_diameter", in.diam_s);
    in.secondary_length = teth.get_double("secondary_length", in.secondary_length);
  }
  teth.finish();

  auto ini = root.table("initial");
  in.tether_length = ini.get_double("tether_length", in.tether_length);
  in.elevation = ini.get_double("elevation_deg", in.elevation / kDeg) * kDeg;
  in.azimuth = ini.get_double("azimuth_deg", in.azimuth / kDeg) * kDeg;
  in.ground_speed = ini.get_double("ground_speed", in.ground_speed);
  in.heading = ini.get_double("heading_deg", in.heading / kDeg) * kDeg;
  in.reel_speed = ini.get_double("reel_speed", in.reel_speed);
  in.angle_of_attack = ini.get_double("angle_of_attack_deg", in.angle_of_attack / kDeg) * kDeg;
  in.induction = ini.get_double("induction", in.induction);
  if (dual) {
    in.cone_angle = ini.get_double("cone_angle_deg", in.cone_angle / kDeg) * kDeg;
    in.loop_rate = ini.get_double("loop_rate", in.loop_rate);
    in.phase = ini.get_double("phase_deg", in.phase / kDeg) * kDeg;
  }
  ini.finish();

  auto ctl = root.table("controls");
  const std::string kind = ctl.get_string("kind", "constant");
  auto& c = s.controls;
  const char* names[] = {"ddl_t", "ddelta_a", "ddelta_e", "ddelta_r"};
  std::vector<double>* rows[] = {&c.ddl_t, &c.ddelta_a, &c.ddelta_e, &c.ddelta_r};
  if (kind == "constant") {
    for (int k = 0; k < 4; ++k)
      if (auto v = ctl.get_double(names[k])) *rows[k] = {*v};
  } else if (kind == "table") {
    c.tabulated = true;
    c.times = ctl.get_double_array("times");
    for (int k = 0; k < 4; ++k) {
      // An absent row is zero throughout; a row written as [] is neither zero nor a row.
      const bool given = ctl.has(names[k]);
      *rows[k] = ctl.get_double_array(names[k]);
      if (given && rows[k]->empty() && !c.times.empty())
        throw InputError(ctl.path_of(names[k]), "[]",
                         fmt::format("must have {} entries (one per controls.times entry; leave "
                                     "the key out for zero)",
                                     c.times.size()));
    }
  } else {
    throw InputError(ctl.path_of("kind"), "\"" + kind + "\"",
                     "must be one of \"constant\", \"table\"");
  }
  ctl.finish();

  auto simt = root.table("simulation");
  auto& o = s.options;
  o.t_end = simt.get_double("t_end", o.t_end);
  o.output_step = simt.get_double("output_step", o.output_step);
  o.rtol = simt.get_double("rtol", o.rtol);
  o.atol = simt.get_double("atol", o.atol);
  o.max_steps = simt.get_int("max_steps", static_cast<int>(o.max_steps));
  o.max_step = simt.get_double("max_step", o.max_step);
  simt.finish();
  root.finish();
  return ValidatedSimulateScenario(std::move(s));
}

ValidatedSimulateScenario load_simulate_scenario(const std::filesystem::path& path) {
  return parse_simulate_scenario(read_input_file(path, "scenario"), path.string());
}

SimulationSetup build_simulation(const ValidatedSimulateScenario& scenario) {
  const SimulateScenario& s = scenario.get();
  model::SystemParams p;
  p.options = model::ModelOptions::from_profile(s.profile);
  p.aircraft =
      physics::upscale(physics::ap2(), s.span);  // paper Sec. III-A, docs/model-formulation.md §6
  p.wind.u_ref = s.u_ref;
  p.tether.diameter = s.initial.diam_t;
  p.aerodynamics = s.aerodynamics;
  p.tether_drag = s.tether_drag;
  p.gravity = s.gravity;
  p.options.bounds.z_min = -1e4;  // bounds are OCP constraints; the simulator does not use them
  model::ScalingHints hints;
  hints.l_t = s.initial.tether_length;
  hints.l_s = s.initial.secondary_length;
  model::SystemModel m(model::Architecture::of(s.architecture, s.kites), p, hints);
  sim::check_output_memory(m, s.options);  // refused before the model is recorded
  auto fns = model::ModelFunctions::record(m);
  const auto& L = m.layout();
  const auto& off = m.offsets();
  const auto& c = s.controls;
  const std::size_t n_rows = c.tabulated ? c.times.size() : 1;
  std::vector<std::vector<double>> table(n_rows, std::vector<double>(L.u.size(), 0.0));
  for (std::size_t r = 0; r < n_rows; ++r) {
    auto at = [&](const std::vector<double>& v) { return v.empty() ? 0.0 : v[r]; };
    table[r][off.ddl_t] = at(c.ddl_t);
    for (int k : m.architecture().kites()) {
      table[r][off.ddelta[k] + 0] = at(c.ddelta_a);
      table[r][off.ddelta[k] + 1] = at(c.ddelta_e);
      table[r][off.ddelta[k] + 2] = at(c.ddelta_r);
    }
  }
  auto pt = sim::initial_point(m, fns, s.initial, table[0]);
  sim::Controls ctl = c.tabulated ? sim::Controls::piecewise_constant(c.times, table)
                                  : sim::Controls::constant(table[0]);
  return SimulationSetup{std::move(m), std::move(fns), std::move(pt), std::move(ctl)};
}

namespace {

std::vector<std::string> csv_columns(const model::SystemModel& m) {
  const auto& L = m.layout();
  std::vector<std::string> cols{"time [s]"};
  for (const auto& b : L.x.blocks())
    for (int i = 0; i < b.size; ++i)
      cols.push_back(L.x.component_name(b.offset + i) + " [" + b.unit + "]");
  for (const auto& b : L.z.blocks())
    for (int i = 0; i < b.size; ++i)
      cols.push_back(L.z.component_name(b.offset + i) + " [" + b.unit + "]");
  for (std::size_t k = 0; k < m.output_names().size(); ++k)
    cols.push_back(m.output_names()[k] + " [" + m.output_units()[k] + "]");
  cols.push_back("energy [J]");
  return cols;
}

std::vector<double> csv_row(const sim::Trajectory& t, int i) {
  std::vector<double> r{t.times[i]};
  for (int k = 0; k < t.x.cols(); ++k) r.push_back(t.x(i, k));
  for (int k = 0; k < t.z.cols(); ++k) r.push_back(t.z(i, k));
  for (int k = 0; k < t.outputs.cols(); ++k) r.push_back(t.outputs(i, k));
  r.push_back(t.energy[i]);
  return r;
}

}  // namespace

std::string trajectory_csv(const model::SystemModel& m, const sim::Trajectory& t) {
  std::string s;
  const auto cols = csv_columns(m);
  for (std::size_t k = 0; k < cols.size(); ++k) s += (k ? "," : "") + cols[k];
  s += "\n";
  for (int i = 0; i < t.size(); ++i) {
    const auto r = csv_row(t, i);
    // "+ 0.0" turns −0 into 0 (no "-0" in the file).
    for (std::size_t k = 0; k < r.size(); ++k)
      s += fmt::format("{}{:.10g}", k ? "," : "", r[k] + 0.0);
    s += "\n";
  }
  return s;
}

namespace {

struct Extremes {
  double min = INFINITY, max = -INFINITY, mean = 0;
};
Extremes extremes(const Eigen::MatrixXd& m, int col, const std::vector<double>& times) {
  Extremes e;
  double area = 0;
  for (int i = 0; i < m.rows(); ++i) {
    e.min = std::min(e.min, m(i, col));
    e.max = std::max(e.max, m(i, col));
    if (i > 0) area += 0.5 * (m(i, col) + m(i - 1, col)) * (times[i] - times[i - 1]);
  }
  const double span = times.back() - times.front();
  e.mean = span > 0 ? area / span : m(0, col);
  return e;
}

}  // namespace

nlohmann::json trajectory_json(const SimulateScenario& s, const model::SystemModel& m,
                               const sim::Trajectory& t) {
  using nlohmann::json;
  const auto& st = t.stats;
  const auto& ac = m.params().aircraft;
  json outputs = json::object();
  for (std::size_t k = 0; k < m.output_names().size(); ++k) {
    const auto e = extremes(t.outputs, static_cast<int>(k), t.times);
    outputs[m.output_names()[k]] = {
        {"unit", m.output_units()[k]}, {"min", e.min}, {"max", e.max}, {"mean", e.mean}};
  }
  // Worst invariants over the run (docs/model-formulation.md §5.6).
  double c_max = 0, dc_max = 0, r_max = 0;
  const int n_seg = m.architecture().num_nodes() - 1;
  for (int i = 0; i < t.size(); ++i) {
    for (int j = 0; j < n_seg; ++j) {
      c_max = std::max(c_max, std::abs(t.invariants(i, 2 * j)));
      dc_max = std::max(dc_max, std::abs(t.invariants(i, 2 * j + 1)));
    }
    for (int k = 2 * n_seg; k < t.invariants.cols(); ++k)
      r_max = std::max(r_max, std::abs(t.invariants(i, k)));
  }
  json final_state = json::object();
  const auto& L = m.layout();
  for (int k = 0; k < L.x.size(); ++k) final_state[L.x.component_name(k)] = t.x(t.size() - 1, k);
  json rows = json::array();
  for (int i = 0; i < t.size(); ++i) rows.push_back(csv_row(t, i));
  return json{
      {"schema", "awefarm.simulate/1"},
      {"source",
       "IDAS (SUNDIALS) BDF integration of the model DAE (docs/model-formulation.md §5.7); "
       "docs/simulation.md"},
      {"system",
       {{"architecture", m.architecture().name()},
        {"profile", to_string(s.profile)},
        {"span_m", ac.b_ref},
        {"kite_mass_kg", ac.m_k},
        {"wind_u_ref_m_per_s", s.u_ref},
        {"aerodynamics", s.aerodynamics},
        {"tether_drag", s.tether_drag},
        {"gravity", s.gravity},
        {"tether_diameter_m", s.initial.diam_t}}},
      {"simulation",
       {{"t_start_s", s.options.t_start},
        {"t_end_s", s.options.t_end},
        {"output_step_s", s.options.output_step},
        {"rtol", s.options.rtol},
        {"atol", s.options.atol},
        {"max_steps", s.options.max_steps}}},
      {"stats",
       {{"steps", st.steps},
        {"residual_evals", st.residual_evals},
        {"jacobian_evals", st.jacobian_evals},
        {"nonlinear_iters", st.nonlinear_iters},
        {"nonlinear_fails", st.nonlinear_fails},
        {"error_test_fails", st.error_test_fails},
        {"restarts", st.restarts},
        {"wall_time_s", st.wall_time}}},
      {"summary",
       {{"outputs", outputs},
        {"energy_J", {{"start", t.energy.front()}, {"end", t.energy.back()}}},
        {"invariants_max", {{"c_m2", c_max}, {"dc_m2_per_s", dc_max}, {"RtR_minus_I", r_max}}},
        {"final_state", final_state}}},
      {"columns", csv_columns(m)},
      {"rows", rows}};
}

std::string simulation_summary(const SimulateScenario& s, const model::SystemModel& m,
                               const sim::Trajectory& t) {
  const auto& ac = m.params().aircraft;
  std::string out = fmt::format(
      "awefarm simulate: {} ({} profile), span {:g} m, kite mass {:.1f} kg, u_ref {:g} m/s\n",
      m.architecture().name(), to_string(s.profile), ac.b_ref, ac.m_k, s.u_ref);
  out += fmt::format("  horizon                  {:g} .. {:g} s, {} samples\n", t.times.front(),
                     t.times.back(), t.size());
  for (std::size_t k = 0; k < m.output_names().size(); ++k) {
    const auto& n = m.output_names()[k];
    if (n.rfind("tension", 0) != 0 && n.rfind("airspeed", 0) != 0 && n != "power") continue;
    const auto e = extremes(t.outputs, static_cast<int>(k), t.times);
    out += fmt::format("  {:<24} {:.4g} .. {:.4g} {} (mean {:.4g})\n", n, e.min, e.max,
                       m.output_units()[k], e.mean);
  }
  out += fmt::format("  energy                   {:.6g} -> {:.6g} J\n", t.energy.front(),
                     t.energy.back());
  out += "  " + t.stats.brief_report() + "\n";
  return out;
}

}  // namespace awefarm::io
