#include "awefarm/io/orbit_scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/aircraft_file.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/ocp/intervals.hpp"
#include "awefarm/physics/params.hpp"
#include "toml_overrides.hpp"
#include "toml_reader.hpp"

namespace awefarm::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

/// Reads an angle given in degrees under `key` (value kept in radians); checks (lo, hi) in deg.
double get_deg(detail::TomlReader& t, const std::string& key, double fallback_rad, double lo,
               double hi, bool closed_hi = false) {
  const double deg = t.get_double(key, fallback_rad / kDeg);
  const bool ok = deg > lo && (closed_hi ? deg <= hi : deg < hi);
  require(ok, t.path_of(key), deg,
          fmt::format("must be in ({:g}, {:g}{} [deg]", lo, hi, closed_hi ? "]" : ")"));
  return deg * kDeg;
}

}  // namespace

study::OrbitProblem read_orbit_scenario(const std::string& toml_text, const std::string& source,
                                        const std::filesystem::path& base_dir,
                                        const std::vector<ScenarioOverride>& overrides) {
  auto doc = detail::parse_toml(toml_text, source);
  detail::apply_overrides(doc, overrides);  // --set (scenario_overrides.cpp)
  detail::TomlReader root(doc, "");
  study::OrbitProblem p;

  // ---- [system] ----
  auto sys = root.table("system");
  p.name = sys.get_string("name", p.name);
  if (p.name.empty()) throw InputError(sys.path_of("name"), "\"\"", "must not be empty");
  p.architecture = model::architecture_kind_from_string(
      sys.get_string("architecture", std::string(to_string(p.architecture))),
      sys.path_of("architecture"));
  p.kites = sys.get_int("kites", 0);  // checked against the architecture by validate()
  p.system.options = model::ModelOptions::from_profile(model::profile_from_string(
      sys.get_string("profile", std::string(to_string(model::Profile::paper))),
      sys.path_of("profile")));
  sys.finish();

  // ---- [aircraft] ----
  auto ac = root.table("aircraft");
  const std::string data = ac.get_string("data", "");
  if (!data.empty()) {
    std::filesystem::path path(data);
    if (path.is_relative() && !base_dir.empty()) path = base_dir / path;
    try {
      // A regular file of bounded size (io/atomic_file.hpp), parsed by io/aircraft_file.hpp.
      std::string text;
      try {
        text = read_input_file(path, ac.path_of("data"));
      } catch (const InputError& e) {  // the file itself (missing, a folder, too large)
        throw InputError(ac.path_of("data"), "\"" + data + "\"", e.rule());
      }
      p.system.aircraft = parse_aircraft_toml(text, path.string());
    } catch (const InputError& e) {
      if (e.field() == ac.path_of("data")) throw;
      throw InputError(ac.path_of("data"), "\"" + data + "\"",
                       std::string("is not a valid aircraft file: ") + e.what());
    }
    p.span = p.system.aircraft.b_ref;  // default span: the file's own
  }
  p.span = ac.get_double("span", p.span);
  p.upscaling_exponent = ac.get_double("upscaling_exponent", p.upscaling_exponent);
  if (auto m = ac.get_double("reference_mass")) p.reference_mass = *m;
  if (auto e = ac.get_double("inertia_exponent")) p.inertia_exponent = *e;
  p.system.aircraft.delta_limits = physics::deflection_limit_set_from_string(
      ac.get_string("delta_limits", std::string(to_string(p.system.aircraft.delta_limits))),
      ac.path_of("delta_limits"));
  ac.finish();

  // ---- [wind] ----
  auto wind = root.table("wind");
  auto& W = p.system.wind;
  W.model = physics::wind_model_from_string(
      wind.get_string("model", std::string(to_string(W.model))), wind.path_of("model"));
  W.u_ref = wind.get_double("u_ref", W.u_ref);
  W.z_ref = wind.get_double("z_ref", W.z_ref);
  W.exp_ref = wind.get_double("exponent", W.exp_ref);
  W.z0 = wind.get_double("z0", W.z0);
  wind.finish();

  // ---- [tether] ----
  auto teth = root.table("tether");
  auto& T = p.system.tether;
  T.rho = teth.get_double("density", T.rho);
  T.cd = teth.get_double("cd", T.cd);
  T.stress_safety_factor = teth.get_double("safety_factor", T.stress_safety_factor);
  T.max_stress = teth.get_double("max_stress", T.max_stress);
  T.n_elements = teth.get_int("n_elements", T.n_elements);
  T.diameter_min = teth.get_double("diameter_min", T.diameter_min);
  T.diameter_max = teth.get_double("diameter_max", T.diameter_max);
  const auto diameter = teth.get_double("diameter");
  if (diameter) T.diameter = *diameter;
  teth.finish();

  // ---- [model] ----
  auto mod = root.table("model");
  auto& O = p.system.options;
  O.averaged_induction = mod.get_bool("averaged_induction", O.averaged_induction);
  O.flight_cylinder = mod.get_bool("flight_cylinder", O.flight_cylinder);
  O.no_overlap = mod.get_bool("no_overlap", O.no_overlap);
  O.acceleration_limit = mod.get_bool("acceleration_limit", O.acceleration_limit);
  O.airspeed_limits = mod.get_bool("airspeed_limits", O.airspeed_limits);
  O.anticollision = mod.get_bool("anticollision", O.anticollision);
  O.tether_stress = mod.get_bool("tether_stress", O.tether_stress);
  O.tether_force_limits = mod.get_bool("tether_force_limits", O.tether_force_limits);
  O.ellipse_margin = model::ellipse_margin_from_string(
      mod.get_string("ellipse_margin", std::string(to_string(O.ellipse_margin))),
      mod.path_of("ellipse_margin"));
  O.induction_force = model::induction_force_from_string(
      mod.get_string("induction_force", std::string(to_string(O.induction_force))),
      mod.path_of("induction_force"));
  O.no_overlap_reel_in = model::no_overlap_reel_in_from_string(
      mod.get_string("no_overlap_reel_in", std::string(to_string(O.no_overlap_reel_in))),
      mod.path_of("no_overlap_reel_in"));
  O.tether_energy = model::tether_energy_from_string(
      mod.get_string("tether_energy", std::string(to_string(O.tether_energy))),
      mod.path_of("tether_energy"));
  O.kappa = mod.get_double("kappa", O.kappa);
  O.kappa_r = mod.get_double("kappa_r", O.kappa_r);
  O.winch_mass = mod.get_double("winch_mass", O.winch_mass);
  O.beta_sign = physics::side_slip_sign_from_string(
      mod.get_string("beta_sign", std::string(to_string(O.beta_sign))), mod.path_of("beta_sign"));
  mod.finish();

  // ---- [bounds] ----
  auto bnd = root.table("bounds");
  auto& B = O.bounds;
  B.z_min = bnd.get_double("z_min", B.z_min);
  B.l_t_min = bnd.get_double("l_t_min", B.l_t_min);
  B.l_t_max = bnd.get_double("l_t_max", B.l_t_max);
  B.dl_t_min = bnd.get_double("dl_t_min", B.dl_t_min);
  B.dl_t_max = bnd.get_double("dl_t_max", B.dl_t_max);
  B.ddl_t_max = bnd.get_double("ddl_t_max", B.ddl_t_max);
  B.omega_max = get_deg(bnd, "omega_max_deg", B.omega_max, 0, 36000);  // [deg/s]
  B.rotation_max_angle = get_deg(bnd, "rotation_max_angle_deg", B.rotation_max_angle, 0, 180, true);
  B.l_s_min = bnd.get_double("l_s_min", B.l_s_min);
  B.l_s_max = bnd.get_double("l_s_max", B.l_s_max);
  B.a_min = bnd.get_double("a_min", B.a_min);
  B.a_max = bnd.get_double("a_max", B.a_max);
  B.radius_min = bnd.get_double("radius_min", B.radius_min);
  B.acceleration_max = bnd.get_double("acceleration_max", B.acceleration_max);
  B.airspeed_min = bnd.get_double("airspeed_min", B.airspeed_min);
  B.airspeed_max = bnd.get_double("airspeed_max", B.airspeed_max);
  B.anticollision_factor = bnd.get_double("anticollision_factor", B.anticollision_factor);
  B.tether_force_min = bnd.get_double("tether_force_min", B.tether_force_min);
  B.tether_force_max = bnd.get_double("tether_force_max", B.tether_force_max);
  B.rated_power = bnd.get_double("rated_power", B.rated_power);
  B.elevation_min = get_deg(bnd, "elevation_min_deg", B.elevation_min, 0, 90);
  B.elevation_max = get_deg(bnd, "elevation_max_deg", B.elevation_max, 0, 90);
  bnd.finish();

  // ---- [ocp] ----
  auto oc = root.table("ocp");
  auto& C = p.ocp;
  C.n_intervals = oc.get_int("n_intervals", C.n_intervals);
  C.degree = oc.get_int("degree", C.degree);
  C.reel_out_fraction = oc.get_double("reel_out_fraction", C.reel_out_fraction);
  C.objective = ocp::objective_kind_from_string(
      oc.get_string("objective", ocp::to_string(C.objective)), oc.path_of("objective"));
  C.packing_density = oc.get_double("packing_density", C.packing_density);
  C.phase_time_min = oc.get_double("phase_time_min", C.phase_time_min);
  C.phase_time_max = oc.get_double("phase_time_max", C.phase_time_max);
  C.threads = oc.get_int("threads", C.threads);
  if (auto r = oc.get_double("fixed_radius")) p.fixed_radius = *r;
  if (oc.has("fixed_elevation_deg"))
    p.fixed_elevation = get_deg(oc, "fixed_elevation_deg", 0, 0, 90);
  p.fixed_tether_diameter = oc.get_bool("fixed_tether_diameter", p.fixed_tether_diameter);
  oc.finish();

  // ---- [guess] ----
  auto gs = root.table("guess");
  auto& G = p.guess;
  if (diameter) G.diam_t = *diameter;  // tether.diameter is also the diam_t guess by default
  G.l_t = gs.get_double("l_t", G.l_t);
  G.elevation = get_deg(gs, "elevation_deg", G.elevation, 0, 90);
  G.cone = get_deg(gs, "cone_deg", G.cone, 0, 90);
  G.l_s = gs.get_double("l_s", G.l_s);
  G.groundspeed = gs.get_double("groundspeed", G.groundspeed);
  G.clockwise = gs.get_bool("clockwise", G.clockwise);
  G.radius = gs.get_double("radius", G.radius);
  G.induction = gs.get_double("induction", G.induction);
  G.diam_t = gs.get_double("diam_t", G.diam_t);
  G.diam_s = gs.get_double("diam_s", G.diam_s);
  gs.finish();

  // ---- [solver] ----
  auto sv = root.table("solver");
  p.max_iter = sv.get_int("max_iter", p.max_iter);
  p.coarse_intervals = sv.get_int("coarse_intervals", p.coarse_intervals);
  if (sv.has("intermediate_intervals")) {
    // Whole numbers of intervals here; their order against coarse_intervals and n_intervals is
    // the problem's rule (OrbitProblem::validate).
    const auto v = sv.get_double_array("intermediate_intervals", 0, 16);
    p.intermediate_intervals.clear();
    for (const double n : v) {
      if (!(n == std::floor(n) && n >= 1 && n <= ocp::kMaxIntervals))
        throw InputError(
            sv.path_of("intermediate_intervals"), fmt::format("[{}]", fmt::join(v, ", ")),
            fmt::format("must be whole numbers of intervals in [1, {}]", ocp::kMaxIntervals));
      p.intermediate_intervals.push_back(static_cast<int>(n));
    }
  }
  p.starts = sv.get_int("starts", p.starts);
  p.start_multipliers = sv.get_bool("start_multipliers", p.start_multipliers);
  p.watch_lost_orbit = sv.get_bool("watch_lost_orbit", p.watch_lost_orbit);
  // "fallback" | "always" | "off"; the booleans of the key's first form read as always / off
  // (docs/solve.md).
  if (const auto b = sv.get_if_bool("dynamics_slacks"))
    p.dynamics_slacks = *b ? study::DynamicsSlacks::always : study::DynamicsSlacks::off;
  else if (sv.has("dynamics_slacks"))
    p.dynamics_slacks = study::dynamics_slacks_from_string(sv.get_string("dynamics_slacks", ""),
                                                           sv.path_of("dynamics_slacks"));
  p.tracking_budget = sv.get_int("tracking_budget", p.tracking_budget);
  if (sv.has("linear_solver"))
    p.ipopt.linear_solver = solver::linear_solver_from_string(sv.get_string("linear_solver", ""),
                                                              sv.path_of("linear_solver"));
  p.ipopt.hsl_library = sv.get_string("hsl_library", p.ipopt.hsl_library);
  sv.finish();
  root.finish();
  return p;  // the problem's rules: study::ValidatedProblem (parse_orbit_scenario)
}

