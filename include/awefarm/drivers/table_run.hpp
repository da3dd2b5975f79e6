#pragma once
/// @file table_run.hpp
/// `awefarm case L` and `awefarm table` (the paper's Table I beside the published values) as
/// library functions: the CLI only parses arguments. The table's cases are runs of the run
/// engine (runs/engine.hpp), each `awefarm solve case_L/scenario.toml` in a child process.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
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

/// What a finished table says, from its runs alone: table.json's document (without its
/// wall_time_s), table.csv and the printed table beside the paper's values.
struct TableSummary {
  nlohmann::json doc;  ///< schema awefarm.table/1: settings, all_converged, one row per case
  std::string csv;     ///< fixed columns, outcome and detail, then every check key seen
  std::string text;    ///< the printed table (two lines per converged case)
  bool all_converged = false;
};

/// Summarises the finished runs of a table (records tagged {"case": "L"}, each with its
/// solution.json when it wrote one): per case the outcome, our a, R, PD, P̄, θe, T beside the
/// paper's Table I, the relative differences, PD = ρ_circle P̄/(π R²) re-derived from the
/// reported numbers, and every check of the solution. A pure function (no files, no clock).
TableSummary summarise_table(const std::vector<runs::RunRecord>& records,
                             const io::CaseSettings& settings);

/// Solves the cases (longest first: A, C, B, D, E) with the run engine and writes table.json,
/// table.csv and case_L/ (every case's folder and log, whatever its outcome); prints the table
/// beside the paper's values. Returns 0 if every case converged, 3 otherwise, 128 + signal when
/// interrupted (then table.json is not written; --resume continues).
int run_table(const TableRequest& request);

}  // namespace awefarm::drivers
