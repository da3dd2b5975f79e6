// OrbitProblem::validate is the one check of a problem: a problem built in code gets every rule
// the scenario parser applies (physical ranges, the guess and fixed values inside their bounds),
// with the scenario's key names, before anything is built.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::study {
namespace {

/// The field of the InputError that validating `p` throws ("<none>" if it passes).
std::string failing_field(const OrbitProblem& p) {
  try {
    const ValidatedProblem checked(p);
  } catch (const InputError& e) {
    return e.field();
  }
  return "<none>";
}

OrbitProblem with(const std::function<void(OrbitProblem&)>& change) {
  OrbitProblem p;
  change(p);
  return p;
}

TEST(OrbitProblem, TheDefaultsPass) { EXPECT_EQ(failing_field(OrbitProblem{}), "<none>"); }

TEST(OrbitProblem, AHandBuiltProblemGetsEveryRuleOfTheScenarioParser) {
  // Cross-field: the guess and the fixed radius inside their bounds (l_t_max 700 m, R_min 5 m).
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.guess.l_t = 1400; })), "guess.l_t");
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.fixed_radius = 1.0; })), "ocp.fixed_radius");
  // Physical range: u_ref = 1000 m/s passes WindParams::validate (u_ref >= 0) but not the range.
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.system.wind.u_ref = 1000; })), "wind.u_ref");
  // A rule of a part, named by its scenario key.
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.starts = 0; })), "solver.starts");
}

TEST(OrbitProblem, SolveOrbitChecksBeforeBuilding) {
  const auto p = with([](OrbitProblem& q) { q.guess.l_t = 1400; });
  try {
    (void)solve_orbit(p);
    FAIL() << "guess.l_t = 1400 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "guess.l_t");
  }
}

}  // namespace
}  // namespace awefarm::study
