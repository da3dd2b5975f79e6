#pragma once
/// @file solve_folder.hpp
/// "Solve one orbit and write its folder": the step behind `awefarm solve`, `awefarm case` and
/// every run of the run engine (a child `awefarm solve`, or with the thread backend the same
/// command in-process: solve_command). Solves with progress, verifies the optimum with IDAS
/// (study/verification.hpp), prints the summary and writes solution.json (always),
/// trajectory.csv, nlp_point.json and the figures orbit.* and timeseries.* (on success) through
/// io::OutputDir (docs/solve.md). The Python package's Solution.save calls
/// write_solution_folder.

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/io/output_dir.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"

namespace awefarm::drivers {

/// The options of `awefarm solve` (docs/solve.md).
struct SolveRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/solve";
  std::optional<int> max_iter, intervals, starts;
  std::optional<double> fixed_radius;
  std::filesystem::path start;         ///< nlp_point.json to start from ("" = the guess)
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set)
  bool verify = true, figures = true;  ///< false: --no-verify, --no-figures
};

/// The problem of a request, checked once, complete (the scenario with its options applied).
/// @throws InputError for any bad input (nothing is written).
study::ValidatedProblem solve_request_problem(const SolveRequest& request);

struct SolveFolderOptions {
  std::string title = "awefarm solve";  ///< the first line of the printed summary
  bool quiet = false;                   ///< no progress on `err`
  std::FILE* out = stdout;              ///< the summary and the file list (the command's stdout)
  std::FILE* err = stderr;              ///< progress and the failure line (the command's stderr)
  /// Asked at every IPOPT iteration (if set); false stops the solve (User_Requested_Stop).
  std::function<bool()> keep_going;
  /// The IDAS verification of the optimum (false: not run, solution.json's checks.verified is
  /// null with the reason) and the figures orbit.* and timeseries.* (`solve --no-verify`,
  /// `--no-figures`: the intermediate first step of a power-curve point, whose solution only
  /// starts the next step; docs/powercurve.md).
  bool verify = true;
  bool figures = true;
};

struct SolveFolderResult {
  int exit_code = 0;  ///< 0 converged, 3 the solver failed (solution.json is a failure report)
  study::OrbitSolution solution;
  study::OrbitVerification verification;
  std::vector<std::filesystem::path> files;  ///< what was written, in `out`
};

/// Writes the folder of a solved orbit: solution.json (io::to_json with the verification)
/// always; trajectory.csv, nlp_point.json and (`figures`) orbit.* and timeseries.* when it
/// succeeded. The files are staged in `out` and committed together; returns their final paths.
/// `progress` (if not null) gets the "drawing the figures" line.
std::vector<std::filesystem::path> write_solution_folder(
    const study::OrbitSolution& solution, const study::OrbitProblem& problem,
    const study::OrbitVerification& verification, io::OutputDir& out, bool figures = true,
    std::FILE* progress = nullptr);

/// Solves `problem`, verifies it, prints the summary (`options.out`) and writes the folder
/// `out` (write_solution_folder). The summary is printed before any file is written. A failed
/// solve still writes solution.json and names the failed stage on `options.err`.
/// @throws InputError for an unusable `out` (before the solve starts).
SolveFolderResult solve_to_folder(const study::ValidatedProblem& problem,
                                  const std::filesystem::path& out,
                                  const SolveFolderOptions& options = {});

/// The run engine's child command line, run in-process (the thread backend's job,
/// runs::thread_launcher): `argv` = {exe, "solve", SCENARIO, --out DIR, [--set KEY=VALUE]...,
/// [--intervals N], [--max-iter N], [--fixed-radius R], [--starts N], [--start FILE]}, printing
/// what `awefarm solve` prints on stdout to `out` and on stderr to `err`; `stop` (a signal
/// number, 0 none) stops the solve. Returns the command's exit code (2 with `awefarm: error:
/// ...` for bad input).
int solve_command(const std::vector<std::string>& argv, std::FILE* out, std::FILE* err,
                  const std::atomic<int>& stop);

}  // namespace awefarm::drivers
