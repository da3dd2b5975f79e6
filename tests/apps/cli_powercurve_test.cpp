// Issue 15: `awefarm powercurve` end to end on a coarse grid (paper case E, fixed cylinder,
// 8 intervals, 3 speeds): every speed converges, P̄ rises with the wind speed, R and θe stay
// those of the design point; a curve killed after its first point resumes to the same points;
// bad input is refused with exit 2 before anything is written.
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_test_util.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using awefarm::testing::read_json;
using awefarm::testing::run_cli;
using awefarm::testing::TempDirTest;
using nlohmann::json;

const std::string kScenario = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/paper_case_E.toml";
const std::string kCurve = "--wind-speeds 6:8:1 --intervals 8";

/// u → P̄ [kW] of a finished curve.
std::map<double, double> power_of(const fs::path& dir) {
  std::map<double, double> m;
  for (const auto& p : read_json(dir / "powercurve.json")["points"])
    if (p["converged"].get<bool>()) m[p["wind_speed_m_per_s"]] = p["average_power_kW"];
  return m;
}

class CliPowercurve : public TempDirTest {};

TEST_F(CliPowercurve, CaseEConvergesAtEverySpeedAndResumesAfterAKill) {
  // 1. A complete curve.
  const fs::path a = dir_ / "a";
  const auto r =
      run_cli(fmt::format("powercurve {} {} --jobs 2 --out {}", kScenario, kCurve, a.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::printf("%s", r.out.c_str());
  const json doc = read_json(a / "powercurve.json");
  EXPECT_EQ(doc["mode"], "fixed");
  EXPECT_EQ(doc["design_speed_m_per_s"].get<double>(), 7.0);  // the scenario's u_ref
  const auto& pts = doc["points"];
  ASSERT_EQ(pts.size(), 3u);
  const double theta = pts[1]["elevation_deg"].get<double>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    ASSERT_TRUE(p["converged"].get<bool>()) << p.dump();
    EXPECT_EQ(p["region"], "operating");
    EXPECT_NEAR(p["radius_m"].get<double>(), 30.4, 1e-6);        // the cylinder of the built unit
    EXPECT_NEAR(p["elevation_deg"].get<double>(), theta, 1e-6);  // θe of the design point
    EXPECT_GT(p["max_tether_stress_MPa"].get<double>(), 0);
    EXPECT_GT(p["max_reel_out_power_kW"].get<double>(), p["average_power_kW"].get<double>());
    if (i > 0)
      EXPECT_GT(p["average_power_kW"].get<double>(), pts[i - 1]["average_power_kW"].get<double>())
          << "P must rise with the wind speed";
  }
  // The annual figures: positive, a capacity factor in (0, 1), the farm N E_unit.
  const auto& an = doc["annual"];
  EXPECT_GT(an["energy_per_unit_MWh"].get<double>(), 0);
  EXPECT_GT(an["capacity_factor"].get<double>(), 0);
  EXPECT_LT(an["capacity_factor"].get<double>(), 1);
  EXPECT_NEAR(an["energy_per_km2_MWh"].get<double>(),
              an["units_per_km2"].get<int>() * an["energy_per_unit_MWh"].get<double>(), 1e-6);
  // Coverage (docs/powercurve.md): the curve ends at its first and last solved speed, the
  // resource's hours split into below + covered + above; no speed beyond the curve was found to
  // give no orbit, so hours outside it make the annual energy a lower bound, and the summary
  // says so.
  const auto& cov = doc["coverage"];
  EXPECT_EQ(cov["u_min"].get<double>(), pts[0]["wind_speed_m_per_s"].get<double>());
  EXPECT_EQ(cov["u_max"].get<double>(), pts[2]["wind_speed_m_per_s"].get<double>());
  EXPECT_NEAR(cov["share_hours_below"].get<double>() + cov["share_hours_covered"].get<double>() +
                  cov["share_hours_above"].get<double>(),
              1.0, 1e-12);
  EXPECT_GT(cov["share_hours_below"].get<double>(), 0);
  EXPECT_TRUE(cov["annual_energy_is_lower_bound"].get<bool>());
  EXPECT_NE(r.out.find("annual energy is a LOWER BOUND"), std::string::npos) << r.out;
  for (const char* f : {"powercurve.csv", "powercurve.svg", "powercurve.png", "resource.svg",
                        "resource.png", "powercurve_sweep.json"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_GT(fs::file_size(a / f), 200u) << f;
  }
  const auto rep = run_cli("report --quiet " + a.string());
  ASSERT_EQ(rep.exit_code, 0) << rep.out;
  std::ifstream html(a / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), {});
  EXPECT_NE(page.find("Power curve"), std::string::npos);
  EXPECT_NE(page.find("annual energy is a LOWER BOUND"), std::string::npos);
  EXPECT_TRUE(fs::exists(a / "report_figures" / "powercurve_1.png"));
  const auto reference = power_of(a);

  // 2. The same curve, killed (with its children) once its first point is finished.
  const fs::path b = dir_ / "b";
  std::vector<std::string> args = {AWEFARM_CLI,     "--quiet", "powercurve",  kScenario,
                                   "--wind-speeds", "6:8:1",   "--intervals", "8",
                                   "--jobs",        "1",       "--out",       b.string()};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);  // its own process group: kill it and its children
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, args[0].c_str(), nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  auto finished_points = [&] {
    int n = 0;
    if (fs::exists(b / "points"))
      for (const auto& e : fs::directory_iterator(b / "points"))
        if (!e.path().filename().string().starts_with(".tmp_")) ++n;
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (finished_points() < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GE(finished_points(), 1);
  ASSERT_LT(finished_points(), 3) << "the curve finished before it could be interrupted";
  EXPECT_FALSE(fs::exists(b / "powercurve.json")) << "an interrupted curve writes no summary";

  const auto refused =
      run_cli(fmt::format("powercurve {} {} --out {}", kScenario, kCurve, b.string()));
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.out.find("--resume"), std::string::npos) << refused.out;

  // 3. Resume: the same points, none lost or duplicated, no staging folder left.
  const auto resumed =
      run_cli(fmt::format("powercurve {} {} --resume --out {}", kScenario, kCurve, b.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("(resumed)"), std::string::npos) << resumed.out;
  const auto after = power_of(b);
  ASSERT_EQ(after.size(), reference.size());
  for (const auto& [u, p] : reference) {
    ASSERT_TRUE(after.contains(u)) << "lost point u = " << u;
    EXPECT_NEAR(after.at(u), p, 0.01 * p) << "u = " << u;
  }
  int dirs = 0;
  for (const auto& e : fs::directory_iterator(b / "points")) {
    EXPECT_FALSE(e.path().filename().string().starts_with(".")) << e.path();
    ++dirs;
  }
  EXPECT_EQ(dirs, 3);
}

// The free cylinder (case B, R optimised at each speed): the point above the design speed is
// solved first on the design point's cylinder (its own run folder, R and θe fixed there), then
// with the cylinder freed from it; the freed point improves PD on the first step and stays near
// the design radius (a direct warm start leaves for the degenerate R → ∞ orbit).
TEST_F(CliPowercurve, FreeCylinderStepsThroughTheNeighboursCylinder) {
  const std::string b_scenario = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/paper_case_B.toml";
  const fs::path a = dir_ / "free";
  const auto r = run_cli(fmt::format(
      "powercurve {} --radius free --wind-speeds 7:8:1 --intervals 8 --jobs 1 --quiet --out {}",
      b_scenario, a.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json doc = read_json(a / "powercurve.json");
  EXPECT_EQ(doc["mode"], "free");
  const auto& pts = doc["points"];
  ASSERT_EQ(pts.size(), 2u);
  ASSERT_TRUE(pts[0]["converged"].get<bool>() && pts[1]["converged"].get<bool>()) << pts.dump();
  const fs::path first = a / "points" / "u_008.000_at_neighbour_cylinder";
  ASSERT_TRUE(fs::exists(first / "solution.json"));
  const json step1 = read_json(first / "solution.json")["summary"];
  EXPECT_NEAR(step1["radius_m"].get<double>(), pts[0]["radius_m"].get<double>(), 1e-9);
  EXPECT_NEAR(step1["elevation_deg"].get<double>(), pts[0]["elevation_deg"].get<double>(), 1e-9);
  const double r8 = pts[1]["radius_m"].get<double>(), r7 = pts[0]["radius_m"].get<double>();
  EXPECT_NE(r8, r7) << "the second step frees R";
  EXPECT_LT(std::abs(r8 / r7 - 1), 0.3);
  // The fixed-cylinder orbit is feasible for the free problem and starts it, so freeing R cannot
  // make the objective worse; PD alone may differ by the share of the objective's
  // regularisation terms (measured 1.1e-3 on this grid with anticollision 3.3 b).
  const auto final_objective = [&](const fs::path& p) {
    return read_json(p / "solution.json")["stages"].back()["objective"].get<double>();
  };
  EXPECT_LE(final_objective(a / "points" / "u_008.000"), final_objective(first) + 1e-9);
  EXPECT_GT(pts[1]["power_density_MW_per_km2"].get<double>(),
            step1["power_density_W_per_m2"].get<double>() * (1 - 3e-3));
  EXPECT_GT(pts[1]["average_power_kW"].get<double>(), pts[0]["average_power_kW"].get<double>());
}

TEST_F(CliPowercurve, BadInputIsRefusedAndNothingIsWritten) {
  const fs::path out = dir_ / "out";
  struct Case {
    std::string args, field;
  };
  const std::string nocyl = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/ap2_single_power.toml";
  const std::vector<Case> cases{
      {kScenario + " --wind-speeds 8:4:1", "--wind-speeds"},   // empty range
      {kScenario + " --wind-speeds -2:4:1", "--wind-speeds"},  // negative speed
      {kScenario + " --wind-speeds 4:8:0", "--wind-speeds"},
      {nocyl + " --wind-speeds 4:8:1 --fixed-radius 30", "--fixed-radius"},  // no cylinder
      {kScenario + " --wind-speeds 4:8:1 --radius free", "ocp.fixed_radius"},
      {kScenario + " --wind-speeds 4:8:1 --radius fixed", "--radius"},
      {kScenario + " --wind-speeds 4:8:1 --fixed-radius 2", "ocp.fixed_radius"},  // < radius_min
      {kScenario + " --wind-speeds 4:8:1 --design " + kScenario, "--design"},     // not a solution
      {kScenario + " --wind-speeds 4:8:1 --set wind.u_ref=9", "--set"},
      {kScenario + " --wind-speeds 4:8:1 --set bounds.rated_power=-5", "bounds.rated_power"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(fmt::format("powercurve {} --out {}", c.args, out.string()));
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.field), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << "nothing is written for bad input: " << c.args;
  }
}

}  // namespace
