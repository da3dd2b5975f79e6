// The run engine (runs/engine.hpp) against a stand-in for `awefarm solve`: a shell script whose
// behaviour the scenario text names (converge, fail, crash, error, sleep). Checks every outcome
// is kept with its folder and log, dependency order and skipping, resume (reuse, refuse changed
// settings, none lost or duplicated) and SIGTERM forwarding to the children.
#include "awefarm/runs/engine.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "awefarm/core/error.hpp"
#include "temp_dir.hpp"

namespace {
namespace fs = std::filesystem;
using namespace awefarm::runs;

class RunEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_runs_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fake_ = dir_ / "fake_solve.sh";
    trace_ = dir_ / "trace.txt";
    std::ofstream(fake_) << R"(#!/bin/sh
# fake `awefarm solve SCENARIO --out DIR [--set K=V] [--start P]`
scen="$2"; out="$4"; shift 4
start=""
while [ $# -gt 0 ]; do
  case "$1" in --start) start="$2"; shift 2;; *) shift;; esac
done
what=$(head -n 1 "$scen")
trace=$(sed -n 2p "$scen")
echo "start $out" >> "$trace"
echo "[solve] stage 'power'"
echo "[solve]   power       iter     0  objective 1"
case "$what" in
  converge*) sleep 0.2
    printf '{"succeeded": true, "summary": {"x": 1}, "start": "%s"}\n' "$start" > "$out/solution.json"
    echo '{}' > "$out/nlp_point.json"; echo "end $out" >> "$trace"; exit 0;;
  fail*) printf '{"succeeded": false, "failure": {"ipopt_status": "Maximum_Iterations_Exceeded", "stage": "power"}}\n' > "$out/solution.json"
    mkdir -p "$out/.awefarm-staging-1-x"; echo "end $out" >> "$trace"; exit 3;;
  crash*) mkdir -p "$out/.awefarm-staging-2-y"; kill -SEGV $$;;
  error*) echo "awefarm: error: wind.u_ref = -1: must be > 0" >&2; exit 2;;
  sleep*) sleep 30; exit 0;;
esac
exit 1
)";
    fs::permissions(fake_, fs::perms::owner_all);
  }
  void TearDown() override { fs::remove_all(dir_); }

  RunSpec spec(const std::string& id, const std::string& what, const std::string& warm = "") {
    RunSpec s;
    s.id = id;
    s.scenario_text = what + "\n" + trace_.string() + "\n";
    s.overrides = {"wind.u_ref=10"};
    s.warm_start = warm;
    return s;
  }
  EngineOptions options(int jobs = 2) {
    EngineOptions o;
    o.jobs = jobs;
    o.executable = fake_.string();
    o.quiet = true;
    return o;
  }
  /// Every entry under `root` whose name starts with '.' (staging folders must not survive).
  std::vector<std::string> hidden(const fs::path& root) {
    std::vector<std::string> h;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.path().filename().string().starts_with(".")) h.push_back(e.path().string());
    return h;
  }
  fs::path dir_, fake_, trace_;
};

TEST_F(RunEngineTest, EveryOutcomeIsKeptWithItsFolderAndLog) {
  const fs::path root = dir_ / "out";
  std::vector<RunRecord> recs;
  {
    RunEngine e(root, options(3));
    e.add(spec("ok", "converge"));
    e.add(spec("bad/fail", "fail"));
    e.add(spec("crash", "crash"));
    e.add(spec("err", "error"));
    recs = e.run();
    EXPECT_EQ(e.interrupted(), 0);
  }
  ASSERT_EQ(recs.size(), 4u);
  EXPECT_EQ(recs[0].outcome, RunOutcome::kConverged);
  EXPECT_EQ(recs[1].outcome, RunOutcome::kFailed);
  EXPECT_EQ(recs[1].detail, "Maximum_Iterations_Exceeded in stage 'power'");
  EXPECT_EQ(recs[2].outcome, RunOutcome::kCrashed);
  EXPECT_EQ(recs[2].detail, "crashed with SIGSEGV");
  EXPECT_EQ(recs[2].signal, SIGSEGV);
  EXPECT_EQ(recs[3].outcome, RunOutcome::kError);
  EXPECT_NE(recs[3].detail.find("exit code 2: awefarm: error: wind.u_ref = -1"), std::string::npos)
      << recs[3].detail;
  for (const auto& r : recs) {
    EXPECT_TRUE(fs::exists(root / r.spec.id / "solve.log")) << r.spec.id << ": the log survives";
    EXPECT_TRUE(fs::exists(root / r.spec.id / "run.json")) << r.spec.id;
    EXPECT_TRUE(fs::exists(root / r.spec.id / "scenario.toml")) << r.spec.id;
  }
  EXPECT_TRUE(hidden(root).empty()) << hidden(root).front();
}

