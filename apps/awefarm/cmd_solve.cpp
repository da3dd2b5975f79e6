// `awefarm solve scenario.toml --out DIR`: one power-optimal periodic orbit (Radau collocation +
// IPOPT through the homotopy of docs/solver.md); writes solution.json, trajectory.csv and the
// figures orbit.* and timeseries.* (docs/solve.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>

#include "awefarm/core/error.hpp"
#include "awefarm/drivers/solve_folder.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "awefarm/study/orbit.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

struct SolveOptions {
  std::string scenario;
  std::string out = "awefarm-out/solve";
  std::optional<int> max_iter, intervals, starts;
  std::optional<double> fixed_radius, wind_speed;
  std::string start;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool dry_run = false;
  bool no_verify = false, no_figures = false;
};

int run_solve(const SolveOptions& o, const GlobalOptions& g) {
  // Everything is checked before the solve starts: the scenario, the overrides, --out. The
  // problem is checked once, complete (the scenario with its flags applied).
  const auto overrides = io::parse_overrides(o.overrides);
  auto problem = io::read_orbit_scenario_file(o.scenario, overrides);
  if (o.starts) problem.starts = *o.starts;
  if (o.fixed_radius) problem.fixed_radius = *o.fixed_radius;
  if (o.wind_speed) problem.system.wind.u_ref = *o.wind_speed;
  if (!o.start.empty()) problem.start = io::load_nlp_point(o.start);
  const study::ValidatedProblem checked = [&] {
    try {
      return io::SolveSettings{o.intervals, o.max_iter}.check(std::move(problem));
    } catch (const InputError& e) {  // named by the option that set the key
      if (!o.wind_speed || e.field() != "wind.u_ref") throw;
      throw InputError("wind_speed", e.value(), e.rule());
    }
  }();
  if (o.dry_run) {
    fmt::print("{}", io::resolved_scenario_text(checked.get(), o.scenario, overrides));
    return 0;
  }
  drivers::SolveFolderOptions fo;
  fo.quiet = g.quiet;
  fo.verify = !o.no_verify;
  fo.figures = !o.no_figures;
  return drivers::solve_to_folder(checked, o.out, fo).exit_code;
}

}  // namespace

Command* add_solve_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "solve", "power-optimal periodic orbit of one system (Radau collocation + IPOPT)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario (TOML, docs/solve.md)")->required();
  sub->add_option("-o,--out", opts->out,
                  "output folder (solution.json, trajectory.csv, orbit.*, timeseries.*)");
  SweepOptions grid;
  grid.intervals = &opts->intervals;
  grid.max_iter = &opts->max_iter;
  grid.overrides = &opts->overrides;
  add_sweep_options(sub, grid);
  sub->add_option("--wind-speed", opts->wind_speed,
                  "reference wind speed u_ref [m/s] at the scenario's wind.z_ref (overrides "
                  "wind.u_ref)");
  sub->add_option("--starts", opts->starts,
                  "multi-start: solve N initial guesses (cone, groundspeed, windings varied; "
                  "docs/solve.md) and keep the best (overrides solver.starts)");
  sub->add_option("--fixed-radius", opts->fixed_radius,
                  "fix the flight-cylinder radius R [m] (overrides ocp.fixed_radius)");
  sub->add_option("--start", opts->start,
                  "start from a previous solution's nlp_point.json (same structure) instead of "
                  "the circular guess; runs only the objective and final stages")
      ->check(CLI::ExistingFile);
  sub->add_flag("--dry-run", opts->dry_run, "print the resolved problem; solve and write nothing");
  sub->add_flag("--no-verify", opts->no_verify,
                "skip the IDAS verification of the optimum (checks.verified is null)");
  sub->add_flag("--no-figures", opts->no_figures, "write no figures (orbit.*, timeseries.*)");
  set_examples(sub, {{"awefarm solve scenarios/paper_case_B.toml --intervals 20 --out out/B",
                      "case B on a coarse grid of 20 intervals: solution.json, trajectory.csv, "
                      "figures"},
                     {"awefarm solve scenarios/ap2_single_power.toml --wind-speed 8 "
                      "--set bounds.l_t_max=500",
                      "the AP2 at u_ref = 8 m/s with a 500 m tether limit"}});
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

Command* add_check_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "check",
      "validate a scenario (with --set overrides) and print the resolved problem; "
      "solves and writes nothing (same as solve --dry-run)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario (TOML, docs/solve.md)")
      ->required()
      ->check(CLI::ExistingFile);
  SweepOptions set;
  set.overrides = &opts->overrides;
  add_sweep_options(sub, set);
  set_examples(sub, {{"awefarm check scenarios/paper_case_B.toml --set ocp.n_intervals=40",
                      "print case B's resolved problem with 40 intervals"}});
  opts->dry_run = true;
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

}  // namespace awefarm::cli
