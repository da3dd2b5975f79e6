// `awefarm solve scenario.toml --out DIR`: one power-optimal periodic orbit (Radau collocation +
// IPOPT through the homotopy of docs/solver.md); writes solution.json, trajectory.csv and the
// figures orbit.* and timeseries.* (docs/solve.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>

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
  std::optional<double> fixed_radius;
  std::string start;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool dry_run = false;
};

int run_solve(const SolveOptions& o, const GlobalOptions& g) {
  // Everything is checked before the solve starts: the scenario, the overrides, --out. The
  // problem is checked once, complete (the scenario with its flags applied).
  const auto overrides = io::parse_overrides(o.overrides);
  auto problem = io::read_orbit_scenario_file(o.scenario, overrides);
  if (o.starts) problem.starts = *o.starts;
  if (o.fixed_radius) problem.fixed_radius = *o.fixed_radius;
  if (!o.start.empty()) problem.start = io::load_nlp_point(o.start);
  const study::ValidatedProblem checked =
      io::SolveSettings{o.intervals, o.max_iter}.check(std::move(problem));
  if (o.dry_run) {
    fmt::print("{}", io::resolved_scenario_text(checked.get(), o.scenario, overrides));
    return 0;
  }
  return drivers::solve_to_folder(checked, o.out, {"awefarm solve", g.quiet}).exit_code;
}

}  // namespace

Command* add_solve_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "solve", "power-optimal periodic orbit of one system (Radau collocation + IPOPT)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario (TOML, docs/solve.md)")->required();
  sub->add_option("-o,--out", opts->out,
                  "output folder (solution.json, trajectory.csv, orbit.*, timeseries.*)");
  sub->add_option("--max-iter", opts->max_iter, "IPOPT iterations per homotopy stage");
  sub->add_option("--intervals", opts->intervals, "collocation intervals N");
  sub->add_option("--starts", opts->starts,
                  "multi-start: solve N initial guesses (cone, groundspeed, windings varied; "
                  "docs/solve.md) and keep the best (overrides solver.starts)");
  sub->add_option("--fixed-radius", opts->fixed_radius,
                  "fix the flight-cylinder radius R [m] (overrides ocp.fixed_radius)");
  sub->add_option("--start", opts->start,
                  "start from a previous solution's nlp_point.json (same structure) instead of "
                  "the circular guess; runs only the objective and final stages")
      ->check(CLI::ExistingFile);
  add_set_option(sub, opts->overrides);
  sub->add_flag("--dry-run", opts->dry_run, "print the resolved problem; solve and write nothing");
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
  add_set_option(sub, opts->overrides);
  opts->dry_run = true;
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

}  // namespace awefarm::cli
