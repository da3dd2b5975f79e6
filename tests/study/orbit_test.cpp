// Issue 4: a power-optimal 6-DOF AP2 S-AWES orbit from a cold start (reduced grid for CI; the
// full 40-interval case runs in bench/orbit_bench), checked independently: stage statuses,
// invariants of the periodic start state, bounds and path constraints re-evaluated from the
// solution, re-integration of one interval with the IDAS simulator, and a regression value.
#include "awefarm/study/orbit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/sim/simulator.hpp"
#include "study/ap2_problems.hpp"

namespace awefarm::study {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

/// scenarios/ap2_single_power.toml on a reduced grid (20 intervals).
OrbitProblem ap2_single(int intervals) {
  return testing::ap2_single_problem(intervals, "ap2_single_power_reduced");
}

TEST(Orbit, Ap2SinglePowerOptimalConvergesAndPassesIndependentChecks) {
  const auto problem = ap2_single(20);
  const auto sol = solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded) << sol.homotopy.stages.back().name << ": "
                             << sol.homotopy.stages.back().status_name;
  EXPECT_EQ(sol.homotopy.stages.back().status_name, "Solve_Succeeded");
  for (const auto& s : sol.homotopy.stages) EXPECT_TRUE(s.succeeded) << s.name;
  // Bounds and path constraints re-evaluated from the solution.
  EXPECT_LT(sol.max_bound_violation, 1e-6);
  EXPECT_LT(sol.max_path_violation, 1e-6) << sol.worst_path_constraint;
  EXPECT_LT(sol.max_dae_residual, 1e-3);  // [N] and [m²/s²] rows, forces ~1e3 N
  EXPECT_GE(sol.l_t_min, 10 - 1e-6);
  EXPECT_LE(sol.l_t_max, 700 + 1e-6);

  // Rebuild the model the solution belongs to (same physics) for independent evaluations.
  auto params = problem.system;
  params.aircraft = problem_aircraft(problem);
  const model::SystemModel m(model::Architecture::single(), params);
  const auto fns = model::ModelFunctions::record(m);
  const auto& L = m.layout();
  const int d = problem.ocp.degree;
  auto point_at = [&](int i) {  // grid point i as a consistent model point
    std::vector<double> pt(L.point_size(), 0.0);
    std::copy(sol.x[i].begin(), sol.x[i].end(), pt.begin() + L.off_x());
    std::copy(sol.theta.begin(), sol.theta.end(), pt.begin() + L.off_theta());
    return pt;
  };
  // Periodic start state x(0) = x(T) (the last grid point): invariants vanish
  // (docs/model-formulation.md §5.6).
  {
    auto pt = point_at(static_cast<int>(sol.x.size()) - 1);
    std::vector<double> c(m.num_invariants());
    m.invariants(pt.data(), c.data());
    // c/ℓ², ċ/(ℓ v) and RᵀR − I: zero up to the discretisation (Baumgarte-stabilised invariants
    // of a collocation solution).
    const double l = sol.x.back()[m.offsets().l_t], v = 30.0;
    EXPECT_LT(std::abs(c[0]) / (l * l), 1e-5);
    EXPECT_LT(std::abs(c[1]) / (l * v), 1e-4);
    for (std::size_t i = 2; i < c.size(); ++i) EXPECT_LT(std::abs(c[i]), 1e-4);
  }
  // Re-integrate interval 1 with IDAS from its start node x_1 (= grid point d − 1) with the
  // interval's control and compare with the collocation end state (grid point 2d − 1).
  {
    auto pt = point_at(d - 1);
    std::copy(sol.u[d].begin(), sol.u[d].end(), pt.begin() + L.off_u());
    model::solve_derivatives(m, fns.residual, pt);
    sim::SimulationOptions so;
    so.t_end = sol.time[2 * d - 1] - sol.time[d - 1];
    so.output_step = so.t_end;
    so.rtol = 1e-10;
    so.atol = 1e-10;
    so.invariant_tol = 1e-4;  // the collocation orbit satisfies c, ċ = 0 to discretisation accuracy
    const auto traj = sim::simulate(m, fns, pt, {}, so);
    const auto& xe = sol.x[2 * d - 1];
    const auto& sc = L.x.scales();
    double worst = 0;
    int wi = 0;
    for (int i = 0; i < L.x.size(); ++i) {
      const double e = std::abs(traj.x(traj.x.rows() - 1, i) - xe[i]) / sc[i];
      if (e > worst) {
        worst = e;
        wi = i;
      }
    }
    double worst_q = 0;
    for (int i = 0; i < 6; ++i)  // q10, dq10
      worst_q = std::max(worst_q, std::abs(traj.x(traj.x.rows() - 1, i) - xe[i]) / sc[i]);
    EXPECT_LT(worst_q, 1e-3) << "position/velocity mismatch over one interval";
    // Radau-4 on 1.5 s intervals does not resolve the AP2's fast rotational modes (L-stable
    // damping): ω differs by ~1 %, positions and speeds by far less. A wrong control, time step or
    // residual would show as O(1) differences.
    EXPECT_LT(worst, 2e-2) << "collocation vs IDAS over one interval (scaled max error) at "
                           << L.x.component_name(wi) << ": IDAS " << traj.x(traj.x.rows() - 1, wi)
                           << " collocation " << xe[wi] << " start " << sol.x[d - 1][wi];
  }
  // Regression (this commit's value, 20 intervals): see the closing note of issue 4.
  std::printf("AP2 S-AWES reduced: P = %.2f W, T = %.3f s, iterations %d, time %.1f s\n",
              sol.average_power, sol.period, sol.homotopy.total_iterations(), sol.solve_time);
  // Regression values measured at commit time (20 intervals, d = 4): P̄ = 8296 W, T = 25.08 s;
  // tolerance 2 % (IPOPT/MUMPS round-off and iteration paths on other machines).
  EXPECT_NEAR(sol.average_power, 8296.0, 0.02 * 8296.0);
  EXPECT_NEAR(sol.period, 25.08, 0.02 * 25.08);
}

