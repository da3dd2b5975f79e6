#pragma once
/// @file solve_folder.hpp
/// "Solve one orbit and write its folder": the step behind `awefarm solve`, `awefarm case` and
/// every run of the run engine (each a child `awefarm solve`). Solves with progress on stderr,
/// verifies the optimum with IDAS (study/verification.hpp), prints the summary on stdout and
/// writes solution.json (always), trajectory.csv, nlp_point.json and the figures orbit.* and
/// timeseries.* (on success) through io::OutputDir (docs/solve.md).

#include <filesystem>
#include <string>
#include <vector>

#include "awefarm/io/output_dir.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"

namespace awefarm::drivers {

struct SolveFolderOptions {
  std::string title = "awefarm solve";  ///< the first line of the printed summary
  bool quiet = false;                   ///< no progress on stderr
};

struct SolveFolderResult {
  int exit_code = 0;  ///< 0 converged, 3 the solver failed (solution.json is a failure report)
  study::OrbitSolution solution;
  study::OrbitVerification verification;
  std::vector<std::filesystem::path> files;  ///< what was written, in `out`
};

/// Writes the folder of a solved orbit: solution.json (io::to_json with the verification)
/// always; trajectory.csv, nlp_point.json, orbit.* and timeseries.* when it succeeded. The files
/// are staged in `out` and committed together; returns their final paths.
std::vector<std::filesystem::path> write_solution_folder(
    const study::OrbitSolution& solution, const study::OrbitProblem& problem,
    const study::OrbitVerification& verification, io::OutputDir& out, bool quiet = false);

/// Solves `problem`, verifies it, prints the summary (stdout) and writes the folder `out`
/// (write_solution_folder). The summary reaches stdout before any file is written. A failed solve
/// still writes solution.json and names the failed stage on stderr.
/// @throws InputError for an unusable `out` (before the solve starts).
SolveFolderResult solve_to_folder(const study::ValidatedProblem& problem,
                                  const std::filesystem::path& out,
                                  const SolveFolderOptions& options = {});

}  // namespace awefarm::drivers
