// Scheduling overhead of the run engine (docs/runs.md), local backend: N trivial runs (a shell
// script that writes solution.json and exits) through io::RunEngine at 1 and 2 jobs, against
// the same N scripts started and waited for directly (fork/exec + waitpid, no engine). The
// difference per run is what the engine adds: folders, run.json, renames, the poll loop.
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <vector>

#include "awefarm/io/runs.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 40;
  const fs::path dir = fs::temp_directory_path() / fmt::format("awefarm_runs_bench_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path fake = dir / "trivial_solve.sh";
  std::ofstream(fake) << "#!/bin/sh\nout=\"$4\"\necho '{\"succeeded\": true, \"summary\": {}}' > "
                         "\"$out/solution.json\"\nexit 0\n";
  fs::permissions(fake, fs::perms::owner_all);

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
    double best = 1e300;
    for (int rep = 0; rep < 3; ++rep) {
      const fs::path root = dir / fmt::format("engine_{}_{}", jobs, rep);
      awefarm::io::EngineOptions o;
      o.jobs = jobs;
      o.quiet = true;
      o.executable = fake.string();
      const auto t0 = Clock::now();
      {
        awefarm::io::RunEngine e(root, o);
        for (int i = 0; i < n; ++i) {
          awefarm::io::RunSpec s;
          s.id = fmt::format("runs/p{:04d}", i);
          s.scenario_text = "trivial\n";
          e.add(std::move(s));
        }
        e.run();
      }
      best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count() / n);
    }
    fmt::print(
        "  engine, --jobs {}: {:.2f} ms per run (wall / runs), overhead vs direct {:+.2f} ms\n",
        jobs, 1e3 * best, 1e3 * (best - direct / jobs));
  }
  fs::remove_all(dir);
  return 0;
}
