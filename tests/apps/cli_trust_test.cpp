// End-to-end regression tests of issue 27, section 2 ("no silently wrong number"): every probe
// input is refused up front with `field = value: rule`, exit 2 and nothing written; an output
// that cannot be written has its own exit code. No test here solves an orbit.
#include <gtest/gtest.h>
#include <sys/mount.h>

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

class CliTrust : public awefarm::testing::TempDirTest {
 protected:
  /// awefarm run in `cwd` (for commands whose default output folder is relative).
  RunResult run_in(const fs::path& cwd, const std::string& args) {
    return run_cli_cmd("cd '" + cwd.string() + "' && " + std::string(AWEFARM_CLI) + " " + args);
  }
  static RunResult run_cli_cmd(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (auto n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    const int status = pclose(p);
    return {WEXITSTATUS(status), out};
  }
  /// `args` exits 2 with `message` and creates no `--out` folder.
  void expect_refused(const std::string& args, const std::string& message) {
    const auto out = dir_ / "never";
    const auto r = run_cli(args + " --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  static std::string paper(const char* file) {
    return (fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / file).string();
  }
};

TEST_F(CliTrust, LongStudyNamesAreRefusedUpFrontLeavingNoFolder) {
  const std::string base = "[base]\ncases = [\"B\"]\n[factors]\n\"wind.u_ref\" = [9]\n";
  for (const std::size_t n : {300u, 5000u}) {
    const auto f = write("long.toml", "[study]\nname = \"" + std::string(n, 'x') + "\"\n" + base);
    for (const char* extra : {"--dry-run", ""}) {
      const auto r = run_in(dir_, "study " + f.string() + " " + extra);
      EXPECT_EQ(r.exit_code, 2) << n << " " << extra << "\n" << r.out;
      EXPECT_NE(r.out.find("study.name = \"xxx"), std::string::npos) << r.out;
      EXPECT_NE(r.out.find("must be at most 200 bytes"), std::string::npos) << r.out;
      EXPECT_FALSE(fs::exists(dir_ / "awefarm-out")) << n << " " << extra;
    }
  }
  // 200 bytes is a valid name (the dry run writes nothing either).
  const auto f = write("ok.toml", "[study]\nname = \"" + std::string(200, 'y') + "\"\n" + base);
  const auto r = run_in(dir_, "study " + f.string() + " --dry-run");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "awefarm-out"));
}

TEST_F(CliTrust, AnEmptyTableAsAStudyFactorIsRefused) {
  const auto f = write("f.toml",
                       "[base]\ncases = [\"B\"]\n[factors]\n\"wind.u_ref\" = [9]\n"
                       "\"bounds.ddl_t_max\" = {}\n");
  expect_refused("study " + f.string(), "factors.bounds.ddl_t_max = {}: must be a list of values");
}

TEST_F(CliTrust, SweepPointsSharingAFolderNameAreRefusedBeforeSolving) {
  expect_refused("pareto " + paper("paper_case_B.toml") + " --radii 30:30.00003:0.00001",
                 "would share points/R_0030.0000");
  expect_refused("powercurve " + paper("paper_case_E.toml") + " --wind-speeds 7:7.0004:0.0002",
                 "would share points/u_007.000");
  // A radius below bounds.radius_min is refused too, naming the rule.
  expect_refused(
      "pareto " + paper("paper_case_B.toml") + " --radii 1:3:1",
      "radii = 1:3:1: gives R = 1 m: ocp.fixed_radius = 1: must be >= bounds.radius_min");
}

TEST_F(CliTrust, WindSpeedsBelowTheUrefMinimumAreRefusedInThePlan) {
  expect_refused("powercurve " + paper("paper_case_E.toml") + " --wind-speeds 0.05:0.05:1",
                 "--wind-speeds = 0.05:0.05:1: gives u_ref = 0.05 m/s: wind.u_ref = 0.05: must be "
                 "in [0.1, 100] [m/s]");
  // 1e-300 rounds to a folder speed of 0 (it reached the child as wind.u_ref = 0).
  expect_refused("powercurve " + paper("paper_case_E.toml") + " --wind-speeds 1e-300:1:1",
                 "gives u_ref = 0 m/s: wind.u_ref = 0: must be > 0 [m/s]");
}

