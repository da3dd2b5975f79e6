// `awefarm case` / `awefarm table`: bad input is rejected before anything runs or is written.
#include <gtest/gtest.h>

#include "cli_test_util.hpp"
#include "png_size.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

TEST(CliTable, BadInputExitsTwoAndWritesNothing) {
  const auto dir = fs::temp_directory_path() / "awefarm_cli_table_test";
  fs::remove_all(dir);
  struct Case {
    std::string args, message;
  } cases[] = {
      {"case Z", "case = Z: must be one of A, B, C, D, E"},
      {"case B --u-ref -3", "--u-ref = -3: must be > 0"},
      {"case B --intervals 2", "--intervals = 2: must be in [4, 2000]"},
      {"table --cases A,Q", "--cases = Q: must be one of A, B, C, D, E"},
      {"table --cases ,", "--cases = ,: must list at least one"},
      {"table --cases B --jobs -1", "--jobs = -1: must be >= 0"},
      {"table --cases B,B", "--cases = B,B: lists case B twice"},
      {"table --cases B --u-ref inf", "wind.u_ref = inf"},
      {"table --cases B --set bounds.bogus=1", "bounds.bogus = 1: unknown key"},
      {"table --cases B --set model.acceleration_limit=3", "model.acceleration_limit = 3: must be true or false"},
      {"case B --set wind.u_ref=-1", "wind.u_ref = -1: must be > 0"},
      {"case B --set nodot=1", "--set = nodot=1: KEY must name a table and a key"},
  };
  for (const auto& c : cases) {
    const auto out = dir / "out";
    const auto r = run_cli(c.args + " --out " + out.string());
    const int rc = r.exit_code;
    const std::string& text = r.out;
    EXPECT_EQ(rc, 2) << c.args << ": " << text;
    EXPECT_NE(text.find(c.message), std::string::npos) << c.args << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(dir);
}

}  // namespace

// The README's main job (`awefarm run` = case B beside the paper) end to end on a coarse grid:
// the row is printed with the published values, table.json/csv and the case's files are written.
TEST(CliTable, MainJobSolvesCaseBBesideThePaper) {
  const auto out = fs::temp_directory_path() / "awefarm_cli_run_test";
  fs::remove_all(out);
  const auto r = run_cli("run --quiet --intervals 8 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("( 7.3)"), std::string::npos) << "paper PD beside ours: " << r.out;
  EXPECT_NE(r.out.find("(  11.0)"), std::string::npos) << "paper P beside ours: " << r.out;
  for (const char* f : {"table.json", "table.csv", "case_B/solution.json", "case_B/orbit.png",
                        "case_B/solve.log", "case_B/run.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "table.json");
  const auto doc = nlohmann::json::parse(in);
  const auto& row = doc["rows"][0];
  EXPECT_EQ(row["case"], "B");
  EXPECT_TRUE(row["succeeded"].get<bool>());
  EXPECT_LT(row["ours"]["pd_identity_error"].get<double>(), 1e-9);
  std::printf("%s", r.out.c_str());

  // `awefarm report` on the finished table: Fig. 2 (case B alone: one panel), Fig. 1 with d = 2R.
  const auto rep = run_cli("report --quiet " + out.string());
  ASSERT_EQ(rep.exit_code, 0) << rep.out;
  std::ifstream html(out / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<svg"), std::string::npos) << "figures are inlined";
  EXPECT_NE(page.find("Table I"), std::string::npos);
  EXPECT_NE(page.find("d = 2R"), std::string::npos);
  EXPECT_EQ(awefarm::testing::png_size(out / "report_figures" / "fig2_trajectories_small.png"),
            (std::pair<std::uint32_t, std::uint32_t>{520, 560}));
  EXPECT_GT(fs::file_size(out / "report_figures" / "fig1_farm_computed_unit.svg"), 1000u);
  // A case that is not in the table is refused.
  const auto nofarm = run_cli("report --farm-case D " + out.string());
  EXPECT_EQ(nofarm.exit_code, 2) << nofarm.out;
  EXPECT_NE(nofarm.out.find("--farm-case = D"), std::string::npos) << nofarm.out;
  fs::remove_all(out);
}

TEST(CliTable, ReportNeedsResults) {
  const auto dir = fs::temp_directory_path() / "awefarm_cli_report_empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto r = run_cli("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("holds neither a table.json"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir)) << "nothing written";
  fs::remove_all(dir);
}
