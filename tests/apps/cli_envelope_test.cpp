// End-to-end tests of the envelope stated with every result (docs/envelope.md) and of the start
// point's structure check, on real solves: case B on a coarse grid (its peak airspeed exceeds the
// AP2 data's 32 m/s, a limit the default reading does not impose) and a small S-AWES orbit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::testing::run_cli;
using nlohmann::json;

class CliEnvelope : public awefarm::testing::TempDirTest {
 protected:
  static json read(const fs::path& p) {
    std::ifstream in(p);
    return json::parse(in);
  }
  static std::string text(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(CliEnvelope, CoarseCaseBWarnsOfItsAirspeedInEveryOutput) {
  const auto out = dir_ / "t";
  // --quiet silences progress, not warnings.
  const auto r = run_cli("table --cases B --intervals 10 --jobs 1 --quiet --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json sol = read(out / "case_B" / "solution.json");
  ASSERT_TRUE(sol["succeeded"].get<bool>());
  const double vmax = sol["summary"]["max_airspeed_m_per_s"].get<double>();
  ASSERT_GT(vmax, 32.0) << "the premise: B's coarse orbit flies faster than the AP2 data allow";

  // The envelope: the airspeed entries agree with the summary (an independent computation of the
  // same peak), the limit is the AP2 data's and is not imposed.
  double peak = 0;
  int imposed_active = 0;
  for (const auto& e : sol["envelope"]) {
    if (e["quantity"] == "airspeed") {
      EXPECT_EQ(e["upper"].get<double>(), 32.0);
      EXPECT_FALSE(e["imposed"].get<bool>());
      EXPECT_EQ(e["limit_source"], "AP2 aircraft data");
      peak = std::max(peak, e["max"].get<double>());
    }
    if (e["imposed"].get<bool>() && e["active_share"].get<double>() > 0) ++imposed_active;
    // An imposed limit is respected by a converged solve.
    if (e["imposed"].get<bool>()) EXPECT_FALSE(e["exceeded"].get<bool>()) << e.dump();
    EXPECT_GE(e["active_share"].get<double>(), 0.0);
    EXPECT_LE(e["active_share"].get<double>(), 1.0);
  }
  EXPECT_NEAR(peak, vmax, 1e-9 * vmax);
  // Paper Sec. IV-A: for the M-AWES the tether-length bound is active at the end of reel-out;
  // some imposed bound is active on part of the cycle.
  EXPECT_GT(imposed_active, 0);

  // Every warning is an exceeded entry that was not imposed or is a model assumption, and the
  // airspeed one is there, as the JSON, the table row, the CSV count and one stderr line.
  const json& ws = sol["warnings"];
  bool airspeed = false;
  for (const auto& w : ws) {
    bool found = false;
    for (const auto& e : sol["envelope"])
      if (e["quantity"] == w["quantity"] && e["where"] == w["where"])
        found = found || (e["exceeded"].get<bool>() &&
                          (!e["imposed"].get<bool>() || e["limit_source"] == "model assumption"));
    EXPECT_TRUE(found) << w.dump();
    if (w["quantity"] == "airspeed") {
      airspeed = true;
      const std::string msg = w["message"];
      EXPECT_NE(msg.find("airspeed limit not imposed"), std::string::npos) << msg;
      EXPECT_NE(msg.find("exceeds 32 m/s (AP2 aircraft data)"), std::string::npos) << msg;
      EXPECT_NE(r.out.find("warning: case B: " + msg + "\n"), std::string::npos) << r.out;
      EXPECT_NE(text(out / "case_B" / "solve.log").find("warning: " + msg + "\n"),
                std::string::npos);
    }
  }
  EXPECT_TRUE(airspeed) << ws.dump();

  const json table = read(out / "table.json");
  EXPECT_EQ(table["rows"][0]["warnings"], ws);
  EXPECT_NE(r.out.find("! " + std::to_string(ws.size()) + " warning(s)"), std::string::npos)
      << r.out;
  const std::string csv = text(out / "table.csv");
  const auto header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",detail,warnings"), std::string::npos) << header;
}

TEST_F(CliEnvelope, StartPointWithTheWrongNumberOfMultipliersIsRefused) {
  const auto s = write("small.toml", awefarm::testing::kSmallOrbitScenario);
  const auto first = dir_ / "first";
  ASSERT_EQ(run_cli("solve -q " + s.string() + " --out " + first.string()).exit_code, 0);
  const json point = read(first / "nlp_point.json");
  for (const int delta : {-1, +1}) {
    json p = point;
    if (delta < 0)
      p["lambda"].erase(p["lambda"].size() - 1);
    else
      p["lambda"].push_back(0.0);
    const auto f = dir_ / "bad_point.json";
    std::ofstream(f) << p.dump();
    const auto out = dir_ / "never";
    const auto r =
        run_cli("solve -q " + s.string() + " --start " + f.string() + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find(std::to_string(point["lambda"].size() + delta) +
                         " constraint multipliers (lambda): must match this problem's " +
                         std::to_string(point["lambda"].size()) + " NLP constraints"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
