#pragma once
// A synthetic results folder for the report tests (no solve): table.json with rows A–E, each
// case's solution.json with a circular S-AWES orbit of radius 0.8 R in the ellipse frame, and
// one pareto.json; a power curve and a study. Shared by tests/plot/report_test.cpp,
// report_render_test.cpp and tests/apps/cli_report_page_test.cpp.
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
  json qx = json::array(), qy = json::array(), qz = json::array(), phase = json::array(),
       time = json::array();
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
    time.push_back(2.0 * (i + 1) / n);  // a 2 s cycle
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
        {"time", {{"unit", "s"}, {"values", time}}},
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

/// Writes dir/powercurve.json: a power curve of four wind speeds (one without an orbit), its
/// annual energy over three resource bins and its coverage of the resource.
inline void write_synthetic_powercurve(const std::filesystem::path& dir) {
  using nlohmann::json;
  std::filesystem::create_directories(dir);
  json pts = json::array();
  for (int u = 4; u <= 10; u += 2) {
    const bool ok = u > 4;
    pts.push_back({{"wind_speed_m_per_s", u},
                   {"region", ok ? "below rated" : "no orbit"},
                   {"status", ok ? "Solve_Succeeded" : "Infeasible_Problem_Detected"},
                   {"converged", ok},
                   {"average_power_kW", ok ? json(0.1 * u * u * u) : json(nullptr)},
                   {"power_density_MW_per_km2", ok ? json(0.05 * u * u * u) : json(nullptr)},
                   {"induction_factor", 0.1},
                   {"elevation_deg", 40.0},
                   {"radius_m", 30.4},
                   {"period_s", 1.6},
                   {"max_tether_force_N", 5000.0},
                   {"max_tether_stress_MPa", 300.0},
                   {"max_airspeed_m_per_s", 40.0},
                   {"verified", ok ? json(true) : json(nullptr)}});
  }
  json bins = json::array();
  for (int b = 0; b < 3; ++b)
    bins.push_back({{"from_m_per_s", 4 + 3 * b},
                    {"to_m_per_s", 7 + 3 * b},
                    {"hours_per_year", 2000.0 - 500 * b},
                    {"energy_MWh_per_year", 10.0 + 5 * b}});
  std::ofstream(dir / "powercurve.json") << json{
      {"schema", "awefarm.powercurve/1"},
      {"name", "synthetic"},
      {"mode", "fixed"},
      {"site", {{"resource", "Weibull k = 2, A = 8 m/s"}, {"reference_height_m", 100.0}}},
      {"annual",
       {{"energy_per_unit_MWh", 45.0},
        {"capacity_factor", 0.3},
        {"units_per_km2", 240},
        {"energy_per_km2_MWh", 10800.0},
        {"bins", bins}}},
      {"coverage",
       {{"u_min", 4.0},
        {"u_max", 10.0},
        {"share_hours_below", 0.12},
        {"share_hours_above", 0.05},
        {"share_hours_covered", 0.83},
        {"quantiles_covered", {0.12, 0.95}},
        {"annual_energy_is_lower_bound", true}}},
      {"points", pts}}.dump();
}

/// Writes dir/study.json: a scenario study of one factor at two levels, one run each.
inline void write_synthetic_study(const std::filesystem::path& dir) {
  using nlohmann::json;
  std::filesystem::create_directories(dir);
  json points = json::array(), runs = json::array();
  for (int i = 0; i < 2; ++i) {
    const std::string level = i == 0 ? "3" : "10";
    points.push_back({{"point", i},
                      {"settings", {{"tether.safety_factor", level}}},
                      {"converged", 1},
                      {"runs", 1},
                      {"runs_index", {i}}});
    runs.push_back({{"point", i},
                    {"outcome", "converged"},
                    {"settings", {{"tether.safety_factor", level}}},
                    {"quantities",
                     {{"PD_MW_per_km2", 8.0 - i},
                      {"P_kW", 13.0 - 2 * i},
                      {"R_m", 18.0 + i},
                      {"a", 0.2},
                      {"theta_e_deg", 44.0},
                      {"period_s", 1.3}}}});
  }
  std::ofstream(dir / "study.json") << json{
      {"schema", "awefarm.study/1"},
      {"name", "synthetic"},
      {"design", "full"},
      {"base", {{"scenario", "scenarios/paper_case_B.toml"}, {"set", json::array()}}},
      {"factors", {{{"key", "tether.safety_factor"}, {"levels", {"3", "10"}}}}},
      {"points", points},
      {"runs", runs}}.dump();
}

}  // namespace awefarm::testing