TEST(Orbit, Ap2SingleMatchesAweboxExampleWithinItsTolerance) {
  // awebox's examples/ampyx_ap2_trajectory.py with its AP2 settings (airspeed limits [10, 32] m/s,
  // tether-force limits [50, 1800] N, stress row off, 40 intervals): its regression test accepts
  // 4.4 kW and 39.6 s (Licitra et al. 2019) within 20 % relative error (docs/ocp-formulation.md §8
  // item 2).
  auto problem = ap2_single(40);
  auto& o = problem.system.options;
  o.airspeed_limits = true;
  o.bounds.airspeed_min = 10;
  o.bounds.airspeed_max = 32;
  o.tether_stress = false;
  o.tether_force_limits = true;
  o.bounds.tether_force_min = 50;
  o.bounds.tether_force_max = 1800;
  problem.coarse_intervals = 10;  // as scenarios/ap2_single_power.toml: mesh continuation 10 → 40
  const auto sol = solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded);
  ASSERT_EQ(sol.homotopy.stages.front().name, "coarse tracking");
  EXPECT_EQ(sol.homotopy.stages.back().name, "final");
  EXPECT_EQ(sol.time.size(), 40u * 4u) << "the solution is on the fine grid";
  // The orbit of the cold solve on 40 intervals (measured: 4.729 kW, 38.24 s; docs/solver.md).
  EXPECT_NEAR(sol.average_power, 4729.0, 0.01 * 4729.0);
  EXPECT_NEAR(sol.period, 38.24, 0.01 * 38.24);
  std::printf("AP2 S-AWES (awebox example settings): P = %.3f kW (awebox 4.4), T = %.2f s (39.6)\n",
              sol.average_power / 1e3, sol.period);
  EXPECT_NEAR(sol.average_power / 1e3, 4.4, 0.2 * 4.4);
  EXPECT_NEAR(sol.period, 39.6, 0.2 * 39.6);
  EXPECT_LE(sol.max_tension, 1800 * (1 + 1e-6));
  EXPECT_LE(sol.max_airspeed, 32 * (1 + 1e-6));
}

}  // namespace
// Multi-start (issue 10): the deterministic guesses, and a 2-start solve on a coarse grid that
// reports both starts, returns the best, and whose first start is the plain single-start solve.
TEST(OrbitMultiStart, GuessesFollowTheDocumentedRule) {
  CircularOrbitParams base;
  base.cone = 20 * kDeg;
  base.groundspeed = 30;
  const auto g0 = multistart_guess(base, 0);
  EXPECT_EQ(g0.cone, base.cone);
  EXPECT_EQ(g0.groundspeed, base.groundspeed);
  EXPECT_EQ(g0.windings, 1);
  const auto g1 = multistart_guess(base, 1);  // (−, +, 1), first group of six
  EXPECT_NEAR(g1.cone, 15 * kDeg, 1e-12);
  EXPECT_NEAR(g1.groundspeed, 36, 1e-12);
  EXPECT_EQ(g1.windings, 1);
  const auto g3 = multistart_guess(base, 3);  // (0, 0, 2)
  EXPECT_NEAR(g3.cone, 20 * kDeg, 1e-12);
  EXPECT_NEAR(g3.groundspeed, 30, 1e-12);
  EXPECT_EQ(g3.windings, 2);
  const auto g7 = multistart_guess(base, 7);  // (−, +, 1), second group: steps doubled
  EXPECT_NEAR(g7.cone, 10 * kDeg, 1e-12);
  EXPECT_NEAR(g7.groundspeed, 42, 1e-12);
  base.cone = 70 * kDeg;  // (+) the first group would give 87.5°: clamped to 80°
  EXPECT_NEAR(multistart_guess(base, 2).cone, 80 * kDeg, 1e-12);
  EXPECT_EQ(g1.l_t, base.l_t);  // everything else is the base's
}

