#pragma once
/// @file table_run.hpp
/// `awefarm case L` and `awefarm table` (the paper's Table I beside the published values) as
/// library functions: the CLI only parses arguments. The table's cases are runs of the run
/// engine (runs.hpp), each `awefarm solve case_L/scenario.toml` in a child process.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/io/runs.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::io {

/// The settings shared by `case`, `table` and `run` (the paper cases' few CLI knobs, then the
/// generic --set overrides on top).
struct CaseSettings {
  std::optional<int> intervals, max_iter;
  std::optional<double> u_ref, omega_max_deg;
  bool no_acceleration_limit = false;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set)
};

/// A Table I label (A–E). @throws InputError(field, text, rule).
char parse_case_label(const std::string& text, const std::string& field);
/// "A,B,C" → labels in the given order. @throws InputError("--cases", ...) for an unknown label,
/// an empty list or entry (A,,B, "B,"), a space (" B") or a label listed twice.
std::vector<char> parse_case_labels(const std::string& text);

/// The scenario text of case `label` with the settings applied (every key explicit, --set not
/// yet applied). @throws InputError for an invalid setting.
std::string paper_case_scenario(char label, const CaseSettings& settings);
/// The problem of case `label` with the settings and overrides applied, checked once
/// (study::ValidatedProblem; an error on the grid or the iteration limit that `intervals` or
/// `max_iter` set names that setting).
study::ValidatedProblem paper_case_problem(char label, const CaseSettings& settings);

struct TableRequest {
  std::string cases = "A,B,C,D,E";
  CaseSettings settings;
  std::filesystem::path out = "awefarm-out/table";
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  bool dry_run = false;  ///< print the resolved problems, solve nothing, write nothing
  /// Where the runs execute (default: local child processes; io::RunLauncher).
  std::shared_ptr<RunLauncher> launcher;
};

/// Solves the cases (longest first: A, C, B, D, E) with the run engine and writes table.json,
/// table.csv and case_L/ (every case's folder and log, whatever its outcome); prints the table
/// beside the paper's values. Returns 0 if every case converged, 3 otherwise, 128 + signal when
/// interrupted (then table.json is not written; --resume continues).
int run_table(const TableRequest& request);

}  // namespace awefarm::io
