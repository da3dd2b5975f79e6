// `--set KEY=VALUE` (io/scenario_overrides.hpp): values of every TOML kind reach the problem,
// bad overrides are named, and a problem built in code (the paper cases) survives the trip
// through its scenario text unchanged.
#include "awefarm/io/scenario_overrides.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/drivers/table_run.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace {
using namespace awefarm;
using io::parse_overrides;

/// Every number of `a` equals `b`'s to 1e-14 relative (degrees ↔ radians round trips).
void expect_same(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a.is_object()) {
    ASSERT_TRUE(b.is_object()) << path;
    EXPECT_EQ(a.size(), b.size()) << path;
    for (const auto& [k, v] : a.items()) {
      ASSERT_TRUE(b.contains(k)) << path << "." << k;
      expect_same(v, b[k], path + "." + k);
    }
  } else if (a.is_number_float() || b.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_NEAR(x, y, 1e-14 * std::max(1.0, std::abs(x))) << path;
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

TEST(ScenarioOverrides, ValuesOfEveryKindReachTheProblem) {
  const std::string base = "[system]\narchitecture = \"dual\"\n[model]\nflight_cylinder = true\n";
  const auto p = io::parse_orbit_scenario(
      base, "s", {},
      parse_overrides({"bounds.ddl_t_max=8", "model.acceleration_limit=false",
                       "model.induction_force=kite_tethers", "system.name=\"my case\"",
                       "wind.u_ref = 12.5", "bounds.omega_max_deg=50",
                       "model.flight_cylinder=false"}));
  EXPECT_EQ(p.system.options.bounds.ddl_t_max, 8.0);
  EXPECT_FALSE(p.system.options.acceleration_limit);
  EXPECT_EQ(std::string(to_string(p.system.options.induction_force)), "kite_tethers");
  EXPECT_EQ(p.name, "my case");
  EXPECT_EQ(p.system.wind.u_ref, 12.5);
  EXPECT_NEAR(p.system.options.bounds.omega_max, 50 * std::numbers::pi / 180, 1e-15);
  EXPECT_FALSE(p.system.options.flight_cylinder) << "an override replaces the file's value";
}

TEST(ScenarioOverrides, BadOverridesAreNamed) {
  auto message = [](const std::vector<std::string>& ov) {
    try {
      (void)io::parse_orbit_scenario("[wind]\nu_ref = 10\n", "s", {}, parse_overrides(ov));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({"bounds.bogus=1"}).find("bounds.bogus = 1: unknown key"), std::string::npos);
  EXPECT_NE(message({"wind.u_ref=fast"}).find("wind.u_ref = \"fast\": must be a number"),
            std::string::npos)
      << message({"wind.u_ref=fast"});
  EXPECT_NE(message({"wind.u_ref.x=1"}).find("wind.u_ref is a value, not a table"),
            std::string::npos);
  EXPECT_NE(message({"wind.u_ref=1", "wind.u_ref=2"}).find("sets wind.u_ref a second time"),
            std::string::npos);
  EXPECT_NE(message({"=3"}).find("set = =3"), std::string::npos);
  EXPECT_NE(message({"wind.u_ref="}).find("VALUE must not be empty"), std::string::npos);
  EXPECT_NE(message({"model.acceleration_limit=[true]"}).find("must be true or false"),
            std::string::npos);
}

TEST(ScenarioOverrides, PaperCasesSurviveTheTripThroughTheirScenarioText) {
  for (const auto& row : study::paper_table()) {
    io::CaseSettings s;
    s.intervals = 12;
    s.omega_max_deg = 50;  // widens the guess's loop (paper_case): must survive too
    study::PaperSettings ps;
    ps.omega_max = 50 * std::numbers::pi / 180;
    const auto direct = study::paper_case(row.label, ps, 12);
    const auto text = io::paper_case_scenario(row.label, s);
    const auto back = io::parse_orbit_scenario(text, "case");
    expect_same(io::problem_to_json(direct), io::problem_to_json(back), std::string(1, row.label));
    EXPECT_EQ(direct.fixed_radius.has_value(), back.fixed_radius.has_value());
    EXPECT_EQ(direct.coarse_intervals, back.coarse_intervals);
  }
  // An override on a paper case: the same problem but for that key.
  io::CaseSettings s;
  s.overrides = {"bounds.ddl_t_max=8"};
  const auto p = io::paper_case_problem('B', s).get();
  EXPECT_EQ(p.system.options.bounds.ddl_t_max, 8.0);
  EXPECT_EQ(p.ocp.n_intervals, 40);
}

// solver.start_multipliers (docs/solve.md): on unless set, read as a boolean, in the JSON.
TEST(ScenarioOverrides, StartMultipliersAreOnUnlessSet) {
  io::CaseSettings s;
  EXPECT_TRUE(io::paper_case_problem('B', s).get().start_multipliers);
  s.overrides = {"solver.start_multipliers=false"};
  const auto p = io::paper_case_problem('B', s).get();
  EXPECT_FALSE(p.start_multipliers);
  EXPECT_EQ(io::problem_to_json(p)["solver"]["start_multipliers"], false);
  s.overrides = {"solver.start_multipliers=0"};
  EXPECT_THROW((void)io::paper_case_problem('B', s), InputError);
}

/// `--set key=value` on case B is refused, naming `key`.
void expect_refused(const std::string& key, const std::string& value) {
  io::CaseSettings s;
  s.overrides = {key + "=" + value};
  try {
    (void)io::paper_case_problem('B', s);
    ADD_FAILURE() << key << " = " << value << " accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), key) << e.what();
  }
}

// solver.dynamics_slacks (docs/solve.md): "fallback" unless set, one of three names or the
// booleans of the key's first form (true: always, false: off), reported in the problem's JSON;
// anything else is refused naming the key. The transcription's own switch stays off.
TEST(ScenarioOverrides, DynamicsSlacksAreAThreeWayChoiceDefaultingToTheFallback) {
  io::CaseSettings s;
  const auto dflt = io::paper_case_problem('B', s).get();
  EXPECT_EQ(dflt.dynamics_slacks, study::DynamicsSlacks::fallback);
  EXPECT_FALSE(dflt.ocp.dynamics_slacks);
  EXPECT_EQ(io::problem_to_json(dflt)["solver"]["dynamics_slacks"], "fallback");
  const std::vector<std::pair<std::string, study::DynamicsSlacks>> accepted = {
      {"always", study::DynamicsSlacks::always},
      {"\"off\"", study::DynamicsSlacks::off},
      {"fallback", study::DynamicsSlacks::fallback},
      {"true", study::DynamicsSlacks::always},
      {"false", study::DynamicsSlacks::off}};
  for (const auto& [value, mode] : accepted) {
    s.overrides = {"solver.dynamics_slacks=" + value};
    const auto p = io::paper_case_problem('B', s).get();
    EXPECT_EQ(p.dynamics_slacks, mode) << value;
    EXPECT_FALSE(p.ocp.dynamics_slacks) << value;
    EXPECT_EQ(io::problem_to_json(p)["solver"]["dynamics_slacks"], std::string(to_string(mode)));
  }
  for (const std::string bad : {"1", "sometimes", "\"\"", "[true]"})
    expect_refused("solver.dynamics_slacks", bad);
}

// solver.tracking_budget (docs/solve.md): the default budget unless set, an integer >= 1.
TEST(ScenarioOverrides, TrackingBudgetIsAPositiveInteger) {
  io::CaseSettings s;
  EXPECT_EQ(io::paper_case_problem('B', s).get().tracking_budget, study::kTrackingBudget);
  s.overrides = {"solver.tracking_budget=7"};
  const auto p = io::paper_case_problem('B', s).get();
  EXPECT_EQ(p.tracking_budget, 7);
  EXPECT_EQ(io::problem_to_json(p)["solver"]["tracking_budget"], 7);
  for (const std::string bad : {"0", "-3", "2.5", "\"many\""})
    expect_refused("solver.tracking_budget", bad);
}

}  // namespace