TEST(OrbitMultiStart, StartsAreValidated) {
  auto p = ap2_single(10);
  p.starts = 0;
  try {
    solve_orbit(p);
    FAIL() << "starts = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "solver.starts");
  }
  p.starts = 2;
  p.start = NlpPoint{{1.0}, {1.0}, {}, {}, {}};
  EXPECT_THROW(solve_orbit(p), InputError);
}

TEST(OrbitMultiStart, TwoStartsOnACoarseGridReportBothAndKeepTheBest) {
  auto problem = ap2_single(10);
  problem.starts = 2;
  std::vector<std::string> stages;
  const auto sol = solve_orbit(problem, [&](const std::string& st, const solver::IterationInfo&) {
    if (stages.empty() || stages.back() != st) stages.push_back(st);
    return true;
  });
  ASSERT_EQ(sol.starts.size(), 2u);
  EXPECT_EQ(stages.front(), "start 1/2: tracking");
  EXPECT_EQ(stages.back().rfind("start 2/2: ", 0), 0u);
  int n_best = 0;
  double best_ok = -std::numeric_limits<double>::infinity();
  for (const auto& s : sol.starts) {
    n_best += s.best;
    if (s.succeeded) best_ok = std::max(best_ok, s.merit);
  }
  EXPECT_EQ(n_best, 1);
  ASSERT_TRUE(sol.succeeded) << "neither start converged";
  const auto& best = sol.starts[sol.starts[0].best ? 0 : 1];
  EXPECT_TRUE(best.succeeded);
  EXPECT_EQ(best.merit, best_ok);
  // Without the flight cylinder the merit is the average power; the returned orbit is the best's.
  EXPECT_EQ(best.merit, best.average_power);
  EXPECT_EQ(sol.average_power, best.average_power);
  EXPECT_EQ(sol.homotopy.total_iterations(), best.iterations);
  EXPECT_EQ(sol.starts[1].guess.cone, multistart_guess(problem.guess, 1).cone);
  // Start 1 is the single-start solve of the same problem, iterate for iterate.
  problem.starts = 1;
  const auto single = solve_orbit(problem);
  EXPECT_TRUE(single.starts.empty());
  EXPECT_EQ(single.succeeded, sol.starts[0].succeeded);
  EXPECT_EQ(single.homotopy.total_iterations(), sol.starts[0].iterations);
  EXPECT_EQ(single.average_power, sol.starts[0].average_power);
}

