// `awefarm case` / `awefarm table`: bad input is rejected before anything runs or is written.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cli_test_util.hpp"
#include "png_size.hpp"
#include "temp_dir.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

/// The pid of a running process whose command line contains `needle` (0: none).
pid_t find_process(const std::string& needle) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "cmdline", std::ios::binary);
    std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    for (auto& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) return std::stoi(name);
  }
  return 0;
}

// Issue 11 item 2: a case whose child is killed (or fails) loses nothing: every case's outcome,
// folder and log are kept and reported, and table.json claims no convergence that did not happen.
TEST(CliTable, EveryOutcomeIsKeptWhenACaseIsKilledOrFails) {
  const auto out = awefarm::testing::temp_dir("awefarm_cli_table_kill");
  fs::remove_all(out);
  std::vector<std::string> args = {AWEFARM_CLI,   "--quiet", "table",      "--cases", "B,E",
                                   "--intervals", "8",       "--max-iter", "3",       "--jobs",
                                   "2",           "--out",   out.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (out / "table.out").string();
  fs::create_directories(out);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Kill case B's solve as soon as it runs.
  bool killed = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!killed && std::chrono::steady_clock::now() < deadline) {
    if (const pid_t child = find_process((out / ".tmp_case_B").string() + " "))
      killed = ::kill(child, SIGKILL) == 0;
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "not every case converged";
  ASSERT_TRUE(killed) << "case B's solve was never seen running";
  std::ifstream in(out / "table.json");
  const auto doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["rows"].size(), 2u);
  const auto& b = doc["rows"][0];
  const auto& e = doc["rows"][1];
  EXPECT_EQ(b["case"], "B");
  EXPECT_EQ(b["outcome"], "killed");
  EXPECT_FALSE(b["succeeded"].get<bool>());
  EXPECT_NE(b["failure"].get<std::string>().find("SIGKILL"), std::string::npos) << b.dump();
  EXPECT_EQ(e["case"], "E");
  EXPECT_EQ(e["succeeded"].get<bool>(), e["outcome"] == "converged");
  EXPECT_FALSE(doc["all_converged"].get<bool>());
  for (const char* f : {"case_B/solve.log", "case_B/run.json", "case_E/solve.log",
                        "case_E/solution.json", "table.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_FALSE(entry.path().filename().string().starts_with(".")) << entry.path();
  fs::remove_all(out);
}

TEST(CliTable, BadInputExitsTwoAndWritesNothing) {
  const auto dir = awefarm::testing::temp_dir("awefarm_cli_table_test");
  fs::remove_all(dir);
  struct Case {
    std::string args, message;
  } cases[] = {
      {"case Z", "case = Z: must be one of A, B, C, D, E"},
      {"case B --wind-speed -3", "--wind-speed = -3: must be > 0"},
      {"case B --intervals 2", "--intervals = 2: must be in [4, 2000]"},
      {"table --cases A,Q", "--cases = Q: must be one of A, B, C, D, E"},
      {"table --cases ,", "--cases = ,: must be labels separated by single commas"},
      {"table --cases B --jobs -1", "--jobs = -1: must be >= 0"},
      {"table --cases B,B", "--cases = B,B: lists case B twice"},
      {"table --cases B --wind-speed inf", "wind.u_ref = inf"},
      {"table --cases B --set bounds.bogus=1", "bounds.bogus = 1: unknown key"},
      {"table --cases B --set model.acceleration_limit=3",
       "model.acceleration_limit = 3: must be true or false"},
      {"case B --set wind.u_ref=-1", "wind.u_ref = -1: must be > 0"},
      {"case B --set nodot=1", "--set = nodot=1: KEY must name a table and a key"},
  };
  for (const auto& c : cases) {
    const auto out = dir / "out";
    const auto r = run_cli(c.args + " --out " + out.string());
    const int rc = r.exit_code;
    const std::string& text = r.out;
    EXPECT_EQ(rc, 2) << c.args << ": " << text;
    EXPECT_NE(text.find(c.message), std::string::npos) << c.args << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(dir);
}

}  // namespace

// The README's main job (`awefarm run` = case B beside the paper) end to end on a coarse grid:
// the row is printed with the published values, table.json/csv and the case's files are written.
TEST(CliTable, MainJobSolvesCaseBBesideThePaper) {
  const auto out = awefarm::testing::temp_dir("awefarm_cli_run_test");
  fs::remove_all(out);
  const auto r = run_cli("run --quiet --intervals 8 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("converged"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("( 7.3)"), std::string::npos) << "paper PD beside ours: " << r.out;
  EXPECT_NE(r.out.find("(  11.0)"), std::string::npos) << "paper P beside ours: " << r.out;
  for (const char* f : {"table.json", "table.csv", "case_B/solution.json", "case_B/orbit.png",
                        "case_B/solve.log", "case_B/run.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "table.json");
  const auto doc = nlohmann::json::parse(in);
  const auto& row = doc["rows"][0];
  EXPECT_EQ(row["case"], "B");
  EXPECT_TRUE(row["succeeded"].get<bool>());
  EXPECT_LT(row["ours"]["pd_identity_error"].get<double>(), 1e-9);
  std::printf("%s", r.out.c_str());

  // `awefarm report` on the finished table: Fig. 2 (case B alone: one panel), Fig. 1 with d = 2R.
  const auto rep = run_cli("report --quiet " + out.string());
  ASSERT_EQ(rep.exit_code, 0) << rep.out;
  std::ifstream html(out / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("<svg"), std::string::npos) << "figures are inlined";
  EXPECT_NE(page.find("Table I"), std::string::npos);
  EXPECT_NE(page.find("d = 2R"), std::string::npos);
  // One panel: one column wide (3.5 in at 300 px per inch, docs/figures.md).
  EXPECT_EQ(
      awefarm::testing::png_size(out / "report_figures" / "fig2_trajectories_small.png").first,
      1050u);
  EXPECT_GT(fs::file_size(out / "report_figures" / "fig1_farm_computed_unit.svg"), 1000u);
  // A case that is not in the table is refused.
  const auto nofarm = run_cli("report --farm-case D " + out.string());
  EXPECT_EQ(nofarm.exit_code, 2) << nofarm.out;
  EXPECT_NE(nofarm.out.find("--farm-case = D"), std::string::npos) << nofarm.out;
  fs::remove_all(out);
}

TEST(CliTable, ReportNeedsResults) {
  const auto dir = awefarm::testing::temp_dir("awefarm_cli_report_empty");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto r = run_cli("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("holds no solution.json"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir)) << "nothing written";
  fs::remove_all(dir);
}
