#include "awefarm/drivers/powercurve_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "awefarm/core/error.hpp"
#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/plot/powercurve_figures.hpp"
#include "awefarm/study/power_density.hpp"
#include "run_tables.hpp"

namespace awefarm::drivers {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::string point_id(double u) { return fmt::format("points/u_{:07.3f}", u); }
/// The suffix of the first step of a two-step point (PowercurvePlan::two_step).
constexpr const char* kFirstStep = "_at_neighbour_cylinder";
/// The suffix of a free-cylinder point's predicted step (docs/powercurve.md "Predicted step").
constexpr const char* kPredicted = "_predicted";

double get(const json& o, const char* key) {
  return o.is_object() && o.contains(key) && o[key].is_number() ? o[key].get<double>() : 0.0;
}
/// Largest value of grid.outputs[name] (0 if absent).
double grid_max(const json& sol, const std::string& name, double scale = 1.0) {
  double m = 0;
  const json* g = sol.contains("grid") ? &sol["grid"] : nullptr;
  if (!g || !g->is_object() || !(*g)["outputs"].contains(name)) return 0;
  for (const auto& v : (*g)["outputs"][name]["values"])
    if (v.is_number()) m = std::max(m, v.get<double>() * scale);
  return m;
}

/// The default site of docs/powercurve.md: Weibull k = 2 with a mean of 7 m/s at 100 m.
study::FarmStudyInput default_site() {
  study::FarmStudyInput in;
  in.wind.kind = study::WindResourceKind::kWeibull;
  in.wind.weibull_k = 2.0;
  in.wind.weibull_a = 7.0 / std::tgamma(1.0 + 1.0 / 2.0);  // mean = A Γ(1 + 1/k)
  in.wind.height = 100.0;
  return in;
}

json nullable(double v, bool ok) { return ok ? json(v) : json(nullptr); }

json point_to_json(const study::PowerCurvePoint& p) {
  const bool c = p.converged;
  return {{"wind_speed_m_per_s", p.wind_speed},
          {"region", study::to_string(p.region)},
          {"converged", p.converged},
          {"status", p.status},
          {"average_power_kW", nullable(p.average_power / 1e3, c)},
          {"power_density_MW_per_km2", nullable(p.power_density, c)},
          {"induction_factor", nullable(p.induction, c)},
          {"elevation_deg", nullable(p.elevation_deg, c)},
          {"radius_m", nullable(p.radius, c)},
          {"period_s", nullable(p.period, c)},
          {"max_tether_force_N", nullable(p.max_tension, c)},
          {"max_tether_stress_MPa", nullable(p.max_stress / 1e6, c)},
          {"max_airspeed_m_per_s", nullable(p.max_airspeed, c)},
          {"max_reel_out_power_kW", nullable(p.max_reel_out_power / 1e3, c)},
          {"verified", p.verified ? json(*p.verified) : json(nullptr)},
          {"iterations", p.iterations},
          {"solve_time_s", p.solve_time},
          {"path", p.path},
          {"folder", p.folder},
          {"path_iterations", p.path_iterations},
          {"path_solve_time_s", p.path_solve_time},
          {"warnings", io::warnings_to_json(p.warnings)}};
}

std::string csv_num(const json& v, const char* spec) {
  return v.is_number() ? fmt::format(fmt::runtime(spec), v.get<double>()) : "";
}

json bins_to_json(const study::AnnualEnergy& e) {
  json b = json::array();
  for (const auto& x : e.bins)
    b.push_back({{"from_m_per_s", x.from},
                 {"to_m_per_s", x.to},
                 {"hours_per_year", x.hours},
                 {"energy_MWh_per_year", x.energy / 1e6}});
  return b;
}
}  // namespace

study::PowerCurvePoint powercurve_point_from_solution(const json& sol, double u) {
  study::PowerCurvePoint p;
  p.wind_speed = u;
  if (!sol.is_object()) {
    p.status = "no solution.json";
    return p;
  }
  p.iterations = sol.value("total_iterations", 0);
  p.solve_time = sol.value("solve_time_s", 0.0);
  p.converged = sol.value("succeeded", false) && sol["summary"].is_object();
  p.warnings = io::warnings_from_json(io::solution_warnings(sol));
  if (!p.converged) {
    p.status = io::solution_failure_text(sol, "failed");
    return p;
  }
  const auto& s = sol["summary"];
  p.status = "converged";
  p.average_power = get(s, "average_power_W");
  p.power_density = get(s, "power_density_W_per_m2");
  p.induction = get(s, "induction_factor");
  p.elevation_deg = get(s, "elevation_deg");
  p.radius = get(s, "radius_m");
  p.period = get(s, "period_s");
  p.max_tension = get(s, "max_tension_N");
  p.max_airspeed = get(s, "max_airspeed_m_per_s");
  // Peak stress over the segments: the main tether (tension10, diam_t) and the kite tethers of
  // an M-AWES (tension21, tension31, diam_s).
  const double dt = get(s, "diam_t_m"), ds = get(s, "diam_s_m");
  const auto area = [](double d) { return std::numbers::pi * d * d / 4; };
  if (dt > 0) p.max_stress = grid_max(sol, "tension10", 1 / area(dt));
  if (ds > 0)
    for (const char* n : {"tension21", "tension31"})
      p.max_stress = std::max(p.max_stress, grid_max(sol, n, 1 / area(ds)));
  p.max_reel_out_power = grid_max(sol, "power");
  const json checks = sol.value("checks", json::object());
  if (checks.is_object() && checks.contains("verified") && checks["verified"].is_boolean())
    p.verified = checks["verified"].get<bool>();
  return p;
}

