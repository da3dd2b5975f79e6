#pragma once
/// @file pareto_io.hpp
/// Files of `awefarm pareto`: one point read back from its solution.json, the front as
/// pareto.json / pareto.csv, and the figure of paper Fig. 4 (PD against P̄_S).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/io/figure.hpp"
#include "awefarm/study/pareto.hpp"

namespace awefarm::io {

/// The point a solution.json (schema awefarm.solution/1) describes; a failed solve gives a
/// point with converged = false and its failure as status.
study::ParetoPoint pareto_point_from_solution(const nlohmann::json& solution, bool seed);

/// All points with units, sorted by R (seed first when R ties).
nlohmann::json pareto_to_json(const std::vector<study::ParetoPoint>& points);
/// One point of pareto_to_json's array read back (units converted to SI).
study::ParetoPoint pareto_point_from_json(const nlohmann::json& row);
/// One row per point: R, seed, status, PD, P̄_S, P̄, θe, a, ellipse ratio, iterations, time.
std::string pareto_csv(const std::vector<study::ParetoPoint>& points);

/// One front of the figure.
struct ParetoFront {
  std::string label;
  std::vector<study::ParetoPoint> points;
};
/// A labelled point (e.g. a Table I case) drawn on top of the fronts.
struct MarkedPoint {
  std::string label;
  double power_per_wing_area = 0, power_density = 0;  ///< [W/m²], [W/m²]
};
/// Paper Fig. 4: PD [MW/km²] against P̄_S [kW/m²], one line per front (converged points only),
/// marked points labelled.
Figure pareto_figure(const std::vector<ParetoFront>& fronts,
                     const std::vector<MarkedPoint>& marks = {});

}  // namespace awefarm::io
