// Issue 30, item 4: B's whole free-cylinder power curve (13 speeds, 4–16 m/s) on a coarse grid
// of 10 intervals, end to end: every point converges and passes its IDAS verification, the
// predicted step (docs/powercurve.md "Predicted step") is taken at every point whose side has
// two operating points, and the curve is physically sensible (P̄ and PD rise with the wind, R
// stays near the design point's, no degenerate orbit). Then the predicted step's fallback: a
// rejected predicted step hands the point to the two steps, which reach exactly the point of a
// curve without the predictor; and a resumed sweep reuses every run.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::testing::read_json;
using awefarm::testing::run_cli;
using awefarm::testing::TempDirTest;
using nlohmann::json;

const std::string kCaseB = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/paper_case_B.toml";

class CliPowercurveSweep : public TempDirTest {};

TEST_F(CliPowercurveSweep, FreeCurveOfThirteenSpeedsTakesThePredictedStepAndResumes) {
  const fs::path a = dir_ / "curve";
  const std::string cmd = fmt::format(
      "powercurve {} --radius free --wind-speeds 4:16:1 --intervals 10 --jobs 2 --predictor secant "
      "--out {}",
      kCaseB, a.string());
  const auto r = run_cli(cmd + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::printf("%s", r.out.c_str());
  const json doc = read_json(a / "powercurve.json");
  const auto& pts = doc["points"];
  ASSERT_EQ(pts.size(), 13u);
  const std::size_t design = 3;  // 7 m/s, the scenario's u_ref
  ASSERT_EQ(pts[design]["wind_speed_m_per_s"].get<double>(), 7.0);
  const double r_design = pts[design]["radius_m"].get<double>();
  int iterations = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    ASSERT_TRUE(p["converged"].get<bool>()) << p.dump();
    EXPECT_EQ(p["region"], "operating");
    EXPECT_EQ(p["verified"], true) << p["wind_speed_m_per_s"];
    ASSERT_TRUE(fs::exists(a / p["folder"].get<std::string>() / "solution.json"));
    iterations += p["path_iterations"].get<int>();
    // The path: the design point cold, its neighbours (one operating point on their side) in
    // two steps, every other point predicted (kept, or rejected and then the two steps).
    const std::string path = p["path"].get<std::string>();
    const std::size_t from_design = i > design ? i - design : design - i;
    if (from_design == 0)
      EXPECT_EQ(path, "cold");
    else if (from_design == 1)
      EXPECT_EQ(path, "two steps");
    else
      EXPECT_TRUE(path.starts_with("predicted")) << path;
    // Physically sensible: the PD-optimal R moves little with the wind (17.6–20.7 m on the paper
    // grid), far from the degenerate orbit's R → ∞; θe inside (0°, 90°).
    EXPECT_GT(p["radius_m"].get<double>(), 0.7 * r_design) << p.dump();
    EXPECT_LT(p["radius_m"].get<double>(), 1.5 * r_design) << p.dump();
    EXPECT_GT(p["elevation_deg"].get<double>(), 0);
    EXPECT_LT(p["elevation_deg"].get<double>(), 90);
    if (i > 0) {  // no rating: below rated everywhere, so P̄ and PD rise with the wind speed
      EXPECT_GT(p["average_power_kW"].get<double>(), pts[i - 1]["average_power_kW"].get<double>())
          << "u = " << p["wind_speed_m_per_s"];
      EXPECT_GT(p["power_density_MW_per_km2"].get<double>(),
                pts[i - 1]["power_density_MW_per_km2"].get<double>());
    }
  }
  std::printf("all runs of the curve: %d iterations\n", iterations);

  // Resumed: every run is reused and the curve is the same.
  const auto again = run_cli(cmd + " --resume");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_NE(again.out.find("(resumed)"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find(" started"), std::string::npos) << "a resumed run was solved again";
  const json doc2 = read_json(a / "powercurve.json");
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(doc2["points"][i]["power_density_MW_per_km2"], pts[i]["power_density_MW_per_km2"]);
    EXPECT_EQ(doc2["points"][i]["path"], pts[i]["path"]);
  }
}

// The fallback: with an iteration limit of 2 the predicted step at 9 m/s (from 8 and 7 m/s)
// cannot converge; the point is then solved in the two steps from its neighbour, exactly as a
// curve without the predictor solves it.
TEST_F(CliPowercurveSweep, ARejectedPredictedStepFallsBackToTheTwoSteps) {
  const auto curve = [&](const std::string& name, const std::string& options) {
    const fs::path out = dir_ / name;
    const auto r =
        run_cli(fmt::format("powercurve {} --radius free --wind-speeds 6:9:1 --intervals 8 --jobs "
                            "2 --quiet {} --out {}",
                            kCaseB, options, out.string()));
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return out;
  };
  const fs::path fb = curve("fallback", "--predictor secant --predicted-max-iter 2");
  const fs::path off = curve("off", "--predictor off");
  const json p9 = read_json(fb / "powercurve.json")["points"][3];
  const json q9 = read_json(off / "powercurve.json")["points"][3];
  ASSERT_EQ(p9["wind_speed_m_per_s"].get<double>(), 9.0);
  ASSERT_TRUE(p9["converged"].get<bool>()) << p9.dump();
  EXPECT_TRUE(p9["path"].get<std::string>().starts_with(
      "predicted step rejected (Maximum_Iterations_Exceeded in stage 'objective')"))
      << p9["path"];
  EXPECT_EQ(p9["folder"], "points/u_009.000");
  // The rejected step keeps its folder (a failure report) and the start it was given.
  EXPECT_FALSE(read_json(fb / "points/u_009.000_predicted/solution.json")["succeeded"].get<bool>());
  EXPECT_TRUE(fs::exists(fb / "points/u_009.000_predicted_start.json"));
  // The first step only starts the second: no figures, no verification.
  const fs::path first = fb / "points/u_009.000_at_neighbour_cylinder";
  EXPECT_TRUE(read_json(first / "solution.json")["checks"]["verified"].is_null());
  EXPECT_FALSE(fs::exists(first / "orbit.png"));
  EXPECT_TRUE(fs::exists(fb / "points/u_009.000/orbit.png"));
  // The same two steps as the curve without the predictor: the same point.
  EXPECT_EQ(q9["path"], "two steps");
  EXPECT_EQ(p9["power_density_MW_per_km2"], q9["power_density_MW_per_km2"]);
  EXPECT_EQ(p9["radius_m"], q9["radius_m"]);
  EXPECT_EQ(p9["iterations"], q9["iterations"]);
  EXPECT_GT(p9["path_iterations"].get<int>(), q9["path_iterations"].get<int>());
}

}  // namespace
