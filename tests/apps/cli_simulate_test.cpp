// End-to-end tests of `awefarm simulate`: exit codes, messages, files written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

class CliSimulate : public awefarm::testing::TempDirTest {};

std::vector<std::string> csv_header(const fs::path& p, int* rows) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  *rows = 0;
  while (std::getline(in, line)) ++*rows;
  return cols;
}

TEST_F(CliSimulate, ExampleScenariosWriteCsvAndJson) {
  struct Case {
    const char* file;
    int n_cols;  // time + n_x + n_z + outputs + energy
    int n_rows;
  } cases[] = {{"simulate_single.toml", 1 + 23 + 1 + 8 + 1, 161},
               {"simulate_dual.toml", 1 + 50 + 3 + 16 + 1, 101}};
  for (const auto& c : cases) {
    const auto out = dir_ / c.file;
    const auto r = run_cli("simulate " + std::string(AWEFARM_SOURCE_DIR) + "/scenarios/" + c.file +
                           " --out " + out.string() + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << c.file << ": " << r.out;
    EXPECT_EQ(r.out.find("[simulate]"), std::string::npos) << "--quiet: " << r.out;
    EXPECT_NE(r.out.find("IDAS: "), std::string::npos) << r.out;
    int rows = 0;
    const auto cols = csv_header(out / "trajectory.csv", &rows);
    EXPECT_EQ(static_cast<int>(cols.size()), c.n_cols) << c.file;
    EXPECT_EQ(rows, c.n_rows) << c.file;
    EXPECT_EQ(cols.front(), "time [s]");
    EXPECT_EQ(cols[1], "q10[0] [m]");
    EXPECT_EQ(cols.back(), "energy [J]");
    EXPECT_NE(std::find(cols.begin(), cols.end(), "tension10 [N]"), cols.end());
    EXPECT_NE(std::find(cols.begin(), cols.end(), "power [W]"), cols.end());
    EXPECT_NE(std::find(cols.begin(), cols.end(), "l_t [m]"), cols.end());
    std::ifstream in(out / "trajectory.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["schema"], "awefarm.simulate/1");
    EXPECT_EQ(j["rows"].size(), static_cast<std::size_t>(c.n_rows));
    EXPECT_EQ(j["columns"].size(), static_cast<std::size_t>(c.n_cols));
    EXPECT_GT(j["stats"]["steps"].get<int>(), 10);
    // Invariants stay small over the run (docs/model-formulation.md §5.6).
    EXPECT_LT(j["summary"]["invariants_max"]["RtR_minus_I"].get<double>(), 1e-4);
    int n = 0;
    for (const auto& e : fs::directory_iterator(out)) {
      (void)e;
      ++n;
    }
    EXPECT_EQ(n, 2) << "only the two result files, no staging folder";
  }
}

TEST_F(CliSimulate, TabulatedControlsSwitchTheReelAcceleration) {
  // l̈_t = u_ddl_t (docs/model-formulation.md §5.5): 0 for 1 s, then 2 m/s² → l_t(2 s) = 300 + 1 m.
  const auto s = write("t.toml", R"(
[system]
architecture = "single"
aerodynamics = false
tether_drag = false
gravity = false
[initial]
tether_length = 300
ground_speed = 20
[controls]
kind = "table"
times = [0, 1]
ddl_t = [0, 2]
[simulation]
t_end = 2
output_step = 0.5
rtol = 1e-9
atol = 1e-9
)");
  const auto out = dir_ / "o";
  const auto r = run_cli("simulate -q " + s.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream in(out / "trajectory.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["summary"]["final_state"]["l_t"].get<double>(), 301.0, 1e-5);  // rtol 1e-9
  EXPECT_NEAR(j["summary"]["final_state"]["dl_t"].get<double>(), 2.0, 1e-6);
  EXPECT_EQ(j["stats"]["restarts"].get<int>(), 1);
}

struct BadCase {
  const char* name;
  const char* toml;
  const char* message;  // expected part of the error message
};

TEST_F(CliSimulate, MalformedScenariosFailWithExitTwoAndWriteNothing) {
  const BadCase cases[] = {
      {"unknown_key", "[initial]\nelevaton_deg = 40\n", "initial.elevaton_deg = 40: unknown key"},
      {"unknown_table", "[sim]\nt_end = 1\n", "sim = "},
      {"wrong_type", "[system]\nspan = \"big\"\n",
       "system.span = \"big\": must be a number (got a string)"},
      {"negative_span", "[system]\nspan = -3\n", "system.span = -3: must be > 0 [m]"},
      {"zero_diameter", "[tether]\ndiameter = 0\n",
       "tether.diameter = 0: must be in [1e-06, 1] [m]"},
      {"architecture", "[system]\narchitecture = \"triple\"\n",
       "system.architecture = \"triple\": must be one of"},
      {"profile", "[system]\nprofile = \"p99\"\n", "system.profile = "},
      {"secondary_on_single", "[tether]\nsecondary_length = 20\n",
       "tether.secondary_length = 20: unknown key"},
      {"elevation", "[initial]\nelevation_deg = 95\n",
       "initial.elevation_deg = 95: must be in (0, 90)"},
      {"t_end", "[simulation]\nt_end = -1\n",
       "simulation.t_end = -1: must be in [1e-06, 1e+06] [s]"},
      {"rtol", "[simulation]\nrtol = 0\n", "simulation.rtol = 0: must be in [1e-14, 0.1]"},
      {"controls_kind", "[controls]\nkind = \"ramp\"\n",
       "controls.kind = \"ramp\": must be one of"},
      {"controls_length", "[controls]\nkind = \"table\"\ntimes = [0, 1]\nddl_t = [0]\n",
       "controls.ddl_t = 1 entries: must have 2 entries"},
      {"controls_order", "[controls]\nkind = \"table\"\ntimes = [0, 2, 1]\n",
       "controls.times[2] = 1: must be > the previous time"},
      {"controls_scalar_in_table", "[controls]\nkind = \"table\"\ntimes = [0]\nddl_t = 1\n",
       "controls.ddl_t = 1: must be an array of numbers"},
      {"syntax", "[system\nspan = 5\n", "TOML syntax error"},
      {"max_steps", "[simulation]\nmax_steps = 0\n", "simulation.max_steps = 0: must be > 0"},
  };
  for (const auto& c : cases) {
    const auto s = write(std::string(c.name) + ".toml", c.toml);
    const auto out = dir_ / (std::string("out_") + c.name);
    const auto r = run_cli("simulate " + s.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": got " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.name << ": output folder was created";
  }
}

TEST_F(CliSimulate, SolverFailureExitsThreeAndWritesNothing) {
  const auto s = write("f.toml", "[simulation]\nt_end = 10\nmax_steps = 5\n");
  const auto out = dir_ / "o";
  const auto r = run_cli("simulate " + s.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("IDA_TOO_MUCH_WORK"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliSimulate, BadCommandLineFailsWithExitTwo) {
  EXPECT_EQ(run_cli("simulate").exit_code, 2);
  EXPECT_EQ(run_cli("simulate /no/such/file.toml").exit_code, 2);
}

}  // namespace