TEST(OrbitSchedule, AFailedFirstAttemptIsSolvedAgainWithTheFallbackSettings) {
  // The objective stage's first attempt is cut at 2 iterations (Maximum_Iterations_Exceeded, a
  // failure); its fallback is the stage's own settings, solved from the same start, so the
  // solve must end on the reference solve's optimum, iterate for iterate, with 2 more iterations.
  auto problem = ap2_single(10);
  const auto reference = solve_orbit(problem);
  ASSERT_TRUE(reference.succeeded);
  problem.schedule_hook = [](std::vector<HomotopyStage>& stages) {
    for (auto& st : stages)
      if (st.id == StageId::objective) {
        st.fallback = st.ipopt;
        st.ipopt.max_iter = 2;
      }
  };
  const auto sol = solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded);
  ASSERT_EQ(sol.homotopy.stages.size(), reference.homotopy.stages.size());
  for (std::size_t i = 0; i < sol.homotopy.stages.size(); ++i) {
    const auto& s = sol.homotopy.stages[i];
    const auto& r = reference.homotopy.stages[i];
    EXPECT_TRUE(s.succeeded) << s.name;
    if (s.name == "objective") {
      EXPECT_EQ(s.attempts, 2);
      EXPECT_EQ(s.iterations, r.iterations + 2);
    } else {
      EXPECT_EQ(s.attempts, 1) << s.name;
      EXPECT_EQ(s.iterations, r.iterations) << s.name;
    }
  }
  EXPECT_EQ(sol.average_power, reference.average_power);
  // A fallback that fails too stops the schedule at that stage.
  problem.schedule_hook = [](std::vector<HomotopyStage>& stages) {
    for (auto& st : stages)
      if (st.id == StageId::objective) {
        st.ipopt.max_iter = 2;
        st.fallback = st.ipopt;
      }
  };
  const auto failed = solve_orbit(problem);
  EXPECT_FALSE(failed.succeeded);
  ASSERT_FALSE(failed.homotopy.stages.empty());
  EXPECT_EQ(failed.homotopy.stages.back().name, "objective");
  EXPECT_EQ(failed.homotopy.stages.back().attempts, 2);
  EXPECT_EQ(failed.homotopy.stages.back().iterations, 4);
}

}  // namespace awefarm::study

namespace awefarm::study {
namespace {

// Mesh continuation of an average-power problem (issue 12): the fine grid starts with the
// objective stage from the coarse optimum's multipliers carried to the fine grid (no tracking
// stage there), and lands on the optimum of the cold solve on the fine grid itself.
TEST(OrbitMeshContinuation, AveragePowerStartsTheFineGridFromTheCoarseMultipliers) {
  auto problem = testing::ap2_single_problem(16, "ap2_mesh_continuation");
  const auto cold = solve_orbit(problem);
  ASSERT_TRUE(cold.succeeded);
  problem.coarse_intervals = 8;
  const auto sol = solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded);
  std::vector<std::string> names;
  for (const auto& s : sol.homotopy.stages) names.push_back(s.name);
  const std::vector<std::string> expected = {
      "coarse tracking", "coarse fictitious", "coarse power", "coarse objective",
      "coarse final",    "objective",         "final"};
  EXPECT_EQ(names, expected);
  EXPECT_EQ(sol.time.size(), 16u * 4u);
  EXPECT_NEAR(sol.average_power, cold.average_power, 1e-4 * cold.average_power);
  EXPECT_NEAR(sol.period, cold.period, 1e-3 * cold.period);