std::vector<std::pair<std::string, double>> PowercurvePlan::point_keys(std::size_t i) const {
  std::vector<std::pair<std::string, double>> keys{{"wind.u_ref", speeds.at(i)}};
  if (fixed_mode) {
    keys.emplace_back("ocp.fixed_radius", *radius);
    if (elevation_deg) keys.emplace_back("ocp.fixed_elevation_deg", *elevation_deg);
  }
  return keys;
}

std::vector<std::pair<std::string, double>> PowercurvePlan::start_keys(std::size_t i,
                                                                       double radius_m,
                                                                       double elevation) const {
  auto keys = point_keys(i);
  keys.emplace_back("ocp.fixed_radius", radius_m);
  keys.emplace_back("ocp.fixed_elevation_deg", elevation);
  return keys;
}

PredictedCheck check_predicted(const study::PowerCurvePoint& p, double predicted_pd,
                               double neighbour_radius) {
  if (!p.converged) return {false, p.status};
  if (!(p.average_power > 0)) return {false, "no power (P <= 0)"};
  if (p.verified && !*p.verified) return {false, "the IDAS verification failed"};
  if (predicted_pd > 0 && p.power_density < kPredictedMinPdShare * predicted_pd)
    return {false, fmt::format("PD {:.6g} W/m2 below {:g} x the predicted {:.6g}", p.power_density,
                               kPredictedMinPdShare, predicted_pd)};
  if (p.radius > kPredictedMaxRadiusRatio * neighbour_radius)
    return {false, fmt::format("R {:.4g} m above {:g} x the neighbour's {:.4g} m", p.radius,
                               kPredictedMaxRadiusRatio, neighbour_radius)};
  return {true, ""};
}

study::NlpPoint predicted_start(const study::NlpPoint& near, double u_near,
                                const study::NlpPoint& far, double u_far, double u) {
  if (near.architecture != far.architecture || near.n_intervals != far.n_intervals ||
      near.degree != far.degree)
    throw InputError("predictor", fmt::format("{} and {}", near.architecture, far.architecture),
                     "needs two points of one problem structure");
  study::NlpPoint p;
  p.w_si = study::secant_extrapolate(near.w_si, u_near, far.w_si, u_far, u);
  p.scales = near.scales;
  p.z_l.assign(p.w_si.size(), 0.0);
  p.z_u.assign(p.w_si.size(), 0.0);
  p.architecture = near.architecture;
  p.n_intervals = near.n_intervals;
  p.degree = near.degree;
  p.hints = near.hints;
  return p;
}

