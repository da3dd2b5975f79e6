// `awefarm report DIR` end to end: a result it cannot read is exit 2 with the file named, and
// nothing is written; a readable folder gives report.html (issue 11 item 8).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_test_util.hpp"
#include "plot/report_fixture.hpp"

namespace awefarm::testing {
namespace {
namespace fs = std::filesystem;

class CliReport : public TempDirTest {};

TEST_F(CliReport, CorruptSolutionJsonExitsTwoNamingTheFile) {
  write_synthetic_results(dir_);
  const auto bad = dir_ / "case_D" / "solution.json";
  std::ofstream(bad) << "not json";
  const auto r = run_cli("report " + dir_.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "report_figures"));
}

TEST_F(CliReport, GarbageParetoJsonExitsTwoNamingTheFile) {
  write("pareto.json", "{\"points\": \"none\"}");
  const auto r = run_cli("report " + dir_.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find((dir_ / "pareto.json").string()), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "report.html"));
}

TEST_F(CliReport, ReadableFolderGivesTheReport) {
  write_synthetic_results(dir_);
  const auto r = run_cli("report " + dir_.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("5 case(s), 1 sweep(s)"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "report.html"));
}

TEST_F(CliReport, APageWithoutPrintFiguresLeavesNoFigureFolder) {
  // A table's report has print figures; a single solution's has none, and the figures of the
  // earlier report in the same folder must not pass for its own.
  write_synthetic_results(dir_);
  ASSERT_EQ(run_cli("report " + dir_.string() + " --quiet").exit_code, 0);
  ASSERT_FALSE(fs::is_empty(dir_ / "report_figures"));
  const fs::path one = dir_ / "one";
  fs::create_directories(one);
  fs::copy(dir_ / "case_B" / "solution.json", one / "solution.json");
  fs::copy(dir_ / "report_figures", one / "report_figures");
  const auto r = run_cli("report " + one.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(one / "report.html"));
  EXPECT_FALSE(fs::exists(one / "report_figures")) << "the older report's figures were kept";
}

}  // namespace
}  // namespace awefarm::testing
