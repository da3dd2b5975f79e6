// The fine grid of the mesh continuation with its retry (study::solve_fine_attempts) on mocked
// stage sequences: which stages run, in which order, and which attempt's optimum is kept. A
// lost attempt must not run its final stage (issue 12: case D's lost first attempt spent 275
// iterations there). The real sequence (HomotopyRun) on an orbit: tests/study/orbit_test.cpp.
// Below them: the barrier cap of the fine stages (mu_max = mu_init) on the schedule and in
// IPOPT.
#include "awefarm/study/continuation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ocp/test_problems.hpp"

namespace awefarm::study {
namespace {

/// A scripted stage: its id, the objective it ends at, and whether it succeeds.
struct Scripted {
  StageId id;
  double objective;
  bool succeeds = true;
  bool stopped_lost = false;  ///< stopped at the degenerate orbit (fails, stopped_lost set)
};

/// A StageSequence that plays a script (the contract of StageSequence::run_through) and counts
/// the stages it ran.
class FakeSequence : public StageSequence {
 public:
  explicit FakeSequence(std::vector<Scripted> script) : script_(std::move(script)) {}
  void run_through(std::optional<StageId> until) override {
    while (!failed() && next_ < script_.size()) {
      const auto& s = script_[next_++];
      StageReport rep;
      rep.name = std::string(to_string(s.id));
      rep.succeeded = s.succeeds;
      rep.objective = s.objective;
      rep.iterations = 10;
      result_.stages.push_back(rep);
      result_.last.objective = s.objective;
      result_.last.w = {s.objective};  // identifies the point a result comes from
      if (s.stopped_lost) {
        result_.stages.back().succeeded = false;
        result_.stopped_lost = true;
        return;
      }
      if (!s.succeeds) return;
      if (until && s.id == *until) break;
    }
    result_.succeeded = !failed() && next_ == script_.size();
  }
  const HomotopyResult& result() const override { return result_; }
  std::size_t size() const override { return script_.size(); }

