#pragma once
/// @file pareto_run.hpp
/// `awefarm pareto` as a library function (docs/pareto.md): the PD-optimal seed, then fixed,
/// increasing R, each a run of the run engine (runs/engine.hpp) warm-started from the finished
/// point with the largest smaller R, until the flight cylinder is inactive or P̄ stops growing.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/runs/engine.hpp"
#include "awefarm/study/pareto.hpp"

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

/// A point beyond which the sweep stops: P̄ grew by less than this factor from the next smaller
/// converged radius (the cylinder stays marginally active when a larger annulus lowers the
/// induction; beyond it R buys no more power).
inline constexpr double kFrontEndPowerGain = 1.005;

/// Where the front ends: the smallest converged R whose cylinder is inactive or whose P̄ grew by
/// less than 0.5 % (kFrontEndPowerGain) from the next smaller converged radius (the seed's for
/// the first); infinity if none. `points`: the finished points by radius (seed excluded).
double front_end_radius(const study::ParetoPoint& seed,
                        const std::map<double, study::ParetoPoint>& points);

/// What a finished sweep says, from its points alone (pareto.json's numbers).
struct ParetoSummary {
  std::vector<study::ParetoPoint> points;  ///< the seed, then the finished points by radius
  bool all_converged = false;
  std::string trends;             ///< study::check_front_trends ("" when PD falls and P̄ grows)
  double front_ends_at = 0;       ///< front_end_radius [m] (infinity: not reached)
  std::vector<double> skipped;    ///< radii of the plan not solved (beyond the front's end) [m]
  double power_gain = 0;          ///< max P̄ / the seed's P̄ over the converged points
  double power_density_loss = 0;  ///< the seed's PD / min PD over the converged points
};

/// Summarises a sweep: the seed (converged), the finished points by radius and the planned
/// radii. A pure function (no files, no clock).
ParetoSummary summarise_pareto(const study::ParetoPoint& seed,
                               const std::map<double, study::ParetoPoint>& points,
                               const std::vector<double>& radii);

}  // namespace awefarm::drivers
