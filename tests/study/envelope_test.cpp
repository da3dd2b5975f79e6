// The flight envelope of a solution (docs/envelope.md) on synthetic trajectories whose extremes,
// active shares and warnings follow by hand.
#include "awefarm/study/envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "awefarm/study/orbit.hpp"

namespace {
using namespace awefarm;
using study::Envelope;
using study::EnvelopeEntry;

/// A single-kite (node 1, label "10") solution of n points on a grid of degree d with uniform
/// intervals of 0.1 s: every variable the envelope reads, all zero except the kite hanging 200 m
/// straight above the ground station with R = I (tether along e3: roll/pitch 0).
struct Synthetic {
  study::OrbitProblem problem;
  study::OrbitSolution sol;

  Synthetic(int intervals, int degree) {
    problem.ocp.degree = degree;
    problem.ocp.n_intervals = intervals;
    auto add = [](std::vector<std::string>& names, const std::string& base, int n) {
      for (int i = 0; i < n; ++i) names.push_back(base + "[" + std::to_string(i) + "]");
    };
    add(sol.x_names, "q10", 3);
    add(sol.x_names, "dq10", 3);
    add(sol.x_names, "omega10", 3);
    add(sol.x_names, "r10", 9);
    add(sol.x_names, "delta10", 3);
    sol.x_names.push_back("l_t");
    sol.x_names.push_back("dl_t");
    add(sol.u_names, "ddelta10", 3);
    sol.u_names.push_back("ddl_t");
    sol.output_names = {"tension10", "airspeed10", "alpha10", "beta10"};
    sol.theta_names = {"diam_t", "a"};
    sol.theta = {0.002, 0.1};
    const int n = intervals * degree;
    for (int k = 0; k < intervals; ++k)
      for (int j = 1; j <= degree; ++j) sol.time.push_back(0.1 * k + 0.1 * j / degree);
    sol.x.assign(n, std::vector<double>(sol.x_names.size(), 0.0));
    sol.xdot.assign(n, std::vector<double>(sol.x_names.size(), 0.0));
    sol.u.assign(n, std::vector<double>(sol.u_names.size(), 0.0));
    sol.outputs.assign(n, std::vector<double>(sol.output_names.size(), 0.0));
    sol.phase.assign(n, 0);
    for (int i = 0; i < n; ++i) {
      set_x(i, "q10[2]", 200);
      set_x(i, "r10[0]", 1);
      set_x(i, "r10[4]", 1);
      set_x(i, "r10[8]", 1);
      set_x(i, "l_t", 200);
      set_out(i, "airspeed10", 20);
      set_out(i, "tension10", 1000);
    }
    sol.succeeded = true;
  }
  static int col(const std::vector<std::string>& names, const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    ADD_FAILURE() << n;
    return 0;
  }
  void set_x(int i, const std::string& n, double v) { sol.x[i][col(sol.x_names, n)] = v; }
  void set_xdot(int i, const std::string& n, double v) { sol.xdot[i][col(sol.x_names, n)] = v; }
  void set_u(int i, const std::string& n, double v) { sol.u[i][col(sol.u_names, n)] = v; }
  void set_out(int i, const std::string& n, double v) {
    sol.outputs[i][col(sol.output_names, n)] = v;
  }
  Envelope envelope() const { return study::flight_envelope(problem, sol); }
};

const EnvelopeEntry& entry(const Envelope& e, const std::string& quantity,
                           const std::string& where) {
  for (const auto& x : e.entries)
    if (x.quantity == quantity && x.where == where) return x;
  ADD_FAILURE() << quantity << " at " << where;
  static EnvelopeEntry none;
  return none;
}

TEST(Envelope, KnownPeakOfANotImposedLimitGivesItsWarning) {
  Synthetic s(10, 1);
  s.set_out(3, "airspeed10", 40);  // one point above the AP2 settings' 32 m/s
  ASSERT_FALSE(s.problem.system.options.airspeed_limits);
  const auto env = s.envelope();
  const auto& v = entry(env, "airspeed", "kite 10");
  EXPECT_DOUBLE_EQ(*v.max, 40);
  EXPECT_DOUBLE_EQ(*v.min, 20);
  EXPECT_DOUBLE_EQ(*v.upper, 32);
  EXPECT_DOUBLE_EQ(*v.lower, 10);
  EXPECT_FALSE(v.imposed);
  EXPECT_TRUE(v.exceeded);
  EXPECT_EQ(v.active_share, 0);  // not imposed
  EXPECT_EQ(v.limit_source, "AP2 aircraft data");
  ASSERT_EQ(env.warnings.size(), 1u);
  EXPECT_EQ(env.warnings[0].quantity, "airspeed");
  EXPECT_EQ(env.warnings[0].where, "kite 10");
  EXPECT_EQ(env.warnings[0].message,
            "airspeed limit not imposed (kite 10): peak 40 m/s exceeds 32 m/s (AP2 aircraft data)");
}

TEST(Envelope, ImposedLimitExceededNowhereGivesNoWarning) {
  Synthetic s(10, 1);
  s.problem.system.options.airspeed_limits = true;
  s.set_out(3, "airspeed10", 32);  // on the bound, not beyond
  const auto env = s.envelope();
  const auto& v = entry(env, "airspeed", "kite 10");
  EXPECT_TRUE(v.imposed);
  EXPECT_FALSE(v.exceeded);
  EXPECT_DOUBLE_EQ(v.active_share, 0.1);  // one point of ten, equal weights (d = 1)
  EXPECT_TRUE(env.warnings.empty());
}

TEST(Envelope, ActiveShareIsTimeWeightedOverTheRadauPoints) {
  // Reel-out at the speed bound for the first 4 of 10 intervals (degree 4): share 0.4 whatever
  // the Radau weights within an interval; then one more point, the first of interval 4, adds
  // h b_1 / T with b_1 the first Radau IIA weight of degree 4.
  Synthetic s(10, 4);
  const double vmax = s.problem.system.options.bounds.dl_t_max;
  for (int i = 0; i < 16; ++i) s.set_x(i, "dl_t", vmax);
  for (int i = 16; i < 40; ++i) s.set_x(i, "dl_t", -5);
  auto env = s.envelope();
  const auto& sp = entry(env, "tether_speed", "tether 10");
  EXPECT_TRUE(sp.imposed);
  EXPECT_NEAR(sp.active_share, 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(*sp.max, vmax);
  s.set_x(16, "dl_t", vmax);
  env = s.envelope();
  // Radau IIA degree 4: nodes 0.0885879595, 0.4094668644,
  // 0.7876594618, 1 with weights 0.2204622112, 0.3881934688, 0.3288443200, 0.0625.
  EXPECT_NEAR(entry(env, "tether_speed", "tether 10").active_share, 0.4 + 0.1 * 0.2204622112, 1e-9);
  EXPECT_TRUE(env.warnings.empty());
}

TEST(Envelope, GeometryStressAccelerationByHand) {
  Synthetic s(10, 1);
  // Point 2: the kite at (200, 0, 200): the tether is 45° off e3 = e_z.
  s.set_x(2, "q10[0]", 200);
  // Point 5: node acceleration (3, 4, 0) m/s² → 5; point 6: 12.5 g (not imposed by default).
  s.set_xdot(5, "dq10[0]", 3);
  s.set_xdot(5, "dq10[1]", 4);
  s.set_xdot(6, "dq10[2]", 12.5 * 9.81);
  // Point 7: the aileron at −10°, the elevator rate at 20°/s.
  s.set_x(7, "delta10[0]", -10 * std::numbers::pi / 180);
  s.set_u(7, "ddelta10[1]", 20 * std::numbers::pi / 180);
  const auto env = s.envelope();
  EXPECT_NEAR(*entry(env, "roll_pitch", "kite 10").max, 45, 1e-9);
  EXPECT_NEAR(*entry(env, "roll_pitch", "kite 10").min, 0, 1e-9);
  const auto& acc = entry(env, "node_acceleration", "node 10");
  EXPECT_NEAR(*acc.max, 12.5 * 9.81, 1e-9);
  EXPECT_NEAR(*acc.min, 0, 1e-12);
  EXPECT_FALSE(acc.imposed);
  EXPECT_TRUE(acc.exceeded);
  EXPECT_NEAR(*entry(env, "aileron", "kite 10").min, -10, 1e-9);
  EXPECT_NEAR(*entry(env, "elevator_rate", "kite 10").max, 20, 1e-9);
  // 1000 N on a 2 mm tether: 1000 / (π 1e-6) Pa = 318.31 MPa.
  const auto& st = entry(env, "tether_stress", "tether 10");
  EXPECT_NEAR(*st.max, 1000 / (std::numbers::pi * 1e-6) / 1e6, 1e-9);
  EXPECT_NEAR(*st.upper, s.problem.system.tether.allowed_stress() / 1e6, 1e-9);
  EXPECT_EQ(st.limit_source, "tether data");
  EXPECT_EQ(entry(env, "ground_clearance", "node 10").min, 200);
  EXPECT_EQ(entry(env, "ground_clearance", "node 10").lower, 100);
  // One warning: the 12 g.
  ASSERT_EQ(env.warnings.size(), 1u);
  EXPECT_EQ(env.warnings[0].quantity, "node_acceleration");
}

TEST(Envelope, SweptTwiceIsAModelAssumptionWarning) {
  Synthetic s(10, 1);
  s.sol.swept_overlap_fraction = 0.118;
  auto env = s.envelope();
  const auto& ov = entry(env, "swept_overlap", "");
  EXPECT_NEAR(*ov.max, 11.8, 1e-12);
  EXPECT_EQ(ov.limit_source, "model assumption");
  EXPECT_TRUE(ov.exceeded);
  ASSERT_EQ(env.warnings.size(), 1u);
  EXPECT_EQ(env.warnings[0].message,
            "11.8 % of the reel-out swept area is swept twice: the averaged induction model "
            "assumes none (model assumption violated; it then under-estimates a)");
  // None swept twice: no warning; not computed: a warning that the assumption is unchecked.
  s.sol.swept_overlap_fraction = 0;
  EXPECT_TRUE(s.envelope().warnings.empty());
  s.sol.swept_overlap_fraction = std::nan("");
  env = s.envelope();
  EXPECT_FALSE(entry(env, "swept_overlap", "").max.has_value());
  ASSERT_EQ(env.warnings.size(), 1u);
  EXPECT_NE(env.warnings[0].message.find("unchecked"), std::string::npos);
}

TEST(Envelope, InductionFactorOnItsBoundIsActiveTheWholeCycle) {
  Synthetic s(10, 1);
  s.sol.theta[1] = 0.5;
  const auto env = s.envelope();
  const auto& a = entry(env, "induction_a", "");
  EXPECT_DOUBLE_EQ(a.active_share, 1);
  EXPECT_FALSE(a.exceeded);
  EXPECT_TRUE(env.warnings.empty());
}

TEST(Envelope, FailedSolveStatesTheEnvelopeWithoutWarningsAndNoGridGivesNothing) {
  Synthetic s(10, 1);
  s.set_out(3, "airspeed10", 40);
  s.sol.succeeded = false;  // the last iterate of a failed stage is not a result
  const auto env = s.envelope();
  EXPECT_TRUE(entry(env, "airspeed", "kite 10").exceeded);
  EXPECT_TRUE(env.warnings.empty());
  s.sol.time.clear();
  EXPECT_TRUE(s.envelope().entries.empty());
}

TEST(Envelope, ScenarioChangedLimitsAreScenarioBounds) {
  Synthetic s(10, 1);
  s.problem.system.options.bounds.airspeed_max = 45;
  const auto env = s.envelope();
  EXPECT_EQ(entry(env, "airspeed", "kite 10").limit_source, "scenario bounds");
  EXPECT_EQ(entry(env, "alpha", "kite 10").limit_source, "Ampyx AP2 aircraft data");
}

}  // namespace