 private:
  std::vector<Scripted> script_;
  std::size_t next_ = 0;
  HomotopyResult result_;
};

std::vector<std::string> names(const HomotopyResult& r) {
  std::vector<std::string> n;
  for (const auto& s : r.stages) n.push_back(s.name);
  return n;
}

constexpr double kCoarse = -9.0;  // the coarse optimum's objective (−PD)

// The tracked start (resampled, objective, final) and the multiplier start (objective, final).
FakeSequence tracked(double obj, double fin, bool obj_ok = true, bool fin_ok = true) {
  return FakeSequence({{StageId::resampled, 0.5},
                       {StageId::objective, obj, obj_ok},
                       {StageId::final_solve, fin, fin_ok}});
}
FakeSequence multipliers(double obj, double fin, bool obj_ok = true, bool fin_ok = true) {
  return FakeSequence({{StageId::objective, obj, obj_ok}, {StageId::final_solve, fin, fin_ok}});
}

TEST(LostOrbit, IsAnObjectiveAboveHalfTheCoarseOne) {
  EXPECT_FALSE(lost_orbit(-9.0, -9.2));  // a better fine optimum
  EXPECT_FALSE(lost_orbit(-9.0, -4.6));
  EXPECT_TRUE(lost_orbit(-9.0, -4.4));
  EXPECT_TRUE(lost_orbit(-9.0, 0.0));  // R → ∞, P̄ → 0
  // No power-producing coarse orbit: nothing to lose.
  EXPECT_FALSE(lost_orbit(0.0, 1.0));
  EXPECT_FALSE(lost_orbit(2.0, 5.0));
}

solver::IterationInfo iterate(double objective, double inf_pr) {
  solver::IterationInfo it;
  it.objective = objective;
  it.inf_pr = inf_pr;
  return it;
}

TEST(LostOrbit, InTheStageIsAnIterateWithAnObjectiveNearZero) {
  EXPECT_TRUE(near_degenerate_orbit(-9.0, iterate(0.3, 1e-3)));
  EXPECT_TRUE(near_degenerate_orbit(-9.0, iterate(-0.4, 1e-2)));
  EXPECT_FALSE(near_degenerate_orbit(-9.0, iterate(0.5, 1e-3)));  // 5.6 % of |−9|
  // Feasible or not: case D's lost attempt reaches zero at inf_pr 0.07–2.5.
  EXPECT_TRUE(near_degenerate_orbit(-9.0, iterate(0.1, 2.5)));
  // Case E's fine objective stage passes a feasible point with objective +6.7 (a strongly
  // power-consuming orbit, not the degenerate one) on its way to its optimum.
  EXPECT_FALSE(near_degenerate_orbit(-2.4, iterate(6.7, 4e-6)));
  EXPECT_FALSE(near_degenerate_orbit(0.0, iterate(0.0, 0.0)));  // nothing to lose
}

/// The iterate at which a watch fed `history` (objective, inf_pr) says lost, or -1.
int lost_at(double coarse_objective, const std::vector<std::pair<double, double>>& history) {
  DegenerateOrbitWatch watch(coarse_objective);
  for (std::size_t k = 0; k < history.size(); ++k)
    if (watch.lost(iterate(history[k].first, history[k].second))) return static_cast<int>(k);
  return -1;
}

TEST(LostOrbit, AWatchStopsAnAttemptThatStaysAtZeroAndNotOneThatCrossesIt) {
  // Shaped like case D's lost first attempt (coarse −0.082 scaled to −1): the objective falls
  // from 0.87 of the coarse one to zero within a few iterates, far from feasible, and stays
  // there. The watch fires at the fifth iterate near zero, not before.
  const std::vector<std::pair<double, double>> lost = {
      {-0.89, 0.5}, {-0.87, 0.3}, {-0.65, 0.9},  {-0.37, 2.1},   {-0.12, 1.7}, {-0.03, 0.28},
      {0.01, 0.07}, {0.048, 2.5}, {0.046, 0.26}, {0.048, 0.014}, {0.05, 0.03}};
  EXPECT_EQ(lost_at(-1.0, lost), 9);
  // Not necessarily consecutive: iterates away from zero in between do not reset the count.
  const std::vector<std::pair<double, double>> back_and_forth = {
      {-0.9, 0.5}, {0.0, 1.0},  {0.0, 1.0}, {0.15, 1.0},
      {0.0, 1.0},  {0.18, 1.0}, {0.0, 1.0}, {0.0, 1.0}};
  EXPECT_EQ(lost_at(-1.0, back_and_forth), 7);
  // A kept attempt that passes a strongly power-consuming orbit (case E in an earlier round:
  // +6.7 against the coarse −2.4) crosses zero twice, one iterate near it each way, and ends at
  // its optimum: never stopped.
  const std::vector<std::pair<double, double>> crossing = {
      {-2.2, 0.4}, {-1.0, 0.9}, {-0.1, 1.2},  {2.0, 0.8},   {6.7, 4e-6},   {6.7, 4e-6},
      {3.0, 0.1},  {0.05, 0.3}, {-1.5, 0.05}, {-2.3, 1e-3}, {-2.41, 1e-6}, {-2.41, 1e-9}};
  EXPECT_EQ(lost_at(-2.4, crossing), -1);
  // Nor an attempt that never comes near zero (the kept attempts measured: 0.47 of the coarse
  // objective at the closest).
  std::vector<std::pair<double, double>> kept(200, {-0.47, 1e-3});
  EXPECT_EQ(lost_at(-1.0, kept), -1);
}

TEST(FineAttempts, AnAttemptStoppedAtTheDegenerateOrbitIsRetried) {
  auto first = FakeSequence({{StageId::resampled, 0.5},
                             {StageId::objective, 0.01, false, /*stopped_lost=*/true},
                             {StageId::final_solve, 0.0}});
  auto retry = multipliers(-9.1, -9.15);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r),
            (std::vector<std::string>{"resampled", "objective", "retry objective", "retry final"}));
  EXPECT_TRUE(r.succeeded);
  EXPECT_EQ(r.last.objective, -9.15);
}

