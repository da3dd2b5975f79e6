// `system.architecture = "multi"` with two kites against today's "dual" M-AWES
// (docs/beyond.md "Two kites are the paper's M-AWES"): case B's problem on a coarse grid gives
// the same NLP bit for bit (sizes, names, bounds, circular guess, and every function the solver
// evaluates, at the guess and at a point away from it). IPOPT is deterministic, so the same NLP
// from the same start gives the same optimum; the homotopy stages act on the NLP only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "awefarm/study/paper_cases.hpp"
#include "orbit_build.hpp"

namespace awefarm::study {
namespace {

/// Bitwise equality of two vectors of doubles (NaN-safe, −0 ≠ +0).
::testing::AssertionResult same_bits(const std::vector<double>& a, const std::vector<double>& b,
                                     const char* what) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << what << ": sizes " << a.size() << " vs " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << what << "[" << i << "]: " << a[i] << " vs " << b[i];
  return ::testing::AssertionSuccess();
}

struct NlpImage {
  std::vector<double> w_lb, w_ub, g_lb, g_ub, w0;
  std::vector<double> f, grad, g, jac, hess;
  std::vector<int> jac_rows, jac_cols, hess_rows, hess_cols;
  std::vector<std::string> names;
};

NlpImage image(const OrbitProblem& p) {
  detail::OrbitBuild build(p);
  auto& nlp = build.nlp();
  build.prepare(nlp, build.circular_guess(nlp));
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  NlpImage im;
  im.w_lb.resize(n), im.w_ub.resize(n), im.g_lb.resize(m), im.g_ub.resize(m), im.w0.resize(n);
  nlp.bounds(im.w_lb, im.w_ub, im.g_lb, im.g_ub);
  nlp.initial_point(im.w0);
  for (int i = 0; i < n; ++i) im.names.push_back(nlp.variable_name(i));
  for (int i = 0; i < m; ++i) im.names.push_back(nlp.constraint_name(i));
  const auto& jp = nlp.jacobian_pattern();
  const auto& hp = nlp.hessian_pattern();
  im.jac_rows = jp.rows, im.jac_cols = jp.cols, im.hess_rows = hp.rows, im.hess_cols = hp.cols;
  // The guess, and a point away from it (every variable moved by its own amount), so that rows
  // inactive or symmetric at the guess are compared too.
  std::vector<double> away = im.w0;
  for (int i = 0; i < n; ++i) away[i] += 1e-2 * std::sin(1.0 + 0.37 * i);
  std::vector<double> lambda(m);
  for (int i = 0; i < m; ++i) lambda[i] = std::cos(0.11 * i);
  for (const auto* w : {&im.w0, &away}) {
    std::vector<double> grad(n), g(m), jac(jp.nnz()), hess(hp.nnz());
    im.f.push_back(nlp.objective(*w, true));
    nlp.gradient(*w, false, grad);
    nlp.constraints(*w, false, g);
    nlp.jacobian(*w, false, jac);
    nlp.hessian(*w, false, 0.7, lambda, true, hess);
    im.grad.insert(im.grad.end(), grad.begin(), grad.end());
    im.g.insert(im.g.end(), g.begin(), g.end());
    im.jac.insert(im.jac.end(), jac.begin(), jac.end());
    im.hess.insert(im.hess.end(), hess.begin(), hess.end());
  }
  return im;
}

TEST(MultiTwoKites, CaseBIsTheDualNlpBitForBit) {
  const OrbitProblem dual = paper_case('B', 10);
  ASSERT_EQ(dual.architecture, model::ArchitectureKind::dual);
  OrbitProblem multi = dual;
  multi.architecture = model::ArchitectureKind::multi;
  multi.kites = 2;
  const NlpImage a = image(dual), b = image(multi);
  EXPECT_GT(a.w0.size(), 1000u);  // a real transcription, not an empty one
  EXPECT_EQ(a.names, b.names);
  EXPECT_EQ(a.jac_rows, b.jac_rows);
  EXPECT_EQ(a.jac_cols, b.jac_cols);
  EXPECT_EQ(a.hess_rows, b.hess_rows);
  EXPECT_EQ(a.hess_cols, b.hess_cols);
  EXPECT_TRUE(same_bits(a.w_lb, b.w_lb, "w_lb"));
  EXPECT_TRUE(same_bits(a.w_ub, b.w_ub, "w_ub"));
  EXPECT_TRUE(same_bits(a.g_lb, b.g_lb, "g_lb"));
  EXPECT_TRUE(same_bits(a.g_ub, b.g_ub, "g_ub"));
  EXPECT_TRUE(same_bits(a.w0, b.w0, "initial point"));
  EXPECT_TRUE(same_bits(a.f, b.f, "objective"));
  EXPECT_TRUE(same_bits(a.grad, b.grad, "gradient"));
  EXPECT_TRUE(same_bits(a.g, b.g, "constraints"));
  EXPECT_TRUE(same_bits(a.jac, b.jac, "jacobian"));
  EXPECT_TRUE(same_bits(a.hess, b.hess, "hessian"));
  // The guess's φ0 (+π/2, docs/ocp-formulation.md §4.10) puts each kite of the pair on its own
  // side of the paper's half plane: every no-overlap row of the guess within its bounds.
  const std::size_t n = a.w0.size();
  int rows = 0;
  for (std::size_t i = 0; i < a.g_lb.size(); ++i) {
    if (a.names[n + i].find("no_overlap") == std::string::npos) continue;
    ++rows;
    EXPECT_GE(a.g[i], a.g_lb[i] - 1e-9) << a.names[n + i];
    EXPECT_LE(a.g[i], a.g_ub[i] + 1e-9) << a.names[n + i];
  }
  EXPECT_GT(rows, 2 * 10);  // both kites on every reel-out node at least
  // The comparison can fail: three kites are another NLP.
  OrbitProblem three = multi;
  three.kites = 3;
  detail::OrbitBuild b3(three);
  EXPECT_NE(b3.nlp().num_variables(), static_cast<int>(a.w0.size()));
}

}  // namespace
}  // namespace awefarm::study
