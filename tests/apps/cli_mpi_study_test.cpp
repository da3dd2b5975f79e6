// `mpirun -n 3 awefarm study STUDY.toml --mpi` against the local backend (docs/runs.md
// "Backends"): the 2×2 study of cli_study_test.cpp (AP2 power orbit, 8 intervals) solved by
// both gives the same folder layout, the same files and the same results (every JSON value but
// timings, the same study.csv but its timing columns). Skipped when the MPI backend is not built.
#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cli_test_util.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::testing::read_json;
using awefarm::testing::run_cli;
using awefarm::testing::TempDirTest;
using nlohmann::json;

class CliMpiStudy : public TempDirTest {};

#ifdef AWEFARM_MPI_LAUNCHER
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

bool is_timing(const std::string& key) { return key.ends_with("time_s"); }

/// `j` without its timings (keys ending in time_s), and the run folder's path made relative.
json without_timings(json j, const std::string& root) {
  if (j.is_object()) {
    json o = json::object();
    for (auto& [k, v] : j.items())
      if (!is_timing(k)) o[k] = without_timings(v, root);
    return o;
  }
  if (j.is_array()) {
    for (auto& v : j) v = without_timings(v, root);
    return j;
  }
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    for (std::size_t p; (p = s.find(root)) != std::string::npos;) s.replace(p, root.size(), "ROOT");
    return s;
  }
  return j;
}

/// study.csv without its timing columns.
std::vector<std::string> csv_without_timings(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  std::vector<std::string> out;
  for (const auto& r : rows) {
    std::string s;
    for (std::size_t c = 0; c < r.size(); ++c)
      if (!is_timing(rows[0][c])) s += r[c] + "|";
    out.push_back(s);
  }
  return out;
}

std::set<std::string> tree(const fs::path& root) {
  std::set<std::string> t;
  for (const auto& e : fs::recursive_directory_iterator(root))
    t.insert(fs::relative(e.path(), root).string());
  return t;
}

TEST_F(CliMpiStudy, TheSameStudyGivesTheSameResultsWithTheLocalAndTheMpiBackend) {
  const auto study = write("s.toml", study_text());
  const fs::path local = dir_ / "local", mpi = dir_ / "mpi";
  const auto l =
      run_cli(fmt::format("--quiet study {} --jobs 2 --out {}", study.string(), local.string()));
  ASSERT_EQ(l.exit_code, 0) << l.out;
  const std::string cmd =
      fmt::format("{} -n 3 --allow-run-as-root --oversubscribe {} study {} --mpi --out {} 2>&1",
                  AWEFARM_MPIEXEC, AWEFARM_CLI, study.string(), mpi.string());
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (auto k = fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  ASSERT_EQ(WEXITSTATUS(pclose(p)), 0) << out;
  EXPECT_NE(out.find("[study] runs/p0004 "), std::string::npos) << "progress lines: " << out;

  EXPECT_EQ(tree(local), tree(mpi)) << "the same folder layout and files";
  const json a = read_json(local / "study.json"), b = read_json(mpi / "study.json");
  EXPECT_EQ(without_timings(a, local.string()), without_timings(b, mpi.string()));
  ASSERT_EQ(a["runs"].size(), 4u);
  for (const auto& run : a["runs"]) EXPECT_EQ(run["outcome"], "converged") << run.dump();
  EXPECT_EQ(csv_without_timings(local / "study.csv"), csv_without_timings(mpi / "study.csv"));
  for (const auto& id : {"p0001", "p0002", "p0003", "p0004"}) {
    const fs::path ra = local / "runs" / id, rb = mpi / "runs" / id;
    EXPECT_EQ(without_timings(read_json(ra / "solution.json"), local.string()),
              without_timings(read_json(rb / "solution.json"), mpi.string()))
        << id;
    EXPECT_EQ(without_timings(read_json(ra / "run.json"), local.string()),
              without_timings(read_json(rb / "run.json"), mpi.string()))
        << id;
  }
}
#else
TEST_F(CliMpiStudy, NotBuilt) { GTEST_SKIP() << "the MPI backend is not built (no Open MPI)"; }
#endif

}  // namespace