TEST(FineAttempts, AStoppedAttemptIsNotResumedWhenTheRetryFails) {
  auto first = FakeSequence({{StageId::resampled, 0.5},
                             {StageId::objective, 0.01, false, /*stopped_lost=*/true},
                             {StageId::final_solve, 0.0}});
  auto retry = multipliers(-9.1, -9.15, /*obj_ok=*/false);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective", "retry objective"}));
  EXPECT_FALSE(r.succeeded);
  EXPECT_EQ(r.last.w, std::vector<double>{-9.1});  // the retry's failed solve is the result
}

TEST(FineAttempts, AnAttemptThatKeepsTheOrbitRunsAloneToItsEnd) {
  auto first = tracked(-9.1, -9.15);
  auto retry = multipliers(-9.3, -9.35);  // better, but never needed
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective", "final"}));
  EXPECT_TRUE(r.succeeded);
  EXPECT_EQ(r.last.objective, -9.15);
  EXPECT_TRUE(retry.result().stages.empty());
}

TEST(FineAttempts, ALostObjectiveStageSkipsThatAttemptsFinalStage) {
  auto first = tracked(-0.001, -0.0012);
  auto retry = multipliers(-9.1, -9.15);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r),
            (std::vector<std::string>{"resampled", "objective", "retry objective", "retry final"}));
  EXPECT_EQ(first.result().stages.size(), 2u);  // its final stage never ran
  EXPECT_TRUE(r.succeeded);
  EXPECT_EQ(r.last.objective, -9.15);
  EXPECT_EQ(r.last.w, std::vector<double>{-9.15});
}

TEST(FineAttempts, WhenTheRetryIsNoBetterTheFirstAttemptIsResumedAtItsFinalStage) {
  auto first = tracked(-0.002, -0.003);
  auto retry = multipliers(-0.001, -0.0015);  // lost too, and worse
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r),
            (std::vector<std::string>{"resampled", "objective", "retry objective", "final"}));
  EXPECT_EQ(retry.result().stages.size(), 1u);
  EXPECT_TRUE(r.succeeded);
  EXPECT_EQ(r.last.objective, -0.003);
}

TEST(FineAttempts, ARetryThatFailsLeavesTheFirstAttempt) {
  {  // fails in its objective stage
    auto first = tracked(-0.002, -0.003);
    auto retry = multipliers(-9.1, -9.15, /*obj_ok=*/false);
    const auto r = solve_fine_attempts(first, retry, kCoarse);
    EXPECT_EQ(names(r),
              (std::vector<std::string>{"resampled", "objective", "retry objective", "final"}));
    EXPECT_TRUE(r.succeeded);
    EXPECT_EQ(r.last.objective, -0.003);
  }
  {  // better after its objective stage, then fails in its final stage
    auto first = tracked(-0.002, -0.003);
    auto retry = multipliers(-9.1, -9.15, true, /*fin_ok=*/false);
    const auto r = solve_fine_attempts(first, retry, kCoarse);
    EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective", "retry objective",
                                                  "retry final", "final"}));
    EXPECT_TRUE(r.succeeded);
    EXPECT_EQ(r.last.objective, -0.003);
  }
}

TEST(FineAttempts, AnOrbitLostInTheFinalStageIsRetriedToo) {
  auto first = tracked(-9.1, -0.001);
  auto retry = multipliers(-9.2, -9.25);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective", "final",
                                                "retry objective", "retry final"}));
  EXPECT_EQ(r.last.objective, -9.25);
}

TEST(FineAttempts, AFailedFirstAttemptIsNotRetried) {
  auto first = tracked(0.0, 0.0, /*obj_ok=*/false);
  auto retry = multipliers(-9.1, -9.15);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective"}));
  EXPECT_FALSE(r.succeeded);
  EXPECT_TRUE(retry.result().stages.empty());
}