TEST_F(RunEngineTest, WarmStartsWaitForTheirDependencyAndAreSkippedWhenItFails) {
  const fs::path root = dir_ / "out";
  RunEngine e(root, options(4));
  e.add(spec("a", "converge"));
  e.add(spec("b", "converge", "a"));
  e.add(spec("f", "fail"));
  e.add(spec("g", "converge", "f"));  // skipped: its start failed
  auto cold = spec("h", "converge", "f");
  cold.cold_if_warm_start_failed = true;  // solved from its cold start instead
  e.add(cold);
  const auto recs = e.run();
  EXPECT_EQ(recs[1].outcome, RunOutcome::kConverged);
  EXPECT_EQ(recs[1].warm_start_used, "a");
  EXPECT_EQ(recs[1].solution.value("start", ""), (root / "a" / "nlp_point.json").string());
  EXPECT_EQ(recs[3].outcome, RunOutcome::kSkipped);
  EXPECT_FALSE(fs::exists(root / "g"));
  EXPECT_EQ(recs[4].outcome, RunOutcome::kConverged);
  EXPECT_EQ(recs[4].solution.value("start", "x"), "") << "cold start";
  // Order: b started only after a ended (the trace of the fake solver).
  std::ifstream t(trace_);
  std::vector<std::string> lines;
  for (std::string l; std::getline(t, l);) lines.push_back(l);
  auto pos = [&](const std::string& l) {
    return std::find(lines.begin(), lines.end(), l) - lines.begin();
  };
  EXPECT_LT(pos("end " + (root / ".tmp_a").string()), pos("start " + (root / ".tmp_b").string()));
}

TEST_F(RunEngineTest, ResumeReusesFinishedRunsRefusesChangedOnesAndRerunsCrashes) {
  const fs::path root = dir_ / "out";
  {
    RunEngine e(root, options());
    e.add(spec("ok", "converge"));
    e.add(spec("crash", "crash"));
    e.run();
  }
  {  // Without --resume (and without replace) the folder is refused.
    RunEngine e(root, options());
    EXPECT_THROW(e.add(spec("ok", "converge")), awefarm::InputError);
  }
  {  // Another setting for a finished run is refused.
    auto o = options();
    o.resume = true;
    RunEngine e(root, o);
    auto changed = spec("ok", "converge");
    changed.overrides = {"wind.u_ref=12"};
    EXPECT_THROW(e.add(changed), awefarm::InputError);
  }
  fs::remove(trace_);
  auto o = options();
  o.resume = true;
  RunEngine e(root, o);
  e.add(spec("ok", "converge"));
  auto fixed = spec("crash", "crash");  // same identity: solved again (a crash is not final)
  e.add(fixed);
  e.add(spec("new", "converge"));
  const auto recs = e.run();
  EXPECT_TRUE(recs[0].resumed);
  EXPECT_EQ(recs[0].outcome, RunOutcome::kConverged);
  EXPECT_FALSE(recs[1].resumed);
  EXPECT_EQ(recs[2].outcome, RunOutcome::kConverged);
  std::ifstream t(trace_);
  std::set<std::string> started;
  for (std::string l; std::getline(t, l);)
    if (l.starts_with("start ")) EXPECT_TRUE(started.insert(l).second) << "solved twice: " << l;
  EXPECT_EQ(started.size(), 2u) << "ok is reused, crash and new are solved";
  EXPECT_THROW(e.add(spec("new", "converge")), awefarm::InputError) << "duplicate id";
}

