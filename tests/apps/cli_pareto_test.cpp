// Issue 6: `awefarm pareto` end to end on a small sweep (paper case A, S-AWES, 8 intervals,
// 3 radii): every point converges, PD falls and P̄ rises with R beyond R* (the physics), the
// figure is written at its size, and a sweep killed after its first point resumes to the same
// set of points, none lost and none duplicated.
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "cli_test_util.hpp"
#include "png_size.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using awefarm::testing::png_size;
using awefarm::testing::read_json;
using awefarm::testing::run_cli;
using awefarm::testing::TempDirTest;
using nlohmann::json;

const std::string kScenario = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/paper_case_A.toml";
const std::string kSweep = "--intervals 8 --radii 3 --jobs 2";

/// R → (PD, P̄) of the non-seed points of a finished sweep; fails on a duplicate radius.
std::map<double, std::pair<double, double>> points_of(const fs::path& dir) {
  std::map<double, std::pair<double, double>> m;
  const json doc = read_json(dir / "pareto.json");
  for (const auto& p : doc["points"]) {
    if (p["seed"].get<bool>()) continue;
    const double r = p["radius_m"];
    EXPECT_FALSE(m.contains(r)) << "duplicate point R = " << r;
    m[r] = {p["power_density_MW_per_km2"], p["average_power_kW"]};
  }
  return m;
}

class CliPareto : public TempDirTest {};

TEST_F(CliPareto, SmallSweepConvergesWithPhysicalTrendsAndResumesAfterAKill) {
  // 1. A complete sweep.
  const fs::path a = dir_ / "a";
  const auto r = run_cli(fmt::format("pareto {} {} --out {}", kScenario, kSweep, a.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json doc = read_json(a / "pareto.json");
  ASSERT_TRUE(doc["all_converged"].get<bool>()) << r.out;
  const auto& pts = doc["points"];
  ASSERT_EQ(pts.size(), 4u) << "seed + 3 radii";
  EXPECT_TRUE(pts[0]["seed"].get<bool>());
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const auto& p0 = pts[i - 1];
    const auto& p1 = pts[i];
    EXPECT_GT(p1["radius_m"].get<double>(), p0["radius_m"].get<double>());
    // Beyond the PD-optimal radius: PD non-increasing, P̄ non-decreasing (0.1 % slack).
    EXPECT_LE(p1["power_density_MW_per_km2"].get<double>(),
              p0["power_density_MW_per_km2"].get<double>() * 1.001);
    EXPECT_GE(p1["average_power_kW"].get<double>(), p0["average_power_kW"].get<double>() * 0.999);
    // P̄_S = P̄ / (|K| S) with one AP2 (S = 3 m²).
    EXPECT_NEAR(p1["power_per_wing_area_kW_per_m2"].get<double>(),
                p1["average_power_kW"].get<double>() / 3.0, 1e-9);
  }
  std::printf("%s", r.out.c_str());
  for (const char* f : {"pareto.csv", "pareto.svg", "pareto.png", "pareto.pdf", "sweep.json"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_GT(fs::file_size(a / f), 200u) << f;
  }
  // One column, 3.5 in × 3.2 in at 300 px per inch (docs/figures.md).
  EXPECT_EQ(png_size(a / "pareto.png"), (std::pair<std::uint32_t, std::uint32_t>{1050, 960}));
  // The report of the sweep: Fig. 4 with the front.
  const auto rep = run_cli("report --quiet " + a.string());
  ASSERT_EQ(rep.exit_code, 0) << rep.out;
  EXPECT_EQ(png_size(a / "report_figures" / "fig4_pareto.png"),
            (std::pair<std::uint32_t, std::uint32_t>{1050, 960}));
  const auto reference = points_of(a);
  ASSERT_EQ(reference.size(), 3u);

  // 2. The same sweep, killed (with its children) once its first point is finished.
  const fs::path b = dir_ / "b";
  std::vector<std::string> args = {AWEFARM_CLI,   "--quiet", "pareto",  kScenario,
                                   "--intervals", "8",       "--radii", "3",
                                   "--jobs",      "1",       "--out",   b.string()};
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
  ASSERT_LT(finished_points(), 3) << "the sweep finished before it could be interrupted";
  EXPECT_FALSE(fs::exists(b / "pareto.json")) << "an interrupted sweep writes no front";

  // Without --resume the folder is refused (nothing is overwritten).
  const auto refused = run_cli(fmt::format("pareto {} {} --out {}", kScenario, kSweep, b.string()));
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.out.find("--resume"), std::string::npos) << refused.out;
  // Resuming with other settings is refused too.
  const auto other = run_cli(
      fmt::format("pareto {} --intervals 9 --radii 3 --resume --out {}", kScenario, b.string()));
  EXPECT_EQ(other.exit_code, 2) << other.out;

  // 3. Resume: the same set of points, the finished ones not solved again.
  const auto resumed =
      run_cli(fmt::format("pareto {} {} --resume --out {}", kScenario, kSweep, b.string()));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("(resumed)"), std::string::npos) << resumed.out;
  const auto after = points_of(b);
  ASSERT_EQ(after.size(), reference.size());
  for (const auto& [radius, v] : reference) {
    ASSERT_TRUE(after.contains(radius)) << "lost point R = " << radius;
    // Same problem, possibly another warm start (jobs 1 vs 2): the same optimum to 1 %.
    EXPECT_NEAR(after.at(radius).first, v.first, 0.01 * v.first) << "R = " << radius;
    EXPECT_NEAR(after.at(radius).second, v.second, 0.01 * v.second) << "R = " << radius;
  }
  int dirs = 0;
  for (const auto& e : fs::directory_iterator(b / "points")) {
    EXPECT_FALSE(e.path().filename().string().starts_with(".tmp_")) << e.path();
    ++dirs;
  }
  EXPECT_EQ(dirs, 3);
}

TEST_F(CliPareto, BadInputIsRefusedBeforeAnythingIsSolved) {
  const fs::path out = dir_ / "out";
  for (const char* radii : {"0:10:1", "20:10:1", "20:30:0", "x", "0", "a:b:c"}) {
    const auto r =
        run_cli(fmt::format("pareto {} --radii {} --out {}", kScenario, radii, out.string()));
    EXPECT_EQ(r.exit_code, 2) << radii << "\n" << r.out;
    EXPECT_NE(r.out.find("--radii"), std::string::npos) << r.out;
  }
  // A scenario without the flight cylinder has no R to sweep.
  const auto nocyl = run_cli(fmt::format("pareto {}/scenarios/ap2_single_power.toml --out {}",
                                         AWEFARM_SOURCE_DIR, out.string()));
  EXPECT_EQ(nocyl.exit_code, 2) << nocyl.out;
  EXPECT_NE(nocyl.out.find("model.flight_cylinder"), std::string::npos) << nocyl.out;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written for bad input";
}

}  // namespace
