#pragma once
/// @file pareto_run.hpp
/// `awefarm pareto` as a library function (docs/pareto.md): the PD-optimal seed, then fixed,
/// increasing R, each a run of the run engine (runs.hpp) warm-started from the finished point
/// with the largest smaller R, until the flight cylinder is inactive or P̄ stops growing.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/io/runs.hpp"

namespace awefarm::io {

struct ParetoRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/pareto";
  std::string radii = "auto";
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  std::optional<int> intervals, max_iter;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set) for every point
  /// Where the runs execute (default: local child processes; io::RunLauncher).
  std::shared_ptr<RunLauncher> launcher;
};

/// Returns 0 if the seed and every point converged, 3 otherwise, 128 + signal when interrupted.
int run_pareto(const ParetoRequest& request);

}  // namespace awefarm::io
