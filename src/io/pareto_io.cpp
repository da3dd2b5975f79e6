#include "awefarm/io/pareto_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "awefarm/io/orbit_io.hpp"

namespace awefarm::io {
namespace {
using nlohmann::json;

double get(const json& o, const char* key) {
  return o.is_object() && o.contains(key) && o[key].is_number() ? o[key].get<double>() : 0.0;
}

}  // namespace

std::vector<study::ParetoPoint> sorted_by_radius(std::vector<study::ParetoPoint> p) {
  std::stable_sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.radius != b.radius ? a.radius < b.radius : a.seed > b.seed;
  });
  return p;
}

study::ParetoPoint pareto_point_from_solution(const json& sol, bool seed) {
  study::ParetoPoint p;
  p.seed = seed;
  if (!sol.is_object()) {
    p.status = "unreadable solution.json";
    return p;
  }
  p.converged = sol.value("succeeded", false) && sol["summary"].is_object();
  if (sol.contains("problem") && sol["problem"]["ocp"]["fixed_radius"].is_number())
    p.radius = sol["problem"]["ocp"]["fixed_radius"].get<double>();
  p.iterations = sol.value("total_iterations", 0);
  p.solve_time = sol.value("solve_time_s", 0.0);
  p.warnings = warnings_from_json(solution_warnings(sol));
  if (p.converged) {
    const auto& s = sol["summary"];
    p.status = "converged";
    p.radius = get(s, "radius_m");
    p.power_density = get(s, "power_density_W_per_m2");
    p.power_per_wing_area = get(s, "power_per_wing_area_W_per_m2");
    p.average_power = get(s, "average_power_W");
    p.elevation_deg = get(s, "elevation_deg");
    p.induction = get(s, "induction_factor");
    p.max_ellipse_ratio = get(sol["checks"], "max_ellipse_ratio");
  } else {
    p.status = solution_failure_text(sol, "failed");
  }
  return p;
}

json pareto_to_json(const std::vector<study::ParetoPoint>& points) {
  json rows = json::array();
  for (const auto& p : sorted_by_radius(points))
    rows.push_back({{"radius_m", p.radius},
                    {"seed", p.seed},
                    {"converged", p.converged},
                    {"status", p.status},
                    {"power_density_MW_per_km2", p.power_density},
                    {"power_per_wing_area_kW_per_m2", p.power_per_wing_area / 1e3},
                    {"average_power_kW", p.average_power / 1e3},
                    {"elevation_deg", p.elevation_deg},
                    {"induction_factor", p.induction},
                    {"max_ellipse_ratio", p.max_ellipse_ratio},
                    {"cylinder_inactive", p.converged && p.cylinder_inactive()},
                    {"iterations", p.iterations},
                    {"solve_time_s", p.solve_time},
                    {"warnings", warnings_to_json(p.warnings)}});
  return rows;
}

study::ParetoPoint pareto_point_from_json(const json& p) {
  study::ParetoPoint pt;
  pt.radius = p.value("radius_m", 0.0);
  pt.seed = p.value("seed", false);
  pt.converged = p.value("converged", false);
  pt.status = p.value("status", "");
  pt.power_density = p.value("power_density_MW_per_km2", 0.0);
  pt.power_per_wing_area = 1e3 * p.value("power_per_wing_area_kW_per_m2", 0.0);
  pt.average_power = 1e3 * p.value("average_power_kW", 0.0);
  pt.elevation_deg = p.value("elevation_deg", 0.0);
  pt.induction = p.value("induction_factor", 0.0);
  pt.max_ellipse_ratio = p.value("max_ellipse_ratio", 0.0);
  pt.iterations = p.value("iterations", 0);
  pt.solve_time = p.value("solve_time_s", 0.0);
  if (p.contains("warnings")) pt.warnings = warnings_from_json(p["warnings"]);
  return pt;
}

std::string pareto_csv(const std::vector<study::ParetoPoint>& points) {
  std::string csv =
      "R_m,seed,status,PD_MW_per_km2,P_S_kW_per_m2,P_kW,theta_e_deg,a,max_ellipse_ratio,"
      "iterations,solve_time_s,warnings\n";
  for (const auto& p : sorted_by_radius(points))
    csv += fmt::format("{:.4f},{},{},{:.5f},{:.5f},{:.4f},{:.3f},{:.5f},{:.5f},{},{:.2f},{}\n",
                       p.radius, p.seed ? 1 : 0, p.converged ? "converged" : p.status,
                       p.power_density, p.power_per_wing_area / 1e3, p.average_power / 1e3,
                       p.elevation_deg, p.induction, p.max_ellipse_ratio, p.iterations,
                       p.solve_time, p.warnings.size());
  return csv;
}

}  // namespace awefarm::io