PowercurvePlan plan_powercurve(study::OrbitProblem& problem, const std::string& wind_speeds,
                               const PowercurveCylinder& c, const std::string& site_text,
                               const std::string& site_source) {
  PowercurvePlan plan;
  plan.name = problem.name;
  plan.wind_speeds = wind_speeds;
  plan.speeds = study::parse_wind_speeds(wind_speeds);
  {
    // Every speed a valid wind.u_ref with its own folder, before anything is solved.
    std::map<std::string, double> named;
    for (const double u : plan.speeds) {
      const auto [it, fresh] = named.emplace(point_id(u), u);
      if (!fresh)
        throw InputError(
            "wind_speeds", wind_speeds,
            fmt::format("gives speeds closer than the folder names' 0.001 m/s ({:.17g} "
                        "and {:.17g} m/s would share {})",
                        it->second, u, it->first));
      auto p = problem;
      p.system.wind.u_ref = u;
      try {
        p.validate();
      } catch (const InputError& e) {
        throw InputError(
            "wind_speeds", wind_speeds,
            fmt::format("gives u_ref = {:g} m/s: {} = {}: {}", u, e.field(), e.value(), e.rule()));
      }
    }
  }
  if (!c.radius.empty() && c.radius != "free")
    throw InputError("radius", c.radius, "must be \"free\" (or give --fixed-radius R)");
  const bool free_mode = c.radius == "free";
  if (free_mode && (c.fixed_radius || c.design || c.elevation_deg))
    throw InputError("radius", "free",
                     "excludes --fixed-radius, --design and --elevation (the cylinder is "
                     "optimised at each speed)");

  // The design point: R and θe.
  std::optional<double> radius = problem.fixed_radius, elevation;
  if (problem.fixed_elevation) elevation = *problem.fixed_elevation * 180 / std::numbers::pi;
  if (c.design) {
    const json& d = *c.design;
    const bool ok = d.is_object() && d.value("schema", "") == "awefarm.solution/1" &&
                    d.value("succeeded", false) && d["summary"].is_object() &&
                    d["summary"]["radius_m"].is_number() &&
                    d["summary"]["elevation_deg"].is_number();
    if (!ok)
      throw InputError("design", c.design_name,
                       "must be a converged solution.json of awefarm solve with a flight "
                       "cylinder (summary.radius_m and summary.elevation_deg)");
    radius = d["summary"]["radius_m"].get<double>();
    elevation = d["summary"]["elevation_deg"].get<double>();
  }
  if (c.fixed_radius) radius = *c.fixed_radius;
  if (c.elevation_deg) elevation = *c.elevation_deg;
  plan.fixed_mode = !free_mode && radius.has_value();
  if (!problem.system.options.flight_cylinder) {
    if (c.fixed_radius)
      throw InputError("fixed_radius", fmt::format("{:g}", *c.fixed_radius),
                       "needs the flight cylinder (model.flight_cylinder = true in the scenario)");
    throw InputError("model.flight_cylinder", "false",
                     "must be true for a power curve (R, θe and PD belong to the cylinder)");
  }
  if (free_mode && problem.fixed_radius)
    throw InputError("ocp.fixed_radius", fmt::format("{:g}", *problem.fixed_radius),
                     "must be unset for --radius free (the cylinder is optimised at each speed)");
  if (!plan.fixed_mode && c.elevation_deg)
    throw InputError("elevation", fmt::format("{:g}", *c.elevation_deg),
                     "needs a fixed cylinder (--fixed-radius R or --design)");
  if (plan.fixed_mode) {
    problem.fixed_radius = *radius;
    if (elevation) {
      require(std::isfinite(*elevation) && *elevation > 0 && *elevation < 90, "elevation",
              *elevation, "must be in (0, 90) [deg]");
      problem.fixed_elevation = *elevation * std::numbers::pi / 180;
    }
    plan.radius = radius;
    plan.elevation_deg = elevation;
  }
  problem.validate();  // R, θe within their bounds
  plan.design = study::design_index(plan.speeds, problem.system.wind.u_ref);
  plan.rated_power = problem.system.options.bounds.rated_power;

  // The site: its resource carried from its height to the scenario's z_ref.
  plan.site = site_text.empty() ? default_site() : io::parse_farm_scenario(site_text, site_source);
  plan.site.validate();
  if (plan.site.wind.kind == study::WindResourceKind::kCubicMean)
    throw InputError("site.wind.kind", "\"cubic_mean\"",
                     "must be \"weibull\" or \"table\" for a power curve (a cubic-mean speed has "
                     "no distribution)");
  plan.z_ref = problem.system.wind.z_ref;
  plan.resource_height = plan.site.wind.height > 0 ? plan.site.wind.height : plan.z_ref;
  plan.shear = study::shear_factor(problem.system.wind, plan.resource_height, plan.z_ref);
  plan.resource = study::scaled_resource(plan.site.wind, plan.shear);
  plan.resource.height = plan.z_ref;
  return plan;
}

