// Scheduling overhead of the run engine (docs/runs.md), per backend: N trivial runs (a shell
// script that writes solution.json and exits) through runs::RunEngine, against the same N scripts
// started and waited for directly (fork/exec + waitpid, no engine). Local backend at 1 and 2
// jobs; MPI backend (when built) with 1 and 2 worker ranks: this program runs itself as the
// driver under `mpirun -n 2|3 awefarm-mpi runs_bench --mpi-driver N`. The difference per run is
// what the engine (folders, run.json, renames, the poll loop) and the backend add.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "awefarm/runs/engine.hpp"
#include "awefarm/runs/mpi_backend.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

void write_fake(const fs::path& fake) {
  std::ofstream(fake) << "#!/bin/sh\nout=\"$4\"\necho '{\"succeeded\": true, \"summary\": {}}' > "
                         "\"$out/solution.json\"\nexit 0\n";
  fs::permissions(fake, fs::perms::owner_all);
}

/// The best of 3 passes of n trivial runs through an engine [s per run].
double engine_time(const fs::path& dir, const std::string& name, const fs::path& fake, int n,
                   int jobs, std::shared_ptr<awefarm::runs::RunLauncher> launcher) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    const fs::path root = dir / fmt::format("{}_{}", name, rep);
    awefarm::runs::EngineOptions o;
    o.jobs = jobs;
    o.quiet = true;
    o.executable = fake.string();
    o.launcher = launcher;
    const auto t0 = Clock::now();
    {
      awefarm::runs::RunEngine e(root, o);
      for (int i = 0; i < n; ++i) {
        awefarm::runs::RunSpec s;
        s.id = fmt::format("runs/p{:04d}", i);
        s.scenario_text = "trivial\n";
        e.add(std::move(s));
      }
      e.run();
    }
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() / n);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  // The driver under awefarm-mpi: the MPI backend's passes, the result on stdout.
  if (argc > 3 && std::strcmp(argv[1], "--mpi-driver") == 0) {
    const int n = std::atoi(argv[2]);
    const fs::path dir = argv[3];
    const auto launcher = awefarm::runs::mpi_launcher({});
    const double t = engine_time(dir, fmt::format("mpi_{}", launcher->slots()),
                                 dir / "trivial_solve.sh", n, 0, launcher);
    fmt::print("{:.6f}\n", t);
    return 0;
  }
  const int n = argc > 1 ? std::atoi(argv[1]) : 40;
  const fs::path dir = fs::temp_directory_path() / fmt::format("awefarm_runs_bench_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path fake = dir / "trivial_solve.sh";
  write_fake(fake);

  // Baseline: the same script run n times directly, one at a time.
  double direct = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    fs::create_directories(dir / "direct");
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) {
      const std::string out = (dir / "direct").string();
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::execl(fake.c_str(), fake.c_str(), "solve", "x", "--out", out.c_str(), nullptr);
        ::_exit(127);
      }
      ::waitpid(pid, nullptr, 0);
    }
    direct = std::min(direct, std::chrono::duration<double>(Clock::now() - t0).count() / n);
  }
  fmt::print("runs_bench: {} trivial runs; direct fork/exec/wait {:.2f} ms per run\n", n,
             1e3 * direct);
  for (int jobs : {1, 2}) {
    const double best = engine_time(dir, fmt::format("engine_{}", jobs), fake, n, jobs, nullptr);
    fmt::print(
        "  local backend, --jobs {}: {:.2f} ms per run (wall / runs), overhead vs direct {:+.2f} "
        "ms\n",
        jobs, 1e3 * best, 1e3 * (best - direct / jobs));
  }
#ifdef AWEFARM_MPI_LAUNCHER
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  for (int workers : {1, 2}) {
    const std::string cmd =
        fmt::format("{} -n {} --allow-run-as-root --oversubscribe {} {} --mpi-driver {} {}",
                    AWEFARM_MPIEXEC, workers + 1, AWEFARM_MPI_LAUNCHER, self, n, dir.string());
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[256] = {};
    const bool ok = p && std::fgets(buf, sizeof buf, p) != nullptr;
    const int status = p ? ::pclose(p) : -1;
    if (!ok || status != 0) {
      fmt::print("  MPI backend, {} worker rank(s): failed ({})\n", workers, cmd);
      continue;
    }
    const double best = std::atof(buf);
    fmt::print(
        "  MPI backend, mpirun -n {} ({} worker rank(s)): {:.2f} ms per run, overhead vs direct "
        "{:+.2f} ms\n",
        workers + 1, workers, 1e3 * best, 1e3 * (best - direct / workers));
  }
#else
  fmt::print("  MPI backend: not built\n");
#endif
  fs::remove_all(dir);
  return 0;
}
