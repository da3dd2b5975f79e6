// `awefarm solve scenario.toml --out DIR`: one power-optimal periodic orbit (Radau collocation +
// IPOPT through the homotopy of docs/solver.md); writes solution.json, trajectory.csv and the
// figures orbit.* and timeseries.* (docs/solve.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/drivers/solve_folder.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

struct SolveOptions {
  drivers::SolveRequest request;
  bool dry_run = false;
};

int run_solve(const SolveOptions& o, const GlobalOptions& g) {
  // Everything is checked before the solve starts: the scenario, the overrides, --out. The
  // problem is checked once, complete (the scenario with its flags applied).
  const study::ValidatedProblem checked = drivers::solve_request_problem(o.request);
  if (o.dry_run) {
    fmt::print("{}", io::resolved_scenario_text(checked.get(), o.request.scenario.string(),
                                                io::parse_overrides(o.request.overrides)));
    return 0;
  }
  drivers::SolveFolderOptions so;
  so.quiet = g.quiet;
  return drivers::solve_to_folder(checked, o.request.out, so).exit_code;
}

}  // namespace

Command* add_solve_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "solve", "power-optimal periodic orbit of one system (Radau collocation + IPOPT)");
  auto opts = std::make_shared<SolveOptions>();
  auto& r = opts->request;
  sub->add_option("scenario", r.scenario, "orbit scenario (TOML, docs/solve.md)")->required();
  sub->add_option("-o,--out", r.out,
                  "output folder (solution.json, trajectory.csv, orbit.*, timeseries.*)");
  sub->add_option("--max-iter", r.max_iter, "IPOPT iterations per homotopy stage");
  sub->add_option("--intervals", r.intervals, "collocation intervals N");
  sub->add_option("--starts", r.starts,
                  "multi-start: solve N initial guesses (cone, groundspeed, windings varied; "
                  "docs/solve.md) and keep the best (overrides solver.starts)");
  sub->add_option("--fixed-radius", r.fixed_radius,
                  "fix the flight-cylinder radius R [m] (overrides ocp.fixed_radius)");
  sub->add_option("--start", r.start,
                  "start from a previous solution's nlp_point.json (same structure) instead of "
                  "the circular guess; runs only the objective and final stages")
      ->check(CLI::ExistingFile);
  add_set_option(sub, r.overrides);
  sub->add_flag("--dry-run", opts->dry_run, "print the resolved problem; solve and write nothing");
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

Command* add_check_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "check",
      "validate a scenario (with --set overrides) and print the resolved problem; "
      "solves and writes nothing (same as solve --dry-run)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->request.scenario, "orbit scenario (TOML, docs/solve.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_set_option(sub, opts->request.overrides);
  opts->dry_run = true;
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

}  // namespace awefarm::cli
