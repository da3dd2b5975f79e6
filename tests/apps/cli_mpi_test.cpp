// `awefarm study|pareto|table|run --mpi` refusals (docs/runs.md "Backends"): too few ranks, --jobs
// with --mpi, a bad study file under mpirun: exit 2 with the rule, nothing written. Skipped
// when the MPI backend is not built.
#include <fmt/format.h>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::testing::run_cli;
using awefarm::testing::RunResult;
using awefarm::testing::TempDirTest;

class CliMpi : public TempDirTest {};

#ifdef AWEFARM_MPI_LAUNCHER
/// `mpirun -n N awefarm ARGS` with the combined output.
RunResult mpirun(int n, const std::string& args) {
  const std::string cmd = fmt::format("{} -n {} --allow-run-as-root --oversubscribe {} {} 2>&1",
                                      AWEFARM_MPIEXEC, n, AWEFARM_CLI, args);
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (auto k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

std::string study_text() {
  return fmt::format(
      "[base]\nscenario = \"{}/scenarios/ap2_single_power.toml\"\n[factors]\n\"wind.u_ref\" = "
      "[9.0, 10.0]\n",
      AWEFARM_SOURCE_DIR);
}

TEST_F(CliMpi, RefusalsExitTwoAndWriteNothing) {
  const auto study = write("s.toml", study_text());
  const fs::path out = dir_ / "out";
  // One rank: nobody to solve.
  const auto one = mpirun(1, fmt::format("study {} --mpi --out {}", study.string(), out.string()));
  EXPECT_EQ(one.exit_code, 2) << one.out;
  EXPECT_NE(one.out.find("needs at least 2 MPI ranks"), std::string::npos) << one.out;
  // Not under mpirun at all: the same (awefarm-mpi is a singleton of one rank).
  const auto plain = run_cli(fmt::format("study {} --mpi --out {}", study.string(), out.string()));
  EXPECT_EQ(plain.exit_code, 2) << plain.out;
  EXPECT_NE(plain.out.find("needs at least 2 MPI ranks"), std::string::npos) << plain.out;
  // --jobs has no meaning with --mpi (one run per worker rank).
  const auto jobs =
      mpirun(2, fmt::format("study {} --mpi --jobs 2 --out {}", study.string(), out.string()));
  EXPECT_EQ(jobs.exit_code, 2) << jobs.out;
  EXPECT_NE(jobs.out.find("--jobs = 2: cannot be combined with --mpi"), std::string::npos)
      << jobs.out;
  // A bad study file is refused by the driver (once, not once per rank).
  const auto bad = write("bad.toml", study_text() + "\"bounds.bogus\" = [1, 2]\n");
  const auto refused =
      mpirun(3, fmt::format("study {} --mpi --out {}", bad.string(), out.string()));
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  const std::string rule = "bounds.bogus = 1: unknown key";
  ASSERT_NE(refused.out.find(rule), std::string::npos) << refused.out;
  EXPECT_EQ(refused.out.find(rule), refused.out.rfind(rule)) << "one driver: " << refused.out;
  // table, run and pareto take --mpi too.
  for (const char* cmd : {"table", "run", "pareto", "study"})
    EXPECT_NE(run_cli(fmt::format("{} --help", cmd)).out.find("--mpi"), std::string::npos) << cmd;
  EXPECT_FALSE(fs::exists(out));
}
#else
TEST_F(CliMpi, NotBuilt) { GTEST_SKIP() << "the MPI backend is not built (no Open MPI)"; }
#endif

}  // namespace
