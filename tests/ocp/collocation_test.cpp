// Collocation tables: the d = 4 Radau numbers of docs/ocp-formulation.md §1.4 (CasADi), and for
// every degree the defining properties (polynomial exactness of quadrature, differentiation and
// integration matrices) plus convergence of collocated linear ODEs.

#include "awefarm/ocp/collocation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "awefarm/core/error.hpp"

namespace awefarm::ocp {
namespace {

constexpr CollocationScheme kSchemes[] = {CollocationScheme::kRadau, CollocationScheme::kLegendre};

TEST(Collocation, RadauDegree4MatchesSpecTable) {
  const Collocation c(4);
  const double tau[] = {0.0, 0.0885879595127039, 0.409466864440735, 0.787659461760847, 1.0};
  for (int j = 0; j <= 4; ++j) EXPECT_NEAR(c.nodes()[j], tau[j], 1e-14) << j;
  // docs/ocp-formulation.md §1.4 rows C0..C4, columns j = 0..4 (10 significant digits given).
  const double C[5][5] = {{-16, -7.1555920235, 2.5082250819, -1.9648779564, 4},
                          {17.8075852345, 5.644107876, -5.0492146384, 3.4924661586, -6.9234882564},
                          {-2.3779130371, 1.9235072771, 1.2211000289, -3.9845178958, 6.5952376696},
                          {0.8203278026, -0.5859014821, 1.7546809888, 0.6347920952, -12.1717494132},
                          {-0.25, 0.1738783526, -0.4347914612, 1.8221375984, 8.5}};
  for (int r = 0; r <= 4; ++r)
    for (int j = 0; j <= 4; ++j) EXPECT_NEAR(c.differentiation()(r, j), C[r][j], 2e-9) << r << j;
  const double b[] = {0.220462211176768, 0.388193468843173, 0.328844319980059, 0.0625};
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(c.quadrature_weights()[j], b[j], 1e-14) << j;
    EXPECT_NEAR(c.basis_integrals()[j + 1], b[j], 1e-14) << j;
  }
  EXPECT_NEAR(c.basis_integrals()[0], 0.0, 1e-14);
  // Radau: ℓ_r(1) = δ_{r4} (continuity x_{k+1} = X_k4).
  for (int r = 0; r <= 4; ++r) EXPECT_NEAR(c.continuity()[r], r == 4 ? 1.0 : 0.0, 1e-14);
}

TEST(Collocation, RejectsInvalidDegreeAndScheme) {
  EXPECT_THROW(Collocation(0), InputError);
  EXPECT_THROW(Collocation(10), InputError);
  try {
    Collocation c(-2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "collocation.degree");
    EXPECT_EQ(e.value(), "-2");
  }
  EXPECT_EQ(collocation_scheme_from_string("radau"), CollocationScheme::kRadau);
  EXPECT_EQ(collocation_scheme_from_string(to_string(CollocationScheme::kLegendre)),
            CollocationScheme::kLegendre);
  EXPECT_THROW(collocation_scheme_from_string("lobatto"), InputError);
}

TEST(Collocation, NodesAreRootsOfTheDefiningPolynomial) {
  // Radau IIA: roots of P_d(2τ−1) − P_{d−1}(2τ−1); Legendre: roots of P_d(2τ−1). The Legendre
  // polynomials are evaluated here independently with Bonnet's recurrence in long double.
  auto P = [](int n, long double x) {
    long double p0 = 1, p1 = x;
    if (n == 0) return p0;
    for (int k = 1; k < n; ++k) {
      const long double p2 = ((2 * k + 1) * x * p1 - k * p0) / (k + 1);
      p0 = p1;
      p1 = p2;
    }
    return p1;
  };
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      ASSERT_EQ(c.nodes().size(), d + 1);
      EXPECT_EQ(c.nodes()[0], 0.0);
      for (int j = 1; j <= d; ++j) {
        const long double x = 2.0L * c.nodes()[j] - 1.0L;
        const long double f = scheme == CollocationScheme::kRadau ? P(d, x) - P(d - 1, x) : P(d, x);
        EXPECT_LT(std::fabs(static_cast<double>(f)), 1e-13) << to_string(scheme) << d << j;
        EXPECT_GT(c.nodes()[j], c.nodes()[j - 1]);
      }
      if (scheme == CollocationScheme::kRadau)
        EXPECT_EQ(c.nodes()[d], 1.0);
      else
        EXPECT_LT(c.nodes()[d], 1.0);
    }
  }
}