study::OrbitProblem parse_orbit_scenario(const std::string& toml_text, const std::string& source,
                                         const std::filesystem::path& base_dir,
                                         const std::vector<ScenarioOverride>& overrides) {
  return study::ValidatedProblem(read_orbit_scenario(toml_text, source, base_dir, overrides)).get();
}

study::OrbitProblem read_orbit_scenario_file(const std::filesystem::path& path,
                                             const std::vector<ScenarioOverride>& overrides) {
  const std::string text = read_input_file(path, "scenario");
  // No silent default system: a file without [system] (e.g. a farm scenario, or an empty file)
  // is not an orbit scenario.
  if (!detail::parse_toml(text, path.string()).contains("system"))
    throw InputError("system", "(missing)",
                     fmt::format("{} has no [system] table; an orbit scenario names its system "
                                 "(name, architecture, profile)",
                                 path.filename().string()));
  return read_orbit_scenario(text, path.string(), path.parent_path(), overrides);
}

study::OrbitProblem load_orbit_scenario(const std::filesystem::path& path,
                                        const std::vector<ScenarioOverride>& overrides) {
  return study::ValidatedProblem(read_orbit_scenario_file(path, overrides)).get();
}

void SolveSettings::apply(study::OrbitProblem& problem) const {
  if (intervals) problem.ocp.n_intervals = *intervals;
  if (max_iter) problem.max_iter = *max_iter;
}