TEST_F(CliTrust, SimulateRefusesAnEmptyControlRowOfATable) {
  const auto s = write("sim.toml", "[controls]\nkind = \"table\"\ntimes = [0, 1]\nddelta_e = []\n");
  expect_refused("simulate " + s.string(), "controls.ddelta_e = []: must have 2 entries");
}

TEST_F(CliTrust, ReportRefusesForeignSchemasAndNonNumbersAndRewritesNothing) {
  const auto dir = dir_ / "results";
  fs::create_directories(dir / "sweep");
  std::ofstream(dir / "report.html") << "old page";
  struct Case {
    const char* file;
    nlohmann::json doc;
    const char* message;
  };
  const nlohmann::json point{{"radius_m", 20.0},
                             {"seed", true},
                             {"converged", true},
                             {"status", "converged"},
                             {"power_density_MW_per_km2", 8.0},
                             {"power_per_wing_area_kW_per_m2", 1.0},
                             {"average_power_kW", 11.0},
                             {"elevation_deg", 40.0},
                             {"induction_factor", 0.1},
                             {"max_ellipse_ratio", 1.0},
                             {"iterations", 100},
                             {"solve_time_s", 1.0}};
  const nlohmann::json pareto{{"schema", "awefarm.pareto/1"},
                              {"seed_radius_m", 20.0},
                              {"power_gain", 1.0},
                              {"power_density_loss", 1.0},
                              {"points", {point}}};
  auto with = [](nlohmann::json d, const std::string& ptr, nlohmann::json v) {
    d[nlohmann::json::json_pointer(ptr)] = std::move(v);
    return d;
  };
  const Case cases[] = {
      {"sweep/pareto.json", with(pareto, "/schema", "awefarm.bogus/9"),
       "schema = \"awefarm.bogus/9\": must be \"awefarm.pareto/1\""},
      {"sweep/pareto.json", with(pareto, "/points/0/power_density_MW_per_km2", "8"),
       "points[0].power_density_MW_per_km2 = \"8\": must be a number"},
      {"sweep/pareto.json", with(pareto, "/points/0/average_power_kW", nullptr),
       "points[0].average_power_kW = null (or missing): must be a number"},
      {"table.json",
       {{"schema", "awefarm.table/1"},
        {"rows",
         {{{"case", "B"},
           {"succeeded", true},
           {"paper", {{"a", 0.21}, {"R_m", 18.4}, {"PD_MW_per_km2", 7.3}, {"P_kW", 11.0}}},
           {"ours",
            {{"a", "0.2"},
             {"R_m", 18.0},
             {"PD_MW_per_km2", 7.0},
             {"P_kW", 11.0},
             {"theta_e_deg", 40.0},
             {"period_s", 2.0}}}}}}},
       "rows[0].ours.a = \"0.2\": must be a number"},
      {"table.json",
       {{"schema", "awefarm.bogus/9"}, {"rows", nlohmann::json::array()}},
       "must be \"awefarm.table/1\""},
      {"study.json",
       {{"schema", "awefarm.study/1"},
        {"points", nlohmann::json::array()},
        {"runs", {{{"point", 1}, {"quantities", {{"PD_MW_per_km2", "7"}}}}}}},
       "runs[0].quantities.PD_MW_per_km2 = \"7\": must be a number or null"},
  };
  for (const auto& c : cases) {
    fs::remove(dir / "table.json");
    fs::remove(dir / "study.json");
    fs::remove(dir / "sweep" / "pareto.json");
    std::ofstream(dir / c.file) << c.doc.dump();
    const auto r = run_cli("report " + dir.string());
    EXPECT_EQ(r.exit_code, 2) << c.file << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.file << "\n" << r.out;
    std::ifstream in(dir / "report.html");
    std::stringstream page;
    page << in.rdbuf();
    EXPECT_EQ(page.str(), "old page") << c.file;
    EXPECT_FALSE(fs::exists(dir / "report_figures")) << c.file;
  }
}

