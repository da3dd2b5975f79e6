#include "awefarm/drivers/pareto_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/plot/pareto_figure.hpp"
#include "awefarm/runs/engine.hpp"
#include "awefarm/study/pareto.hpp"
#include "run_tables.hpp"

namespace awefarm::drivers {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
std::string point_name(double r) { return fmt::format("R_{:09.4f}", r); }
}  // namespace

double front_end_radius(const study::ParetoPoint& seed,
                        const std::map<double, study::ParetoPoint>& points) {
  double prev_p = seed.average_power;
  for (const auto& [r, p] : points) {
    if (!p.converged) continue;
    if (p.cylinder_inactive() || p.average_power < prev_p * kFrontEndPowerGain) return r;
    prev_p = p.average_power;
  }
  return std::numeric_limits<double>::infinity();
}

ParetoSummary summarise_pareto(const study::ParetoPoint& seed,
                               const std::map<double, study::ParetoPoint>& points,
                               const std::vector<double>& radii) {
  ParetoSummary sum;
  sum.points.push_back(seed);
  for (const auto& [r, p] : points) sum.points.push_back(p);
  sum.all_converged = true;
  for (const auto& p : sum.points) sum.all_converged = sum.all_converged && p.converged;
  sum.trends = study::check_front_trends(sum.points);
  sum.front_ends_at = front_end_radius(seed, points);
  for (double r : radii)
    if (!points.contains(r)) sum.skipped.push_back(r);
  double p_max = seed.average_power, pd_min = seed.power_density;
  for (const auto& p : sum.points)
    if (p.converged) {
      p_max = std::max(p_max, p.average_power);
      pd_min = std::min(pd_min, p.power_density);
    }
  sum.power_gain = p_max / seed.average_power;
  sum.power_density_loss = seed.power_density / pd_min;
  return sum;
}

