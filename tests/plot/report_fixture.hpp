#pragma once
// A synthetic results folder for the report tests (no solve): table.json with rows A–E, each
// case's solution.json with a circular S-AWES orbit of radius 0.8 R in the ellipse frame, and
// one pareto.json. Shared by tests/plot/report_test.cpp and report_render_test.cpp.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

namespace awefarm::testing {

inline nlohmann::json synthetic_solution(const std::string& name, double radius) {
  using nlohmann::json;
  const int n = 40;
  const double te = 0.9;  // θe [rad]
  json qx = json::array(), qy = json::array(), qz = json::array(), phase = json::array();
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 1) / n;
    // A circle of radius 0.8 R in the ellipse frame (ŷ, ẑ) around a centre 300 m out along θe.
    const double yh = 0.8 * radius * std::cos(a), zh = 0.8 * radius * std::sin(te) * std::sin(a);
    const double d = 300;
    // ẑ = q_z cos θe − q_x sin θe with q = d (cos θe, 0, sin θe) + ẑ (−sin θe, 0, cos θe).
    qx.push_back(d * std::cos(te) - zh * std::sin(te));
    qy.push_back(yh);
    qz.push_back(d * std::sin(te) + zh * std::cos(te));
    phase.push_back(i < n / 2 ? 0 : 1);
  }
  return {
      {"schema", "awefarm.solution/1"},
      {"name", name},
      {"succeeded", true},
      {"problem",
       {{"system", {{"architecture", "single"}}},
        {"aircraft", {{"span", 5.5}}},
        {"model",
         {{"flight_cylinder", true}, {"no_overlap", false}, {"ellipse_margin", "paper"}}}}},
      {"summary",
       {{"l_t_min_m", 280.0},
        {"power_density_W_per_m2", 8.0},
        {"power_per_wing_area_W_per_m2", 2500.0}}},
      {"checks", {{"verification", {{"ran", true}, {"passed", true}, {"max_state_defect", 1e-3}}}}},
      {"grid",
       {{"theta",
         {{"ell_radius", {{"value", radius}}},
          {"ell_elevation", {{"value", te}}},
          {"ell_theta", {{"value", 0.0}}}}},
        {"x",
         {{"q10[0]", {{"values", qx}}},
          {"q10[1]", {{"values", qy}}},
          {"q10[2]", {{"values", qz}}}}},
        {"phase", {{"values", phase}}}}}};
}

/// Writes the folder: table.json, case_A..E/solution.json, sweep/pareto.json.
inline void write_synthetic_results(const std::filesystem::path& dir) {
  using nlohmann::json;
  namespace fs = std::filesystem;
  json rows = json::array();
  const std::string labels = "ABCDE";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::string l(1, labels[i]);
    fs::create_directories(dir / ("case_" + l));
    std::ofstream(dir / ("case_" + l) / "solution.json")
        << synthetic_solution("case_" + l, 20.0 + 4 * i).dump();
    rows.push_back(
        {{"case", l},
         {"system", "S-AWES"},
         {"span_m", 5.5},
         {"succeeded", true},
         {"ours",
          {{"a", 0.02},
           {"R_m", 20.0 + 4 * i},
           {"PD_MW_per_km2", 8.0},
           {"P_kW", 13.0},
           {"theta_e_deg", 50.0},
           {"period_s", 3.0}}},
         {"paper", {{"a", 0.02}, {"R_m", 20.0}, {"PD_MW_per_km2", 8.0}, {"P_kW", 11.0}}}});
  }
  std::ofstream(dir / "table.json") << json{
      {"schema", "awefarm.table/1"},
      {"settings", {{"intervals", 10}}},
      {"rows", rows}}.dump();
  json pts = json::array();
  for (int r = 20; r <= 40; r += 4)
    pts.push_back({{"radius_m", r},
                   {"converged", true},
                   {"status", "Solve_Succeeded"},
                   {"power_density_MW_per_km2", 8.0 - 0.01 * (r - 20) * (r - 20)},
                   {"power_per_wing_area_kW_per_m2", 2.5 + 0.05 * (r - 20)},
                   {"average_power_kW", 13.0 + 0.5 * (r - 20)},
                   {"elevation_deg", 50.0},
                   {"induction_factor", 0.02},
                   {"max_ellipse_ratio", 1.0},
                   {"iterations", 100},
                   {"solve_time_s", 1.0},
                   {"seed", r == 20}});
  fs::create_directories(dir / "sweep");
  std::ofstream(dir / "sweep" / "pareto.json") << json{
      {"schema", "awefarm.pareto/1"}, {"name", "sweep"},
      {"seed_radius_m", 20.0},        {"power_gain", 1.5},
      {"power_density_loss", 1.2},    {"points", pts}}.dump();
}

}  // namespace awefarm::testing
