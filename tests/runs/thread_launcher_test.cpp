// The run engine's thread backend (io/thread_launcher.hpp) with stand-in jobs (no solver): the
// engine keeps its outcomes, folders and logs; the log holds a child's stdout and stderr in a
// child's order; a signal stops a job and is reported as the signal; an exception is exit 1;
// jobs run at once up to the slots.
#include "awefarm/runs/thread_launcher.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "awefarm/runs/engine.hpp"
#include "temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using namespace awefarm::runs;

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A stand-in for `awefarm solve SCENARIO --out DIR ...`: the scenario's first word says what
/// to do (converge, fail, error, throw).
int fake_solve(const std::vector<std::string>& argv, std::FILE* out, std::FILE* err,
               const std::atomic<int>&) {
  const std::string what = read(argv.at(2));
  const fs::path dir = argv.at(4);
  const bool solves = what.starts_with("converge") || what.starts_with("fail");
  if (solves) std::fprintf(out, "summary\n");  // stdout: buffered until the job returns
  std::fprintf(err, "[solve] stage 'power'\n");
  if (what.starts_with("converge")) {
    std::ofstream(dir / "solution.json") << R"({"succeeded": true, "summary": {}})";
    return 0;
  }
  if (what.starts_with("fail")) {
    std::ofstream(dir / "solution.json")
        << R"({"succeeded": false, "failure": {"ipopt_status": "Maximum_Iterations_Exceeded", "stage": "power"}})";
    return 3;
  }
  if (what.starts_with("throw")) throw std::runtime_error("a bug");
  std::fprintf(err, "awefarm: error: wind.u_ref = -1: must be > 0\n");
  return 2;
}

class ThreadLauncherTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_threads_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ThreadLauncherTest, TheEngineKeepsEveryOutcomeWithItsFolderAndLog) {
  EngineOptions eo;
  eo.quiet = true;
  eo.launcher = thread_launcher(2, &fake_solve);
  RunEngine engine(dir_ / "runs", eo);
  for (const char* what : {"converge", "fail", "error", "throw"}) {
    RunSpec s;
    s.id = what;
    s.scenario_text = what;
    engine.add(s);
  }
  const auto records = engine.run();
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0].outcome, RunOutcome::kConverged);
  EXPECT_EQ(records[1].outcome, RunOutcome::kFailed);
  EXPECT_EQ(records[1].detail, "Maximum_Iterations_Exceeded in stage 'power'");
  EXPECT_EQ(records[2].outcome, RunOutcome::kError);
  EXPECT_EQ(records[2].exit_code, 2);
  EXPECT_EQ(records[2].detail, "exit code 2: awefarm: error: wind.u_ref = -1: must be > 0");
  EXPECT_EQ(records[3].outcome, RunOutcome::kError);
  EXPECT_EQ(records[3].exit_code, 1);
  EXPECT_EQ(records[3].detail, "exit code 1: awefarm: internal error: a bug");
  for (const auto& r : records) EXPECT_TRUE(fs::exists(r.dir / "run.json")) << r.spec.id;
  // A child's order: stderr at once, stdout when it is flushed (here: when the job returns),
  // although the job printed the summary first.
  EXPECT_EQ(read(records[0].dir / "solve.log"), "[solve] stage 'power'\nsummary\n");
  EXPECT_EQ(read(records[1].dir / "solve.log"), "[solve] stage 'power'\nsummary\n");
}

TEST_F(ThreadLauncherTest, ASignalStopsAJobAndIsReportedAsTheSignal) {
  std::atomic<bool> polled{false};
  auto launcher = thread_launcher(1, [&](const std::vector<std::string>&, std::FILE*, std::FILE*,
                                         const std::atomic<int>& stop) {
    while (stop.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    polled = true;
    return 3;  // what a stopped solve returns (User_Requested_Stop); the signal wins
  });
  const long h = launcher->start({"awefarm", "solve"}, dir_ / "log");
  EXPECT_TRUE(launcher->wait(50).empty());  // still running
  launcher->signal(h, SIGINT);
  std::vector<std::pair<long, int>> ended;
  for (int i = 0; i < 200 && ended.empty(); ++i) ended = launcher->wait(50);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].first, h);
  EXPECT_TRUE(WIFSIGNALED(ended[0].second));
  EXPECT_EQ(WTERMSIG(ended[0].second), SIGINT);
  EXPECT_TRUE(polled);
}

TEST_F(ThreadLauncherTest, JobsRunAtOnceUpToTheSlots) {
  std::atomic<int> running{0}, most{0};
  auto job = [&](const std::vector<std::string>&, std::FILE*, std::FILE*, const std::atomic<int>&) {
    const int now = ++running;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    --running;
    return 0;
  };
  EngineOptions eo;
  eo.quiet = true;
  eo.launcher = thread_launcher(2, job);
  RunEngine engine(dir_ / "runs", eo);
  EXPECT_EQ(engine.jobs(), 2);
  for (int i = 0; i < 4; ++i) {
    RunSpec s;
    s.id = "r" + std::to_string(i);
    s.scenario_text = "x";
    engine.add(s);
  }
  const auto records = engine.run();
  EXPECT_EQ(most.load(), 2);
  for (const auto& r : records) EXPECT_EQ(r.exit_code, 0) << r.spec.id;  // no solution.json
}

}  // namespace
