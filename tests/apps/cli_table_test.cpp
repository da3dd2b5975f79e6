// `awefarm case` / `awefarm table`: bad input is rejected before anything runs or is written.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {
namespace fs = std::filesystem;

std::pair<int, std::string> run_cli(const std::string& args) {
  const std::string cmd = std::string(AWEFARM_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (auto n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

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
    const auto [rc, text] = run_cli(c.args + " --out " + out.string());
    EXPECT_EQ(rc, 2) << c.args << ": " << text;
    EXPECT_NE(text.find(c.message), std::string::npos) << c.args << ": " << text;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  fs::remove_all(dir);
}

}  // namespace
