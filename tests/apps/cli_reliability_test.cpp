// End-to-end regression tests of issue 11 (reliability): unbounded work refused up front, no
// damaged file called success, every number range-checked before anything is built, readable
// messages, and the CLI conventions (--version, --quiet and --out defaults in every help).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::testing::run_cli;
using awefarm::testing::RunResult;

class CliReliability : public awefarm::testing::TempDirTest {
 protected:
  /// Runs awefarm with files limited to `kib` KiB (RLIMIT_FSIZE; SIGXFSZ ignored so a write past
  /// the limit fails with EFBIG, as on a full disk).
  RunResult run_with_file_limit(int kib, const std::string& args) {
    // Debian's sh (dash) counts `ulimit -f` in 512-byte blocks.
    const std::string cmd = "sh -c 'trap \"\" XFSZ; ulimit -f " + std::to_string(kib * 2) +
                            " 2>/dev/null; exec " + std::string(AWEFARM_CLI) + " " + args + "'";
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (auto n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WEXITSTATUS(status), out};
  }
  int entries(const fs::path& d) {
    if (!fs::exists(d)) return 0;
    int n = 0;
    for (const auto& e : fs::directory_iterator(d)) {
      (void)e;
      ++n;
    }
    return n;
  }
  void expect_input_error(const std::string& args, const std::string& message) {
    const auto out = dir_ / "never";
    const auto r = run_cli(args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
};

// ---- item 1: the farm packing's work is bounded by the inputs ----
TEST_F(CliReliability, FarmRefusesInputsWhoseWorkIsUnbounded) {
  // Used to segfault (lattice count overflowing an int).
  expect_input_error("farm -q --unit-diameter 1e-9", "farm.layout.unit_diameter = 1e-09");
  expect_input_error("farm -q --park-diameter 1e12", "farm.layout.park_diameter = 1e+12");
  // The sizing rule would ask for 7e11 units: refused before the conversion to int.
  expect_input_error("farm -q --units 0 --unit-diameter 1e-3",
                     "farm.layout.unit_diameter = 0.001: gives 7e+11 units");
  const auto s = write("huge.toml", "[farm.layout]\npark_diameter = 1e308\n");
  expect_input_error("farm -q " + s.string(), "farm.layout.park_diameter = 1e+308");
}

TEST_F(CliReliability, FarmWithTinyUnitsInALargeParkStaysSmall) {
  // 30 units of 0.16 m in a 1000 m park used to build a 88-million-point lattice (> 3 GB);
  // within 1.5 GB of address space it now packs at once.
  const auto out = dir_ / "tiny";
  const std::string cmd = "sh -c 'ulimit -v 1500000; exec " + std::string(AWEFARM_CLI) +
                          " farm -q --unit-diameter 0.16 --out " + out.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (auto n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int status = pclose(p);
  ASSERT_EQ(WEXITSTATUS(status), 0) << text;
  std::ifstream in(out / "farm.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["layout"]["units"].size(), 30u);
}

// ---- item 3: no damaged file called success ----
TEST_F(CliReliability, FarmOnAFullDiskFailsWithTheOsErrorAndWritesNothing) {
  const auto out = dir_ / "full";
  // farm.json (a few KiB) fits, the figures do not.
  const auto r = run_with_file_limit(16, "farm --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.out;  // kExitWriteError: could not write the output
  EXPECT_NE(r.out.find("File too large"), std::string::npos) << r.out;  // strerror(EFBIG)
  EXPECT_NE(r.out.find("cannot write"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("eta_tot"), std::string::npos) << "the summary still reaches stdout\n"
                                                      << r.out;
  EXPECT_EQ(entries(out), 0) << "no truncated farm.pdf, no staging folder";
}

TEST_F(CliReliability, SolveOnAFullDiskKeepsTheSummaryAndNamesTheOsError) {
  const auto s = write("small.toml", awefarm::testing::kSmallOrbitScenario);
  const auto out = dir_ / "full";
  const auto r = run_with_file_limit(8, "solve --quiet " + s.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.out;  // kExitWriteError: could not write the output
  EXPECT_NE(r.out.find("File too large"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("solution.json"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("average power"), std::string::npos) << "summary lost\n" << r.out;
  EXPECT_EQ(entries(out), 0);
}

// ---- item 5: simulate output bounded by memory up front ----
TEST_F(CliReliability, SimulateRefusesAnOutputThatDoesNotFitInMemory) {
  std::ifstream in(fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / "simulate_single.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find("[simulation]");
  ASSERT_NE(at, std::string::npos);
  // 5e6 samples (inside the 1e7 sample cap, but many GB of output): refused before the model
  // is recorded (it used to die of memory).
  text = text.substr(0, at) + "[simulation]\nt_end = 0.5\noutput_step = 1e-7\n";
  const auto s = write("dense.toml", text);
  expect_input_error("simulate -q " + s.string(),
                     "simulation.output_step = 1e-07: with simulation.t_end = 0.5 s");
}

// ---- items 9, 10: every number finite and in a physical range, exit 2 before any solve ----
TEST_F(CliReliability, OutOfRangeNumbersAreInputErrors) {
  const std::string sys = "[system]\nname = \"x\"\n";
  struct Case {
    std::string toml, args, message;
  };
  const Case solve_cases[] = {
      {"[bounds]\nz_min = -1\n", "", "bounds.z_min = -1: must be in [0, 10000] [m]"},
      {"[wind]\nu_ref = 1e300\n", "", "wind.u_ref = 1e+300: must be in [0.1, 100] [m/s]"},
      {"[aircraft]\nreference_mass = 5e-324\n", "", "aircraft.reference_mass = 4.94066e-324"},
      {"[guess]\ngroundspeed = 1e-300\n", "", "guess.groundspeed = 1e-300"},
      {"", "--fixed-radius inf", "ocp.fixed_radius = inf"},
      {"[solverr]\nmax_iter = 3\n", "", "solverr = (a table): unknown key"},
  };
  for (const auto& c : solve_cases) {
    const auto s = write("s.toml", sys + c.toml);
    expect_input_error("solve -q " + s.string() + " " + c.args, c.message);
  }
  expect_input_error("case B -q --wind-speed 1e308", "wind.u_ref = 1e+308");
  expect_input_error("case B -q --omega-max 1e-300", "bounds.omega_max_deg = 1e-300");
  // A --start file that is JSON but not an nlp_point (used to be json type_error.302).
  const auto st = write("start.json", "{\"schema\":1}");
  const auto s = write("s.toml", sys);
  expect_input_error("solve -q " + s.string() + " --start " + st.string(), "start = ");

  std::ifstream in(fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / "simulate_single.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string sim = ss.str();
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string t = sim;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  const Case sim_cases[] = {
      {replace("elevation_deg = 40", "elevation_deg = -1"), "", "initial.elevation_deg = -1"},
      {replace("tether_length = 400", "tether_length = 1e308"), "",
       "initial.tether_length = 1e+308"},
      {replace("t_end = 8.0", "t_end = 1e-300"), "", "simulation.t_end = 1e-300"},
  };
  for (const auto& c : sim_cases) {
    const auto f = write("sim.toml", c.toml);
    expect_input_error("simulate -q " + f.string(), c.message);
  }

  const Case farm_cases[] = {
      {"[site.wind]\nspeed = 1e200\n", "", "site.wind.speed = 1e+200: must be in (0, 100] [m/s]"},
      {"[site.wind]\nkind = \"weibull\"\nk = 1e-3\nA = 8\n", "",
       "site.wind.k = 0.001: must be in [0.3, 20]"},
      {"[farm.layout]\nunit_count = 0\nunit_diameter = 1e-6\n", "",
       "farm.layout.unit_diameter = 1e-06: gives 7e+17 units"},
  };
  for (const auto& c : farm_cases) {
    const auto f = write("farm.toml", c.toml);
    expect_input_error("farm -q " + f.string(), c.message);
  }
}

// ---- item 11: clear, bounded messages ----
TEST_F(CliReliability, MessagesAreShortEscapedAndNameTheRealCause) {
  // An aircraft file that is a folder: the message says so (it used to blame aircraft.name).
  fs::create_directories(dir_ / "kite.toml");
  const auto s = write("s.toml", "[system]\n[aircraft]\ndata = \"kite.toml\"\n");
  expect_input_error("solve -q " + s.string(), "aircraft.data = \"kite.toml\": is a folder");

  // An unknown option is named as such (it used to read "File does not exist: 1").
  auto r = run_cli("farm --out " + (dir_ / "x").string() + " --bogus 1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--bogus"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("File does not exist"), std::string::npos) << r.out;

  // A 200 KB string value and a control character in a key: truncated and escaped.
  const auto big = write(
      "big.toml", "[system]\nname = \"x\"\narchitecture = \"" + std::string(200000, 'a') + "\"\n");
  r = run_cli("solve -q " + big.string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.out.substr(0, 400);
  EXPECT_LT(r.out.size(), 1000u) << r.out.substr(0, 400);
  // TOML's \u escape puts an ESC into a key (raw control characters are a syntax error).
  const auto ctl = write("ctl.toml", "[system]\nname = \"x\"\n\"k\\u001b[31m\" = 1\n");
  r = run_cli("solve -q " + ctl.string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << "raw escape character reached the terminal";
  EXPECT_NE(r.out.find("\\x1b"), std::string::npos) << r.out;

  // report names its own argument, not an --out it does not have.
  write("file", "x");
  r = run_cli("report " + (dir_ / "file").string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out.find("--out"), std::string::npos) << r.out;
}

// ---- item 12: conventions ----
TEST_F(CliReliability, VersionQuietAndOutDefaultsInEveryHelp) {
  auto r = run_cli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out.rfind("awefarm ", 0), 0u) << r.out;
  for (const char* cmd :
       {"run", "farm", "simulate", "solve", "case", "table", "pareto", "report"}) {
    r = run_cli(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd << r.out;
    EXPECT_NE(r.out.find("--quiet"), std::string::npos) << cmd << "\n" << r.out;
    if (std::string(cmd) != "report")
      EXPECT_NE(r.out.find("--out TEXT=awefarm-out/"), std::string::npos)
          << cmd << ": default of --out\n"
          << r.out;
  }
  r = run_cli("report --help");
  EXPECT_NE(r.out.find("report.html"), std::string::npos) << r.out;
}

TEST_F(CliReliability, EveryHelpEndsWithAnExampleAndShowsItsOwnDefaults) {
  for (const char* cmd : {"", "run", "farm", "simulate", "solve", "check", "case", "table",
                          "pareto", "powercurve", "report", "study"}) {
    const auto r = run_cli(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd << r.out;
    EXPECT_NE(r.out.find("\nExample"), std::string::npos) << cmd << "\n" << r.out;
  }
  // run solves case B (table's default is every case): each help shows its own --cases.
  EXPECT_NE(run_cli("run --help").out.find("--cases TEXT=B "), std::string::npos);
  EXPECT_NE(run_cli("table --help").out.find("--cases TEXT=A,B,C,D,E "), std::string::npos);
  // One name per concept: the reference wind speed is --wind-speed wherever it is an option.
  for (const char* cmd : {"solve", "case", "table", "run"}) {
    const auto r = run_cli(std::string(cmd) + " --help");
    EXPECT_NE(r.out.find("--wind-speed"), std::string::npos) << cmd;
    EXPECT_EQ(r.out.find("--u-ref"), std::string::npos) << cmd;
  }
}

TEST_F(CliReliability, EmptyOutMissingSystemAndNonRegularFilesAreRefused) {
  auto r = run_cli("pareto " +
                   (fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / "paper_case_B.toml").string() +
                   " --out ''");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--out = \"\": must name a folder"), std::string::npos) << r.out;

  // A file without [system] (here a farm scenario) is not silently the default S-AWES.
  const auto farm = fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / "farm_fig1.toml";
  expect_input_error("solve -q " + farm.string(), "system = (missing)");
  // /dev/zero used to be read to exhaustion (3 GB and more).
  expect_input_error("solve -q /dev/zero", "scenario = /dev/zero: is not a regular file");
  // A file beyond the 16 MiB limit (sparse: nothing is really written).
  const auto huge = dir_ / "huge.toml";
  std::ofstream(huge) << "[system]\n";
  fs::resize_file(huge, 17u << 20);
  expect_input_error("solve -q " + huge.string(), "input files are limited to 16777216 bytes");
}

}  // namespace
