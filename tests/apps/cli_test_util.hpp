#pragma once
// Shared helpers of the CLI end-to-end tests: run the awefarm binary, capture its output.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"

namespace awefarm::testing {

struct RunResult {
  int exit_code;
  std::string out;  // stdout + stderr
};

/// A JSON file the CLI wrote (solution.json, powercurve.json, ...), parsed.
inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return nlohmann::json::parse(in);
}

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

/// A small S-AWES power-optimal orbit (no induction, cylinder or no-overlap, 8 intervals of
/// degree 3) that converges through the whole homotopy in a few seconds.
inline constexpr const char* kSmallOrbitScenario = R"(
[system]
name = "small"
[model]
averaged_induction = false
flight_cylinder = false
no_overlap = false
[bounds]
ddl_t_max = 2.4
dl_t_min = -15
dl_t_max = 20
[tether]
diameter = 0.002
[ocp]
n_intervals = 8
degree = 3
objective = "average_power"
phase_time_min = 5
phase_time_max = 50
fixed_tether_diameter = true
[guess]
l_t = 200
elevation_deg = 45
cone_deg = 15
groundspeed = 15
)";

/// A fixture with a fresh temporary folder per test (named after the test) and a helper that
/// writes scenario files into it.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = awefarm::testing::temp_dir(
        "awefarm_" + std::string(::testing::UnitTest::GetInstance()->current_test_suite()->name()) +
        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::filesystem::path dir_;
};

}  // namespace awefarm::testing