TEST(FineAttempts, ASchedulePausedAtItsLastStageIsFinished) {
  // Without a final stage (a hook dropped it) the objective stage ends the attempt.
  FakeSequence first({{StageId::resampled, 0.5}, {StageId::objective, -9.1}});
  auto retry = multipliers(-9.2, -9.25);
  const auto r = solve_fine_attempts(first, retry, kCoarse);
  EXPECT_EQ(names(r), (std::vector<std::string>{"resampled", "objective"}));
  EXPECT_TRUE(r.succeeded);
  EXPECT_TRUE(first.finished());
}

// The barrier cap of the fine stages (docs/solver.md, "Fine-grid settings"): every
// fine-grid stage of both starts, and its fallback, has mu_max = its own mu_init; no coarse
// stage has a mu_max.
TEST(BarrierCap, IsOnEveryFineStageAndItsFallbackAndOnNoCoarseOne) {
  const auto schedule = default_schedule(3000, ocp::ObjectiveKind::power_density);
  for (const FineStart start : {FineStart::tracked, FineStart::multipliers}) {
    const auto fine = fine_grid_stages(schedule, start);
    ASSERT_FALSE(fine.empty());
    for (const auto& st : fine) {
      ASSERT_TRUE(st.ipopt.double_options.contains("mu_max")) << st.name();
      EXPECT_EQ(st.ipopt.double_options.at("mu_max"), st.ipopt.mu_init) << st.name();
      ASSERT_TRUE(st.fallback) << st.name();
      ASSERT_TRUE(st.fallback->double_options.contains("mu_max")) << st.name();
      EXPECT_EQ(st.fallback->double_options.at("mu_max"), st.fallback->mu_init) << st.name();
    }
  }
  for (const auto& st : coarse_grid_stages(schedule))
    EXPECT_FALSE(st.ipopt.double_options.contains("mu_max")) << st.name();
}

TEST(BarrierCap, AProblemsOwnMuMaxWins) {
  auto fine = fine_grid_stages(default_schedule(3000, ocp::ObjectiveKind::power_density));
  IpoptOverrides overrides;
  overrides.double_options["mu_max"] = 5.0;
  for (auto& st : fine) {
    overrides.apply(st);  // as the orbit problem applies its IPOPT overrides (orbit_build.cpp)
    EXPECT_EQ(st.ipopt.double_options.at("mu_max"), 5.0) << st.name();
    EXPECT_EQ(st.fallback->double_options.at("mu_max"), 5.0) << st.name();
  }
}

// IPOPT honours the cap: a primal-only start with the adaptive μ rule and mu_init 1e-3 (bound
// multipliers started at IPOPT's 1, the fine tracking stage's situation) raises μ above mu_init
// without it, and never with it.
TEST(BarrierCap, KeepsIpoptsAdaptiveMuAtOrBelowMuInit) {
  solver::IpoptSettings s;
  s.mu_strategy = solver::MuStrategy::adaptive;
  s.mu_init = 1e-3;
  s.warm_start = false;
  const auto largest_mu = [](const solver::SolveResult& r) {
    double m = 0;
    for (std::size_t i = 1; i < r.history.size(); ++i) m = std::max(m, r.history[i].mu);
    return m;
  };
  test::Hs071 free_mu;
  const auto r0 = solver::solve(free_mu, s);
  ASSERT_TRUE(r0.succeeded()) << r0.brief_report();
  EXPECT_GT(largest_mu(r0), 1e-3);
  s.double_options["mu_max"] = s.mu_init;  // the fine stages' cap
  test::Hs071 capped;
  const auto r1 = solver::solve(capped, s);
  ASSERT_TRUE(r1.succeeded()) << r1.brief_report();
  EXPECT_LE(largest_mu(r1), 1e-3 * (1 + 1e-12));
  EXPECT_NEAR(r1.objective, r0.objective, 1e-6);
}

}  // namespace
}  // namespace awefarm::study