TEST_F(CliTrust, StartPointOfAnotherStructureIsRefused) {
  const auto s = write("s.toml", "[system]\nname = \"x\"\n");
  const nlohmann::json point{{"schema", "awefarm.nlp_point/1"},
                             {"architecture", "single"},
                             {"n_intervals", 40},
                             {"degree", 4},
                             {"w_si", {1.0, 2.0}},
                             {"scales", {1.0, 1.0}},
                             {"lambda", {0.0}},
                             {"z_l", {0.0, 0.0}},
                             {"z_u", {0.0, 0.0}}};
  auto write_point = [&](const nlohmann::json& p) {
    const auto f = dir_ / "nlp_point.json";
    std::ofstream(f) << p.dump();
    return f.string();
  };
  auto changed = [&](const char* key, nlohmann::json v) {
    auto p = point;
    p[key] = std::move(v);
    return write_point(p);
  };
  expect_refused("solve -q " + s.string() + " --start " + changed("architecture", "dual"),
                 "start = architecture dual: must be the problem's architecture single");
  expect_refused("solve -q " + s.string() + " --start " + changed("degree", 3),
                 "start = degree 3: must be the problem's degree 4");
  expect_refused("solve -q " + s.string() + " --intervals 20 --start " + write_point(point),
                 "start = n_intervals 40: must be the problem's n_intervals 20");
  auto p = point;
  p.erase("degree");
  expect_refused("solve -q " + s.string() + " --start " + write_point(p), "start = ");
}

TEST_F(CliTrust, TypeErrorsReadFieldValueRule) {
  const auto s = write("s.toml", "[system]\nname = \"x\"\n");
  expect_refused("solve " + s.string() + " --intervals 4.5",
                 "--intervals = 4.5: must be an integer");
  expect_refused("case B --wind-speed fast", "--wind-speed = fast: must be a number");
  expect_refused("table --jobs two", "--jobs = two: must be an integer");
  const auto r = run_cli("solve " + s.string() + " --max-iter 1e3 --out " + (dir_ / "n").string());
  EXPECT_EQ(r.out.find("not a number of the right kind"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Could not convert"), std::string::npos) << r.out;
}

TEST_F(CliTrust, EmptyValuesAndMalformedCaseListsAreRefused) {
  const auto s = write("s.toml", "[system]\nname = \"x\"\n");
  expect_refused("solve " + s.string() + " --intervals \"\"",
                 "--intervals = \"\": must not be empty");
  expect_refused("solve " + s.string() + " --fixed-radius \"\"",
                 "--fixed-radius = \"\": must not be empty");
  expect_refused("table --jobs \"\"", "--jobs = \"\": must not be empty");
  expect_refused("case B --wind-speed \"\"", "--wind-speed = \"\": must not be empty");
  expect_refused("farm --units \"\"", "--units = \"\": must not be empty");
  expect_refused("table --cases \"\"", "--cases = \"\": must not be empty");
  expect_refused("table --cases A,,B", "--cases = A,,B: must be labels separated by single commas");
  expect_refused("table --cases B,", "--cases = B,: must be labels separated by single commas");
  expect_refused("table --cases \" B\"",
                 "--cases =  B: must be labels separated by commas without");
  expect_refused("table --cases A,B,A", "lists case A twice");
}

TEST_F(CliTrust, AFullDiskHasItsOwnExitCode) {
  // A 64 KiB tmpfs, nearly filled: farm.json fits, the figures do not (ENOSPC). Needs root (a
  // mount); elsewhere the RLIMIT_FSIZE tests of cli_reliability_test cover exit 4 (EFBIG).
  const auto mnt = dir_ / "disk";
  fs::create_directories(mnt);
  if (mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64k") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (not root?)";
  struct Unmount {
    fs::path p;
    ~Unmount() { umount(p.c_str()); }
  } unmount{mnt};
  const auto out = mnt / "out";
  const auto r = run_cli("farm --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 4) << r.out;
  EXPECT_NE(r.out.find("No space left on device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("could not write the output"), std::string::npos) << r.out;
  // Nothing under a final name: the folder is empty or gone (no staging folder left).
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << r.out;
}

}  // namespace
