// IDAS verification of an optimum (study/verification.hpp): a converged coarse solve passes;
// the same solution with one interval's control or one node's state disturbed fails, with the
// defect the disturbance predicts in closed form (l̇_t and l_t are pure integrators of the reel
// acceleration, docs/model-formulation.md §5.2, so their change does not depend on the rest of
// the model).
#include "awefarm/study/verification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "study/ap2_problems.hpp"

namespace awefarm::study {
namespace {

/// The AP2 S-AWES power-optimal orbit of tests/study/orbit_test.cpp (study/ap2_problems.hpp).
OrbitProblem ap2_single(int intervals) {
  return testing::ap2_single_problem(intervals, "ap2_single_power_coarse");
}

int index_of(const std::vector<std::string>& names, const std::string& n) {
  return static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin());
}

/// One converged coarse solve shared by the tests of this file.
class Verification : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new OrbitProblem(ap2_single(10));
    solution_ = new OrbitSolution(solve_orbit(*problem_));
  }
  static void TearDownTestSuite() {
    delete problem_;
    delete solution_;
  }
  /// The normaliser verify_orbit uses for state i: max |x_i| over the grid (≥ the layout scale,
  /// which is below that for l_t and l̇_t here).
  static double grid_max(const OrbitSolution& s, int i) {
    double m = 0;
    for (const auto& row : s.x) m = std::max(m, std::abs(row[i]));
    return m;
  }
  static OrbitProblem* problem_;
  static OrbitSolution* solution_;
};
OrbitProblem* Verification::problem_ = nullptr;
OrbitSolution* Verification::solution_ = nullptr;

TEST_F(Verification, ConvergedCoarseSolvePasses) {
  const auto& s = *solution_;
  ASSERT_TRUE(s.succeeded);
  const auto v = verify_orbit(*problem_, s);
  std::printf("[measured] AP2 S-AWES, 10 intervals: %s\n", verification_brief(v).c_str());
  EXPECT_TRUE(v.ran);
  EXPECT_TRUE(v.passed) << v.note;
  EXPECT_EQ(v.intervals, 10);
  ASSERT_EQ(v.interval_defects.size(), 10u);
  EXPECT_LT(v.max_state_defect, v.tolerances.state_defect);
  // Independent of the tolerances: the power integral and the forces at the collocation points
  // of a converged orbit agree to far better than 1 % with the simulation of its controls.
  EXPECT_LT(v.average_power_rel_diff, 5e-3);
  EXPECT_LT(v.peak_tension_rel_diff, 2e-2);
  EXPECT_GT(v.steps, 100);
}

TEST_F(Verification, DisturbedControlFailsWithThePredictedDefect) {
  auto s = *solution_;
  ASSERT_TRUE(s.succeeded);
  const int d = problem_->ocp.degree, k = 3;
  const int iu = index_of(s.u_names, "ddl_t"), idl = index_of(s.x_names, "dl_t");
  ASSERT_LT(iu, static_cast<int>(s.u_names.size()));
  // Interval k's reel acceleration + Δ: l̇_t at its end changes by Δ h exactly.
  const double h = s.time[k * d + d - 1] - s.time[k * d - 1];
  const double n_dl = grid_max(s, idl), delta = 0.3 * n_dl / h;  // a 30 % change of l̇_t
  for (int j = 0; j < d; ++j) s.u[k * d + j][iu] += delta;
  const auto v = verify_orbit(*problem_, s);
  std::printf("[measured] control of interval %d disturbed: %s\n", k,
              verification_brief(v).c_str());
  EXPECT_FALSE(v.passed);
  const double expected = delta * h / n_dl;  // 0.3
  // The interval's largest defect is at least l̇_t's (others may be larger: the tension changes).
  EXPECT_GE(v.interval_defects[k], 0.95 * expected);
  EXPECT_LT(v.interval_defects[k], 10 * expected);
  // The other intervals are untouched.
  const auto v0 = verify_orbit(*problem_, *solution_);
  for (int i = 0; i < v.intervals; ++i)
    if (i != k) EXPECT_NEAR(v.interval_defects[i], v0.interval_defects[i], 1e-9) << i;
}

TEST_F(Verification, DisturbedStateFailsWithThePredictedDefect) {
  auto s = *solution_;
  ASSERT_TRUE(s.succeeded);
  const int d = problem_->ocp.degree, k = 5;
  const int il = index_of(s.x_names, "l_t");
  // The end node of interval k − 1 (= the start of interval k) with l_t + δ: the simulation of
  // interval k − 1 misses it by δ; interval k starts from it and carries the same δ to its end
  // (l_t(t) = l_t(t_k) + ∫ l̇_t), so its own defect stays small in l_t (not in the positions,
  // which the violated tether constraint now pulls).
  const double n_l = grid_max(s, il), delta = 0.1 * n_l;
  s.x[k * d - 1][il] += delta;
  const auto v0 = verify_orbit(*problem_, *solution_);
  const auto v = verify_orbit(*problem_, s);
  std::printf("[measured] l_t of node %d disturbed by %.1f m: %s\n", k, delta,
              verification_brief(v).c_str());
  EXPECT_FALSE(v.passed);
  EXPECT_NEAR(v.interval_defects[k - 1], 0.1, 0.1 * 0.1 + v0.interval_defects[k - 1]);
}

TEST(VerificationOptions, RejectsNonPositiveSettingsAndSkipsFailedSolves) {
  VerificationOptions o;
  o.rtol = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.tolerances.state_defect = -1;
  EXPECT_THROW(o.validate(), InputError);
  OrbitSolution failed;  // succeeded = false
  const auto v = verify_orbit(ap2_single(10), failed);
  EXPECT_FALSE(v.ran);
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.note.find("not run"), std::string::npos);
}

}  // namespace
}  // namespace awefarm::study