int run_pareto(const ParetoRequest& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  // ---- everything is checked before anything is solved ----
  const auto overrides = io::parse_overrides(o.overrides);
  const study::ValidatedProblem checked = io::SolveSettings{o.intervals, o.max_iter}.check(
      io::read_orbit_scenario_file(o.scenario, overrides));  // the scenario with the options, once
  const study::OrbitProblem& problem = checked.get();
  if (!problem.system.options.flight_cylinder)
    throw InputError("model.flight_cylinder", "false",
                     "must be true for a Pareto sweep (the sweep fixes the cylinder radius R)");
  if (problem.fixed_radius)
    throw InputError(
        "ocp.fixed_radius", fmt::format("{}", *problem.fixed_radius),
        "must be unset for a Pareto sweep (the sweep starts from the PD optimum, R free)");
  if (problem.ocp.objective != ocp::ObjectiveKind::power_density)
    throw InputError("ocp.objective", ocp::to_string(problem.ocp.objective),
                     "must be \"power_density\" for a Pareto sweep");
  const auto spec = study::parse_radii(o.radii);
  if (spec.kind == study::RadiiSpec::Kind::kList) {
    // Every listed radius, whatever R* turns out to be: a valid fixed R with its own folder.
    std::map<std::string, double> named;
    for (const double r : study::sweep_radii(spec, 0.0)) {
      const auto [it, fresh] = named.emplace(point_name(r), r);
      if (!fresh)
        throw InputError(
            "radii", o.radii,
            fmt::format("gives radii closer than the folder names' 1e-4 m ({:.17g} and "
                        "{:.17g} m would share points/{})",
                        it->second, r, it->first));
      auto p = problem;
      p.fixed_radius = r;
      try {
        p.validate();
      } catch (const InputError& e) {
        throw InputError(
            "radii", o.radii,
            fmt::format("gives R = {:g} m: {} = {}: {}", r, e.field(), e.value(), e.rule()));
      }
    }
  }
  require(o.jobs >= 0, "jobs", o.jobs, "must be >= 0 (0: number of cores)");
  if (o.out.empty()) throw InputError("out", "\"\"", "must name a folder");

  const fs::path out(o.out);
  const json manifest{{"schema", "awefarm.pareto_sweep/1"},
                      {"scenario", fs::absolute(o.scenario).string()},
                      {"scenario_text", io::read_text(o.scenario)},
                      {"intervals", o.intervals ? json(*o.intervals) : json(nullptr)},
                      {"max_iter", o.max_iter ? json(*o.max_iter) : json(nullptr)},
                      {"overrides", o.overrides},
                      {"radii", o.radii}};
  const runs::DriverManifest sweep{"sweep.json",
                                   "sweep",
                                   manifest,
                                   {"scenario_text", "intervals", "max_iter", "overrides", "radii"},
                                   "another scenario, --intervals, --max-iter, --set or --radii"};
  runs::check_manifest(out, sweep, o.resume);

  runs::EngineOptions eo = detail::engine_options(o, "pareto");
  eo.describe = [](const runs::RunRecord& r) {
    if (!r.solution.is_object()) return std::string(to_string(r.outcome)) + ": " + r.detail;
    const auto p = io::pareto_point_from_solution(r.solution, r.spec.id == "seed");
    if (!p.converged) return std::string(to_string(r.outcome)) + ": " + p.status;
    return fmt::format(
        "converged: R {:.3f} m, PD {:.3f} MW/km², P_S {:.3f} kW/m², P {:.2f} kW, "
        "theta_e {:.1f} deg, a {:.3f}{}",
        p.radius, p.power_density, p.power_per_wing_area / 1e3, p.average_power / 1e3,
        p.elevation_deg, p.induction, p.cylinder_inactive() ? ", cylinder inactive" : "");
  };
  runs::RunEngine engine(out, eo);
  fs::create_directories(out / "points");
  runs::write_manifest(out, sweep);
  std::vector<std::string> args;
  if (o.intervals) args.insert(args.end(), {"--intervals", std::to_string(*o.intervals)});
  if (o.max_iter) args.insert(args.end(), {"--max-iter", std::to_string(*o.max_iter)});
  auto spec_for = [&](const std::string& id) {
    runs::RunSpec s;
    s.id = id;
    s.scenario_file = fs::absolute(o.scenario);
    s.overrides = o.overrides;
    s.args = args;
    return s;
  };

  // ---- the seed, then the points as slots free up (each from the best finished start) ----
  std::optional<study::ParetoPoint> seed;
  std::vector<double> radii;
  std::map<double, study::ParetoPoint> done;
  std::map<double, std::string> start_of;  // finished converged points: R → run id
  std::map<std::string, double> radius_of;
  std::size_t next = 0;
  auto inactive_radius = [&] { return front_end_radius(*seed, done); };
  auto top_up = [&] {
    while (engine.free_slots() > 0 && next < radii.size()) {
      const double r = radii[next++];
      if (r > inactive_radius()) continue;  // beyond the P̄_S optimum: R no longer matters
      // Warm start: the finished point with the largest R below r (its orbit fits in R).
      auto it = start_of.lower_bound(r);
      --it;  // the seed's R* < r is always there
      runs::RunSpec s = spec_for("points/" + point_name(r));
      s.args.insert(s.args.end(), {"--fixed-radius", fmt::format("{:.17g}", r)});
      s.warm_start = it->second;
      s.cold_if_warm_start_failed = false;
      s.tag = {{"radius_m", r}};
      radius_of[s.id] = r;
      engine.add(std::move(s));
    }
  };
  std::string seed_problem;
  engine.add(spec_for("seed"));
  const auto records = engine.run([&](const runs::RunRecord& rec) {
    if (rec.spec.id == "seed") {
      if (!rec.solution.is_object()) {
        seed_problem = rec.detail;
        return;
      }
      seed = io::pareto_point_from_solution(rec.solution, true);
      if (!seed->converged) return;
      radii = study::sweep_radii(spec, seed->radius);
      if (radii.empty())
        throw InputError(
            "radii", o.radii,
            fmt::format("gives no radius above the PD-optimal R* = {:.4g} m", seed->radius));
      start_of[seed->radius] = "seed";
      top_up();
      return;
    }
    const double r = radius_of.at(rec.spec.id);
    study::ParetoPoint p;
    if (rec.solution.is_object()) {
      p = io::pareto_point_from_solution(rec.solution, false);
    } else {
      p.status = fmt::format("{}: {}", to_string(rec.outcome), rec.detail);
    }
    p.radius = r;
    done[r] = p;
    if (p.converged) start_of[r] = rec.spec.id;
    top_up();
  });
  if (engine.interrupted()) return runs::interrupted_exit_code(engine.interrupted());
  const fs::path seed_dir = out / "seed";
  if (!seed || !seed->converged) {
    fmt::print(stderr, "awefarm: the PD-optimal seed failed ({}); see {}\n",
               seed ? seed->status : seed_problem, (seed_dir / "solve.log").string());
    return 3;
  }
  if (!o.quiet)
    fmt::print(stderr,
               "[pareto] seed: R* = {:.3f} m, PD {:.3f} MW/km², P_S {:.3f} kW/m² ({:.0f} s)\n",
               seed->radius, seed->power_density, seed->power_per_wing_area / 1e3, elapsed());

  // ---- the front ----
  const ParetoSummary sum = summarise_pareto(*seed, done, radii);
  const auto& points = sum.points;
  json doc{{"schema", "awefarm.pareto/1"},
           {"source", "paper Sec. V-B: PD against P_S at fixed, increasing R"},
           {"scenario", fs::absolute(o.scenario).string()},
           {"name", problem.name},
           {"radii", o.radii},
           {"overrides", o.overrides},
           {"seed_radius_m", seed->radius},
           {"front_ends_at_m",
            std::isfinite(sum.front_ends_at) ? json(sum.front_ends_at) : json(nullptr)},
           {"not_solved_beyond_inactive_m", sum.skipped},
           {"power_gain", sum.power_gain},
           {"power_density_loss", sum.power_density_loss},
           {"trends", sum.trends.empty() ? json("PD non-increasing, P non-decreasing in R")
                                         : json(sum.trends)},
           {"all_converged", sum.all_converged},
           {"points", io::pareto_to_json(points)}};
  io::OutputDir files(out);
  io::write_text(files.stage("pareto.json"), doc.dump(1) + "\n");
  io::write_text(files.stage("pareto.csv"), io::pareto_csv(points));
  for (const auto& f :
       plot::pareto_figure({{problem.name, points}},
                           {{"PD optimum", seed->power_per_wing_area, seed->power_density}})
           .save(files.staging() / "pareto"))
    files.add(f);
  files.commit();

  fmt::print("awefarm pareto: '{}', {} points beyond R* = {:.3f} m\n", problem.name, done.size(),
             seed->radius);
  fmt::print("  {:>9} {:>10} {:>11} {:>9} {:>8} {:>7}  {}\n", "R [m]", "PD", "P_S", "P [kW]",
             "th_e", "a", "status");
  for (const auto& p : io::pareto_to_json(points))
    fmt::print("  {:>9.3f} {:>10.3f} {:>11.3f} {:>9.2f} {:>8.1f} {:>7.3f}  {}{}\n",
               p["radius_m"].get<double>(), p["power_density_MW_per_km2"].get<double>(),
               p["power_per_wing_area_kW_per_m2"].get<double>(),
               p["average_power_kW"].get<double>(), p["elevation_deg"].get<double>(),
               p["induction_factor"].get<double>(),
               p["seed"].get<bool>() ? "seed (PD optimum), " : "", p["status"].get<std::string>());
  fmt::print("  P gain x{:.2f}, PD loss x{:.2f}; trends: {}\n", sum.power_gain,
             sum.power_density_loss, sum.trends.empty() ? "as the physics demands" : sum.trends);
  fmt::print("  files: {}/pareto.json, pareto.csv, pareto.svg/.png/.pdf, seed/, points/\n",
             out.string());
  (void)records;
  return sum.all_converged ? 0 : 3;
}

}  // namespace awefarm::drivers