json powercurve_document(const PowercurvePlan& plan,
                         std::vector<std::optional<study::PowerCurvePoint>> solved,
                         const std::string& scenario, const std::vector<std::string>& overrides) {
  const auto& speeds = plan.speeds;
  const std::size_t d0 = plan.design;
  AWEFARM_DEMAND(solved.size() == speeds.size() && solved[d0].has_value());
  std::vector<study::PowerCurvePoint> points;
  std::vector<bool> attempted;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    if (solved[i]) {
      points.push_back(*solved[i]);
      attempted.push_back(true);
    } else {
      study::PowerCurvePoint p;
      p.wind_speed = speeds[i];
      p.status = "not solved: the curve had ended on this side";
      points.push_back(p);
      attempted.push_back(false);
    }
  }
  study::classify_points(points, attempted, speeds[d0], plan.rated_power);
  const auto curve = study::curve_of(points, speeds[d0]);
  const auto pd_curve = study::curve_of(points, speeds[d0], true);
  const auto unit = study::annual_energy(curve, plan.resource);
  const auto per_m2 = study::annual_energy(pd_curve, plan.resource);  // [Wh/m² = MWh/km²]
  const double packing = plan.site.layout.packing_density;
  const double design_radius = points[d0].radius;
  const int units = study::units_per_km2(design_radius, packing);
  // Fixed cylinder: the built farm, N units per km². Free: every speed has its own optimal
  // cylinder, so the per-km² figure is the PD-weighted envelope, not one farm.
  const double energy_km2_MWh = plan.fixed_mode ? units * unit.energy / 1e6 : per_m2.energy;
  const double rated_pd = pd_curve.rated();  // [MW/km²]

  // Coverage: the hours outside the curve count zero (docs/powercurve.md "Coverage").
  bool no_orbit_below = false, no_orbit_above = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto r = points[i].region;
    if (!attempted[i] || curve.empty() || r == study::CurveRegion::kOperating ||
        r == study::CurveRegion::kRated)
      continue;
    no_orbit_below = no_orbit_below || points[i].wind_speed < curve.speeds().front();
    no_orbit_above = no_orbit_above || points[i].wind_speed > curve.speeds().back();
  }
  const auto cov = study::curve_coverage(curve, plan.resource, no_orbit_below, no_orbit_above);
  const json coverage{
      {"u_min", curve.empty() ? json(nullptr) : json(cov.u_min)},
      {"u_max", curve.empty() ? json(nullptr) : json(cov.u_max)},
      {"share_hours_below", cov.share_hours_below},
      {"share_hours_above", cov.share_hours_above},
      {"share_hours_covered", cov.share_hours_covered},
      {"quantiles_covered", {cov.quantile_min, cov.quantile_max}},
      {"annual_energy_is_lower_bound", cov.annual_energy_is_lower_bound},
      {"description",
       "the curve's wind-speed range at the reference height and the resource's hours below, "
       "inside and above it; hours outside the curve count zero, so the annual energy is a lower "
       "bound when power might be possible there (no solved speed beyond the curve's end found "
       "no orbit)"}};
  const study::GenericTurbine turbine;
  const auto turbine_norm = study::annual_energy(turbine.curve(1.0), plan.resource);
  const auto conv = study::conventional_farm_bound(plan.site.air_density, turbine.rated_speed,
                                                   plan.site.conventional_spacing, packing);
  json conventional{
      {"turbine",
       {{"definition",
         "p(v) = 0 below cut-in, (v^3 - v_ci^3)/(v_r^3 - v_ci^3) to rated, 1 to cut-out, 0 "
         "beyond (docs/powercurve.md)"},
        {"cut_in_m_per_s", turbine.cut_in},
        {"rated_speed_m_per_s", turbine.rated_speed},
        {"cut_out_m_per_s", turbine.cut_out}}},
      {"capacity_factor", turbine_norm.capacity_factor},
      {"sec2_farm",
       {{"description",
         "rotors at Betz' limit at rated speed, ground circles of spacing rotor diameters, "
         "packed with rho_circle (paper Sec. II)"},
        {"spacing_rotor_diameters", plan.site.conventional_spacing},
        {"rated_power_density_MW_per_km2", conv.pd_max},
        {"annual_energy_MWh_per_km2",
         conv.pd_max * turbine_norm.mean_power * study::kHoursPerYear}}},
      {"same_rated_power_density",
       {{"rated_power_density_MW_per_km2", rated_pd},
        {"annual_energy_MWh_per_km2", rated_pd * turbine_norm.mean_power * study::kHoursPerYear}}}};

  json jpoints = json::array();
  for (const auto& p : points) jpoints.push_back(point_to_json(p));
  int converged = 0;
  for (const auto& p : points) converged += p.converged ? 1 : 0;
  const bool fixed = plan.fixed_mode;
  return json{
      {"schema", "awefarm.powercurve/1"},
      {"source",
       "awefarm powercurve: the orbit re-optimised at each wind speed (docs/powercurve.md)"},
      {"scenario", scenario},
      {"name", plan.name},
      {"mode", fixed ? "fixed" : "free"},
      {"fixed_radius_m", fixed ? json(*plan.radius) : json(nullptr)},
      {"fixed_elevation_deg",
       fixed && plan.elevation_deg ? json(*plan.elevation_deg) : json(nullptr)},
      {"design_speed_m_per_s", speeds[d0]},
      {"rated_power_W", plan.rated_power > 0 ? json(plan.rated_power) : json(nullptr)},
      {"wind_speeds", plan.wind_speeds},
      {"overrides", overrides},
      {"converged_points", converged},
      {"curve",
       {{"description",
         "P linear between the operating points around the design point, zero outside them "
         "(never extrapolated)"},
        {"first_speed_m_per_s", curve.empty() ? json(nullptr) : json(curve.speeds().front())},
        {"last_speed_m_per_s", curve.empty() ? json(nullptr) : json(curve.speeds().back())}}},
      {"points", jpoints},
      {"coverage", coverage},
      {"site",
       {{"resource", plan.site.wind.describe()},
        {"resource_height_m", plan.resource_height},
        {"reference_height_m", plan.z_ref},
        {"shear_factor", plan.shear},
        {"resource_at_reference_height", plan.resource.describe()},
        {"mean_cube_at_reference_height_m3_per_s3", plan.resource.mean_cube()},
        {"air_density_kg_per_m3", plan.site.air_density},
        {"packing_density", packing}}},
      {"annual",
       {{"energy_per_unit_MWh", unit.energy / 1e6},
        {"mean_power_per_unit_kW", unit.mean_power / 1e3},
        {"rated_power_per_unit_kW", unit.rated / 1e3},
        {"capacity_factor", unit.capacity_factor},
        {"farm_radius_m", design_radius},
        {"units_per_km2", units},
        {"energy_per_km2_MWh", energy_km2_MWh},
        {"energy_per_km2_from_PD_MWh", per_m2.energy},
        {"energy_per_km2_note",
         fixed ? "units_per_km2 (sizing rule of paper eq. (1) for 1 km^2, d = 2R) x the "
                 "unit's annual energy"
               : "free cylinder: each speed has its own optimal R, so this is the "
                 "PD-weighted envelope (integral of PD f dv), not one built farm"},
        {"rated_power_density_MW_per_km2", rated_pd},
        {"bins", bins_to_json(unit)}}},
      {"conventional", conventional}};
}