namespace awefarm::study {
namespace {

/// IPOPT's five warm-start pushes of a stage, all equal to `push`.
bool pushes_are(const solver::IpoptSettings& s, double push) {
  return s.warm_start_bound_push == push && s.warm_start_bound_frac == push &&
         s.warm_start_slack_bound_push == push && s.warm_start_slack_bound_frac == push &&
         s.warm_start_mult_bound_push == push;
}

// The retry after a lost first attempt (docs/solver.md, "Lost orbit and retry"): the power
// density's retry is the multiplier start with IPOPT's own warm-start pushes on its objective
// stage (with the first attempt's 1e-3 there, case D at tether safety factor 3 took 1,260 retry
// iterations instead of 22 on the paper grid); every other setting, and the average power's
// retry (the tracked start), are fine_grid_stages' own.
TEST(RetryStages, KeepIpoptsWarmStartPushesOnTheMultiplierStartsObjectiveStage) {
  const auto schedule = default_schedule(3000, ocp::ObjectiveKind::power_density);
  const solver::IpoptSettings ipopt_default;
  const auto first = fine_grid_stages(schedule, FineStart::multipliers);
  const auto retry = retry_grid_stages(schedule, FineStart::tracked);
  ASSERT_EQ(retry.size(), first.size());
  bool objective_seen = false;
  for (std::size_t i = 0; i < retry.size(); ++i) {
    EXPECT_EQ(retry[i].id, first[i].id);
    EXPECT_TRUE(retry[i].retry);
    EXPECT_FALSE(first[i].retry);
    EXPECT_EQ(retry[i].ipopt.mu_init, first[i].ipopt.mu_init) << retry[i].name();
    EXPECT_EQ(retry[i].ipopt.double_options, first[i].ipopt.double_options) << retry[i].name();
    if (retry[i].id != StageId::objective) continue;
    objective_seen = true;
    EXPECT_TRUE(pushes_are(first[i].ipopt, 1e-2));  // the average power's first attempt
    EXPECT_TRUE(pushes_are(retry[i].ipopt, ipopt_default.warm_start_bound_push));
    ASSERT_TRUE(retry[i].fallback);
    EXPECT_TRUE(pushes_are(*retry[i].fallback, ipopt_default.warm_start_bound_push));
  }
  EXPECT_TRUE(objective_seen);
  const auto tracked = fine_grid_stages(schedule, FineStart::tracked);
  const auto retry_of_power = retry_grid_stages(schedule, FineStart::multipliers);
  ASSERT_EQ(retry_of_power.size(), tracked.size());
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    EXPECT_EQ(retry_of_power[i].id, tracked[i].id);
    EXPECT_TRUE(pushes_are(retry_of_power[i].ipopt, tracked[i].ipopt.warm_start_bound_push));
  }
}

// The stages of an intermediate grid of the mesh continuation
// (OrbitProblem::intermediate_intervals) are the fine grid's, with their settings, named by their
// grid.
TEST(IntermediateGridStages, AreTheFineGridsStagesNamedByTheirGrid) {
  const auto schedule = default_schedule(3000, ocp::ObjectiveKind::power_density);
  const auto fine = fine_grid_stages(schedule, FineStart::tracked);
  const auto mid = intermediate_grid_stages(fine, 20);
  ASSERT_EQ(mid.size(), fine.size());
  for (std::size_t i = 0; i < mid.size(); ++i) {
    EXPECT_EQ(mid[i].grid, StageGrid::intermediate);
    EXPECT_EQ(mid[i].name(), "grid 20 " + fine[i].name());
    EXPECT_EQ(mid[i].ipopt.double_options, fine[i].ipopt.double_options);
    EXPECT_EQ(mid[i].ipopt.mu_init, fine[i].ipopt.mu_init);
  }
  EXPECT_EQ(mid.front().name(), "grid 20 resampled");
}

}  // namespace
}  // namespace awefarm::study