TEST_F(RunEngineTest, SigtermIsForwardedAndLeavesAResumableState) {
  const fs::path root = dir_ / "out";
  std::vector<RunRecord> recs;
  int sig = 0;
  const auto t0 = std::chrono::steady_clock::now();
  {
    RunEngine e(root, options(2));
    e.add(spec("ok", "converge"));
    e.add(spec("long1", "sleep"));
    e.add(spec("long2", "sleep"));
    e.add(spec("later", "converge"));
    std::thread killer([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      ::kill(::getpid(), SIGTERM);
    });
    recs = e.run();
    killer.join();
    sig = e.interrupted();
  }
  EXPECT_EQ(sig, SIGTERM);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(15))
      << "the sleeping children were stopped, not waited for";
  EXPECT_EQ(recs[0].outcome, RunOutcome::kConverged);
  int interrupted = 0;
  for (const auto& r : recs) interrupted += r.outcome == RunOutcome::kInterrupted ? 1 : 0;
  EXPECT_GE(interrupted, 2);
  EXPECT_TRUE(fs::exists(root / "ok" / "solution.json"));
  EXPECT_TRUE(hidden(root).empty()) << "no staging folder survives an interruption";
  for (const auto& r : recs)
    if (r.outcome == RunOutcome::kInterrupted) EXPECT_FALSE(fs::exists(root / r.spec.id));
  // No child is left running: nothing writes into the folder any more.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::ifstream t(trace_);
  int starts = 0;
  for (std::string l; std::getline(t, l);) starts += l.starts_with("start ") ? 1 : 0;
  EXPECT_LE(starts, 4);
}

// Issue 11 item 13: `table` and `run` used to print nothing while a case ran. Each child's stage
// and IPOPT iteration lines reach stderr prefixed with the label and the run's id; --quiet (and
// forward_progress = false) silence them.
TEST_F(RunEngineTest, ChildProgressIsForwardedPrefixedWithTheRun) {
  const auto captured = [&](bool quiet, bool forward) {
    const fs::path root = dir_ / (quiet ? "q" : forward ? "f" : "n");
    auto o = options(1);
    o.quiet = quiet;
    o.forward_progress = forward;
    o.label = "table";
    RunEngine e(root, o);
    e.add(spec("case_B", "converge"));
    ::testing::internal::CaptureStderr();
    const auto recs = e.run();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(recs.at(0).outcome, RunOutcome::kConverged);
    return err;
  };
  const std::string err = captured(false, true);
  EXPECT_NE(err.find("[table case_B] stage 'power'\n"), std::string::npos) << err;
  EXPECT_NE(err.find("[table case_B] power       iter     0  objective 1\n"), std::string::npos)
      << err;
  EXPECT_EQ(err.find("[solve]"), std::string::npos)
      << "the child's own prefix is replaced: " << err;
  const std::string unforwarded = captured(false, false);
  EXPECT_EQ(unforwarded.find("stage 'power'"), std::string::npos) << unforwarded;
  EXPECT_NE(unforwarded.find("[table"), std::string::npos) << "the engine's own lines stay";
  EXPECT_EQ(captured(true, true), "") << "--quiet";
}

// Issue 11 item 10: `pareto --out <a folder that cannot be written>` used to end in an internal
// "filesystem error" (exit 1). /proc refuses new folders even for root.
TEST_F(RunEngineTest, AnOutFolderThatCannotBeCreatedIsAnInputErrorNamingOut) {
  try {
    RunEngine e("/proc/awefarm-no-such-folder/runs", options());
    ADD_FAILURE() << "no error";
  } catch (const awefarm::InputError& e) {
    EXPECT_EQ(e.field(), "out");
    EXPECT_NE(std::string(e.what()).find("cannot be created"), std::string::npos) << e.what();
  }
}

TEST_F(RunEngineTest, ASecondEngineOnTheSameFolderIsRefused) {
  const fs::path root = dir_ / "out";
  RunEngine a(root, options());
  EXPECT_THROW(RunEngine(root, options()), awefarm::InputError);
}

}  // namespace
