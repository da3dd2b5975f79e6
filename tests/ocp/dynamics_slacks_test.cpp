// The dynamics slacks of the transcription (OcpOptions::dynamics_slacks, docs/solver.md,
// "Dynamics slacks"): at any point they can absorb every DAE row; fixed at 0 they leave the
// problem without them (same rows, same objective); their derivatives against central
// differences; the homotopy's first stage then starts feasible on the collocation rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "awefarm/ocp/nlp_check.hpp"
#include "awefarm/ocp/periodic_ocp.hpp"

namespace awefarm::ocp {
namespace {

struct Pair {
  model::SystemModel m{model::Architecture::dual(), model::SystemParams{}};
  model::ModelFunctions f = model::ModelFunctions::record(m);
  OcpOptions base() const {
    OcpOptions o;
    o.n_intervals = 4;
    o.degree = 2;
    return o;
  }
  OcpOptions with_slacks() const {
    auto o = base();
    o.dynamics_slacks = true;
    return o;
  }
};

/// A stage with the slacks free (slack_weight > 0).
StageSettings free_slacks(double gamma, double slack_weight, double tracking_weight = 0.0) {
  StageSettings s;
  s.gamma = gamma;
  s.slack_weight = slack_weight;
  s.tracking_weight = tracking_weight;
  return s;
}

std::vector<double> seeded_point(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.6, 1.4);
  std::vector<double> w(n);
  for (auto& v : w) v = U(rng);
  return w;
}

TEST(DynamicsSlacks, OnePerDaeRowAndPointAppendedAfterTheTranscription) {
  Pair p;
  PeriodicOcp plain(p.m, p.f, p.base());
  PeriodicOcp slack(p.m, p.f, p.with_slacks());
  EXPECT_EQ(plain.num_slacks(), 0);
  EXPECT_EQ(slack.num_slacks(), 4 * 2 * p.m.num_residuals());
  EXPECT_EQ(slack.num_variables(), plain.num_variables() + slack.num_slacks());
  EXPECT_EQ(slack.num_constraints(), plain.num_constraints());
  // Every other variable keeps its place.
  EXPECT_EQ(slack.idx_z(3, 2, 2), plain.idx_z(3, 2, 2));
  EXPECT_EQ(slack.variable_name(plain.num_variables()),
            "slack[0,1]." + p.m.residual_names().front());
  EXPECT_EQ(slack.variable_name(slack.num_variables() - 1),
            "slack[3,2]." + p.m.residual_names().back());
}

// Fixed at 0 (slack_weight 0, every stage but the first): the bounds pin them, and at any point
// with s = 0 the rows and the objective are those of the transcription without slacks.
TEST(DynamicsSlacks, FixedAtZeroTheyLeaveTheProblemWithoutThem) {
  Pair p;
  PeriodicOcp plain(p.m, p.f, p.base());
  PeriodicOcp slack(p.m, p.f, p.with_slacks());
  StageSettings s;
  s.gamma = 0.4;
  s.tracking_weight = 0.3;
  plain.set_stage(s);
  slack.set_stage(s);
  const int n0 = plain.num_variables(), n = slack.num_variables(), m = slack.num_constraints();
  std::vector<double> lb(n), ub(n), glb(m), gub(m);
  slack.bounds(lb, ub, glb, gub);
  for (int i = n0; i < n; ++i) EXPECT_TRUE(lb[i] == 0.0 && ub[i] == 0.0) << slack.variable_name(i);
  const auto w0 = seeded_point(n0, 3);
  auto w = w0;
  w.resize(n, 0.0);
  plain.set_reference(w0);
  slack.set_reference(w);
  std::vector<double> g0(m), g(m);
  plain.constraints(w0, true, g0);
  slack.constraints(w, true, g);
  for (int r = 0; r < m; ++r) EXPECT_EQ(g[r], g0[r]) << slack.constraint_name(r);
  EXPECT_EQ(slack.objective(w, true), plain.objective(w0, true));
}

// Free (the first stage): with_residuals_in_slacks makes every collocation row vanish at any
// point, leaving every other row as it was.
TEST(DynamicsSlacks, AbsorbEveryDaeRowAtAnyPoint) {
  Pair p;
  PeriodicOcp slack(p.m, p.f, p.with_slacks());
  slack.set_stage(free_slacks(1.0, 10.0));
  const int n = slack.num_variables(), m = slack.num_constraints();
  std::vector<double> lb(n), ub(n), glb(m), gub(m);
  slack.bounds(lb, ub, glb, gub);
  for (int i = n - slack.num_slacks(); i < n; ++i)
    EXPECT_TRUE(std::isinf(lb[i]) && std::isinf(ub[i]));
  auto w = seeded_point(n, 4);
  std::vector<double> g_before(m), g(m);
  slack.constraints(w, true, g_before);
  const auto w1 = slack.with_residuals_in_slacks(w);
  slack.constraints(w1, true, g);
  const auto& coll = slack.constraint_set("collocation").rows;
  double before = 0;
  for (int r : coll) {
    before = std::max(before, std::abs(g_before[r]));
    EXPECT_NEAR(g[r], 0.0, 1e-12 * (1 + std::abs(g_before[r]))) << slack.constraint_name(r);
  }
  EXPECT_GT(before, 1e-2);  // the point was infeasible
  for (const auto& set : slack.constraint_sets()) {
    if (set.name == "collocation") continue;
    for (int r : set.rows) EXPECT_EQ(g[r], g_before[r]) << slack.constraint_name(r);
  }
}

TEST(DynamicsSlacks, ExactDerivatives) {
  Pair p;
  PeriodicOcp slack(p.m, p.f, p.with_slacks());
  slack.set_stage(free_slacks(0.7, 3.0, 0.2));
  slack.set_reference(std::vector<double>(slack.num_variables(), 0.9));
  const auto w = seeded_point(slack.num_variables(), 5);
  NlpCheckOptions opt;
  opt.tolerance = 2e-5;
  opt.sigma = 0.7;
  opt.seed = 5;
  const NlpCheckReport rep = check_nlp_derivatives(slack, w, opt);
  EXPECT_TRUE(rep.passed()) << rep.to_string();
  EXPECT_GT(rep.jacobian.n_compared, 0);
}

}  // namespace
}  // namespace awefarm::ocp
