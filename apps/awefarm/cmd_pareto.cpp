// `awefarm pareto scenario.toml`: the Pareto front of power density against power per wing
// area (paper Sec. V-B). The PD-optimal solution (the seed) is solved first; then orbits at
// fixed, increasing R, each in its own child process (`awefarm solve --fixed-radius R --start
// <nlp_point.json>`), warm-started from the finished point with the largest smaller R, until the
// flight cylinder is inactive. Every finished point is a complete folder under points/, so an
// interrupted sweep resumes (--resume) where it stopped.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/study/pareto.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ParetoOptions {
  std::string scenario;
  std::string out = "awefarm-out/pareto";
  std::string radii = "auto";
  int jobs = 0;
  bool resume = false;
  std::optional<int> intervals, max_iter;
};

using io::read_json;

std::string point_name(double r) { return fmt::format("R_{:09.4f}", r); }

int run_pareto(const ParetoOptions& o, const GlobalOptions& g) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  // ---- everything is checked before anything is solved ----
  auto problem = io::load_orbit_scenario(o.scenario);
  if (o.intervals) {
    require(*o.intervals >= 4 && *o.intervals <= 2000, "--intervals", *o.intervals, "must be in [4, 2000]");
    problem.ocp.n_intervals = *o.intervals;
  }
  if (o.max_iter) {
    require(*o.max_iter >= 1, "--max-iter", *o.max_iter, "must be >= 1");
    problem.max_iter = *o.max_iter;
  }
  io::validate_orbit_problem(problem);
  if (!problem.system.options.flight_cylinder)
    throw InputError("model.flight_cylinder", "false",
                     "must be true for a Pareto sweep (the sweep fixes the cylinder radius R)");
  if (problem.fixed_radius)
    throw InputError("ocp.fixed_radius", fmt::format("{}", *problem.fixed_radius),
                     "must be unset for a Pareto sweep (the sweep starts from the PD optimum, R free)");
  if (problem.ocp.objective != ocp::ObjectiveKind::power_density)
    throw InputError("ocp.objective", ocp::to_string(problem.ocp.objective),
                     "must be \"power_density\" for a Pareto sweep");
  const auto spec = study::parse_radii(o.radii);
  require(o.jobs >= 0, "--jobs", o.jobs, "must be >= 0 (0: number of cores)");
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());

  const fs::path out(o.out);
  const json manifest{{"schema", "awefarm.pareto_sweep/1"},
                      {"scenario", fs::absolute(o.scenario).string()},
                      {"scenario_text", io::read_text(o.scenario)},
                      {"intervals", o.intervals ? json(*o.intervals) : json(nullptr)},
                      {"max_iter", o.max_iter ? json(*o.max_iter) : json(nullptr)},
                      {"radii", o.radii}};
  if (fs::exists(out / "sweep.json")) {
    if (!o.resume)
      throw InputError("--out", o.out,
                       "already holds a sweep (sweep.json): pass --resume to continue it, or "
                       "choose another folder");
    json old = read_json(out / "sweep.json");
    if (!old.is_object() || old.value("scenario_text", "") != manifest["scenario_text"] ||
        old["intervals"] != manifest["intervals"] || old["max_iter"] != manifest["max_iter"] ||
        old.value("radii", "") != o.radii)
      throw InputError("--resume", o.out,
                       "the folder's sweep was started with another scenario, --intervals, "
                       "--max-iter or --radii; resume it with the same ones");
  } else if (fs::exists(out) && !fs::is_directory(out)) {
    throw InputError("--out", o.out, "exists and is not a folder");
  }
  fs::create_directories(out / "points");
  if (!fs::exists(out / "sweep.json")) {
    io::write_text(out / ".sweep.json.tmp", manifest.dump(1) + "\n");
    fs::rename(out / ".sweep.json.tmp", out / "sweep.json");
  }
  // Leftovers of an interrupted run: unfinished work folders (never a finished point).
  for (const auto& e : fs::directory_iterator(out / "points"))
    if (e.path().filename().string().starts_with(".tmp_")) fs::remove_all(e.path());
  if (fs::exists(out / ".tmp_seed")) fs::remove_all(out / ".tmp_seed");

  const std::string self = self_executable();
  auto solve_args = [&](const fs::path& dir) {
    std::vector<std::string> a = {self, "--quiet", "solve", fs::absolute(o.scenario).string(),
                                  "--out", dir.string()};
    if (o.intervals) a.insert(a.end(), {"--intervals", std::to_string(*o.intervals)});
    if (o.max_iter) a.insert(a.end(), {"--max-iter", std::to_string(*o.max_iter)});
    return a;
  };
  // Runs to completion into `tmp`, then renames it to `dir`: a folder under its final name is
  // always a finished solve.
  auto finish = [&](const fs::path& tmp, const fs::path& dir) {
    if (fs::exists(tmp / "solution.json")) {
      fs::remove_all(dir);
      fs::rename(tmp, dir);
      return true;
    }
    return false;
  };

  // ---- the seed: the PD-optimal solution ----
  const fs::path seed_dir = out / "seed";
  if (!fs::exists(seed_dir / "solution.json")) {
    if (!g.quiet) fmt::print(stderr, "[pareto] solving the PD-optimal seed (R free)\n");
    fs::create_directories(out / ".tmp_seed");
    const pid_t pid = spawn_logged(solve_args(out / ".tmp_seed"), out / ".tmp_seed" / "solve.log");
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!finish(out / ".tmp_seed", seed_dir))
      throw std::runtime_error(fmt::format("the seed solve wrote no solution.json (exit status {}, log {})",
                                           status, (out / ".tmp_seed" / "solve.log").string()));
  } else if (!g.quiet) {
    fmt::print(stderr, "[pareto] seed found in {} (resumed)\n", seed_dir.string());
  }
  const auto seed = io::pareto_point_from_solution(read_json(seed_dir / "solution.json"), true);
  if (!seed.converged) {
    fmt::print(stderr, "awefarm: the PD-optimal seed failed ({}); see {}\n", seed.status,
               (seed_dir / "solve.log").string());
    return 3;
  }
  if (!g.quiet)
    fmt::print(stderr, "[pareto] seed: R* = {:.3f} m, PD {:.3f} MW/km², P_S {:.3f} kW/m² ({:.0f} s)\n",
               seed.radius, seed.power_density, seed.power_per_wing_area / 1e3, elapsed());

  // ---- the points ----
  const auto radii = study::sweep_radii(spec, seed.radius);
  if (radii.empty())
    throw InputError("--radii", o.radii,
                     fmt::format("gives no radius above the PD-optimal R* = {:.4g} m", seed.radius));
  std::map<double, study::ParetoPoint> done;
  std::map<double, fs::path> start_of;  // finished converged points: R → nlp_point.json
  start_of[seed.radius] = seed_dir / "nlp_point.json";
  for (double r : radii) {
    const fs::path dir = out / "points" / point_name(r);
    if (fs::exists(dir / "solution.json")) {
      auto p = io::pareto_point_from_solution(read_json(dir / "solution.json"), false);
      p.radius = r;
      done[r] = p;
      if (p.converged) start_of[r] = dir / "nlp_point.json";
    }
  }
  const std::size_t resumed = done.size();
  if (!g.quiet && resumed > 0)
    fmt::print(stderr, "[pareto] {} of {} points found (resumed)\n", resumed, radii.size());
  // Where the front ends: the smallest R with the cylinder inactive, or (the cylinder stays
  // marginally active when a larger annulus lowers the induction) where P̄ grew by less than
  // 0.5 % from the next smaller converged radius — beyond it R buys no more power.
  auto inactive_radius = [&] {
    double r_in = std::numeric_limits<double>::infinity();
    double prev_p = seed.average_power;
    for (const auto& [r, p] : done) {
      if (!p.converged) continue;
      if (p.cylinder_inactive() || p.average_power < prev_p * 1.005) {
        r_in = std::min(r_in, r);
        break;
      }
      prev_p = p.average_power;
    }
    return r_in;
  };
  std::map<pid_t, double> running;
  std::size_t next = 0;
  const double t_points = elapsed();
  std::size_t solved_now = 0;
  while (true) {
    while (static_cast<int>(running.size()) < jobs && next < radii.size()) {
      const double r = radii[next++];
      if (done.contains(r)) continue;
      if (r > inactive_radius()) continue;  // beyond the P̄_S optimum: R no longer matters
      // Warm start: the finished point with the largest R below r (its orbit fits in R).
      auto it = start_of.lower_bound(r);
      --it;  // the seed's R* < r is always there
      const fs::path tmp = out / "points" / (".tmp_" + point_name(r));
      fs::create_directories(tmp);
      auto args = solve_args(tmp);
      args.insert(args.end(), {"--fixed-radius", fmt::format("{:.17g}", r), "--start", it->second.string()});
      running[spawn_logged(args, tmp / "solve.log")] = r;
      if (!g.quiet)
        fmt::print(stderr, "[pareto] R = {:.3f} m started (warm start from R = {:.3f} m)\n", r, it->first);
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const double r = it->second;
    running.erase(it);
    const fs::path dir = out / "points" / point_name(r);
    study::ParetoPoint p;
    p.radius = r;
    if (finish(out / "points" / (".tmp_" + point_name(r)), dir)) {
      p = io::pareto_point_from_solution(read_json(dir / "solution.json"), false);
      p.radius = r;
      if (p.converged) start_of[r] = dir / "nlp_point.json";
    } else {
      p.status = fmt::format("no solution.json (exit status {})", status);
    }
    done[r] = p;
    ++solved_now;
    if (!g.quiet) {
      std::size_t remaining = 0;
      for (double rr : radii)
        if (!done.contains(rr) && rr <= inactive_radius()) ++remaining;
      const double per = (elapsed() - t_points) / solved_now;
      fmt::print(stderr,
                 "[pareto] R = {:.3f} m {}: PD {:.3f} MW/km², P_S {:.3f} kW/m², P {:.2f} kW, "
                 "theta_e {:.1f} deg, a {:.3f}{} ({}/{} done, {:.0f} s elapsed, ~{:.0f} s to go)\n",
                 r, p.converged ? "converged" : p.status, p.power_density,
                 p.power_per_wing_area / 1e3, p.average_power / 1e3, p.elevation_deg, p.induction,
                 p.converged && p.cylinder_inactive() ? ", cylinder inactive" : "", done.size(),
                 done.size() + remaining, elapsed(), per * remaining / std::max<std::size_t>(1, jobs));
    }
  }

  // ---- the front ----
  std::vector<study::ParetoPoint> points{seed};
  for (const auto& [r, p] : done) points.push_back(p);
  bool all_ok = true;
  for (const auto& p : points) all_ok = all_ok && p.converged;
  const std::string trends = study::check_front_trends(points);
  const double r_in = inactive_radius();
  json skipped = json::array();
  for (double r : radii)
    if (!done.contains(r)) skipped.push_back(r);
  double p_max = seed.average_power, pd_min = seed.power_density;
  for (const auto& p : points)
    if (p.converged) {
      p_max = std::max(p_max, p.average_power);
      pd_min = std::min(pd_min, p.power_density);
    }
  json doc{{"schema", "awefarm.pareto/1"},
           {"source", "paper Sec. V-B: PD against P_S at fixed, increasing R"},
           {"scenario", fs::absolute(o.scenario).string()},
           {"name", problem.name},
           {"radii", o.radii},
           {"seed_radius_m", seed.radius},
           {"front_ends_at_m", std::isfinite(r_in) ? json(r_in) : json(nullptr)},
           {"not_solved_beyond_inactive_m", skipped},
           {"power_gain", p_max / seed.average_power},
           {"power_density_loss", seed.power_density / pd_min},
           {"trends", trends.empty() ? json("PD non-increasing, P non-decreasing in R") : json(trends)},
           {"all_converged", all_ok},
           {"points", io::pareto_to_json(points)}};
  io::OutputDir files(out);
  io::write_text(files.stage("pareto.json"), doc.dump(1) + "\n");
  io::write_text(files.stage("pareto.csv"), io::pareto_csv(points));
  for (const auto& f : io::pareto_figure({{problem.name, points}},
                                         {{"PD optimum", seed.power_per_wing_area, seed.power_density}})
                           .save(files.staging() / "pareto"))
    files.add(f);
  files.commit();

  fmt::print("awefarm pareto: '{}', {} points beyond R* = {:.3f} m\n", problem.name, done.size(), seed.radius);
  fmt::print("  {:>9} {:>10} {:>11} {:>9} {:>8} {:>7}  {}\n", "R [m]", "PD", "P_S", "P [kW]", "th_e",
             "a", "status");
  for (const auto& p : io::pareto_to_json(points))
    fmt::print("  {:>9.3f} {:>10.3f} {:>11.3f} {:>9.2f} {:>8.1f} {:>7.3f}  {}{}\n",
               p["radius_m"].get<double>(), p["power_density_MW_per_km2"].get<double>(),
               p["power_per_wing_area_kW_per_m2"].get<double>(), p["average_power_kW"].get<double>(),
               p["elevation_deg"].get<double>(), p["induction_factor"].get<double>(),
               p["seed"].get<bool>() ? "seed (PD optimum), " : "", p["status"].get<std::string>());
  fmt::print("  P gain x{:.2f}, PD loss x{:.2f}; trends: {}\n", p_max / seed.average_power,
             seed.power_density / pd_min, trends.empty() ? "as the physics demands" : trends);
  fmt::print("  files: {}/pareto.json, pareto.csv, pareto.svg/.png/.pdf, seed/, points/\n", o.out);
  return all_ok ? 0 : 3;
}

}  // namespace

Command* add_pareto_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "pareto", "Pareto front of power density vs power per wing area (paper Sec. V-B)");
  auto opts = std::make_shared<ParetoOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario with the flight cylinder and the PD objective")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--out", opts->out, "sweep folder (pareto.json, pareto.csv, pareto.*, seed/, points/)");
  sub->add_option("--radii", opts->radii,
                  "FROM:TO:STEP [m], a count N (R* 3^(i/N)), or auto (R* 1.15^i until the "
                  "cylinder is inactive or P stops growing; default)");
  sub->add_option("-j,--jobs", opts->jobs, "points solved at once (default: number of cores)");
  sub->add_flag("--resume", opts->resume, "continue an interrupted sweep in --out");
  sub->add_option("--intervals", opts->intervals, "collocation intervals N");
  sub->add_option("--max-iter", opts->max_iter, "IPOPT iterations per homotopy stage");
  return register_command(sub, [opts, &global] { return run_pareto(*opts, global); });
}

}  // namespace awefarm::cli
