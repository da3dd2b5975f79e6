#pragma once
/// @file pareto_io.hpp
/// Files of `awefarm pareto`: one point read back from its solution.json, the front as
/// pareto.json / pareto.csv, and the figure of paper Fig. 4 (PD against P̄_S).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/study/pareto.hpp"

namespace awefarm::io {

/// The point a solution.json (schema awefarm.solution/1) describes; a failed solve gives a
/// point with converged = false and its failure as status.
study::ParetoPoint pareto_point_from_solution(const nlohmann::json& solution, bool seed);

/// All points with units, sorted by R (seed first when R ties).
nlohmann::json pareto_to_json(const std::vector<study::ParetoPoint>& points);
/// One point of pareto_to_json's array read back (units converted to SI).
study::ParetoPoint pareto_point_from_json(const nlohmann::json& row);
/// The points sorted by radius, the seed first among equal radii (the CSV's and the figure's
/// order).
std::vector<study::ParetoPoint> sorted_by_radius(std::vector<study::ParetoPoint> points);
/// One row per point: R, seed, status, PD, P̄_S, P̄, θe, a, ellipse ratio, iterations, time.
std::string pareto_csv(const std::vector<study::ParetoPoint>& points);

}  // namespace awefarm::io
