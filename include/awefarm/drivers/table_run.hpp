#pragma once
/// @file table_run.hpp
/// `awefarm case L` and `awefarm table` (the paper's Table I beside the published values) as
/// library functions: the CLI only parses arguments. The table's cases are runs of the run
/// engine (runs/engine.hpp), each `awefarm solve case_L/scenario.toml` in a child process.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/io/paper_case_scenario.hpp"
#include "awefarm/runs/engine.hpp"

namespace awefarm::drivers {

struct TableRequest {
  std::string cases = "A,B,C,D,E";
  io::CaseSettings settings;
  std::filesystem::path out = "awefarm-out/table";
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  bool dry_run = false;  ///< print the resolved problems, solve nothing, write nothing
  /// Where the runs execute (default: local child processes; runs::RunLauncher).
  std::shared_ptr<runs::RunLauncher> launcher;
};

/// Solves the cases (longest first: A, C, B, D, E) with the run engine and writes table.json,
/// table.csv and case_L/ (every case's folder and log, whatever its outcome); prints the table
/// beside the paper's values. Returns 0 if every case converged, 3 otherwise, 128 + signal when
/// interrupted (then table.json is not written; --resume continues).
int run_table(const TableRequest& request);

}  // namespace awefarm::drivers