TEST(Collocation, QuadratureExactToDegree2dMinus2Radau2dMinus1Legendre) {
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      const Eigen::VectorXd t = c.collocation_points();
      const Eigen::VectorXd& b = c.quadrature_weights();
      EXPECT_NEAR(b.sum(), 1.0, 1e-14);
      const int exact = scheme == CollocationScheme::kRadau ? 2 * d - 2 : 2 * d - 1;
      for (int p = 0; p <= exact; ++p) {
        double q = 0.0;
        for (int j = 0; j < d; ++j) q += b[j] * std::pow(t[j], p);
        EXPECT_NEAR(q, 1.0 / (p + 1), 2e-14) << to_string(scheme) << " d=" << d << " p=" << p;
      }
      // One degree more is not exact (so the test above is not trivially passed).
      double q = 0.0;
      for (int j = 0; j < d; ++j) q += b[j] * std::pow(t[j], exact + 1);
      EXPECT_GT(std::fabs(q - 1.0 / (exact + 2)), 1e-12) << to_string(scheme) << d;
      // Full-basis integrals: exact for degree ≤ d.
      EXPECT_NEAR(c.basis_integrals().sum(), 1.0, 1e-14);
      for (int p = 0; p <= d; ++p) {
        double s = 0.0;
        for (int r = 0; r <= d; ++r) s += c.basis_integrals()[r] * std::pow(c.nodes()[r], p);
        EXPECT_NEAR(s, 1.0 / (p + 1), 2e-14);
      }
      if (d >= 2 || scheme == CollocationScheme::kLegendre) {
        EXPECT_NEAR(c.basis_integrals()[0], 0.0, 1e-14);
        EXPECT_LT((c.basis_integrals().tail(d) - b).cwiseAbs().maxCoeff(), 1e-14);
      }
    }
  }
}

TEST(Collocation, DifferentiationMatrixExactOnDegreeD) {
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      const Eigen::VectorXd& tau = c.nodes();
      for (int p = 0; p <= d; ++p) {
        for (int j = 0; j <= d; ++j) {
          double deriv = 0.0;
          for (int r = 0; r <= d; ++r) deriv += c.differentiation()(r, j) * std::pow(tau[r], p);
          const double ref = p == 0 ? 0.0 : p * std::pow(tau[j], p - 1);
          EXPECT_NEAR(deriv, ref, 1e-11 * (1 + std::fabs(ref))) << d << " p=" << p << " j=" << j;
        }
        // End value and the basis at an arbitrary point reproduce τ^p too.
        double end = 0.0;
        for (int r = 0; r <= d; ++r) end += c.continuity()[r] * std::pow(tau[r], p);
        EXPECT_NEAR(end, 1.0, 1e-12);
        const Eigen::VectorXd l = c.basis_values(0.37);
        double mid = 0.0, dmid = 0.0;
        for (int r = 0; r <= d; ++r) {
          mid += l[r] * std::pow(tau[r], p);
          dmid += c.basis_derivative(r, 0.37) * std::pow(tau[r], p);
        }
        EXPECT_NEAR(mid, std::pow(0.37, p), 1e-12);
        EXPECT_NEAR(dmid, p == 0 ? 0.0 : p * std::pow(0.37, p - 1), 1e-11);
      }
      // basis_derivative at the nodes equals the matrix.
      for (int r = 0; r <= d; ++r)
        for (int j = 0; j <= d; ++j)
          EXPECT_NEAR(c.basis_derivative(r, tau[j]), c.differentiation()(r, j),
                      1e-10 * (1 + std::fabs(c.differentiation()(r, j))));
    }
  }
}

