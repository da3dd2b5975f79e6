// The fallback of the tracking stage (solver.dynamics_slacks = "fallback", docs/solver.md,
// "Dynamics slacks"): a homotopy whose tracking stage stays within its budget is the homotopy
// without slacks, iterate for iterate; one whose tracking stage is abandoned is, after that stage,
// the homotopy with the slacks from the same guess ("always"), iterate for iterate, and its final
// point is a point of the problem without slacks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/study/orbit.hpp"
#include "study/ap2_problems.hpp"

namespace awefarm::study {
namespace {

std::vector<std::string> stage_names(const OrbitSolution& s) {
  std::vector<std::string> n;
  for (const auto& st : s.homotopy.stages) n.push_back(st.name);
  return n;
}

TEST(TrackingFallback, WithinTheBudgetTheSolveIsTheHomotopyWithoutSlacks) {
  auto problem = testing::ap2_single_problem(10, "fallback_untriggered");
  problem.dynamics_slacks = DynamicsSlacks::off;
  const auto off = solve_orbit(problem);
  ASSERT_TRUE(off.succeeded);
  problem.dynamics_slacks = DynamicsSlacks::fallback;  // the default
  const auto dflt = solve_orbit(problem);
  ASSERT_TRUE(dflt.succeeded);
  ASSERT_LT(off.homotopy.stages.front().iterations, problem.tracking_budget);
  EXPECT_EQ(stage_names(dflt), stage_names(off));
  for (std::size_t i = 0; i < off.homotopy.stages.size(); ++i)
    EXPECT_EQ(dflt.homotopy.stages[i].iterations, off.homotopy.stages[i].iterations)
        << off.homotopy.stages[i].name;
  // Bit for bit: the same NLP (no slack variables) and the same iterates.
  EXPECT_EQ(dflt.average_power, off.average_power);
  EXPECT_EQ(dflt.homotopy.last.objective, off.homotopy.last.objective);
  EXPECT_EQ(dflt.homotopy.last.w, off.homotopy.last.w);
  EXPECT_EQ(dflt.final_point.w_si, off.final_point.w_si);
}

TEST(TrackingFallback, AnAbandonedCoarseTrackingStageRestartsWithTheDynamicsSlacks) {
  // The mesh continuation (8 → 16 intervals) with a budget of 3 tracking iterations, which the
  // coarse tracking stage needs more than: abandoned at its iteration limit.
  auto problem = testing::ap2_single_problem(16, "fallback_triggered");
  problem.coarse_intervals = 8;
  problem.dynamics_slacks = DynamicsSlacks::always;
  const auto always = solve_orbit(problem);
  ASSERT_TRUE(always.succeeded);
  problem.dynamics_slacks = DynamicsSlacks::fallback;
  problem.tracking_budget = 3;
  std::vector<std::string> progress_stages;
  const auto sol = solve_orbit(problem, [&](const std::string& st, const solver::IterationInfo&) {
    if (progress_stages.empty() || progress_stages.back() != st) progress_stages.push_back(st);
    return true;
  });
  ASSERT_TRUE(sol.succeeded);
  const auto& abandoned = sol.homotopy.stages.front();
  EXPECT_EQ(abandoned.name, "coarse tracking");
  EXPECT_FALSE(abandoned.succeeded);
  EXPECT_EQ(abandoned.status, solver::SolveStatus::kMaximumIterationsExceeded);
  EXPECT_EQ(abandoned.iterations, 3);
  // Then the whole continuation with the slacks, reported (and reported in progress) with the
  // prefix "fallback ", iterate for iterate the solve with "always".
  std::vector<std::string> expected = {"coarse tracking"};
  for (const auto& n : stage_names(always)) expected.push_back("fallback " + n);
  EXPECT_EQ(stage_names(sol), expected);
  EXPECT_EQ(expected[1], "fallback coarse slacks");
  EXPECT_EQ(progress_stages, expected);
  ASSERT_EQ(sol.homotopy.stages.size(), always.homotopy.stages.size() + 1);
  for (std::size_t i = 0; i < always.homotopy.stages.size(); ++i)
    EXPECT_EQ(sol.homotopy.stages[i + 1].iterations, always.homotopy.stages[i].iterations)
        << expected[i + 1];
  EXPECT_EQ(sol.homotopy.total_iterations(), always.homotopy.total_iterations() + 3);
  EXPECT_EQ(sol.average_power, always.average_power);
  EXPECT_EQ(sol.homotopy.last.w, always.homotopy.last.w);

  // The final point is one of the problem without slacks (the transcription of every start
  // from it): its variables are those of the untriggered solve, and a start from it solves.
  problem.tracking_budget = kTrackingBudget;
  const auto plain = solve_orbit(problem);
  ASSERT_TRUE(plain.succeeded);
  ASSERT_EQ(stage_names(plain).front(), "coarse tracking");
  EXPECT_EQ(sol.final_point.w_si.size(), plain.final_point.w_si.size());
  EXPECT_EQ(sol.final_point.scales, plain.final_point.scales);
  EXPECT_EQ(sol.final_point.z_l.size(), plain.final_point.z_l.size());
  EXPECT_EQ(sol.final_point.lambda.size(), plain.final_point.lambda.size());
  EXPECT_GT(always.final_point.w_si.size(), sol.final_point.w_si.size());
  problem.start = sol.final_point;
  const auto warm = solve_orbit(problem);
  ASSERT_TRUE(warm.succeeded);
  EXPECT_EQ(stage_names(warm), (std::vector<std::string>{"objective", "final"}));
  EXPECT_NEAR(warm.average_power, sol.average_power, 1e-6 * sol.average_power);
}

TEST(TrackingFallback, AStopAskedForByTheCallerOrTheOffModeDoesNotFallBack) {
  auto problem = testing::ap2_single_problem(10, "fallback_stopped");
  problem.tracking_budget = 2;
  // Stopped by the caller in the tracking stage: no fallback.
  const auto stopped = solve_orbit(
      problem, [](const std::string&, const solver::IterationInfo& it) { return it.iter < 1; });
  EXPECT_FALSE(stopped.succeeded);
  EXPECT_EQ(stage_names(stopped), (std::vector<std::string>{"tracking"}));
  EXPECT_EQ(stopped.homotopy.stages.front().status, solver::SolveStatus::kUserRequestedStop);
  // "off": the tracking stage runs to solver.max_iter (here 2) and its failure fails the solve.
  problem.dynamics_slacks = DynamicsSlacks::off;
  problem.max_iter = 2;
  const auto off = solve_orbit(problem);
  EXPECT_FALSE(off.succeeded);
  EXPECT_EQ(stage_names(off), (std::vector<std::string>{"tracking"}));
  // The library's own switch of the transcription is not a second way to ask for slacks.
  problem.ocp.dynamics_slacks = true;
  EXPECT_THROW((void)ValidatedProblem(problem), InputError);
}

}  // namespace
}  // namespace awefarm::study
