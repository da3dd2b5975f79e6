#pragma once
/// @file collocation.hpp
/// Collocation tables of one interval in normalised time τ ∈ [0, 1] (docs/ocp-formulation.md §1.4;
/// awebox awebox/ocp/collocation.py, CasADi collocation_points): nodes τ_0 = 0 < τ_1 < … < τ_d, the
/// Lagrange basis ℓ_0..ℓ_d through them, its derivative matrix, continuity coefficients,
/// quadrature weights and the integration (Butcher) matrix.
///
/// On an interval [t_k, t_k + h] with node values X_0 = x_k, X_1..X_d the state polynomial is
///     x(t_k + τ h) = Σ_r ℓ_r(τ) X_r,
/// its derivative at collocation point j is ẋ_j = (1/h) Σ_r C(r, j) X_r, the end value is
/// x_{k+1} = Σ_r D(r) X_r, and ∫ over the interval of a function sampled at τ_1..τ_d is
/// h Σ_j b(j-1) f_j.
///
/// All numbers are computed, not tabulated: Gauss nodes as eigenvalues of the Legendre Jacobi
/// matrix (Golub–Welsch), Radau nodes from Golub's Gauss–Radau modification of it, both polished
/// by Newton on the defining polynomial; C from the barycentric formula; integrals by a Gauss
/// rule that is exact for the basis polynomials.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace awefarm::ocp {

/// Collocation point family.
enum class CollocationScheme {
  kRadau,  ///< Radau IIA: τ_1..τ_d are the roots of P_d(2τ−1) − P_{d−1}(2τ−1), τ_d = 1
  kLegendre,  ///< Gauss–Legendre: τ_1..τ_d are the roots of P_d(2τ−1), all interior
};

/// "radau" / "legendre".
std::string to_string(CollocationScheme scheme);
/// Inverse of to_string(); throws InputError("collocation.scheme", name, …) otherwise.
CollocationScheme collocation_scheme_from_string(std::string_view name);

/// Immutable collocation tables of degree d (1 ≤ d ≤ 9) for one scheme. Cheap to copy.
class Collocation {
 public:
  static constexpr int kMaxDegree = 9;

  /// @param degree polynomial degree d = number of collocation points, 1..kMaxDegree.
  /// @throws InputError("collocation.degree", d, "must be in 1..9") otherwise.
  explicit Collocation(int degree, CollocationScheme scheme = CollocationScheme::kRadau);

  int degree() const { return degree_; }
  CollocationScheme scheme() const { return scheme_; }

  /// τ_0 = 0, τ_1..τ_d (size d+1, increasing).
  const Eigen::VectorXd& nodes() const { return tau_; }
  /// The collocation points τ_1..τ_d (size d).
  Eigen::VectorXd collocation_points() const { return tau_.tail(degree_); }

  /// C(r, j) = ℓ_r'(τ_j), r, j = 0..d ((d+1)×(d+1)); columns j = 1..d enter the collocation
  /// equations Σ_r C(r, j) X_r = h f(X_j) (docs/ocp-formulation.md §1.4 rows C0..C4 for d = 4).
  const Eigen::MatrixXd& differentiation() const { return C_; }
  /// D(r) = ℓ_r(1) (size d+1): x_{k+1} = Σ_r D(r) X_r. Radau: D = e_d.
  const Eigen::VectorXd& continuity() const { return D_; }
  /// B(r) = ∫₀¹ ℓ_r(τ) dτ over the full basis ℓ_0..ℓ_d (size d+1). For Radau with d ≥ 2 and for
  /// Legendre B(0) = 0 and B(1..d) = quadrature_weights().
  const Eigen::VectorXd& basis_integrals() const { return B_; }
  /// b(j−1) = ∫₀¹ ℓ̃_j(τ) dτ, j = 1..d, ℓ̃ the Lagrange basis on τ_1..τ_d only (size d): the
  /// Radau (exact to degree 2d−2) or Gauss (2d−1) quadrature; sums to 1 (docs/ocp-formulation.md
  /// §1.4, b).
  const Eigen::VectorXd& quadrature_weights() const { return b_; }
  /// A(j−1, i−1) = ∫₀^{τ_j} ℓ̃_i(τ) dτ, i, j = 1..d (d×d, the Butcher matrix): the integral of f
  /// from the interval start to τ_j is h Σ_i A(j−1, i−1) f_i (docs/ocp-formulation.md §1.4,
  /// integral outputs). Equals the inverse of the transpose of C restricted to rows and
  /// columns 1..d; for Radau the last row is b.
  const Eigen::MatrixXd& integration() const { return A_; }

  /// ℓ_r(τ), r = 0..d, for any τ (extrapolation allowed).
  double basis(int r, double tau) const;
  /// ℓ_r'(τ), r = 0..d.
  double basis_derivative(int r, double tau) const;
  /// (ℓ_0(τ), …, ℓ_d(τ)): the interpolation weights of the state polynomial at τ.
  Eigen::VectorXd basis_values(double tau) const;

 private:
  int degree_;
  CollocationScheme scheme_;
  Eigen::VectorXd tau_, D_, B_, b_, bary_;
  Eigen::MatrixXd C_, A_;
};

/// Nodes of the Gauss–Legendre rule with n points on [−1, 1] (increasing) and its weights;
/// used to integrate polynomials of degree ≤ 2n−1 exactly. n ≥ 1.
void gauss_legendre(int n, Eigen::VectorXd& x, Eigen::VectorXd& w);

}  // namespace awefarm::ocp
