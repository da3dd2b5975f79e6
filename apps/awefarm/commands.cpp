#include "commands.hpp"

#include <CLI/CLI.hpp>
#include <memory>
#include <stdexcept>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/runs/mpi_backend.hpp"

namespace awefarm::cli {
namespace {
std::vector<std::unique_ptr<Command>>& registry() {
  static std::vector<std::unique_ptr<Command>> r;
  return r;
}
}  // namespace

Command* register_command(CLI::App* sub, std::function<int()> run) {
  registry().push_back(std::make_unique<Command>(Command{sub, std::move(run)}));
  return registry().back().get();
}

std::shared_ptr<runs::RunLauncher> batch_launcher(bool mpi, int jobs, const GlobalOptions& g) {
  if (!mpi) return nullptr;
  auto launcher = runs::mpi_launcher(g.argv);  // outside awefarm-mpi: execs it, never returns
  if (jobs != 0)
    throw InputError("--jobs", std::to_string(jobs),
                     "cannot be combined with --mpi (one run per worker rank: mpirun -n N runs "
                     "N-1 at once)");
  return launcher;
}

void add_sweep_options(CLI::App* sub, const SweepOptions& o) {
  const std::string group = o.jobs ? "Sweep options" : "Options";
  if (o.jobs)
    sub->add_option("-j,--jobs", *o.jobs, o.runs + " solved at once (default: number of cores)")
        ->group(group);
  if (o.resume)
    sub->add_flag(
           "--resume", *o.resume,
           "continue in --out: reuse the finished " + o.runs + " (same settings), solve the rest")
        ->group(group);
  if (o.intervals)
    sub->add_option("--intervals", *o.intervals,
                    "collocation intervals N (default: " + o.intervals_default + ")")
        ->group(group);
  if (o.max_iter)
    sub->add_option("--max-iter", *o.max_iter, "IPOPT iterations per homotopy stage")->group(group);
  if (o.overrides)
    sub->add_option("--set", *o.overrides,
                    "KEY=VALUE: set a scenario key by its dotted name (e.g. bounds.ddl_t_max=8, "
                    "model.acceleration_limit=false); repeatable")
        ->allow_extra_args(false)
        ->type_name("KEY=VALUE")
        ->group(group);
  if (o.mpi)
    sub->add_flag("--mpi", *o.mpi,
                  "solve the runs on MPI ranks: mpirun -n N awefarm ... --mpi (rank 0 schedules, "
                  "ranks 1..N-1 solve one run each; needs awefarm-mpi, docs/runs.md)")
        ->group(group);
}

void set_examples(CLI::App* sub, const std::vector<std::pair<std::string, std::string>>& lines) {
  std::string text = lines.size() == 1 ? "\nExample:\n" : "\nExamples:\n";
  for (const auto& [command, what] : lines) text += "  " + command + "\n      " + what + "\n";
  sub->footer(text);
}

int dispatch(CLI::App&, const GlobalOptions&) {
  for (const auto& c : registry())
    if (c->app->parsed()) return c->run();
  return 2;
}

}  // namespace awefarm::cli
