#pragma once
// Shared helpers of the CLI end-to-end tests: run the awefarm binary, capture its output.
#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace awefarm::testing {

struct RunResult {
  int exit_code;
  std::string out;  // stdout + stderr
};

/// Runs `awefarm <args>` (the binary under test, AWEFARM_CLI) and returns its exit code and
/// combined output.
inline RunResult run_cli(const std::string& args) {
  const std::string cmd = std::string(AWEFARM_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (auto n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace awefarm::testing
