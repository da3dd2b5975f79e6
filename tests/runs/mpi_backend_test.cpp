// The run engine's MPI backend (runs/mpi_backend.hpp, apps/awefarm_mpi) against a stand-in for
// `awefarm solve` (a shell script, as in runs_test.cpp). The outer tests start
// `mpirun -n 3 awefarm-mpi <this test binary> --gtest_filter=MpiDriver.X`: rank 0 runs this
// binary again as the driver (the MpiDriver tests, skipped unless started so), whose engine
// sends every run through rank 0 to the worker ranks 1 and 2. Checked: the runs run on the
// worker ranks, in dependency order (a warm start only after its run ended, with its
// nlp_point.json); a worker rank killed under `mpirun --enable-recovery` loses only its run,
// reported killed and solved again by --resume; a worker killed under plain mpirun (the job is
// torn down) leaves a state --resume continues with nothing lost or solved twice; SIGTERM to
// mpirun (a batch system's time limit) stops the driver as SIGTERM stops the local backend.
// Skipped when the MPI backend is not built (no AWEFARM_MPI_LAUNCHER).
#include "awefarm/runs/mpi_backend.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "awefarm/runs/engine.hpp"
#include "temp_dir.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using namespace awefarm::runs;
using Clock = std::chrono::steady_clock;

// ---- the driver side (run by awefarm-mpi's rank 0; skipped when started otherwise) ----

fs::path test_dir() {
  const char* d = std::getenv("AWEFARM_MPI_TEST_DIR");
  return d ? fs::path(d) : fs::path();
}
bool is_driver() { return std::getenv(kMpiFdVariable) && std::getenv("AWEFARM_MPI_TEST_DIR"); }

/// `awefarm solve SCENARIO --out DIR ... [--start P]`: the scenario's first line says what to do.
/// It records the MPI rank it runs on and (for "victim") the pid of its worker rank.
void write_fake(const fs::path& dir) {
  std::ofstream(dir / "fake_solve.sh") << R"(#!/bin/sh
scen="$2"; out="$4"; shift 4
start=""
while [ $# -gt 0 ]; do
  case "$1" in --start) start="$2"; shift 2;; *) shift;; esac
done
what=$(head -n 1 "$scen")
dir=$(sed -n 2p "$scen")
echo "start $out rank=${OMPI_COMM_WORLD_RANK:-none}" >> "$dir/trace.txt"
converge() {
  sleep 0.2
  printf '{"succeeded": true, "summary": {}, "start": "%s"}\n' "$start" > "$out/solution.json"
  echo '{}' > "$out/nlp_point.json"; echo "end $out" >> "$dir/trace.txt"; exit 0
}
case "$what" in
  converge*) converge;;
  fail*) printf '{"succeeded": false, "failure": {"ipopt_status": "Infeasible", "stage": "power"}}\n' > "$out/solution.json"
    echo "end $out" >> "$dir/trace.txt"; exit 3;;
  victim*) if [ -e "$dir/victim.pid" ]; then converge; fi
    echo $PPID > "$dir/victim.pid.tmp"; mv "$dir/victim.pid.tmp" "$dir/victim.pid"; exec sleep 60;;
  slow*) sleep 1.5; converge;;
esac
exit 1
)";
  fs::permissions(dir / "fake_solve.sh", fs::perms::owner_all);
}

RunSpec spec(const std::string& id, const std::string& what, const std::string& warm = "") {
  RunSpec s;
  s.id = id;
  s.scenario_text = what + "\n" + test_dir().string() + "\n";
  s.warm_start = warm;
  return s;
}

std::vector<RunRecord> drive(const std::vector<RunSpec>& specs, bool resume) {
  EngineOptions o;
  o.quiet = true;
  o.resume = resume;
  o.executable = (test_dir() / "fake_solve.sh").string();
  o.launcher = mpi_launcher({});
  RunEngine e(test_dir() / "out", o);
  EXPECT_EQ(e.jobs(), 2) << "mpirun -n 3: two worker ranks";
  for (const auto& s : specs) e.add(s);
  auto recs = e.run();
  std::ofstream(test_dir() / "interrupted.txt") << e.interrupted() << "\n";
  return recs;
}