TEST(Collocation, IntegrationMatrixIsButcherMatrixAndInverseOfC) {
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      const Eigen::MatrixXd& A = c.integration();
      const Eigen::VectorXd t = c.collocation_points();
      // ∫_0^{τ_j} τ^p dτ for p ≤ d−1 (Butcher simplifying condition C(d)).
      for (int p = 0; p < d; ++p)
        for (int j = 0; j < d; ++j) {
          double s = 0.0;
          for (int i = 0; i < d; ++i) s += A(j, i) * std::pow(t[i], p);
          EXPECT_NEAR(s, std::pow(t[j], p + 1) / (p + 1), 1e-13) << d << p << j;
        }
      // docs/ocp-formulation.md §1.4: A = inverse of (C restricted to rows/columns 1..d),
      // transposed for our A(j, i) indexing.
      const Eigen::MatrixXd Csub = c.differentiation().bottomRightCorner(d, d);
      EXPECT_LT((A * Csub.transpose() - Eigen::MatrixXd::Identity(d, d)).cwiseAbs().maxCoeff(),
                1e-11);
      if (scheme == CollocationScheme::kRadau)
        EXPECT_LT((A.row(d - 1).transpose() - c.quadrature_weights()).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

/// Collocates ẋ = M x over [0, T] with N intervals; returns x(T). Per interval, solves the
/// (d·n)×(d·n) linear system Σ_r C(r, j) X_r = h M X_j, j = 1..d, with X_0 = x_k, then
/// x_{k+1} = Σ_r D(r) X_r.
Eigen::VectorXd collocate_linear(const Collocation& c, const Eigen::MatrixXd& M,
                                 const Eigen::VectorXd& x0, double T, int N) {
  const int d = c.degree(), n = static_cast<int>(x0.size());
  const double h = T / N;
  const Eigen::MatrixXd& C = c.differentiation();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(d * n, d * n);
  for (int j = 1; j <= d; ++j)
    for (int r = 1; r <= d; ++r) {
      K.block((j - 1) * n, (r - 1) * n, n, n) = C(r, j) * Eigen::MatrixXd::Identity(n, n);
      if (r == j) K.block((j - 1) * n, (r - 1) * n, n, n) -= h * M;
    }
  const auto lu = K.partialPivLu();
  Eigen::VectorXd x = x0, rhs(d * n);
  for (int k = 0; k < N; ++k) {
    for (int j = 1; j <= d; ++j) rhs.segment((j - 1) * n, n) = -C(0, j) * x;
    const Eigen::VectorXd X = lu.solve(rhs);
    Eigen::VectorXd next = c.continuity()[0] * x;
    for (int r = 1; r <= d; ++r) next += c.continuity()[r] * X.segment((r - 1) * n, n);
    x = next;
  }
  return x;
}

TEST(Collocation, HarmonicOscillatorConvergesAtOrder2dMinus1) {
  // ẋ = [[0, 1], [−ω², 0]] x over one period-ish; Radau IIA has superconvergence order 2d−1 at
  // the interval ends, Gauss–Legendre 2d. Compare with exp(M T).
  const double omega = 2.0, T = 3.0;
  Eigen::Matrix2d M;
  M << 0, 1, -omega * omega, 0;
  const Eigen::Vector2d x0(1.0, 0.5);
  const Eigen::Vector2d exact = (M * T).exp() * x0;
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= 3; ++d) {
      const Collocation c(d, scheme);
      const int order = scheme == CollocationScheme::kRadau ? 2 * d - 1 : 2 * d;
      const int N = 100;
      const double e1 = (collocate_linear(c, M, x0, T, N) - exact).norm();
      const double e2 = (collocate_linear(c, M, x0, T, 2 * N) - exact).norm();
      const double observed = std::log2(e1 / e2);
      EXPECT_NEAR(observed, order, 0.25) << to_string(scheme) << " d=" << d << " e=" << e1;
    }
    // High degree: machine precision with few intervals.
    const Collocation c9(9, scheme);
    EXPECT_LT((collocate_linear(c9, M, x0, T, 10) - exact).norm(), 1e-11);
  }
}

TEST(Collocation, PolynomialSolutionIsReproducedExactly) {
  // A chain of d+1 integrators ẋ_i = x_{i+1}, ẋ_{d+1} = 0 has polynomial solutions of degree d,
  // which lie in the collocation space: the collocated solution is exact for any N.
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      const int n = d + 1;
      Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i + 1 < n; ++i) M(i, i + 1) = 1.0;
      Eigen::VectorXd x0 = Eigen::VectorXd::LinSpaced(n, 1.0, 0.5);
      const double T = 1.7;
      const Eigen::VectorXd exact = (M * T).exp() * x0;  // finite series: a polynomial in T
      const Eigen::VectorXd x = collocate_linear(c, M, x0, T, 3);
      EXPECT_LT((x - exact).cwiseAbs().maxCoeff(), 1e-11 * exact.cwiseAbs().maxCoeff())
          << to_string(scheme) << " d=" << d;
    }
  }
}

TEST(Collocation, IntegratingOneOverAPeriodGivesThePeriod) {
  // Integral outputs (docs/ocp-formulation.md §1.4): I_kj = I_k + h Σ_i A(j, i) f_i, I_{k+1} = I_k
  // + h Σ_j b_j f_j.
  const double T = 7.3;
  for (auto scheme : kSchemes) {
    for (int d = 1; d <= Collocation::kMaxDegree; ++d) {
      const Collocation c(d, scheme);
      const int N = 13;
      const double h = T / N;
      double I = 0.0, I_end_of_last_point = 0.0;
      for (int k = 0; k < N; ++k) {
        I_end_of_last_point = I + h * c.integration().row(d - 1).sum();
        I += h * c.quadrature_weights().sum();
      }
      EXPECT_NEAR(I, T, 1e-12);
      if (scheme == CollocationScheme::kRadau) EXPECT_NEAR(I_end_of_last_point, T, 1e-12);
      // And ∫ sin² over one period of sin(2πt/T) is T/2 (exact up to quadrature error).
      double s = 0.0;
      for (int k = 0; k < N; ++k)
        for (int j = 0; j < d; ++j) {
          const double t = (k + c.collocation_points()[j]) * h;
          s += h * c.quadrature_weights()[j] * std::pow(std::sin(2 * M_PI * t / T), 2);
        }
      if (d >= 2) EXPECT_NEAR(s, T / 2, 1e-12);
    }
  }
}

TEST(Collocation, GaussLegendreRule) {
  Eigen::VectorXd x, w;
  gauss_legendre(5, x, w);
  EXPECT_NEAR(w.sum(), 2.0, 1e-14);
  for (int p = 0; p <= 9; ++p) {
    double s = 0.0;
    for (int q = 0; q < 5; ++q) s += w[q] * std::pow(x[q], p);
    EXPECT_NEAR(s, p % 2 ? 0.0 : 2.0 / (p + 1), 1e-14);
  }
}

}  // namespace
}  // namespace awefarm::ocp
