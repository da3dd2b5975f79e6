// drivers::summarise_table on hand-made run records (no solve): the rows beside the paper's
// Table I, the PD identity re-derived from the reported numbers, failed cases, the CSV's check
// columns and the settings block.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "awefarm/drivers/table_run.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace awefarm::drivers {
namespace {

using nlohmann::json;

/// A converged case whose solution reports a, R [m], PD [W/m²], P̄ [W] (and no packing density:
/// the paper's 0.7 applies).
runs::RunRecord converged(char label, double a, double r, double pd, double p_w) {
  runs::RunRecord rec;
  rec.spec.id = std::string("case_") + label;
  rec.spec.tag = {{"case", std::string(1, label)}};
  rec.outcome = runs::RunOutcome::kConverged;
  rec.exit_code = 0;
  rec.solution = {{"succeeded", true},
                  {"summary",
                   {{"induction_factor", a},
                    {"radius_m", r},
                    {"power_density_W_per_m2", pd},
                    {"average_power_W", p_w},
                    {"elevation_deg", 30.0},
                    {"period_s", 12.5}}},
                  {"problem", {{"ocp", json::object()}}},
                  {"checks",
                   {{"max_path_violation", 1e-9},
                    {"max_dae_residual", 2e-10},
                    {"verified", true},
                    {"verification", {{"passed", true}}}}},
                  {"stages", json::array({{{"ipopt_status", "Solve_Succeeded"}}})},
                  {"total_iterations", 321},
                  {"solve_time_s", 4.5}};
  return rec;
}

TEST(TableSummary, ConvergedCaseBesideThePaper) {
  // PD = ρ_circle P̄/(π R²) with ρ = 0.7, P̄ = 10 kW, R = 50 m: 2.8/π W/m² (hand calculation).
  const double pd = 2.8 / std::numbers::pi;
  const auto& b = study::paper_row('B');
  const auto s = summarise_table({converged('B', 1.1 * b.induction, 50, pd, 1e4)}, {});
  EXPECT_TRUE(s.all_converged);
  ASSERT_EQ(s.doc["rows"].size(), 1u);
  const json& row = s.doc["rows"][0];
  EXPECT_EQ(row["case"], "B");
  EXPECT_EQ(row["status"], "converged");
  EXPECT_NEAR(row["ours"]["pd_identity_error"].get<double>(), 0.0, 1e-14);
  EXPECT_NEAR(row["ours"]["P_kW"].get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(row["relative_difference"]["a"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(row["relative_difference"]["R"].get<double>(), (50 - b.radius) / b.radius, 1e-12);
  EXPECT_EQ(row["iterations"], 321);
  EXPECT_EQ(row["paper"]["R_m"].get<double>(), b.radius);
  // The CSV: header with the check columns (nested checks flattened), one row per case.
  const auto nl = s.csv.find('\n');
  const std::string header = s.csv.substr(0, nl);
  EXPECT_NE(header.find(",check.max_path_violation"), std::string::npos);
  EXPECT_NE(header.find(",check.verification.passed"), std::string::npos);
  EXPECT_EQ(s.csv.rfind("B,M-AWES,", nl + 1), nl + 1);
  EXPECT_NE(s.text.find("IDAS verification passed"), std::string::npos);
}

TEST(TableSummary, ThePdIdentityCatchesAnInconsistentReport) {
  // A solution that reports PD = 1 W/m² for P̄ = 10 kW at R = 50 m: |2.8/π − 1| / 1.
  const auto s = summarise_table({converged('A', 0.2, 50, 1.0, 1e4)}, {});
  EXPECT_NEAR(s.doc["rows"][0]["ours"]["pd_identity_error"].get<double>(),
              1.0 - 2.8 / std::numbers::pi, 1e-12);
}

TEST(TableSummary, AFailedCaseIsARowWithItsLog) {
  runs::RunRecord failed;
  failed.spec.id = "case_C";
  failed.spec.tag = {{"case", "C"}};
  failed.outcome = runs::RunOutcome::kFailed;
  failed.exit_code = 3;
  failed.detail = "Maximum_Iterations_Exceeded in stage 'final'";
  const auto s =
      summarise_table({converged('B', 0.3, 20, 2.8 / std::numbers::pi * 6.25, 1e4), failed}, {});
  EXPECT_FALSE(s.all_converged);
  EXPECT_FALSE(s.doc["all_converged"].get<bool>());
  const json& row = s.doc["rows"][1];
  EXPECT_FALSE(row["succeeded"].get<bool>());
  EXPECT_EQ(row["outcome"], "failed");
  EXPECT_EQ(row["failure"], failed.detail + " (see case_C/solve.log)");
  EXPECT_FALSE(row.contains("ours"));
  // Its CSV line has the status and the paper's values but no numbers of ours.
  EXPECT_NE(s.csv.find("\nC,S-AWES,"), std::string::npos);
  EXPECT_NE(s.csv.find(",failed,Maximum_Iterations_Exceeded in stage 'final'"), std::string::npos);
}

TEST(TableSummary, SettingsBlockNamesTheDefaultsAndOverrides) {
  io::CaseSettings st;
  st.overrides = {"bounds.ddl_t_max=8"};
  st.max_iter = 50;
  const auto s = summarise_table({}, st);
  const json& set = s.doc["settings"];
  EXPECT_EQ(set["u_ref_m_per_s"].get<double>(), study::PaperSettings{}.u_ref);
  EXPECT_EQ(set["intervals"], "paper (40 / 100)");
  EXPECT_EQ(set["max_iter"], 50);
  EXPECT_EQ(set["overrides"], json::array({"bounds.ddl_t_max=8"}));
  EXPECT_EQ(set["omega_max_deg_per_s"].get<double>(), 360.0);
  EXPECT_TRUE(s.all_converged);  // no case, none failed
}

}  // namespace
}  // namespace awefarm::drivers