std::vector<fs::path> write_powercurve_files(const json& doc, const fs::path& out, bool figures) {
  io::OutputDir files(out);
  io::write_text(files.stage("powercurve.json"), doc.dump(1) + "\n");
  io::write_text(files.stage("powercurve.csv"), powercurve_csv(doc));
  if (figures) {
    for (const auto& f : plot::powercurve_figure(doc).save(files.staging() / "powercurve"))
      files.add(f);
    for (const auto& f : plot::resource_figure(doc).save(files.staging() / "resource"))
      files.add(f);
  }
  return files.commit();
}

int run_powercurve(const PowercurveRequest& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  // ---- everything is checked before anything is written ----
  const auto overrides = io::parse_overrides(o.overrides);
  for (const auto& ov : overrides)
    if (ov.key == "wind.u_ref" || ov.key == "ocp.fixed_radius" ||
        ov.key == "ocp.fixed_elevation_deg")
      throw InputError("set", ov.text(),
                       "is set by powercurve at each point (use --wind-speeds, --fixed-radius, "
                       "--elevation or --design)");
  // The scenario with the options; checked once, with the cylinder of the plan (plan_powercurve).
  auto problem = io::read_orbit_scenario_file(o.scenario, overrides);
  const io::SolveSettings settings{o.intervals, o.max_iter};
  settings.apply(problem);
  require(o.jobs >= 0, "jobs", o.jobs, "must be >= 0 (0: number of cores)");
  if (o.predictor != "secant" && o.predictor != "off")
    throw InputError("predictor", o.predictor, "must be \"secant\" or \"off\"");
  require(o.predicted_max_iter >= 1, "predicted_max_iter", o.predicted_max_iter, "must be >= 1");
  if (o.out.empty()) throw InputError("out", "\"\"", "must name a folder");
  PowercurveCylinder cylinder{o.radius, o.fixed_radius, o.elevation_deg, std::nullopt,
                              o.design.string()};
  if (!o.design.empty()) cylinder.design = io::read_json(o.design);
  const std::string site_text = o.site.empty() ? std::string() : io::read_text(o.site);
  PowercurvePlan plan = settings.named([&] {
    return plan_powercurve(problem, o.wind_speeds, cylinder, site_text, o.site.string());
  });
  const auto& speeds = plan.speeds;
  const std::size_t d0 = plan.design;

  const fs::path out(o.out);
  const json manifest{
      {"schema", "awefarm.powercurve_sweep/1"},
      {"scenario", fs::absolute(o.scenario).string()},
      {"scenario_text", io::read_text(o.scenario)},
      {"intervals", o.intervals ? json(*o.intervals) : json(nullptr)},
      {"max_iter", o.max_iter ? json(*o.max_iter) : json(nullptr)},
      {"overrides", o.overrides},
      {"wind_speeds", o.wind_speeds},
      {"mode", plan.fixed_mode ? "fixed" : "free"},
      {"radius_m", plan.fixed_mode ? json(*plan.radius) : json(nullptr)},
      {"elevation_deg",
       plan.fixed_mode && plan.elevation_deg ? json(*plan.elevation_deg) : json(nullptr)},
      {"site_text", site_text},
      {"predictor", o.predictor},
      {"predicted_max_iter", o.predicted_max_iter}};
  // Resume only with the same settings: every key of the manifest (runs::check_manifest).
  runs::DriverManifest sweep{"powercurve_sweep.json",
                             "power curve",
                             manifest,
                             {},
                             "another scenario, --wind-speeds, cylinder, --site, --intervals, "
                             "--max-iter or --set"};
  for (const auto& [k, v] : manifest.items()) sweep.compared.push_back(k);
  runs::check_manifest(out, sweep, o.resume);

  runs::EngineOptions eo = detail::engine_options(o, "powercurve");
  std::map<std::string, double> speed_of;
  eo.describe = [&speed_of](const runs::RunRecord& r) {
    if (!r.solution.is_object()) return std::string(to_string(r.outcome)) + ": " + r.detail;
    const auto p = powercurve_point_from_solution(r.solution, speed_of.at(r.spec.id));
    if (!p.converged) return std::string(to_string(r.outcome)) + ": " + p.status;
    return fmt::format(
        "converged: u_ref {:.2f} m/s, P {:.2f} kW, PD {:.3f} MW/km², theta_e {:.1f} deg, R "
        "{:.2f} m, a {:.3f}, peak reel-out power {:.1f} kW",
        p.wind_speed, p.average_power / 1e3, p.power_density, p.elevation_deg, p.radius,
        p.induction, p.max_reel_out_power / 1e3);
  };
  runs::RunEngine engine(out, eo);
  fs::create_directories(out / "points");
  runs::write_manifest(out, sweep);

  // ---- the design point, then each side outward (study::CurveSchedule) ----
  study::CurveSchedule schedule(speeds.size(), d0);
  std::vector<std::optional<study::PowerCurvePoint>> done(speeds.size());
  std::map<std::string, std::size_t> index_of;
  std::set<std::string> first_steps;  // ids of the first steps of two-step points
  std::set<std::string> predicted;    // ids of predicted steps
  // Per point: the run whose solution is the point (its folder), the steps taken, their
  // iterations and solve time, and for a predicted step its neighbour, predicted PD and the
  // neighbour's R (check_predicted).
  std::vector<std::string> point_run(speeds.size()), path(speeds.size());
  std::vector<int> path_iterations(speeds.size(), 0);
  std::vector<double> path_time(speeds.size(), 0.0);
  std::vector<std::size_t> neighbour(speeds.size(), 0);
  std::vector<double> predicted_pd(speeds.size(), 0.0);
  const bool use_predictor = !plan.fixed_mode && o.predictor == "secant";
  const int predicted_max_iter = std::min(problem.max_iter, o.predicted_max_iter);
  auto add_run = [&](std::size_t i, const std::string& id,
                     const std::vector<std::pair<std::string, double>>& keys,
                     const std::string& warm_start, bool primal_start = false,
                     const fs::path& start_file = {}, bool intermediate = false) {
    runs::RunSpec s;
    s.id = id;
    s.scenario_file = fs::absolute(o.scenario);
    s.overrides = o.overrides;
    for (const auto& [key, value] : keys)
      s.overrides.push_back(fmt::format("{}={:.17g}", key, value));
    if (primal_start) s.overrides.push_back("solver.start_multipliers=false");
    if (o.intervals) s.args.insert(s.args.end(), {"--intervals", std::to_string(*o.intervals)});
    if (!start_file.empty()) {
      // The predicted step: watched for the degenerate orbit, with an iteration cap.
      s.overrides.push_back("solver.watch_lost_orbit=true");
      s.args.insert(s.args.end(), {"--max-iter", std::to_string(predicted_max_iter)});
    } else if (o.max_iter) {
      s.args.insert(s.args.end(), {"--max-iter", std::to_string(*o.max_iter)});
    }
    // The first step of two only starts the second (its nlp_point.json): no IDAS verification,
    // no figures.
    if (intermediate) s.args.insert(s.args.end(), {"--no-verify", "--no-figures"});
    s.tag = {{"wind_speed_m_per_s", speeds[i]}};
    s.warm_start = warm_start;
    s.start_file = start_file;
    speed_of[s.id] = speeds[i];
    index_of[s.id] = i;
    engine.add(std::move(s));
  };
  // The first step of a two-step point i from its neighbour j: the new speed on j's cylinder.
  auto add_first_step = [&](std::size_t i, std::size_t j) {
    const auto& from = *done[j];
    const std::string id = point_id(speeds[i]) + kFirstStep;
    first_steps.insert(id);
    add_run(i, id, plan.start_keys(i, from.radius, from.elevation_deg), point_run[j], false, {},
            true);
  };
  // The predicted step of point i: the secant through its side's last two operating points j
  // (the neighbour) and k, then R free from that point alone, watched for the degenerate orbit.
  auto add_predicted = [&](std::size_t i, std::size_t j, std::size_t k) {
    const auto near = io::load_nlp_point(out / point_run[j] / "nlp_point.json");
    const auto far = io::load_nlp_point(out / point_run[k] / "nlp_point.json");
    const auto start = predicted_start(near, speeds[j], far, speeds[k], speeds[i]);
    const std::string id = point_id(speeds[i]) + kPredicted;
    const fs::path file = out / (id + "_start.json");
    io::write_text(file, io::nlp_point_to_json(start, problem).dump() + "\n");
    predicted.insert(id);
    neighbour[i] = j;
    predicted_pd[i] = study::secant_extrapolate({done[j]->power_density}, speeds[j],
                                                {done[k]->power_density}, speeds[k], speeds[i])
                          .front();
    add_run(i, id, plan.point_keys(i), "", true, file);
  };
  auto add_ready = [&] {
    for (const auto& t : schedule.take_ready()) {
      const std::string id = point_id(speeds[t.index]);
      if (plan.two_step(t.warm_start)) {
        if (use_predictor && t.secant_from) {
          add_predicted(t.index, *t.warm_start, *t.secant_from);
        } else {
          path[t.index] = "two steps";
          add_first_step(t.index, *t.warm_start);
        }
      } else {
        path[t.index] = t.warm_start ? "warm start" : "cold";
        add_run(t.index, id, plan.point_keys(t.index),
                t.warm_start ? point_run[*t.warm_start] : std::string());
      }
    }
  };
  add_ready();
  std::string design_problem;
  engine.run([&](const runs::RunRecord& rec) {
    // add() may reallocate the engine's records: copy what is needed from `rec` first.
    const std::string id = rec.spec.id;
    const std::size_t i = index_of.at(id);
    if (rec.outcome == runs::RunOutcome::kSkipped) return;
    study::PowerCurvePoint p;
    if (rec.solution.is_object()) {
      p = powercurve_point_from_solution(rec.solution, speeds[i]);
    } else {
      p.wind_speed = speeds[i];
      p.status = fmt::format("{}: {}", to_string(rec.outcome), rec.detail);
    }
    path_iterations[i] += p.iterations;
    path_time[i] += p.solve_time;
    const bool operating = p.converged && p.average_power > 0;
    if (predicted.contains(id)) {
      const auto check = check_predicted(p, predicted_pd[i], done[neighbour[i]]->radius);
      if (!check.accepted) {
        // The fallback: today's two steps from the same neighbour.
        path[i] = "predicted step rejected (" + check.reason + "), then two steps";
        add_first_step(i, neighbour[i]);
        return;
      }
      path[i] = "predicted";
    }
    if (first_steps.contains(id) && operating) {  // the second step: the cylinder freed
      // From the first step's primal point alone: with its multipliers (of the problem with R
      // fixed) case B's free step crept, 445 iterations at 10 m/s, 905 at 12 m/s and 390 at
      // 16 m/s on the paper grid, against 103, 69 and 33 to the same optima (docs/powercurve.md).
      add_run(i, point_id(speeds[i]), plan.point_keys(i), id, true);
      return;
    }
    point_run[i] = id;
    p.path = path[i];
    p.folder = id;
    p.path_iterations = path_iterations[i];
    p.path_solve_time = path_time[i];
    if (i == d0 && !operating) design_problem = p.status;
    // Fixed mode without a given θe: the other points fly at the design point's θe.
    if (i == d0 && operating && plan.fixed_mode && !plan.elevation_deg)
      plan.elevation_deg = p.elevation_deg;
    done[i] = std::move(p);
    schedule.finished(i, operating);
    add_ready();
  });
  if (engine.interrupted()) return runs::interrupted_exit_code(engine.interrupted());
  if (!schedule.design_operating()) {
    fmt::print(stderr, "awefarm: the design point at u_ref = {:g} m/s failed ({}); see {}\n",
               speeds[d0], design_problem, (out / point_id(speeds[d0]) / "solve.log").string());
    return 3;
  }

  // ---- the curve, the annual figures ----
  const json doc = powercurve_document(plan, done, fs::absolute(o.scenario).string(), o.overrides);
  write_powercurve_files(doc, out);

  const auto& an = doc["annual"];
  const auto& conv = doc["conventional"]["sec2_farm"];
  fmt::print("awefarm powercurve: '{}', {} cylinder{}, design point u_ref = {:g} m/s\n", plan.name,
             plan.fixed_mode ? "fixed" : "free",
             plan.fixed_mode ? fmt::format(" (R = {:.2f} m, theta_e = {:.1f} deg)", *plan.radius,
                                           plan.elevation_deg.value_or(0))
                             : "",
             speeds[d0]);
  fmt::print("  {:>7} {:>9} {:>9} {:>7} {:>7} {:>7} {:>9} {:>9}  {}\n", "u [m/s]", "P [kW]", "PD",
             "a", "th_e", "R [m]", "F_t [kN]", "sigma MPa", "region");
  for (const auto& p : doc["points"])
    if (p["converged"].get<bool>())
      fmt::print("  {:>7.2f} {:>9.2f} {:>9.3f} {:>7.3f} {:>7.1f} {:>7.2f} {:>9.2f} {:>9.1f}  {}\n",
                 p["wind_speed_m_per_s"].get<double>(), p["average_power_kW"].get<double>(),
                 p["power_density_MW_per_km2"].get<double>(), p["induction_factor"].get<double>(),
                 p["elevation_deg"].get<double>(), p["radius_m"].get<double>(),
                 p["max_tether_force_N"].get<double>() / 1e3,
                 p["max_tether_stress_MPa"].get<double>(), p["region"].get<std::string>());
    else
      fmt::print("  {:>7.2f} {:>9} {:>9} {:>7} {:>7} {:>7} {:>9} {:>9}  {} ({})\n",
                 p["wind_speed_m_per_s"].get<double>(), "-", "-", "-", "-", "-", "-", "-",
                 p["region"].get<std::string>(), p["status"].get<std::string>());
  fmt::print(
      "  site {} -> {}; unit: {:.1f} MWh/yr, capacity factor {:.3f}; farm: {} units/km², "
      "{:.0f} MWh/km²/yr; conventional (Sec. II, rated {:.2f} MW/km²): {:.0f} MWh/km²/yr\n",
      plan.site.wind.describe(), plan.resource.describe(), an["energy_per_unit_MWh"].get<double>(),
      an["capacity_factor"].get<double>(), an["units_per_km2"].get<int>(),
      an["energy_per_km2_MWh"].get<double>(), conv["rated_power_density_MW_per_km2"].get<double>(),
      conv["annual_energy_MWh_per_km2"].get<double>());
  fmt::print("  {}\n", plot::coverage_sentence(doc["coverage"]));
  fmt::print(
      "  files: {}/powercurve.json, powercurve.csv, powercurve.*, resource.*, points/ ({:.0f} s)\n",
      out.string(), elapsed());
  return 0;
}

