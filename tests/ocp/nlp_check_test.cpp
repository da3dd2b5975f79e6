// The NLP derivative checker on problems with hand-written derivatives: passes on correct
// ones, and names the wrong or structurally missing entry on deliberately broken ones.

#include "awefarm/ocp/nlp_check.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "awefarm/core/error.hpp"
#include "ocp/test_problems.hpp"

namespace awefarm::ocp {
namespace {

std::vector<double> random_point(int n, unsigned seed, double lo, double hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(lo, hi);
  std::vector<double> w(n);
  for (double& v : w) v = dist(rng);
  return w;
}

TEST(NlpCheck, Hs071DerivativesPass) {
  test::Hs071 nlp;
  const auto w = random_point(4, 3, 1.0, 5.0);
  const NlpCheckReport r = check_nlp_derivatives(nlp, w);
  EXPECT_TRUE(r.passed()) << r.to_string();
  EXPECT_EQ(r.gradient.n_compared, 4);
  EXPECT_EQ(r.jacobian.n_compared, 8);
  EXPECT_EQ(r.hessian.n_compared, 10);
  EXPECT_LT(r.jacobian.max_error, 1e-8);
  EXPECT_LT(r.hessian.max_error, 1e-7);
}

TEST(NlpCheck, DetectsAWrongJacobianEntryAndNamesIt) {
  test::Hs071 nlp;
  nlp.jacobian_error = 1e-3;
  const auto w = random_point(4, 4, 1.0, 5.0);
  const NlpCheckReport r = check_nlp_derivatives(nlp, w);
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(r.jacobian.n_failed, 1);
  EXPECT_EQ(r.jacobian.worst_row, 0);
  EXPECT_EQ(r.jacobian.worst_col, 2);
  EXPECT_EQ(r.worst_jacobian_entry, "product>=25 / w[2]");
  EXPECT_NE(r.to_string().find("product>=25 / w[2]"), std::string::npos) << r.to_string();
  // The Hessian check uses the (wrong) provided Jacobian, but that entry is constant in w, so
  // it stays consistent: only the Jacobian fails.
  EXPECT_TRUE(r.hessian.passed()) << r.to_string();
}

TEST(NlpCheck, DetectsAnEntryMissingFromTheHessianPattern) {
  test::Hs071 nlp;
  nlp.drop_hessian_entry = true;
  const auto w = random_point(4, 5, 1.0, 5.0);
  const NlpCheckReport r = check_nlp_derivatives(nlp, w);
  EXPECT_FALSE(r.passed());
  EXPECT_TRUE(r.jacobian.passed());
  EXPECT_EQ(r.hessian.n_missing_in_pattern, 1) << r.to_string();
  EXPECT_EQ(r.hessian.worst_row, 3);
  EXPECT_EQ(r.hessian.worst_col, 0);
}

TEST(NlpCheck, OscillatorTranscriptionsPass) {
  for (bool free_period : {false, true}) {
    for (auto scheme : {CollocationScheme::kRadau, CollocationScheme::kLegendre}) {
      test::OscillatorOcp::Options o;
      o.n_intervals = 5;
      o.degree = 3;
      o.scheme = scheme;
      o.free_period = free_period;
      test::OscillatorOcp nlp(o);
      auto w = random_point(nlp.num_variables(), 7, -1.0, 1.0);
      if (free_period) w[nlp.t_index()] = 5.0;
      NlpCheckOptions opt;
      opt.sigma = 0.7;
      const NlpCheckReport r = check_nlp_derivatives(nlp, w, opt);
      EXPECT_TRUE(r.passed()) << "free_period " << free_period << "\n" << r.to_string();
      EXPECT_EQ(r.gradient.n_compared, nlp.num_variables());
    }
  }
}

TEST(NlpCheck, RejectsWrongSizes) {
  test::Hs071 nlp;
  std::vector<double> w(3, 1.0);
  EXPECT_THROW(check_nlp_derivatives(nlp, w), InputError);
  std::vector<double> w4(4, 2.0);
  NlpCheckOptions opt;
  opt.lambda = {1.0};
  EXPECT_THROW(check_nlp_derivatives(nlp, w4, opt), InputError);
}

}  // namespace
}  // namespace awefarm::ocp