std::string SolveSettings::option_of(const std::string& field) const {
  if (intervals && field == "ocp.n_intervals") return "intervals";
  if (max_iter && field == "solver.max_iter") return "max_iter";
  return "";
}

study::ValidatedProblem SolveSettings::check(study::OrbitProblem problem) const {
  apply(problem);
  return named([&] { return study::ValidatedProblem(std::move(problem)); });
}

nlohmann::json problem_to_json(const study::OrbitProblem& p) {
  using nlohmann::json;
  const auto& O = p.system.options;
  const auto& B = O.bounds;
  const auto& W = p.system.wind;
  const auto& T = p.system.tether;
  const auto& C = p.ocp;
  const auto& G = p.guess;
  json solver_keys{{"max_iter", p.max_iter},
                   {"coarse_intervals", p.coarse_intervals},
                   {"intermediate_intervals", p.intermediate_intervals},
                   {"dynamics_slacks", std::string(study::to_string(p.dynamics_slacks))},
                   {"tracking_budget", p.tracking_budget},
                   {"start_multipliers", p.start_multipliers},
                   {"watch_lost_orbit", p.watch_lost_orbit},
                   {"linear_solver", std::string(solver::to_string(p.ipopt.linear_solver.value_or(
                                         solver::LinearSolver::mumps)))}};
  if (!p.ipopt.hsl_library.empty()) solver_keys["hsl_library"] = p.ipopt.hsl_library;
  json aircraft{{"name", p.system.aircraft.name},
                {"reference_span_m", p.system.aircraft.b_ref},
                {"span", p.span},
                {"upscaling_exponent", p.upscaling_exponent},
                {"delta_limits", std::string(to_string(p.system.aircraft.delta_limits))}};
  aircraft["reference_mass"] =
      p.reference_mass ? json(*p.reference_mass) : json(p.system.aircraft.m_ref_upscaling);
  aircraft["inertia_exponent"] =
      p.inertia_exponent ? *p.inertia_exponent : p.upscaling_exponent + 2.0;
  json ocp{{"n_intervals", C.n_intervals},
           {"degree", C.degree},
           {"reel_out_fraction", C.reel_out_fraction},
           {"objective", ocp::to_string(C.objective)},
           {"packing_density", C.packing_density},
           {"phase_time_min", C.phase_time_min},
           {"phase_time_max", C.phase_time_max},
           {"fixed_tether_diameter", p.fixed_tether_diameter},
           {"threads", C.threads}};
  ocp["fixed_radius"] = p.fixed_radius ? json(*p.fixed_radius) : json(nullptr);
  ocp["fixed_elevation_deg"] = p.fixed_elevation ? json(*p.fixed_elevation / kDeg) : json(nullptr);
  return json{{"system",
               {{"name", p.name},
                {"architecture", to_string(p.architecture)},
                {"kites", p.tree().num_kites()},
                {"profile", to_string(O.profile)}}},
              {"aircraft", aircraft},
              {"wind",
               {{"model", std::string(to_string(W.model))},
                {"u_ref", W.u_ref},
                {"z_ref", W.z_ref},
                {"exponent", W.exp_ref},
                {"z0", W.z0}}},
              {"tether",
               {{"density", T.rho},
                {"cd", T.cd},
                {"safety_factor", T.stress_safety_factor},
                {"max_stress", T.max_stress},
                {"n_elements", T.n_elements},
                {"diameter", T.diameter},
                {"diameter_min", T.diameter_min},
                {"diameter_max", T.diameter_max}}},
              {"model",
               {{"averaged_induction", O.averaged_induction},
                {"flight_cylinder", O.flight_cylinder},
                {"no_overlap", O.no_overlap},
                {"acceleration_limit", O.acceleration_limit},
                {"airspeed_limits", O.airspeed_limits},
                {"anticollision", O.anticollision},
                {"tether_stress", O.tether_stress},
                {"tether_force_limits", O.tether_force_limits},
                {"ellipse_margin", std::string(to_string(O.ellipse_margin))},
                {"induction_force", std::string(to_string(O.induction_force))},
                {"no_overlap_reel_in", std::string(to_string(O.no_overlap_reel_in))},
                {"tether_energy", std::string(to_string(O.tether_energy))},
                {"kappa", O.kappa},
                {"kappa_r", O.kappa_r},
                {"winch_mass", O.winch_mass},
                {"beta_sign", std::string(to_string(O.beta_sign))}}},
              {"bounds",
               {{"z_min", B.z_min},
                {"l_t_min", B.l_t_min},
                {"l_t_max", B.l_t_max},
                {"dl_t_min", B.dl_t_min},
                {"dl_t_max", B.dl_t_max},
                {"ddl_t_max", B.ddl_t_max},
                {"omega_max_deg", B.omega_max / kDeg},
                {"rotation_max_angle_deg", B.rotation_max_angle / kDeg},
                {"l_s_min", B.l_s_min},
                {"l_s_max", B.l_s_max},
                {"a_min", B.a_min},
                {"a_max", B.a_max},
                {"radius_min", B.radius_min},
                {"elevation_min_deg", B.elevation_min / kDeg},
                {"elevation_max_deg", B.elevation_max / kDeg},
                {"acceleration_max", B.acceleration_max},
                {"airspeed_min", B.airspeed_min},
                {"airspeed_max", B.airspeed_max},
                {"anticollision_factor", B.anticollision_factor},
                {"tether_force_min", B.tether_force_min},
                {"tether_force_max", B.tether_force_max},
                {"rated_power", B.rated_power > 0 ? json(B.rated_power) : json(nullptr)}}},
              {"ocp", ocp},
              {"guess",
               {{"l_t", G.l_t},
                {"elevation_deg", G.elevation / kDeg},
                {"cone_deg", G.cone / kDeg},
                {"l_s", G.l_s},
                {"groundspeed", G.groundspeed},
                {"clockwise", G.clockwise},
                {"radius", G.radius},
                {"induction", G.induction},
                {"diam_t", G.diam_t},
                {"diam_s", G.diam_s}}},
              {"solver", solver_keys}};
}

}  // namespace awefarm::io
