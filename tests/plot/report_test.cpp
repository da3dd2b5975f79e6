// `awefarm report` (plot::write_report): every inlined figure has its own ids; a result file that
// cannot be read (corrupt solution.json, garbage table.json or pareto.json) is an InputError
// naming the file, and nothing is written (issue 11 items 7 and 8).
#include "awefarm/plot/report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "awefarm/core/error.hpp"
#include "awefarm/io/output_dir.hpp"
#include "plot/report_fixture.hpp"
#include "temp_dir.hpp"

namespace awefarm::plot {
namespace {
namespace fs = std::filesystem;

class Report : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_report_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    testing::write_synthetic_results(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// Expects write_report to throw an InputError whose message names `file`, and no report.
  void expect_error_naming(const fs::path& file) {
    try {
      write_report(dir_);
      FAIL() << "no error for " << file;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir_ / "report.html"));
  }
  fs::path dir_;
};

TEST(PrefixSvgIds, PrefixesDefinitionsAndEveryKindOfReference) {
  const std::string svg =
      "<svg><defs><g id=\"glyph0-1\"/><clipPath id='clip1'/></defs>"
      "<use xlink:href=\"#glyph0-1\" x=\"1\"/><use href=\"#glyph0-1\"/>"
      "<path clip-path=\"url(#clip1)\" data-id=\"keep\" fill=\"url(#grad2)\"/></svg>";
  EXPECT_EQ(prefix_svg_ids(svg, "f2-"),
            "<svg><defs><g id=\"f2-glyph0-1\"/><clipPath id='f2-clip1'/></defs>"
            "<use xlink:href=\"#f2-glyph0-1\" x=\"1\"/><use href=\"#f2-glyph0-1\"/>"
            "<path clip-path=\"url(#f2-clip1)\" data-id=\"keep\" fill=\"url(#f2-grad2)\"/></svg>");
}

TEST_F(Report, EveryIdOfThePageIsUniqueAndEveryReferenceResolves) {
  const auto r = write_report(dir_);
  EXPECT_EQ(r.cases, 5);
  EXPECT_EQ(r.sweeps, 1);
  const std::string html = io::read_text(r.html);
  std::map<std::string, int> ids;
  const std::regex id_re(R"re(\sid="([^"]+)")re"), ref_re(R"re((?:href="#|url\(#)([^")]+))re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), id_re);
       it != std::sregex_iterator(); ++it)
    ++ids[(*it)[1]];
  ASSERT_GT(ids.size(), 100u);  // cairo's glyphs and clip paths of 5 figures
  for (const auto& [id, count] : ids) EXPECT_EQ(count, 1) << "duplicate id " << id;
  int refs = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), ref_re);
       it != std::sregex_iterator(); ++it, ++refs)
    EXPECT_TRUE(ids.contains((*it)[1])) << "dangling reference #" << (*it)[1];
  EXPECT_GT(refs, 100);
  // Each figure references only its own ids.
  for (int f = 1; f <= 5; ++f) {
    const auto b = html.find("<figure id=\"figure" + std::to_string(f) + "\">");
    ASSERT_NE(b, std::string::npos) << f;
    const auto e = html.find("</figure>", b);
    const std::string fig = html.substr(b, e - b);
    for (auto it = std::sregex_iterator(fig.begin(), fig.end(), ref_re);
         it != std::sregex_iterator(); ++it)
      EXPECT_TRUE(std::string((*it)[1]).starts_with("f" + std::to_string(f) + "-")) << (*it)[1];
  }
  // The verification verdict of each case is in Table I.
  EXPECT_NE(html.find("passed (state defect 1.0e-03)"), std::string::npos);
}

TEST_F(Report, CorruptSolutionJsonIsAnErrorNamingTheFile) {
  const auto f = dir_ / "case_C" / "solution.json";
  std::ofstream(f) << "{\"schema\": \"awefarm.solution/1\", \"succeeded\": tr";  // truncated
  expect_error_naming(f);
}

TEST_F(Report, MissingSolutionOfAConvergedCaseIsAnError) {
  const auto f = dir_ / "case_B" / "solution.json";
  fs::remove(f);
  expect_error_naming(f);
}

TEST_F(Report, SolutionWithAMalformedGridIsAnErrorNamingTheFile) {
  const auto f = dir_ / "case_A" / "solution.json";
  auto sol = testing::synthetic_solution("case_A", 20);
  sol["grid"]["x"]["q10[1]"]["values"] = "garbage";
  std::ofstream(f) << sol.dump();
  expect_error_naming(f);
}

TEST_F(Report, GarbageTableJsonIsAnErrorNamingTheFile) {
  for (const char* text :
       {"garbage", "[1, 2, 3]", "{\"rows\": 5}", "{\"rows\": [{\"case\": 7}]}"}) {
    std::ofstream(dir_ / "table.json") << text;
    expect_error_naming(dir_ / "table.json");
  }
}

TEST_F(Report, GarbageParetoJsonIsAnErrorNamingTheFile) {
  const auto f = dir_ / "sweep" / "pareto.json";
  for (const char* text : {"garbage", "{\"name\": \"x\"}", "{\"points\": [1, 2]}",
                           "{\"points\": [{\"radius_m\": 20, \"status\": 3}]}"}) {
    std::ofstream(f) << text;
    expect_error_naming(f);
  }
}

TEST_F(Report, FailedCaseWithoutSolutionIsReportedNotAnError) {
  // A case whose child never started has no solution.json: its row shows the failure.
  std::ofstream(dir_ / "table.json")
      << R"j({"schema": "awefarm.table/1", "rows": [{"case": "B", "succeeded": false,
             "paper": {"a": 0.21, "R_m": 18.4, "PD_MW_per_km2": 7.3, "P_kW": 11.0},
             "failure": "crashed (SIGKILL)"}]})j";
  fs::remove_all(dir_ / "case_B");
  const auto r = write_report(dir_);
  EXPECT_EQ(r.cases, 0);
  EXPECT_NE(io::read_text(r.html).find("crashed (SIGKILL)"), std::string::npos);
}

}  // namespace
}  // namespace awefarm::plot
