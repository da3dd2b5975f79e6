// End-to-end tests of `awefarm farm` / `awefarm run`: exit codes, messages, files written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

class CliFarm : public awefarm::testing::TempDirTest {};

TEST_F(CliFarm, DefaultScenarioWritesJsonAndFigures) {
  const auto out = dir_ / "out";
  const auto r = run_cli("farm --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("eta_tot 20.7 %"), std::string::npos) << r.out;
  for (const char* f : {"farm.json", "farm.svg", "farm.png", "farm.pdf"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  std::ifstream in(out / "farm.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["bound_theta_45"]["pd_max_MW_per_km2"].get<double>(), 42.68, 0.01);
  EXPECT_EQ(j["layout"]["unit_count"].get<int>(), 30);
  EXPECT_EQ(j["layout"]["units"].size(), 30u);
  // Nothing but the results: the staging folder is gone.
  int n = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 4);
}

TEST_F(CliFarm, ScenarioFileWithWeibullAndOverrides) {
  const auto s = write("w.toml", R"(
[site]
air_density = 1.225
[site.wind]
kind = "weibull"
k = 2.0
A = 8.0
[farm]
elevation_deg = 35
[farm.layout]
park_diameter = 2000
unit_count = 0          # from the sizing rule
unit_diameter = 100
)");
  const auto out = dir_ / "o";
  const auto r = run_cli("farm -q " + s.string() + " --l-min 500 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(out / "farm.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["site"]["wind"]["kind"], "weibull");
  EXPECT_NEAR(j["site"]["wind"]["mean_cube_m3_per_s3"].get<double>(), 512 * std::tgamma(2.5), 1e-9);
  EXPECT_EQ(j["layout"]["unit_count"].get<int>(), 280);  // floor(0.7 · 20²)
  EXPECT_DOUBLE_EQ(j["layout"]["l_min_m"].get<double>(), 500.0);
}

struct BadCase {
  const char* name;
  const char* toml;
  const char* message;  // expected part of the error message
};

TEST_F(CliFarm, MalformedScenariosFailWithExitTwoAndWriteNothing) {
  const BadCase cases[] = {
      {"unknown_key", "[farm]\nelevaton_deg = 40\n", "farm.elevaton_deg = 40: unknown key"},
      {"unknown_table", "[frm]\nx = 1\n", "frm = "},
      {"wrong_type", "[farm.layout]\npark_diameter = \"big\"\n",
       "farm.layout.park_diameter = \"big\": must be a number (got a string)"},
      {"negative_diameter", "[farm.layout]\npark_diameter = -5.0\n",
       "farm.layout.park_diameter = -5: must be in (0, 100000] [m]"},
      {"elevation_range", "[farm]\nelevation_deg = 95\n",
       "farm.elevation_deg = 95: must be in (0, 90)"},
      {"packing_range", "[farm]\npacking_density = 1.5\n",
       "farm.packing_density = 1.5: must be in (0, 1]"},
      {"syntax", "[farm\nelevation_deg = 40\n", "TOML syntax error"},
      {"wind_kind", "[site.wind]\nkind = \"gauss\"\n",
       "site.wind.kind = \"gauss\": must be one of"},
      {"key_of_other_kind", "[site.wind]\nkind = \"cubic_mean\"\nk = 2\n",
       "site.wind.k = 2: unknown key"},
      {"table_mismatch", "[site.wind]\nkind = \"table\"\nspeeds = [4, 8]\nfrequencies = [1]\n",
       "site.wind.frequencies = 1 entries"},
      {"overfull_park", "[farm.layout]\nunit_count = 100\nunit_diameter = 100\n",
       "cannot exceed the hexagonal packing density"},
      {"negative_speed", "[site.wind]\nspeed = -7\n",
       "site.wind.speed = -7: must be in (0, 100] [m/s]"},
  };
  for (const auto& c : cases) {
    const auto s = write(std::string(c.name) + ".toml", c.toml);
    const auto out = dir_ / (std::string("out_") + c.name);
    const auto r = run_cli("farm " + s.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": got " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": output folder was created";
  }
}

TEST_F(CliFarm, BadCommandLineFailsWithExitTwo) {
  EXPECT_EQ(run_cli("farm --elevation abc").exit_code, 2);
  EXPECT_EQ(run_cli("farm /no/such/file.toml").exit_code, 2);
  EXPECT_EQ(run_cli("nosuchcommand").exit_code, 2);
  const auto out = dir_ / "o";
  const auto r = run_cli("farm --unit-diameter -3 --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("farm.layout.unit_diameter = -3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliFarm, ExistingOutputFolderKeepsOtherFiles) {
  const auto out = dir_ / "keep";
  fs::create_directories(out);
  std::ofstream(out / "mine.txt") << "x";
  ASSERT_EQ(run_cli("farm -q --out " + out.string()).exit_code, 0);
  EXPECT_TRUE(fs::exists(out / "mine.txt"));
  EXPECT_TRUE(fs::exists(out / "farm.json"));
  // A failing run into the same folder leaves the earlier results untouched.
  const auto before = fs::last_write_time(out / "farm.json");
  EXPECT_EQ(run_cli("farm --elevation 100 --out " + out.string()).exit_code, 2);
  EXPECT_EQ(fs::last_write_time(out / "farm.json"), before);
}

}  // namespace
