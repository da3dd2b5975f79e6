#pragma once
// The CLI's commands: each registers its options and runs through dispatch(). Declarations
// only: every command's .cpp includes CLI11 and the library headers it uses.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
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

/// The options the sweep commands share (table, run, pareto, powercurve, study), and solve's and
/// case's grid options, declared once (commands.cpp) with one name and one help text each: where
/// each value goes, nullptr where the command has no such option.
struct SweepOptions {
  int* jobs = nullptr;                            ///< -j,--jobs N (0: the number of cores)
  bool* resume = nullptr;                         ///< --resume
  bool* mpi = nullptr;                            ///< --mpi (docs/runs.md "Backends")
  std::optional<int>* intervals = nullptr;        ///< --intervals N
  std::optional<int>* max_iter = nullptr;         ///< --max-iter N
  std::vector<std::string>* overrides = nullptr;  ///< --set KEY=VALUE (repeatable)
  std::string runs = "runs";                      ///< what one run is, in the help ("cases")
  std::string intervals_default = "the scenario's ocp.n_intervals";
};
void add_sweep_options(CLI::App* sub, const SweepOptions& options);
/// Every sweep option of a request with jobs, resume, intervals, max_iter and overrides (pareto,
/// powercurve), --mpi into `mpi`.
template <class Request>
void add_sweep_options_of(CLI::App* sub, Request& r, bool& mpi, const std::string& runs) {
  SweepOptions o;
  o.jobs = &r.jobs;
  o.resume = &r.resume;
  o.mpi = &mpi;
  o.intervals = &r.intervals;
  o.max_iter = &r.max_iter;
  o.overrides = &r.overrides;
  o.runs = runs;
  add_sweep_options(sub, o);
}

/// The example closing a command's --help: one command line per entry, each with a comment.
void set_examples(CLI::App* sub, const std::vector<std::pair<std::string, std::string>>& lines);
/// The run engine's launcher for a batch command: nullptr (the local backend) without --mpi;
/// with it the MPI relay (this process first becomes awefarm-mpi under mpirun, which starts the
/// command again as the driver). @throws InputError for --mpi with --jobs.
std::shared_ptr<runs::RunLauncher> batch_launcher(bool mpi, int jobs, const GlobalOptions& g);

/// Runs the parsed sub-command; returns the exit code.
int dispatch(CLI::App& app, const GlobalOptions& global);

/// Registers a command (used by the add_*_command functions).
Command* register_command(CLI::App* sub, std::function<int()> run);

}  // namespace awefarm::cli