TEST(MpiDriver, Dependencies) {
  if (!is_driver()) GTEST_SKIP() << "the driver of MpiBackend.*: runs only under awefarm-mpi";
  const auto recs =
      drive({spec("a", "converge"), spec("b", "converge", "a"), spec("c", "converge", "b"),
             spec("f", "fail"), spec("g", "converge", "f"), spec("d", "slow")},
            false);
  ASSERT_EQ(recs.size(), 6u);
  EXPECT_EQ(recs[2].outcome, RunOutcome::kConverged);
  EXPECT_EQ(recs[2].warm_start_used, "b");
  EXPECT_EQ(recs[2].solution.value("start", ""),
            (test_dir() / "out" / "b" / "nlp_point.json").string());
  EXPECT_EQ(recs[3].outcome, RunOutcome::kFailed);
  EXPECT_EQ(recs[3].detail, "Infeasible in stage 'power'");
  EXPECT_EQ(recs[4].outcome, RunOutcome::kSkipped);
  EXPECT_EQ(recs[5].outcome, RunOutcome::kConverged);
}

std::vector<RunSpec> victim_specs() {
  std::vector<RunSpec> s = {spec("victim", "victim")};
  for (int i = 0; i < 5; ++i) s.push_back(spec("r" + std::to_string(i), "converge"));
  return s;
}

TEST(MpiDriver, KilledWorker) {
  if (!is_driver()) GTEST_SKIP() << "the driver of MpiBackend.*: runs only under awefarm-mpi";
  const bool resume = std::getenv("AWEFARM_MPI_TEST_RESUME") != nullptr;
  const auto recs = drive(victim_specs(), resume);
  std::ofstream out(test_dir() / "outcomes.txt");
  for (const auto& r : recs)
    out << r.spec.id << " " << to_string(r.outcome) << (r.resumed ? " resumed" : "") << "\n";
}

// ---- the outer tests ----

