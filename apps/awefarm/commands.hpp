#pragma once
// The CLI's commands: each registers its options and runs through dispatch(). Declarations
// only: every command's .cpp includes CLI11 and the library headers it uses.
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace awefarm::runs {
class RunLauncher;
}  // namespace awefarm::runs

namespace awefarm::cli {

struct GlobalOptions {
  bool quiet = false;
  std::vector<std::string> argv;  ///< the whole command line (--mpi re-executes it)
};

/// One registered command: its CLI11 sub-app and the function that runs it.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command* add_run_command(CLI::App& app, const GlobalOptions& global);
Command* add_farm_command(CLI::App& app, const GlobalOptions& global);
Command* add_simulate_command(CLI::App& app, const GlobalOptions& global);
Command* add_solve_command(CLI::App& app, const GlobalOptions& global);

Command* add_case_command(CLI::App& app, const GlobalOptions& global);
Command* add_table_command(CLI::App& app, const GlobalOptions& global);

Command* add_pareto_command(CLI::App& app, const GlobalOptions& global);
Command* add_report_command(CLI::App& app, const GlobalOptions& global);
Command* add_powercurve_command(CLI::App& app, const GlobalOptions& global);

Command* add_check_command(CLI::App& app, const GlobalOptions& global);
Command* add_study_command(CLI::App& app, const GlobalOptions& global);

/// `--set KEY=VALUE` (repeatable; one KEY=VALUE per --set): scenario overrides.
void add_set_option(CLI::App* sub, std::vector<std::string>& overrides);

/// `--mpi`: run the batch's solves on the MPI backend (docs/runs.md "Backends").
void add_mpi_option(CLI::App* sub, bool& mpi);
/// The run engine's launcher for a batch command: nullptr (the local backend) without --mpi;
/// with it the MPI relay (this process first becomes awefarm-mpi under mpirun, which starts the
/// command again as the driver). @throws InputError for --mpi with --jobs.
std::shared_ptr<runs::RunLauncher> batch_launcher(bool mpi, int jobs, const GlobalOptions& g);

/// Runs the parsed sub-command; returns the exit code.
int dispatch(CLI::App& app, const GlobalOptions& global);

/// Registers a command (used by the add_*_command functions).
Command* register_command(CLI::App* sub, std::function<int()> run);

}  // namespace awefarm::cli
