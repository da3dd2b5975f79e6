#pragma once
/// @file solve_folder.hpp
/// `awefarm solve` as library functions: one orbit solved and its folder written (solution.json
/// with the IDAS verification and the multi-start report, trajectory.csv, nlp_point.json, the
/// figures; docs/solve.md). The CLI's `solve`, the run engine's thread backend (each run an
/// in-process `awefarm solve`) and the Python package's Solution.save all call these.

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"

namespace awefarm::io {

/// The options of `awefarm solve` (docs/solve.md).
struct SolveRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/solve";
  std::optional<int> max_iter, intervals, starts;
  std::optional<double> fixed_radius;
  std::filesystem::path start;         ///< nlp_point.json to start from ("" = the guess)
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set)
};

/// The problem of a request, checked once, complete (the scenario with its options applied).
/// @throws InputError for any bad input (nothing is written).
study::ValidatedProblem solve_request_problem(const SolveRequest& request);

/// Where a solve prints: `out` gets the summary and the file list (the command's stdout), `err`
/// the progress and the failure line (its stderr; none when `quiet`). `keep_going` (if set) is
/// asked at every IPOPT iteration; false stops the solve (IPOPT User_Requested_Stop).
struct SolveOutput {
  std::FILE* out = stdout;
  std::FILE* err = stderr;
  bool quiet = false;
  std::function<bool()> keep_going;
};

/// solution.json's document as `awefarm solve` writes it: io::to_json with the verification and,
/// for a multi-start solve, every start ("starts", the best marked).
nlohmann::json solution_document(const study::OrbitSolution& solution,
                                 const study::OrbitProblem& problem,
                                 const study::OrbitVerification& verification);

/// Writes `doc` as solution.json and, for a converged solve, trajectory.csv, nlp_point.json and
/// (`figures`) orbit.* and timeseries.* into `out_dir`, all or nothing (io::OutputDir); `progress`
/// (if not null) gets the "drawing the figures" line. Returns the paths.
std::vector<std::filesystem::path> write_solution_files(const study::OrbitSolution& solution,
                                                        const study::OrbitProblem& problem,
                                                        const nlohmann::json& doc,
                                                        const std::filesystem::path& out_dir,
                                                        bool figures = true,
                                                        std::FILE* progress = nullptr);

/// Solves `problem`, verifies the optimum, writes its folder (write_solution_files) and prints
/// as `awefarm solve` does; returns 0 on success and 3 on a solver failure.
int solve_and_write(const study::ValidatedProblem& problem, const std::filesystem::path& out_dir,
                    const SolveOutput& output, const std::string& title = "awefarm solve");

/// The run engine's child command line, run in-process (the thread backend's job,
/// io::thread_launcher): `argv` = {exe, "solve", SCENARIO, --out DIR, [--set KEY=VALUE]...,
/// [--intervals N], [--max-iter N], [--fixed-radius R], [--starts N], [--start FILE]}, printing
/// what `awefarm solve` prints on stdout to `out` and on stderr to `err`; `stop` (a signal number,
/// 0 none) stops the solve. Returns the command's exit code (2 with `awefarm: error: ...` for
/// bad input).
int solve_command(const std::vector<std::string>& argv, std::FILE* out, std::FILE* err,
                  const std::atomic<int>& stop);

}  // namespace awefarm::io
