// `awefarm pareto scenario.toml`: the Pareto front of power density against power per wing
// area (paper Sec. V-B; docs/pareto.md). Argument parsing only; the sweep is drivers::run_pareto
// (src/drivers/pareto_run.cpp) on the run engine.
#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/drivers/pareto_run.hpp"
#include "commands.hpp"

namespace awefarm::cli {

Command* add_pareto_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "pareto", "Pareto front of power density vs power per wing area (paper Sec. V-B)");
  auto opts = std::make_shared<drivers::ParetoRequest>();
  sub->add_option("scenario", opts->scenario,
                  "orbit scenario with the flight cylinder and the PD objective")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--out", opts->out,
                  "sweep folder (pareto.json, pareto.csv, pareto.*, seed/, points/)")
      ->capture_default_str();
  sub->add_option("--radii", opts->radii,
                  "FROM:TO:STEP [m], a list R1,R2,... [m], a count N (R* 3^(i/N)), or auto (R* "
                  "1.15^i until the "
                  "cylinder is inactive or P stops growing; default)");
  auto mpi = std::make_shared<bool>(false);
  add_sweep_options_of(sub, *opts, *mpi, "points");
  set_examples(sub, {{"awefarm pareto scenarios/paper_case_B.toml --radii 5 --intervals 20",
                      "case B's front: the PD optimum and 5 larger radii, on a coarse grid"}});
  return register_command(sub, [opts, mpi, &global] {
    opts->quiet = global.quiet;
    opts->launcher = batch_launcher(*mpi, opts->jobs, global);
    return drivers::run_pareto(*opts);
  });
}

}  // namespace awefarm::cli
