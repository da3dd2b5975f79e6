#include "awefarm/ocp/collocation.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::ocp {

namespace {

/// Legendre polynomial P_n(x) and its derivative by the three-term recurrences
/// (k+1) P_{k+1} = (2k+1) x P_k − k P_{k−1},  P'_{k+1} = P'_{k−1} + (2k+1) P_k.
void legendre(int n, double x, double& p, double& dp) {
  double p_prev = 1.0, p_cur = x, dp_prev = 0.0, dp_cur = 1.0;
  if (n == 0) {
    p = 1.0;
    dp = 0.0;
    return;
  }
  for (int k = 1; k < n; ++k) {
    const double p_next = ((2 * k + 1) * x * p_cur - k * p_prev) / (k + 1);
    const double dp_next = dp_prev + (2 * k + 1) * p_cur;
    p_prev = p_cur;
    p_cur = p_next;
    dp_prev = dp_cur;
    dp_cur = dp_next;
  }
  p = p_cur;
  dp = dp_cur;
}

/// The Legendre Jacobi matrix of size n: zero diagonal, off-diagonal β_k = k / sqrt(4k² − 1).
Eigen::MatrixXd legendre_jacobi_matrix(int n) {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) {
    const double beta = k / std::sqrt(4.0 * k * k - 1.0);
    J(k - 1, k) = J(k, k - 1) = beta;
  }
  return J;
}

/// Lagrange basis polynomial r through `nodes` at t (product formula).
double lagrange(const Eigen::VectorXd& nodes, int r, double t) {
  double v = 1.0;
  for (int m = 0; m < nodes.size(); ++m)
    if (m != r) v *= (t - nodes[m]) / (nodes[r] - nodes[m]);
  return v;
}

/// Derivative of the Lagrange basis polynomial r through `nodes` at t (sum of products, valid at
/// the nodes too).
double lagrange_derivative(const Eigen::VectorXd& nodes, int r, double t) {
  double sum = 0.0;
  for (int m = 0; m < nodes.size(); ++m) {
    if (m == r) continue;
    double prod = 1.0 / (nodes[r] - nodes[m]);
    for (int l = 0; l < nodes.size(); ++l)
      if (l != r && l != m) prod *= (t - nodes[l]) / (nodes[r] - nodes[l]);
    sum += prod;
  }
  return sum;
}

/// ∫_0^{upper} of the Lagrange basis polynomial r through `nodes` (degree nodes.size()−1), by a
/// Gauss–Legendre rule with enough points to be exact.
double lagrange_integral(const Eigen::VectorXd& nodes, int r, double upper) {
  Eigen::VectorXd x, w;
  gauss_legendre(static_cast<int>(nodes.size()) / 2 + 1, x, w);
  double s = 0.0;
  for (int q = 0; q < x.size(); ++q) s += w[q] * lagrange(nodes, r, 0.5 * upper * (x[q] + 1.0));
  return 0.5 * upper * s;
}

/// Collocation points τ_1..τ_d in (0, 1] of the scheme.
Eigen::VectorXd collocation_roots(int d, CollocationScheme scheme) {
  Eigen::MatrixXd J = legendre_jacobi_matrix(d);
  if (scheme == CollocationScheme::kRadau) {
    // Golub (1973), Gauss–Radau with the fixed node x0 = +1: with J_{d−1} the leading block and
    // β_{d−1} the last off-diagonal, solve (J_{d−1} − x0 I) δ = β_{d−1}² e_{d−1} and set the
    // last diagonal entry to x0 + δ_{d−1}; the eigenvalues are then the Radau nodes.
    const double x0 = 1.0;
    double a_last = x0;
    if (d > 1) {
      const double beta = J(d - 2, d - 1);
      Eigen::MatrixXd Jm = J.topLeftCorner(d - 1, d - 1);
      Jm.diagonal().array() -= x0;
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(d - 1);
      rhs[d - 2] = beta * beta;
      const Eigen::VectorXd delta = Jm.partialPivLu().solve(rhs);
      a_last = x0 + delta[d - 2];
    }
    J(d - 1, d - 1) = a_last;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J, Eigen::EigenvaluesOnly);
  AWEFARM_DEMAND(eig.info() == Eigen::Success);
  Eigen::VectorXd x = eig.eigenvalues();  // increasing
  // Newton polish on the defining polynomial: P_d (Legendre), P_d − P_{d−1} (Radau).
  const int n_free = scheme == CollocationScheme::kRadau ? d - 1 : d;
  for (int i = 0; i < n_free; ++i) {
    for (int it = 0; it < 3; ++it) {
      double p, dp, q = 0.0, dq = 0.0;
      legendre(d, x[i], p, dp);
      if (scheme == CollocationScheme::kRadau) legendre(d - 1, x[i], q, dq);
      x[i] -= (p - q) / (dp - dq);
    }
  }
  if (scheme == CollocationScheme::kRadau) x[d - 1] = 1.0;
  return 0.5 * (x.array() + 1.0);
}

}  // namespace

