// End-to-end tests of `awefarm solve`: exit codes, messages, files written, one real solve.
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

class CliSolve : public awefarm::testing::TempDirTest {};

// A small S-AWES power-optimal orbit (no induction, cylinder or no-overlap) that converges
// through the whole homotopy in a few seconds.
constexpr const char* kSmall = R"(
[system]
name = "small"
[model]
averaged_induction = false
flight_cylinder = false
no_overlap = false
[bounds]
ddl_t_max = 2.4
dl_t_min = -15
dl_t_max = 20
[tether]
diameter = 0.002
[ocp]
n_intervals = 10
degree = 3
objective = "average_power"
phase_time_min = 5
phase_time_max = 50
fixed_tether_diameter = true
[guess]
l_t = 200
elevation_deg = 45
cone_deg = 15
groundspeed = 15
)";

TEST_F(CliSolve, SmallRealSolveWritesEverything) {
  const auto s = write("small.toml", kSmall);
  const auto out = dir_ / "out";
  const auto r = run_cli("solve " + s.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("[solve] stage 'tracking'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  for (const char* f : {"solution.json", "trajectory.csv", "orbit.svg", "orbit.png", "orbit.pdf",
                        "timeseries.svg", "timeseries.png", "timeseries.pdf", "nlp_point.json"})
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  int n = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 9);  // nothing else (no staging folder left)

  std::ifstream in(out / "solution.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "awefarm.solution/1");
  EXPECT_TRUE(j["succeeded"].get<bool>());
  EXPECT_EQ(j["problem"]["ocp"]["n_intervals"].get<int>(), 10);
  EXPECT_NEAR(j["problem"]["guess"]["elevation_deg"].get<double>(), 45, 1e-9);
  const auto& sum = j["summary"];
  EXPECT_GT(sum["average_power_W"].get<double>(), 0);
  EXPECT_GT(sum["period_s"].get<double>(), 10);
  EXPECT_NEAR(sum["diam_t_m"].get<double>(), 0.002, 1e-12);  // fixed
  EXPECT_TRUE(sum["radius_m"].is_null());                    // no cylinder: not a result
  EXPECT_GE(j["stages"].size(), 4u);
  for (const auto& st : j["stages"]) {
    EXPECT_TRUE(st["succeeded"].get<bool>()) << st.dump();
    EXPECT_GT(st["iterations"].get<int>(), 0) << st.dump();
    // The CLI counts MUMPS's calls: at least one factorisation and one solve per iteration,
    // with their time.
    ASSERT_TRUE(st["factorizations"].is_number_integer()) << st.dump();
    EXPECT_GE(st["factorizations"].get<int>(), st["iterations"].get<int>()) << st.dump();
    EXPECT_GE(st["linear_solves"].get<int>(), st["iterations"].get<int>()) << st.dump();
    EXPECT_GT(st["factorization_time_s"].get<double>(), 0) << st.dump();
    EXPECT_LE(st["factorization_time_s"].get<double>() + st["linear_solve_time_s"].get<double>(),
              st["wall_time_s"].get<double>())
        << st.dump();
  }
  EXPECT_EQ(j["stages"].back()["ipopt_status"], "Solve_Succeeded");
  EXPECT_LT(j["checks"]["max_path_violation"].get<double>(), 1e-4);
  const auto& g = j["grid"];
  const std::size_t pts = 10 * 3;
  EXPECT_EQ(g["time"]["values"].size(), pts);
  EXPECT_EQ(g["x"]["q10[2]"]["unit"], "m");
  EXPECT_EQ(g["x"]["q10[2]"]["values"].size(), pts);
  EXPECT_EQ(g["z"]["lambda10"]["unit"], "N/m");
  EXPECT_EQ(g["u"]["ddl_t"]["values"].size(), pts);
  EXPECT_EQ(g["outputs"]["tension10"]["unit"], "N");
  EXPECT_NEAR(g["theta"]["diam_t"]["value"].get<double>(), 0.002, 1e-12);

  std::ifstream csv(out / "trajectory.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time [s],phase [-],q10[0] [m]", 0), 0u) << header;
  EXPECT_NE(header.find("tension10 [N]"), std::string::npos);
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(pts));

  // --start from the saved NLP point: only the objective and final stages, the same optimum in
  // a few iterations.
  const auto again = dir_ / "again";
  const auto w = run_cli("solve " + s.string() + " --quiet --start " +
                         (out / "nlp_point.json").string() + " --out " + again.string());
  ASSERT_EQ(w.exit_code, 0) << w.out;
  std::ifstream in2(again / "solution.json");
  const auto j2 = nlohmann::json::parse(in2);
  ASSERT_EQ(j2["stages"].size(), 2u);
  EXPECT_EQ(j2["stages"][0]["name"], "objective");
  EXPECT_LE(j2["total_iterations"].get<int>(), 20);
  EXPECT_NEAR(j2["summary"]["average_power_W"].get<double>(), sum["average_power_W"].get<double>(),
              1e-4 * sum["average_power_W"].get<double>());
  // A point of another grid is refused before anything is solved.
  const auto bad = run_cli("solve " + s.string() + " --intervals 12 --start " +
                           (out / "nlp_point.json").string() + " --out " + (dir_ / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.out.find("start ="), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "solution.json"));
}

