// The validation-only entry point (io/scenario_check.hpp) that the fuzzer drives: every shipped
// scenario passes for its kind, and damaged texts end in InputError, never another exception.
#include "awefarm/io/scenario_check.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "awefarm/core/error.hpp"

namespace {
namespace fs = std::filesystem;
using awefarm::InputError;
using awefarm::io::check_scenario;
using awefarm::io::ScenarioKind;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

ScenarioKind kind_of(const std::string& name) {
  if (name.starts_with("farm")) return ScenarioKind::kFarm;
  if (name.starts_with("simulate")) return ScenarioKind::kSimulate;
  return ScenarioKind::kOrbit;
}

TEST(ScenarioCheck, EveryShippedScenarioIsValidForItsKind) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(AWEFARM_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() != ".toml") continue;
    const auto name = e.path().filename().string();
    EXPECT_NO_THROW(check_scenario(slurp(e.path()), kind_of(name))) << name;
    ++n;
  }
  EXPECT_GE(n, 10);
}

TEST(ScenarioCheck, DataFilesAreNotReadUnlessAllowed) {
  EXPECT_THROW(
      check_scenario("[system]\n[aircraft]\ndata = \"/etc/passwd\"\n", ScenarioKind::kOrbit),
      InputError);
}

TEST(ScenarioCheck, MutatedScenariosOnlyEverRaiseInputError) {
  // A seeded mutation pass over the shipped files (the fuzzer's corpus): byte flips, deletions
  // and duplicated lines. Anything but success or InputError fails the test.
  std::mt19937 rng(11);
  std::vector<std::string> corpus;
  for (const auto& e : fs::directory_iterator(fs::path(AWEFARM_SOURCE_DIR) / "scenarios"))
    if (e.path().extension() == ".toml") corpus.push_back(slurp(e.path()));
  const std::string alphabet = "0123456789.-+e=[]\"#\n infnaE_abc";
  for (int it = 0; it < 600; ++it) {
    std::string t = corpus[rng() % corpus.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits && !t.empty(); ++k) {
      const std::size_t at = rng() % t.size();
      switch (rng() % 3) {
        case 0:
          t[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          t.erase(at, 1 + rng() % 8);
          break;
        default:
          t.insert(at, t.substr(at, std::min<std::size_t>(40, t.size() - at)));
          break;
      }
    }
    for (auto kind : {ScenarioKind::kOrbit, ScenarioKind::kFarm, ScenarioKind::kSimulate}) {
      try {
        check_scenario(t, kind);
      } catch (const InputError&) {
      } catch (const std::exception& e) {
        ADD_FAILURE() << "kind " << static_cast<int>(kind) << ": " << e.what() << "\n" << t;
      }
    }
  }
}

}  // namespace
