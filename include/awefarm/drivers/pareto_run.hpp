#pragma once
/// @file pareto_run.hpp
/// `awefarm pareto` as a library function (docs/pareto.md): the PD-optimal seed, then fixed,
/// increasing R, each a run of the run engine (runs/engine.hpp) warm-started from the finished
/// point with the largest smaller R, until the flight cylinder is inactive or P̄ stops growing.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/runs/engine.hpp"

namespace awefarm::drivers {

struct ParetoRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/pareto";
  std::string radii = "auto";
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  std::optional<int> intervals, max_iter;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set) for every point
  /// Where the runs execute (default: local child processes; runs::RunLauncher).
  std::shared_ptr<runs::RunLauncher> launcher;
};

/// Returns 0 if the seed and every point converged, 3 otherwise, 128 + signal when interrupted.
int run_pareto(const ParetoRequest& request);

}  // namespace awefarm::drivers