  // A first fine attempt that loses the orbit (here forced: its objective stage without the
  // power term ends at the regularisation's objective ≥ 0) does not run its final stage; the
  // other start (the tracked one: resampled, objective, final) runs from the same resampled
  // point on the same transcription and ends on the optimum of the cold solve.
  problem.schedule_hook = [](std::vector<HomotopyStage>& stages) {
    if (stages.front().grid == StageGrid::problem && stages.front().id == StageId::objective)
      stages.front().settings.power_weight = 0.0;
  };
  const auto lost = solve_orbit(problem);
  ASSERT_TRUE(lost.succeeded);
  names.clear();
  for (const auto& s : lost.homotopy.stages) names.push_back(s.name);
  const std::vector<std::string> expected_lost = {
      "coarse tracking", "coarse fictitious", "coarse power",    "coarse objective", "coarse final",
      "objective",       "retry resampled",   "retry objective", "retry final"};
  EXPECT_EQ(names, expected_lost);
  EXPECT_GE(lost.homotopy.stages[5].objective, 0.0);
  EXPECT_NEAR(lost.average_power, cold.average_power, 1e-4 * cold.average_power);
  EXPECT_NEAR(lost.period, cold.period, 1e-3 * cold.period);
}

// Intermediate grids (OrbitProblem::intermediate_intervals, docs/solver.md "Mesh continuation"):
// the coarse optimum goes to 12 intervals first, the fine-grid stages run there, and that
// optimum goes to the problem's 16. The same NLP on 16 intervals is then solved from another
// start; both end at Solve_Succeeded with tol 1e-8, where P̄ (stationary at the optimum) agrees
// far below 1e-6 relative, while AP2's neighbouring optima differ by 1e-3 (the 10 → 11 m/s
// scaling in docs/solver.md, 4906.5 against 4913.6 W): 1e-6 tells the same optimum from another.
TEST(OrbitMeshContinuation, IntermediateGridsReachTheOptimumOfTheDirectContinuation) {
  auto problem = testing::ap2_single_problem(16, "ap2_mesh_levels");
  problem.coarse_intervals = 8;
  const auto direct = solve_orbit(problem);
  ASSERT_TRUE(direct.succeeded);
  problem.intermediate_intervals = {12};
  std::vector<StageGrid> grids;  // the grid of every stage list the hook sees
  problem.schedule_hook = [&](std::vector<HomotopyStage>& stages) {
    grids.push_back(stages.front().grid);
  };
  const auto sol = solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded);
  std::vector<std::string> names;
  for (const auto& s : sol.homotopy.stages) names.push_back(s.name);
  const std::vector<std::string> expected = {
      "coarse tracking",  "coarse fictitious", "coarse power",
      "coarse objective", "coarse final",      "grid 12 objective",
      "grid 12 final",    "objective",         "final"};
  EXPECT_EQ(names, expected);
  // The coarse schedule, then each level's first attempt and retry.
  const std::vector<StageGrid> expected_grids = {StageGrid::coarse, StageGrid::intermediate,
                                                 StageGrid::intermediate, StageGrid::problem,
                                                 StageGrid::problem};
  EXPECT_EQ(grids, expected_grids);
  EXPECT_EQ(sol.time.size(), 16u * 4u) << "the solution is on the problem's grid";
  EXPECT_NEAR(sol.average_power, direct.average_power, 1e-6 * direct.average_power);
  EXPECT_NEAR(sol.period, direct.period, 1e-4 * direct.period);
}

TEST(OrbitWarmStart, ANeighbouringWindSpeedCarriesThePointsMultipliersIntoItsOwnScaling) {
  // A power-curve step: the optimum at 10 m/s starts the problem at 11 m/s, whose guess gives
  // other scales (the airspeed, reel-speed and integral scales follow u_ref). The problem keeps
  // its own scales (the controls' regularisation is in scaled variables, so adopting the
  // point's scales would change the optimum) and gets the point's multipliers rescaled.
  auto at10 = testing::ap2_single_problem(12, "ap2_warm_10");
  const auto s10 = solve_orbit(at10);
  ASSERT_TRUE(s10.succeeded);
  ASSERT_TRUE(s10.final_point.hints.has_value());
  EXPECT_DOUBLE_EQ(s10.final_point.hints->wind_speed, 10.0);
  auto at11 = testing::ap2_single_problem(12, "ap2_warm_11");
  at11.system.wind.u_ref = 11;
  const auto cold = solve_orbit(at11);
  ASSERT_TRUE(cold.succeeded);
  // The two scalings differ (else this test shows nothing).
  ASSERT_NE(cold.final_point.scales, s10.final_point.scales);

  auto warm_problem = at11;
  warm_problem.start = s10.final_point;
  const auto warm = solve_orbit(warm_problem);
  ASSERT_TRUE(warm.succeeded);
  EXPECT_EQ(warm.final_point.scales, cold.final_point.scales);
  EXPECT_NEAR(warm.average_power, cold.average_power, 1e-6 * cold.average_power);

  // The same point without its hints: a primal warm start only (with the fine grid's settings,
  // docs/solver.md "Warm starts from a solution"), the same optimum. Both starts take a fraction
  // of the cold solve's iterations.
  auto primal_problem = at11;
  primal_problem.start = s10.final_point;
  primal_problem.start->hints.reset();
  const auto primal = solve_orbit(primal_problem);
  ASSERT_TRUE(primal.succeeded);
  EXPECT_NEAR(primal.average_power, cold.average_power, 1e-6 * cold.average_power);
  EXPECT_LT(2 * warm.homotopy.total_iterations(), cold.homotopy.total_iterations());
  EXPECT_LT(2 * primal.homotopy.total_iterations(), cold.homotopy.total_iterations());
}

}  // namespace
}  // namespace awefarm::study
