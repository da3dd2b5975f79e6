// `awefarm case` / `awefarm table`: bad input is rejected before anything runs or is written.
#include <gtest/gtest.h>

#include "cli_test_util.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {
namespace fs = std::filesystem;

using awefarm::testing::run_cli;

TEST(CliTable, BadInputExitsTwoAndWritesNothing) {
  const auto dir = fs::temp_directory_path() / "awefarm_cli_table_test";
  fs::remove_all(dir);
  struct Case {
    std::string args, message;
  } cases[] = {
      {"case Z", "case = Z: must be one of A, B, C, D, E"},
      {"case B --u-ref -3", "--u-ref = -3: must be > 0"},
      {"case B --intervals 2", "--intervals = 2: must be in [4, 2000]"},
      {"table --cases A,Q", "--cases = Q: must be one of A, B, C, D, E"},
      {"table --cases ,", "--cases = ,: must list at least one"},
      {"table --cases B --jobs -1", "--jobs = -1: must be >= 0"},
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
