// awefarm command-line interface: a thin layer over the library (never calls IPOPT itself).
// Exit codes: 0 success, 2 bad input (nothing written), 3 solver failure, 1 internal error.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "awefarm/core/error.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"awefarm: power-density-optimal vertical airborne-wind-energy farms"};
  app.require_subcommand(1);
  app.fallthrough();  // global options (--quiet) also after the sub-command
  awefarm::cli::GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "silence progress output on stderr");

  auto run = awefarm::cli::add_run_command(app, global);
  auto farm = awefarm::cli::add_farm_command(app, global);
  awefarm::cli::add_simulate_command(app, global);
  awefarm::cli::add_solve_command(app, global);
  awefarm::cli::add_case_command(app, global);
  awefarm::cli::add_table_command(app, global);
  awefarm::cli::add_pareto_command(app, global);
  awefarm::cli::add_report_command(app, global);
  awefarm::cli::add_check_command(app, global);
  awefarm::cli::add_study_command(app, global);
  (void)run;
  (void)farm;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return awefarm::cli::dispatch(app, global);
  } catch (const awefarm::InputError& e) {
    std::cerr << "awefarm: error: " << e.what() << "\n";
    return 2;
  } catch (const awefarm::SolverError& e) {
    std::cerr << "awefarm: solver failure (" << e.status() << "): " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "awefarm: internal error: " << e.what() << "\n";
    return 1;
  }
}
