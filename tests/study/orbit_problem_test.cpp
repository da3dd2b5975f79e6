// OrbitProblem::validate is the one check of a problem: a problem built in code gets every rule
// the scenario parser applies (physical ranges, the guess and fixed values inside their bounds),
// with the scenario's key names, before anything is built.
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::study {
namespace {

/// The field and the message of the InputError that validating `p` throws ("<none>" if it
/// passes).
std::pair<std::string, std::string> failure(const OrbitProblem& p) {
  try {
    const ValidatedProblem checked(p);
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {"<none>", "<none>"};
}
std::string failing_field(const OrbitProblem& p) { return failure(p).first; }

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
  // The linear solver's library is part of the check (docs/solver.md, "HSL linear solvers").
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) {
              p.ipopt.linear_solver = solver::LinearSolver::ma57;
              p.ipopt.hsl_library = "/nonexistent/libhsl.so";
            })),
            "solver.hsl_library");
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) {
              p.ipopt.linear_solver = solver::LinearSolver::ma86;
              p.ipopt.hsl_library = "libm.so.6";  // loads, but is no HSL
            })),
            "solver.linear_solver");
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.ipopt.hsl_library = "libm.so.6"; })),
            "solver.hsl_library");
  EXPECT_EQ(failing_field(
                with([](OrbitProblem& p) { p.ipopt.linear_solver = solver::LinearSolver::mumps; })),
            "<none>");
}

TEST(OrbitProblem, RulesThePartsBuiltFromItUsedToFindAreTheProblemCheck) {
  // These were found only by the parts solve_orbit builds (the CLI, the transcription of the
  // coarse grid, the guess of a later start), or not at all; they are problem rules now, so the
  // parts' own checks are invariants in the solve (src/study/orbit_build.cpp).
  // A fixed radius without the flight cylinder does not enter the model.
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) {
              p.system.options.flight_cylinder = false;
              p.fixed_radius = 30;
            })),
            "ocp.fixed_radius");
  // Both phases on the coarse grid too: round(4 × 0.1) = 0 reel-out intervals, while the
  // problem's 40 intervals have round(40 × 0.1) = 4.
  const auto fraction = [](int coarse) {
    return with([coarse](OrbitProblem& p) {
      p.ocp.n_intervals = 40;
      p.ocp.reel_out_fraction = 0.1;
      p.coarse_intervals = coarse;
    });
  };
  EXPECT_EQ(failing_field(fraction(0)), "<none>");
  EXPECT_EQ(failing_field(fraction(4)), "ocp.reel_out_fraction");
  EXPECT_EQ(failing_field(fraction(10)), "<none>");  // round(10 × 0.1) = 1
  // Every start's guess: start 4 (the third multistart pattern) doubles the windings, 6 → 12,
  // beyond the guess's 10; starts 2 and 3 keep them.
  const auto starts = [](int n) {
    return with([n](OrbitProblem& p) {
      p.guess.windings = 6;
      p.starts = n;
    });
  };
  EXPECT_EQ(failing_field(starts(3)), "<none>");
  EXPECT_EQ(failing_field(starts(4)), "solver.starts");
  // The physics parts' rules name the scenario keys, not the struct fields (exp_ref, rho).
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.system.wind.exp_ref = 1.5; })),
            "wind.exponent");
  EXPECT_EQ(failing_field(with([](OrbitProblem& p) { p.system.tether.rho = -1; })),
            "tether.density");
}

std::string failing_message(const OrbitProblem& p) { return failure(p).second; }

TEST(OrbitProblem, IntermediateGridsAscendBetweenTheCoarseAndTheProblemsGrid) {
  // solver.intermediate_intervals (docs/solve.md): strictly ascending, each above
  // solver.coarse_intervals and below ocp.n_intervals, and only with the mesh continuation.
  const auto levels = [](int coarse, std::vector<int> mid) {
    return with([coarse, mid](OrbitProblem& p) {
      p.ocp.n_intervals = 40;
      p.coarse_intervals = coarse;
      p.intermediate_intervals = mid;
    });
  };
  EXPECT_EQ(failing_field(levels(10, {})), "<none>");
  EXPECT_EQ(failing_field(levels(10, {20})), "<none>");
  EXPECT_EQ(failing_field(levels(10, {15, 25, 39})), "<none>");
  EXPECT_EQ(failing_message(levels(10, {10})),
            "solver.intermediate_intervals = [10]: must ascend strictly between "
            "solver.coarse_intervals (10) and ocp.n_intervals (40); 10 does not");
  EXPECT_EQ(failing_field(levels(10, {40})), "solver.intermediate_intervals");
  EXPECT_EQ(failing_field(levels(10, {30, 20})), "solver.intermediate_intervals");
  EXPECT_EQ(failing_field(levels(10, {20, 20})), "solver.intermediate_intervals");
  EXPECT_EQ(failing_message(levels(0, {20})),
            "solver.intermediate_intervals = [20]: needs the mesh continuation: "
            "solver.coarse_intervals in [4, 39] (here 0)");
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
