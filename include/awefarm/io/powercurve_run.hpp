#pragma once
/// @file powercurve_run.hpp
/// `awefarm powercurve` as a library function (docs/powercurve.md): the orbit re-optimised at
/// each wind speed u_ref, each a run of the run engine (runs.hpp) warm-started from the
/// neighbouring converged speed: first the design point (the speed nearest the scenario's
/// u_ref), then outward both ways. Two modes: the flight cylinder fixed (R and θe of a design
/// point: a unit of a built farm) or free (the PD-optimal design at each speed). The curve is
/// combined with a wind resource into annual energy per unit, capacity factor and annual energy
/// per km² of the farm layout, beside a conventional farm.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/io/figure.hpp"
#include "awefarm/io/runs.hpp"
#include "awefarm/study/power_curve.hpp"

namespace awefarm::io {

struct PowercurveRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/powercurve";
  std::string wind_speeds;  ///< FROM:TO:STEP [m/s] (required)
  /// The cylinder: "" (default: fixed if the scenario fixes R or --fixed-radius/--design is
  /// given, free otherwise) or "free".
  std::string radius;
  std::optional<double> fixed_radius;   ///< --fixed-radius R [m]
  std::optional<double> elevation_deg;  ///< --elevation θe [deg] (fixed mode)
  std::filesystem::path design;         ///< --design solution.json: R and θe of a design point
  std::filesystem::path site;  ///< --site: a farm scenario ([site], [farm] packing_density)
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  std::optional<int> intervals, max_iter;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set) for every point
  std::shared_ptr<RunLauncher> launcher;
};

/// Returns 0 if the design point converged (the curve is written; points beyond its ends are
/// marked in the files), 3 if it did not, 128 + signal when interrupted.
/// @throws InputError (nothing written) for bad input.
int run_powercurve(const PowercurveRequest& request);

/// One point from its solution.json at wind speed `u` (a missing solution: status only).
study::PowerCurvePoint powercurve_point_from_solution(const nlohmann::json& solution, double u);

/// The figures of a powercurve.json document: P̄ and PD against the wind speed; the resource
/// histogram (hours per bin) with the unit's energy per bin.
Figure powercurve_figure(const nlohmann::json& doc);
Figure resource_figure(const nlohmann::json& doc);

}  // namespace awefarm::io
