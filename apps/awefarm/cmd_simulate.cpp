// `awefarm simulate scenario.toml --out DIR`: IDAS simulation of one system from a compact initial
// state (docs/simulation.md); writes trajectory.csv and trajectory.json.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/simulate_scenario.hpp"
#include "awefarm/sim/simulator.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out = "awefarm-out/simulate";
};

int run_simulate(const SimulateOptions& o, const GlobalOptions& g) {
  // All input is checked (scenario, model, consistent initial point) before anything is written.
  const auto checked = io::load_simulate_scenario(o.scenario);
  const io::SimulateScenario& scenario = checked.get();
  if (!g.quiet)
    fmt::print(stderr, "[simulate] recording the {} model and building the initial state\n",
               model::Architecture::of(scenario.architecture, scenario.kites).name());
  const auto setup = io::build_simulation(checked);
  if (!g.quiet)
    fmt::print(stderr, "[simulate] integrating {:g} .. {:g} s with IDAS (rtol {:g})\n",
               scenario.options.t_start, scenario.options.t_end, scenario.options.rtol);
  io::OutputDir out(o.out);  // checked before the work starts
  const auto traj =
      sim::simulate(setup.model, setup.fns, setup.initial_point, setup.controls, scenario.options);
  // The summary reaches stdout even if writing the files fails afterwards (exit 1, OS error).
  fmt::print("{}", io::simulation_summary(scenario, setup.model, traj));
  std::fflush(stdout);
  io::write_text(out.stage("trajectory.csv"), io::trajectory_csv(setup.model, traj));
  io::write_text(out.stage("trajectory.json"),
                 io::trajectory_json(scenario, setup.model, traj).dump(1) + "\n");
  const auto files = out.commit();
  fmt::print("  files                   ");
  for (const auto& f : files) fmt::print(" {}", f.string());
  fmt::print("\n");
  return 0;
}

}  // namespace

Command* add_simulate_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "simulate", "integrate the DAE of one system from a scenario's initial state (IDAS)");
  auto opts = std::make_shared<SimulateOptions>();
  sub->add_option("scenario", opts->scenario, "simulation scenario (TOML)")->required();
  sub->add_option("-o,--out", opts->out, "output folder (trajectory.csv, trajectory.json)");
  set_examples(sub, {{"awefarm simulate scenarios/simulate_single.toml --out out/sim",
                      "integrate the single-kite DAE from the scenario's initial state"}});
  return register_command(sub, [opts, &global] { return run_simulate(*opts, global); });
}

}  // namespace awefarm::cli
