#pragma once
// The CLI's commands: each registers its options and runs through dispatch().
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace awefarm::cli {

struct GlobalOptions {
  bool quiet = false;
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

/// Runs the parsed sub-command; returns the exit code.
int dispatch(CLI::App& app, const GlobalOptions& global);

/// Registers a command (used by the add_*_command functions).
Command* register_command(CLI::App* sub, std::function<int()> run);

}  // namespace awefarm::cli
