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

void add_mpi_option(CLI::App* sub, bool& mpi) {
  sub->add_flag("--mpi", mpi,
                "solve the runs on MPI ranks: mpirun -n N awefarm ... --mpi (rank 0 schedules, "
                "ranks 1..N-1 solve one run each; needs awefarm-mpi, docs/runs.md)");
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

void add_set_option(CLI::App* sub, std::vector<std::string>& overrides) {
  sub->add_option("--set", overrides,
                  "KEY=VALUE: set a scenario key by its dotted name (e.g. bounds.ddl_t_max=8, "
                  "model.acceleration_limit=false); repeatable")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

int dispatch(CLI::App&, const GlobalOptions&) {
  for (const auto& c : registry())
    if (c->app->parsed()) return c->run();
  return 2;
}

}  // namespace awefarm::cli