#ifdef AWEFARM_MPI_LAUNCHER
class MpiBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_mpi_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_fake(dir_);
  }
  void TearDown() override {
    if (!std::getenv("AWEFARM_KEEP_TEST_DIR")) fs::remove_all(dir_);  // kept for debugging
  }

  /// Starts `mpirun -n 3 [extra] awefarm-mpi <this binary> --gtest_filter=MpiDriver.<test>`.
  pid_t start(const std::string& test, const std::vector<std::string>& extra,
              const std::vector<std::string>& env = {}) {
    std::vector<std::string> args = {AWEFARM_MPIEXEC, "-n", "3", "--allow-run-as-root",
                                     "--oversubscribe"};
    args.insert(args.end(), extra.begin(), extra.end());
    args.insert(args.end(), {AWEFARM_MPI_LAUNCHER, fs::read_symlink("/proc/self/exe").string(),
                             "--gtest_color=no", "--gtest_filter=MpiDriver." + test});
    std::vector<std::string> envs = {"AWEFARM_MPI_TEST_DIR=" + dir_.string(),
                                     "AWEFARM_MPI_TIMEOUT=5"};
    envs.insert(envs.end(), env.begin(), env.end());
    for (char** e = environ; *e; ++e)
      if (!std::string(*e).starts_with("AWEFARM_MPI_TEST_")) envs.push_back(*e);
    std::vector<char*> argv, envp;
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    for (auto& s : envs) envp.push_back(s.data());
    envp.push_back(nullptr);
    const std::string log = (dir_ / ("mpirun_" + test + ".log")).string();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), envp.data()), 0);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
  }
  /// mpirun's exit code; a job that hangs is stopped after 90 s (a failure).
  int finish(pid_t pid) {
    int status = 0;
    const auto until = Clock::now() + std::chrono::seconds(90);
    while (::waitpid(pid, &status, WNOHANG) == 0) {
      if (Clock::now() > until) {
        ADD_FAILURE() << "mpirun did not end within 90 s: stopped";
        ::kill(pid, SIGTERM);
        std::this_thread::sleep_for(std::chrono::seconds(3));
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  std::string log(const std::string& test) {
    std::ifstream f(dir_ / ("mpirun_" + test + ".log"));
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
  std::vector<std::string> trace() {
    std::ifstream t(dir_ / "trace.txt");
    std::vector<std::string> lines;
    for (std::string l; std::getline(t, l);) lines.push_back(l);
    return lines;
  }
  std::string outcomes() {
    std::ifstream f(dir_ / "outcomes.txt");
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
  /// Waits until no engine holds the folder (the driver outlives a torn-down job briefly).
  void wait_unlocked(const fs::path& root) {
    const auto until = Clock::now() + std::chrono::seconds(20);
    while (Clock::now() < until) {
      const int fd = ::open(root.c_str(), O_RDONLY | O_DIRECTORY);
      const bool free = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
      if (fd >= 0) ::close(fd);
      if (free) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "the driver still holds " << root;
  }
  pid_t wait_for_victim() {
    const auto until = Clock::now() + std::chrono::seconds(30);
    while (!fs::exists(dir_ / "victim.pid") && Clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pid_t pid = 0;
    std::ifstream(dir_ / "victim.pid") >> pid;
    return pid;
  }
  std::vector<std::string> hidden(const fs::path& root) {
    std::vector<std::string> h;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.path().filename().string().starts_with(".")) h.push_back(e.path().string());
    return h;
  }
  fs::path dir_;
};

TEST_F(MpiBackend, RunsOnWorkerRanksInDependencyOrder) {
  const int code = finish(start("Dependencies", {}));
  ASSERT_EQ(code, 0) << log("Dependencies");
  EXPECT_NE(log("Dependencies").find("[  PASSED  ] 1 test"), std::string::npos)
      << log("Dependencies");
  const auto lines = trace();
  auto pos = [&](const std::string& prefix) {
    return std::find_if(lines.begin(), lines.end(),
                        [&](const std::string& l) { return l.starts_with(prefix); }) -
           lines.begin();
  };
  const fs::path out = dir_ / "out";
  const long n = static_cast<long>(lines.size());
  ASSERT_LT(pos("start " + (out / ".tmp_c").string()), n);
  EXPECT_LT(pos("end " + (out / ".tmp_a").string()), pos("start " + (out / ".tmp_b").string()));
  EXPECT_LT(pos("end " + (out / ".tmp_b").string()), pos("start " + (out / ".tmp_c").string()));
  EXPECT_EQ(pos("start " + (out / ".tmp_g").string()), n) << "g is skipped: its start failed";
  // Every run ran on a worker rank (1 or 2), never on rank 0 or outside MPI.
  std::set<std::string> ranks;
  for (const auto& l : lines)
    if (l.starts_with("start ")) ranks.insert(l.substr(l.find("rank=")));
  EXPECT_TRUE(ranks.contains("rank=1") || ranks.contains("rank=2"));
  EXPECT_FALSE(ranks.contains("rank=0"));
  EXPECT_FALSE(ranks.contains("rank=none"));
  for (const char* id : {"a", "b", "c", "f", "d"}) EXPECT_TRUE(fs::exists(out / id / "run.json"));
  EXPECT_TRUE(hidden(out).empty()) << hidden(out).front();
}

TEST_F(MpiBackend, AKilledWorkerLosesOnlyItsRunWithRecoveryAndResumeSolvesIt) {
  const pid_t mpirun = start("KilledWorker", {"--enable-recovery"});
  const pid_t worker = wait_for_victim();
  ASSERT_GT(worker, 0) << log("KilledWorker");
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  EXPECT_EQ(finish(mpirun), 0) << log("KilledWorker");
  const std::string first = outcomes();
  EXPECT_NE(first.find("victim killed\n"), std::string::npos) << first << log("KilledWorker");
  for (int i = 0; i < 5; ++i)
    EXPECT_NE(first.find("r" + std::to_string(i) + " converged\n"), std::string::npos) << first;
  EXPECT_NE(log("KilledWorker").find("lost"), std::string::npos) << "rank 0 reports the rank";
  EXPECT_TRUE(fs::exists(dir_ / "out" / "victim" / "run.json")) << "reported: killed";
  // Resume: the killed run is solved again, the others are reused.
  fs::remove(dir_ / "trace.txt");
  const int code = finish(start("KilledWorker", {}, {"AWEFARM_MPI_TEST_RESUME=1"}));
  ASSERT_EQ(code, 0) << log("KilledWorker");
  const std::string second = outcomes();
  EXPECT_NE(second.find("victim converged\n"), std::string::npos) << second;
  for (int i = 0; i < 5; ++i)
    EXPECT_NE(second.find("r" + std::to_string(i) + " converged resumed\n"), std::string::npos)
        << second;
  EXPECT_EQ(trace().size(), 2u) << "only the victim is solved again (start, end)";
  EXPECT_TRUE(hidden(dir_ / "out").empty()) << hidden(dir_ / "out").front();
}

TEST_F(MpiBackend, AKilledWorkerEndsAPlainMpirunJobResumably) {
  const pid_t mpirun = start("KilledWorker", {});
  const pid_t worker = wait_for_victim();
  ASSERT_GT(worker, 0) << log("KilledWorker");
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  EXPECT_NE(finish(mpirun), 0) << "mpirun ends the job when a rank dies";
  wait_unlocked(dir_ / "out");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "victim")) << "the lost run is no finished folder";
  EXPECT_TRUE(hidden(dir_ / "out").empty()) << hidden(dir_ / "out").front();
  std::set<std::string> finished;
  for (const auto& e : fs::directory_iterator(dir_ / "out")) finished.insert(e.path().filename());
  // Resume: every run exactly once, the finished ones reused.
  fs::remove(dir_ / "trace.txt");
  const int code = finish(start("KilledWorker", {}, {"AWEFARM_MPI_TEST_RESUME=1"}));
  ASSERT_EQ(code, 0) << log("KilledWorker");
  const std::string second = outcomes();
  for (const auto& id : finished)
    EXPECT_NE(second.find(id + " converged resumed\n"), std::string::npos) << id << second;
  EXPECT_NE(second.find("victim converged\n"), std::string::npos) << second;
  std::set<std::string> started;
  for (const auto& l : trace())
    if (l.starts_with("start ")) EXPECT_TRUE(started.insert(l).second) << "solved twice: " << l;
  EXPECT_EQ(started.size(), 6 - finished.size());
}
TEST_F(MpiBackend, SigtermToMpirunStopsTheRunsAndLeavesNoStagingFolder) {
  const pid_t mpirun = start("KilledWorker", {});
  ASSERT_GT(wait_for_victim(), 0) << log("KilledWorker");
  ASSERT_EQ(::kill(mpirun, SIGTERM), 0);
  const int code = finish(mpirun);
  EXPECT_NE(code, 0);
  wait_unlocked(dir_ / "out");
  int sig = 0;
  std::ifstream(dir_ / "interrupted.txt") >> sig;
  EXPECT_EQ(sig, SIGTERM) << "the driver stopped as on SIGTERM (mpirun exit " << code << ")\n"
                          << log("KilledWorker");
  // mpirun signals the runs directly too: a run whose end reached the driver before the stop is
  // recorded killed (solved again by --resume), otherwise it is interrupted (no folder).
  if (fs::exists(dir_ / "out" / "victim")) {
    std::ifstream f(dir_ / "out" / "victim" / "run.json");
    const std::string meta((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_NE(meta.find("\"outcome\": \"killed\""), std::string::npos) << meta;
  }
  EXPECT_TRUE(hidden(dir_ / "out").empty()) << hidden(dir_ / "out").front();
}
#else
TEST(MpiBackend, NotBuilt) { GTEST_SKIP() << "the MPI backend is not built (no Open MPI)"; }
#endif

}  // namespace
