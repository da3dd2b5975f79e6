// `awefarm study` end to end (docs/study.md): a 2×2 full-factorial study on a coarse grid (the
// AP2 power orbit, 8 intervals), its resume after SIGKILL (no run lost, none solved twice), and
// bad study files (exit 2, nothing written).
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli_test_util.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using awefarm::testing::read_json;
using awefarm::testing::run_cli;
using awefarm::testing::TempDirTest;
using nlohmann::json;

std::string study_text() {
  return fmt::format(R"([study]
name = "two_by_two"
design = "full"

[base]
scenario = "{}/scenarios/ap2_single_power.toml"
set = {{ "ocp.n_intervals" = 8 }}

[factors]
"wind.u_ref" = [9.0, 10.0]
"bounds.airspeed_max" = [30.0, 32.0]
)",
                     AWEFARM_SOURCE_DIR);
}

std::vector<std::string> hidden(const fs::path& root) {
  std::vector<std::string> h;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename().string().starts_with(".")) h.push_back(e.path().string());
  return h;
}

class CliStudy : public TempDirTest {};

TEST_F(CliStudy, TwoByTwoStudyResumesAfterSigkillWithNoRunLostOrDuplicated) {
  const auto file = write("s.toml", study_text());
  const fs::path out = dir_ / "out";
  // 1. Started with one job, killed (with its children) once the first run is finished.
  std::vector<std::string> args = {AWEFARM_CLI, "--quiet", "study", file.string(),
                                   "--jobs",    "1",       "--out", out.string()};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, args[0].c_str(), nullptr, &attr, argv.data(), environ), 0);
  posix_spawnattr_destroy(&attr);
  auto finished = [&] {
    int n = 0;
    if (fs::exists(out / "runs"))
      for (const auto& e : fs::directory_iterator(out / "runs"))
        if (!e.path().filename().string().starts_with(".")) ++n;
    return n;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (finished() < 1 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_GE(finished(), 1);
  ASSERT_LT(finished(), 4) << "the study finished before it could be interrupted";
  EXPECT_FALSE(fs::exists(out / "study.json")) << "an interrupted study writes no summary";
  const auto first_run_json = fs::last_write_time(out / "runs" / "p0001" / "run.json");

  // Without --resume the folder is refused; with another study file too.
  const auto refused = run_cli(fmt::format("study {} --out {}", file.string(), out.string()));
  EXPECT_EQ(refused.exit_code, 2) << refused.out;
  EXPECT_NE(refused.out.find("--resume"), std::string::npos) << refused.out;
  std::string other_text = study_text();
  other_text.replace(other_text.find("9.0"), 3, "8.5");
  const auto other = write("other.toml", other_text);
  const auto changed =
      run_cli(fmt::format("study {} --resume --out {}", other.string(), out.string()));
  EXPECT_EQ(changed.exit_code, 2) << changed.out;

  // 2. Resume: the four runs, the finished one reused, none solved twice.
  const auto r =
      run_cli(fmt::format("study {} --resume --jobs 2 --out {}", file.string(), out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("(resumed)"), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(out / "runs" / "p0001" / "run.json"), first_run_json)
      << "the finished run is reused, not solved again";
  const json doc = read_json(out / "study.json");
  ASSERT_EQ(doc["runs"].size(), 4u);
  std::set<std::pair<std::string, std::string>> combos;
  for (const auto& run : doc["runs"]) {
    EXPECT_EQ(run["outcome"], "converged") << run.dump();
    combos.insert({run["settings"]["wind.u_ref"].get<std::string>(),
                   run["settings"]["bounds.airspeed_max"].get<std::string>()});
    EXPECT_TRUE(run["quantities"]["P_kW"].is_number());
    EXPECT_TRUE(run["checks"].is_object()) << "every check of the run's solution.json";
  }
  EXPECT_EQ(combos.size(), 4u) << "every combination once";
  EXPECT_TRUE(doc["runs"][0]["resumed"].get<bool>());
  // Physics: more wind gives more power (the cube law, here at the same airspeed bound).
  auto power = [&](const std::string& u, const std::string& v) {
    for (const auto& run : doc["runs"])
      if (run["settings"]["wind.u_ref"] == u && run["settings"]["bounds.airspeed_max"] == v)
        return run["quantities"]["P_kW"].get<double>();
    return -1.0;
  };
  EXPECT_GT(power("10.0", "32.0"), power("9.0", "32.0"));
  // study.csv: a header and one row per run, one column per factor and per quantity.
  std::ifstream csv(out / "study.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col :
       {"wind.u_ref", "bounds.airspeed_max", "outcome", "PD_MW_per_km2", "P_kW", "R_m", "a",
        "theta_e_deg", "period_s", "iterations", "check.max_dae_residual"})
    EXPECT_NE(header.find(col), std::string::npos) << col << " in " << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 4);
  EXPECT_GT(fs::file_size(out / "figures" / "main_effect_P_kW.png"), 1000u);
  EXPECT_TRUE(hidden(out).empty()) << hidden(out).front();

  // 3. `awefarm report` shows the study: one row per point with the run's numbers, and every
  // figure the study drew, inlined.
  const auto rep = run_cli("report " + out.string());
  ASSERT_EQ(rep.exit_code, 0) << rep.out;
  EXPECT_NE(rep.out.find("1 study(ies)"), std::string::npos) << rep.out;
  std::ifstream html_in(out / "report.html");
  const std::string html((std::istreambuf_iterator<char>(html_in)), {});
  EXPECT_NE(html.find("Study two_by_two"), std::string::npos);
  for (const auto& run : doc["runs"])
    EXPECT_NE(html.find(fmt::format("<td>{:.3f}</td>", run["quantities"]["P_kW"].get<double>())),
              std::string::npos)
        << "the power of " << run["settings"].dump() << " is on the page";
  std::size_t svgs = 0;
  for (const auto& e : fs::directory_iterator(out / "figures"))
    svgs += e.path().extension() == ".svg";
  // Figures inlined into the page's markup; <script> blocks (the embedded plotly.js holds an
  // "<svg" in a string) are not markup.
  std::size_t inlined = 0;
  for (std::size_t at = 0; at < html.size();) {
    const auto svg = html.find("<svg", at);
    const auto script = html.find("<script", at);
    if (svg == std::string::npos) break;
    if (script != std::string::npos && script < svg) {
      const auto end = html.find("</script>", script);
      if (end == std::string::npos) break;
      at = end + 9;
      continue;
    }
    ++inlined;
    at = svg + 4;
  }
  EXPECT_GE(svgs, 1u);
  EXPECT_EQ(inlined, svgs) << "each of the study's figures once";
  // A damaged study.json is an error naming the file, and the page is not rewritten.
  const auto page_time = fs::last_write_time(out / "report.html");
  {
    std::ofstream bad(out / "study.json");
    bad << R"({"name": "two_by_two", "points": [{"point": "one"}], "runs": []})";
  }
  const auto damaged = run_cli("report " + out.string());
  EXPECT_EQ(damaged.exit_code, 2) << damaged.out;
  EXPECT_NE(damaged.out.find((out / "study.json").string()), std::string::npos) << damaged.out;
  EXPECT_EQ(fs::last_write_time(out / "report.html"), page_time);
}

TEST_F(CliStudy, BadStudyFilesExitTwoAndWriteNothing) {
  const std::string base = fmt::format(
      "[base]\nscenario = \"{}/scenarios/ap2_single_power.toml\"\n", AWEFARM_SOURCE_DIR);
  struct Case {
    std::string text, message, extra;
  } cases[] = {
      {base + "[factors]\n\"bounds.bogus\" = [1, 2]\n", "bounds.bogus = 1: unknown key", ""},
      {base + "[factors]\n\"model.acceleration_limit\" = [3]\n",
       "model.acceleration_limit = 3: must be true or false", ""},
      {base + "[factors]\n\"wind.u_ref\" = []\n",
       "factors.wind.u_ref = []: must list at least one value", ""},
      {base + "[factors]\n\"wind.u_ref\" = 9\n", "factors.wind.u_ref = 9: must be a list", ""},
      {base + "[factors]\n", "factors = <missing>", ""},
      {base + "[factors]\na.x = [1,2,3,4,5,6]\nb.y = [1,2,3,4,5,6]\nc.z = [1,2,3,4,5,6]\n",
       "design = 216 runs: is larger than 200 runs: pass --force", ""},
      {base + "[study]\ndesign = \"latin\"\n[factors]\n\"wind.u_ref\" = [9]\n",
       "study.design = \"latin\": must be one of", ""},
      {"[base]\ncases = [\"B\", \"Q\"]\n[factors]\n\"wind.u_ref\" = [9]\n", "base.cases", ""},
      {"[factors]\n\"wind.u_ref\" = [9]\n", "base = <missing>", ""},
      {base + "[factors]\n\"wind.u_ref\" = [9]\n[typo]\n", "typo = ", ""},
      {base + "[study]\ndesign = \"points\"\n", "points = <missing>", ""},
      {base + "[study]\njobs = 3\n[factors]\n\"wind.u_ref\" = [9]\n", "study.jobs = 3: unknown key",
       ""},
  };
  for (const auto& c : cases) {
    const auto f = write("bad.toml", c.text);
    const fs::path out = dir_ / "out";
    const auto r = run_cli(fmt::format("study {} --out {} {}", f.string(), out.string(), c.extra));
    EXPECT_EQ(r.exit_code, 2) << c.text << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.text << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << c.text;
  }
  // --dry-run validates and lists the runs without writing anything.
  const auto f = write("ok.toml", study_text());
  const fs::path out = dir_ / "dry";
  const auto dry = run_cli(fmt::format("study {} --dry-run --out {}", f.string(), out.string()));
  EXPECT_EQ(dry.exit_code, 0) << dry.out;
  EXPECT_NE(dry.out.find("4 run(s)"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("--set bounds.airspeed_max=32.0 --set wind.u_ref=10.0"), std::string::npos)
      << dry.out;
  EXPECT_FALSE(fs::exists(out));
  // A level is passed on as the text the user wrote (shortest round trip), not as 17 digits.
  const auto g = write("levels.toml",
                       "[base]\ncases = [\"B\"]\n[factors]\n\"bounds.anticollision_factor\" = "
                       "[3.3, 0.1, 4e-7]\n");
  const auto lv = run_cli(fmt::format("study {} --dry-run --out {}", g.string(), out.string()));
  EXPECT_EQ(lv.exit_code, 0) << lv.out;
  for (const char* t :
       {"anticollision_factor=3.3\n", "anticollision_factor=0.1\n", "anticollision_factor=4e-07\n"})
    EXPECT_NE(lv.out.find(t), std::string::npos) << t << "\n" << lv.out;
  EXPECT_EQ(lv.out.find("2999"), std::string::npos) << lv.out;
  EXPECT_FALSE(fs::exists(out));
}

// Every study file shipped in scenarios/studies/ (the designs docs/paper.md reports) validates:
// its --dry-run exits 0, lists as many runs as its header announces and writes nothing. A key
// renamed in the scenario reader or a level out of its range would break the documented study.
TEST_F(CliStudy, ShippedStudyFilesValidate) {
  const fs::path dir = fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / "studies";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++files;
    const fs::path out = dir_ / entry.path().stem();
    const auto r =
        run_cli(fmt::format("study {} --dry-run --out {}", entry.path().string(), out.string()));
    EXPECT_EQ(r.exit_code, 0) << entry.path() << "\n" << r.out;
    // "N point(s), M run(s)": one listed line per run.
    const auto pos = r.out.find(" run(s)");
    ASSERT_NE(pos, std::string::npos) << r.out;
    auto start = r.out.rfind(' ', pos - 1);
    const int announced = std::stoi(r.out.substr(start + 1, pos - start - 1));
    int listed = 0;
    for (std::size_t at = r.out.find("  runs/"); at != std::string::npos;
         at = r.out.find("  runs/", at + 1))
      ++listed;
    EXPECT_EQ(listed, announced) << entry.path() << "\n" << r.out;
    EXPECT_GT(announced, 0) << entry.path();
    EXPECT_FALSE(fs::exists(out)) << entry.path();
  }
  EXPECT_GE(files, 1) << dir;
}

}  // namespace
