// End-to-end tests of N-kite units (docs/model-formulation.md §1.1, §9.2.1, §9.4): bad kite
// counts, and a coarse-grid three-kite solve of case B's setting through `awefarm solve`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

class CliNKites : public awefarm::testing::TempDirTest {};

const std::string kCaseB = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/paper_case_B.toml";

TEST_F(CliNKites, BadKiteCountsExitTwoAndWriteNothing) {
  struct Case {
    const char* name;
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"zero", "--set system.architecture=multi --set system.kites=0",
       "system.kites = 0: must be an integer in [1, 6]"},
      {"seven", "--set system.architecture=multi --set system.kites=7",
       "system.kites = 7: must be an integer in [1, 6]"},
      {"non_integer", "--set system.architecture=multi --set system.kites=2.5",
       "system.kites = 2.5: must be an integer"},
      {"missing", "--set system.architecture=multi",
       "system.kites = 0: must be an integer in [1, 6]"},
      {"dual_three", "--set system.kites=3", "system.kites = 3: must be 2 with"},
  };
  for (const auto& c : cases) {
    const auto out = dir_ / c.name;
    const auto r = run_cli("solve " + kCaseB + " " + c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    // The same rule through `check` (every command reads the scenario the same way).
    const auto rc = run_cli("check " + kCaseB + " " + c.args);
    EXPECT_EQ(rc.exit_code, 2) << c.name << ": " << rc.out;
  }
  // A scenario file's own key, and the resolved problem echoes the count.
  const auto ok =
      run_cli("check " + kCaseB + " --set system.architecture=multi --set system.kites=4");
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_NE(ok.out.find("kites = 4"), std::string::npos) << ok.out;
}

// Case B's setting with the tether safety factor 10, the alternative reading of docs/beyond.md
// (measured in docs/notes/nkites-study.md: PD 11.75 MW/km², 375 iterations on 10 intervals).
TEST_F(CliNKites, ThreeKitesCoarseSolveKeepsEveryKiteInItsSector) {
  const auto out = dir_ / "n3";
  const auto r = run_cli("solve " + kCaseB +
                         " --set system.architecture=multi --set system.kites=3 --set "
                         "tether.safety_factor=10 --intervals 10 --quiet --out " +
                         out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  nlohmann::json sol;
  std::ifstream(out / "solution.json") >> sol;
  ASSERT_TRUE(sol["succeeded"].get<bool>());
  EXPECT_EQ(sol["problem"]["system"]["kites"], 3);
  // Independent check of the sector rule on the solved grid: the angle of each kite in the
  // ellipse frame, relative to φ0, lies in [2πi/3, 2π(i+1)/3] on every reel-out point.
  const auto& g = sol["grid"];
  const double te = g["theta"]["ell_elevation"]["value"], phi0 = g["theta"]["ell_theta"]["value"];
  const auto col = [&](const std::string& name) {
    return g["x"][name]["values"].get<std::vector<double>>();
  };
  const auto phase = g["phase"]["values"].get<std::vector<int>>();
  const double w = 2 * std::numbers::pi / 3;
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 2) + "1";
    const auto qx = col("q" + n + "[0]"), qy = col("q" + n + "[1]"), qz = col("q" + n + "[2]");
    ASSERT_EQ(qx.size(), phase.size());
    for (std::size_t k = 0; k < phase.size(); ++k) {
      if (phase[k] != 0) continue;
      const double yh = qy[k], zh = qz[k] * std::cos(te) - qx[k] * std::sin(te);
      double a = std::atan2(zh, yh) - phi0 - w * i;
      a = std::remainder(a - w / 2, 2 * std::numbers::pi) + w / 2;  // centred on the sector
      EXPECT_GE(a, -1e-4) << "kite " << n << " point " << k;
      EXPECT_LE(a, w + 1e-4) << "kite " << n << " point " << k;
    }
  }
  // Ellipse use: shares of π R² sin θe in (0, 1], swept more than once at most swept.
  const auto& eu = sol["ellipse_use"];
  ASSERT_TRUE(eu.is_object());
  const double R = sol["summary"]["radius_m"];
  EXPECT_NEAR(eu["ellipse_area_m2"].get<double>(), std::numbers::pi * R * R * std::sin(te),
              1e-6 * R * R);
  EXPECT_GT(eu["swept_share"].get<double>(), 0.0);
  EXPECT_LE(eu["swept_share"].get<double>(), 1.0);
  EXPECT_LE(eu["swept_more_than_once_share"].get<double>(), eu["swept_share"].get<double>());
  EXPECT_NE(r.out.find("ellipse"), std::string::npos);
}

}  // namespace