void gauss_legendre(int n, Eigen::VectorXd& x, Eigen::VectorXd& w) {
  AWEFARM_DEMAND(n >= 1);
  // Golub–Welsch: nodes are the eigenvalues of the Jacobi matrix, weights 2 v_0².
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(legendre_jacobi_matrix(n));
  AWEFARM_DEMAND(eig.info() == Eigen::Success);
  x = eig.eigenvalues();
  w = 2.0 * eig.eigenvectors().row(0).transpose().array().square();
}

namespace {
constexpr EnumNames<CollocationScheme, 2> kSchemes{
    {{CollocationScheme::kRadau, "radau"}, {CollocationScheme::kLegendre, "legendre"}}};
}  // namespace

std::string to_string(CollocationScheme scheme) { return std::string(enum_name(kSchemes, scheme)); }

CollocationScheme collocation_scheme_from_string(std::string_view name) {
  return enum_from_name(kSchemes, name, "collocation.scheme");
}

Collocation::Collocation(int degree, CollocationScheme scheme) : degree_(degree), scheme_(scheme) {
  if (degree < 1 || degree > kMaxDegree)
    throw InputError("collocation.degree", std::to_string(degree),
                     "must be in 1.." + std::to_string(kMaxDegree));
  const int d = degree;
  tau_.resize(d + 1);
  tau_[0] = 0.0;
  tau_.tail(d) = collocation_roots(d, scheme);

  // Barycentric weights w_r = 1 / Π_{m≠r} (τ_r − τ_m).
  bary_.resize(d + 1);
  for (int r = 0; r <= d; ++r) {
    double prod = 1.0;
    for (int m = 0; m <= d; ++m)
      if (m != r) prod *= tau_[r] - tau_[m];
    bary_[r] = 1.0 / prod;
  }
  // Differentiation matrix (barycentric form): ℓ_r'(τ_j) = (w_r / w_j) / (τ_j − τ_r) for r ≠ j,
  // ℓ_j'(τ_j) = Σ_{m≠j} 1 / (τ_j − τ_m).
  C_.resize(d + 1, d + 1);
  for (int j = 0; j <= d; ++j) {
    double diag = 0.0;
    for (int r = 0; r <= d; ++r) {
      if (r == j) continue;
      C_(r, j) = (bary_[r] / bary_[j]) / (tau_[j] - tau_[r]);
      diag += 1.0 / (tau_[j] - tau_[r]);
    }
    C_(j, j) = diag;
  }
  D_.resize(d + 1);
  B_.resize(d + 1);
  for (int r = 0; r <= d; ++r) {
    D_[r] = lagrange(tau_, r, 1.0);
    B_[r] = lagrange_integral(tau_, r, 1.0);
  }
  const Eigen::VectorXd pts = tau_.tail(d);
  b_.resize(d);
  A_.resize(d, d);
  for (int i = 0; i < d; ++i) {
    b_[i] = lagrange_integral(pts, i, 1.0);
    for (int j = 0; j < d; ++j) A_(j, i) = lagrange_integral(pts, i, pts[j]);
  }
}

double Collocation::basis(int r, double tau) const {
  AWEFARM_DEMAND(r >= 0 && r <= degree_);
  return lagrange(tau_, r, tau);
}

double Collocation::basis_derivative(int r, double tau) const {
  AWEFARM_DEMAND(r >= 0 && r <= degree_);
  return lagrange_derivative(tau_, r, tau);
}

Eigen::VectorXd Collocation::basis_values(double tau) const {
  Eigen::VectorXd v(degree_ + 1);
  for (int r = 0; r <= degree_; ++r) v[r] = lagrange(tau_, r, tau);
  return v;
}

}  // namespace awefarm::ocp