std::string powercurve_csv(const json& doc) {
  const json& points = doc.at("points");
  std::string s =
      "wind_speed_m_per_s,region,status,P_kW,PD_MW_per_km2,a,theta_e_deg,R_m,period_s,"
      "max_tether_force_N,max_tether_stress_MPa,max_airspeed_m_per_s,max_reel_out_power_kW,"
      "verified,iterations,solve_time_s,warnings,annual_energy_is_lower_bound,"
      "share_hours_outside_curve\n";
  const json cov = doc.value("coverage", json::object());
  const std::string lower_bound =
      cov.value("annual_energy_is_lower_bound", false) ? "true" : "false";
  const std::string outside =
      cov.contains("share_hours_covered") && cov["share_hours_covered"].is_number()
          ? fmt::format("{:.6g}", 1 - cov["share_hours_covered"].get<double>())
          : "";
  for (const auto& p : points) {
    std::string status = p["status"].get<std::string>();
    std::replace(status.begin(), status.end(), ',', ';');
    s += fmt::format(
        "{:g},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.2f},{},{},{}\n",
        p["wind_speed_m_per_s"].get<double>(), p["region"].get<std::string>(), status,
        csv_num(p["average_power_kW"], "{:.6g}"), csv_num(p["power_density_MW_per_km2"], "{:.6g}"),
        csv_num(p["induction_factor"], "{:.6g}"), csv_num(p["elevation_deg"], "{:.6g}"),
        csv_num(p["radius_m"], "{:.6g}"), csv_num(p["period_s"], "{:.6g}"),
        csv_num(p["max_tether_force_N"], "{:.6g}"), csv_num(p["max_tether_stress_MPa"], "{:.6g}"),
        csv_num(p["max_airspeed_m_per_s"], "{:.6g}"), csv_num(p["max_reel_out_power_kW"], "{:.6g}"),
        p["verified"].is_boolean() ? (p["verified"].get<bool>() ? "true" : "false") : "",
        p["iterations"].get<int>(), p["solve_time_s"].get<double>(),
        p.contains("warnings") && p["warnings"].is_array() ? p["warnings"].size() : 0, lower_bound,
        outside);
  }
  return s;
}

}  // namespace awefarm::drivers