TEST_F(CliSolve, QuietAndOverridesFromTheCommandLine) {
  const auto s = write("small.toml", kSmall);
  const auto out = dir_ / "out";
  // --max-iter 3 cannot finish the tracking stage: exit 3, a failure report, no figures
  // (without the fallback of the tracking stage, which would fail the same way one stage later).
  const auto r = run_cli("solve " + s.string() +
                         " --quiet --max-iter 3 --intervals 8 --set solver.dynamics_slacks=off "
                         "--out " +
                         out.string());
  ASSERT_EQ(r.exit_code, 3) << r.out;
  EXPECT_EQ(r.out.find("[solve]"), std::string::npos) << r.out;  // no progress lines
  EXPECT_NE(r.out.find("solve failed in stage 'tracking'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Maximum_Iterations_Exceeded"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out / "solution.json"));
  EXPECT_FALSE(fs::exists(out / "orbit.svg"));
  EXPECT_FALSE(fs::exists(out / "timeseries.svg"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  std::ifstream in(out / "solution.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["succeeded"].get<bool>());
  EXPECT_NE(j["note"].get<std::string>().find("FAILED"), std::string::npos);
  EXPECT_EQ(j["failure"]["stage"], "tracking");
  EXPECT_EQ(j["failure"]["ipopt_status"], "Maximum_Iterations_Exceeded");
  EXPECT_EQ(j["problem"]["ocp"]["n_intervals"].get<int>(), 8);
  EXPECT_EQ(j["problem"]["solver"]["max_iter"].get<int>(), 3);
  EXPECT_EQ(j["stages"].size(), 1u);
}

// The fallback of the tracking stage (docs/solver.md, "Dynamics slacks"): a budget of 2
// iterations abandons the tracking stage; one progress line says so, the homotopy runs again with
// the dynamics slacks and succeeds, and solution.json lists the abandoned stage and the fallback's.
TEST_F(CliSolve, AnAbandonedTrackingStageFallsBackToTheDynamicsSlacks) {
  const auto s = write("small.toml", kSmall);
  const auto out = dir_ / "out";
  const auto r =
      run_cli("solve " + s.string() + " --set solver.tracking_budget=2 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("[solve] stage 'tracking' abandoned after 2 iterations: the homotopy starts "
                       "again from the same guess with the dynamics slacks"),
            std::string::npos)
      << r.out;
  std::ifstream in(out / "solution.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["succeeded"].get<bool>());
  EXPECT_FALSE(j.contains("failure"));
  EXPECT_EQ(j["problem"]["solver"]["dynamics_slacks"], "fallback");
  EXPECT_EQ(j["problem"]["solver"]["tracking_budget"], 2);
  const auto& st = j["stages"];
  ASSERT_EQ(st.size(), 7u) << st.dump();
  EXPECT_EQ(st[0]["name"], "tracking");
  EXPECT_FALSE(st[0]["succeeded"].get<bool>());
  EXPECT_EQ(st[0]["ipopt_status"], "Maximum_Iterations_Exceeded");
  EXPECT_EQ(st[0]["iterations"], 2);
  const char* fallback[] = {"slacks", "tracking", "fictitious", "power", "objective", "final"};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(st[i + 1]["name"], std::string("fallback ") + fallback[i]);
    EXPECT_TRUE(st[i + 1]["succeeded"].get<bool>()) << st[i + 1].dump();
  }
  EXPECT_EQ(j["convergence"][1]["grid"], "problem");
  // The final point is one of the problem without slacks: a start from it solves.
  const auto warm =
      run_cli("solve " + s.string() + " --quiet --start " + (out / "nlp_point.json").string() +
              " --out " + (dir_ / "warm").string());
  EXPECT_EQ(warm.exit_code, 0) << warm.out;
}

struct BadCase {
  const char* name;
  const char* toml;
  const char* args;
  const char* message;
};

TEST_F(CliSolve, BadInputExitsTwoAndWritesNothing) {
  const BadCase cases[] = {
      {"unknown_key", "[ocp]\nn_interval = 40\n", "", "ocp.n_interval = 40: unknown key"},
      {"bad_type", "[guess]\nl_t = \"long\"\n", "", "guess.l_t = \"long\": must be a number"},
      {"bad_value", "[wind]\nu_ref = -3\n", "", "wind.u_ref = -3: must be > 0 [m/s]"},
      {"cross_field", "[guess]\nl_t = 5\n", "", "guess.l_t = 5: must be in [bounds.l_t_min"},
      {"bad_override", "", "--intervals 2", "--intervals = 2: must be in [4, 2000]"},
      {"bad_max_iter", "", "--max-iter 0", "--max-iter = 0: must be >= 1"},
      {"bad_slacks", "", "--set solver.dynamics_slacks=sometimes",
       "solver.dynamics_slacks = \"sometimes\": must be one of \"fallback\", \"always\", \"off\""},
      {"bad_budget", "[solver]\ntracking_budget = 0\n", "",
       "solver.tracking_budget = 0: must be in [1, 100000]"},
      // An HSL solver without its library: refused before the solve (docs/solver.md).
      {"hsl_missing", "", "--set solver.linear_solver=ma57 --set solver.hsl_library=/no/libhsl.so",
       "solver.hsl_library = \"/no/libhsl.so\": cannot be loaded as the HSL library for ma57"},
  };
  for (const auto& c : cases) {
    const auto s =
        write(std::string(c.name) + ".toml", std::string("[system]\nname = \"x\"\n") + c.toml);
    const auto out = dir_ / (std::string("out_") + c.name);
    const auto r = run_cli("solve " + s.string() + " " + c.args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.name << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  const auto r = run_cli("solve " + (dir_ / "missing.toml").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

}  // namespace
