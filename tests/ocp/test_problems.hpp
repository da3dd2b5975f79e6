#pragma once
// Small ocp::Nlp problems with known solutions, shared by tests/ocp, tests/solver and
// bench/solver_bench: HS071 (IPOPT's textbook problem), an infeasible problem, and a periodic
// forced harmonic oscillator transcribed with the Radau tables of ocp/collocation.hpp.

#include <cmath>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "awefarm/ocp/collocation.hpp"
#include "awefarm/ocp/nlp.hpp"

namespace awefarm::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Hock–Schittkowski problem 71 (IPOPT's C++ tutorial):
///   min x0 x3 (x0 + x1 + x2) + x2
///   s.t. x0 x1 x2 x3 ≥ 25,  x0² + x1² + x2² + x3² = 40,  1 ≤ x ≤ 5,  x(0) = (1, 5, 5, 1).
/// Optimum f* = 17.0140173, x* = (1, 4.7429994, 3.8211503, 1.3794082).
class Hs071 : public ocp::Nlp {
 public:
  Hs071() {
    jac_ = {{0, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 2, 3, 0, 1, 2, 3}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j <= i; ++j) {
        hess_.rows.push_back(i);
        hess_.cols.push_back(j);
      }
  }
  /// Deliberate errors for the derivative checker's own test.
  double jacobian_error = 0.0;      ///< added to dg0/dx2
  bool drop_hessian_entry = false;  ///< leaves (3,0) out of the Hessian pattern

  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  void bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override {
    for (int i = 0; i < 4; ++i) w_lb[i] = 1.0, w_ub[i] = 5.0;
    g_lb[0] = 25.0, g_ub[0] = kInf;
    g_lb[1] = g_ub[1] = 40.0;
  }
  void initial_point(std::span<double> w) const override {
    w[0] = 1.0, w[1] = 5.0, w[2] = 5.0, w[3] = 1.0;
  }
  double objective(std::span<const double> x, bool) override {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
  void gradient(std::span<const double> x, bool, std::span<double> g) override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  void constraints(std::span<const double> x, bool, std::span<double> g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  const ocp::TripletPattern& jacobian_pattern() const override { return jac_; }
  void jacobian(std::span<const double> x, bool, std::span<double> v) override {
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3] + jacobian_error;
    v[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) v[4 + i] = 2 * x[i];
  }
  const ocp::TripletPattern& hessian_pattern() const override {
    if (!drop_hessian_entry) return hess_;
    dropped_ = hess_;
    dropped_.rows.erase(dropped_.rows.begin() + 6);  // entry (3, 0)
    dropped_.cols.erase(dropped_.cols.begin() + 6);
    return dropped_;
  }
  void hessian(std::span<const double> x, bool, double s, std::span<const double> l, bool,
               std::span<double> v) override {
    // Lower triangle in row order: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
    double h[10] = {s * 2 * x[3],
                    s * x[3] + l[0] * x[2] * x[3],
                    0.0,
                    s * x[3] + l[0] * x[1] * x[3],
                    l[0] * x[0] * x[3],
                    0.0,
                    s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2],
                    s * x[0] + l[0] * x[0] * x[2],
                    s * x[0] + l[0] * x[0] * x[1],
                    0.0};
    for (int i : {0, 2, 5, 9}) h[i] += 2 * l[1];
    int k = 0;
    for (int e = 0; e < 10; ++e)
      if (!(drop_hessian_entry && e == 6)) v[k++] = h[e];
  }
  std::string constraint_name(int i) const override {
    return i == 0 ? "product>=25" : "sum_of_squares=40";
  }

 private:
  ocp::TripletPattern jac_, hess_;
  mutable ocp::TripletPattern dropped_;
};

/// An infeasible problem: min x0² + x1² s.t. x0² + x1² ≤ 1 and x0 + x1 ≥ 3 (the disc reaches
/// x0 + x1 ≤ √2 only).
class InfeasibleNlp : public ocp::Nlp {
 public:
  InfeasibleNlp() {
    jac_ = {{0, 0, 1, 1}, {0, 1, 0, 1}};
    hess_ = {{0, 1}, {0, 1}};
  }
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 2; }
  void bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override {
    w_lb[0] = w_lb[1] = -kInf;
    w_ub[0] = w_ub[1] = kInf;
    g_lb[0] = -kInf, g_ub[0] = 1.0;
    g_lb[1] = 3.0, g_ub[1] = kInf;
  }
  void initial_point(std::span<double> w) const override { w[0] = 0.5, w[1] = -0.5; }
  double objective(std::span<const double> x, bool) override { return x[0] * x[0] + x[1] * x[1]; }
  void gradient(std::span<const double> x, bool, std::span<double> g) override {
    g[0] = 2 * x[0], g[1] = 2 * x[1];
  }
  void constraints(std::span<const double> x, bool, std::span<double> g) override {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] + x[1];
  }
  const ocp::TripletPattern& jacobian_pattern() const override { return jac_; }
  void jacobian(std::span<const double> x, bool, std::span<double> v) override {
    v[0] = 2 * x[0], v[1] = 2 * x[1], v[2] = 1.0, v[3] = 1.0;
  }
  const ocp::TripletPattern& hessian_pattern() const override { return hess_; }
  void hessian(std::span<const double>, bool, double s, std::span<const double> l, bool,
               std::span<double> v) override {
    v[0] = v[1] = 2 * s + 2 * l[0];
  }
  std::string constraint_name(int i) const override {
    return i == 0 ? "inside_unit_disc" : "x0+x1>=3";
  }

 private:
  ocp::TripletPattern jac_, hess_;
};

/// Periodic optimal control of a forced harmonic oscillator, transcribed by Radau collocation
/// (docs/ocp-formulation.md §1.4: states at the interval start and at the collocation points,
/// continuity and full-state periodicity; controls at the collocation points, u_param 'poly'):
///   ẋ0 = x1,  ẋ1 = −ω² x0 + u,  x(0) = x(T),
///   fixed T:  min ∫₀ᵀ ½(x0 − cos(2πt/T))² + ½ρu² dt,
///   free T:   min (1/T) ∫₀ᵀ (same) dt, T ∈ [T_lb, T_ub] (written in normalised time s = t/T).
///
/// Closed-form optimum (derivation). The problem is linear-quadratic and periodic, so it
/// decouples into Fourier modes e^{ikΩt}, Ω = 2π/T. For mode k the dynamics give
/// u_k = (ω² − k²Ω²) x0_k (a unique x0_k for every u_k when ω ≠ kΩ) and the cost is a positive
/// definite quadratic in x0_k: every mode without reference (k ≠ ±1) is zero at the optimum.
/// For k = 1 write x0 = X cos Ωt (the reference is even, and the odd part only adds cost) and
/// κ = ω² − Ω², so u = κ x0 and
///   J(X) = (T/4)[(X − 1)² + ρκ²X²]  →  X* = 1/(1 + ρκ²),  J* = (T/4) ρκ²/(1 + ρκ²),
/// with x1* = −ΩX* sin Ωt, u* = κX* cos Ωt. The time-averaged cost of the free-period problem
/// is J*/T = ¼ρκ²/(1 + ρκ²), minimal (= 0) at resonance κ = 0: T* = 2π/ω, x0* = cos ωt,
/// u* = 0.
class OscillatorOcp : public ocp::Nlp {
 public:
  struct Options {
    double omega = 1.0;  ///< natural frequency [rad/s]
    double rho = 0.5;    ///< control weight
    int n_intervals = 20;
    int degree = 4;
    ocp::CollocationScheme scheme = ocp::CollocationScheme::kRadau;
    double period = 4.0 * std::numbers::pi / 3.0;  ///< fixed T, or the initial guess if free
    bool free_period = false;
    double period_lb = 1.0, period_ub = 20.0;
  };

  explicit OscillatorOcp(const Options& o) : o_(o), c_(o.degree, o.scheme) {
    const int N = o.n_intervals, d = o.degree;
    nb_ = 2 * (d + 1) + d;
    n_ = N * nb_ + 2 + (o.free_period ? 1 : 0);
    m_ = 2 * d * N + 2 * N + 2;
    build_patterns();
  }

  const Options& options() const { return o_; }
  const ocp::Collocation& collocation() const { return c_; }

  // --- layout ---
  /// State component c at node r of interval k (r = 0: x_k; r ≥ 1: X_kr; k = N, r = 0: x_N).
  int x_index(int k, int r, int c) const {
    return k == o_.n_intervals ? o_.n_intervals * nb_ + c : k * nb_ + 2 * r + c;
  }
  int u_index(int k, int j) const { return k * nb_ + 2 * (o_.degree + 1) + (j - 1); }
  int t_index() const { return o_.n_intervals * nb_ + 2; }
  /// Phase 2π t / T of node r of interval k.
  double phase(int k, int r) const {
    return 2.0 * std::numbers::pi * (k + c_.nodes()[r]) / o_.n_intervals;
  }
  double period(std::span<const double> w) const {
    return o_.free_period ? w[t_index()] : o_.period;
  }

  // --- the closed-form optimum ---
  double kappa(double T) const {
    const double Om = 2.0 * std::numbers::pi / T;
    return o_.omega * o_.omega - Om * Om;
  }
  double optimal_amplitude(double T) const {
    const double k = kappa(T);
    return 1.0 / (1.0 + o_.rho * k * k);
  }
  /// J* of the fixed-period problem.
  double optimal_objective_fixed() const {
    const double k = kappa(o_.period), rk2 = o_.rho * k * k;
    return o_.period / 4.0 * rk2 / (1.0 + rk2);
  }

  // --- Nlp ---
  int num_variables() const override { return n_; }
  int num_constraints() const override { return m_; }
  void bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override {
    for (int i = 0; i < n_; ++i) w_lb[i] = -kInf, w_ub[i] = kInf;
    if (o_.free_period) w_lb[t_index()] = o_.period_lb, w_ub[t_index()] = o_.period_ub;
    for (int i = 0; i < m_; ++i) g_lb[i] = g_ub[i] = 0.0;
  }
  void initial_point(std::span<double> w) const override {
    const int N = o_.n_intervals, d = o_.degree;
    const double T = o_.period, Om = 2.0 * std::numbers::pi / T;
    for (int i = 0; i < n_; ++i) w[i] = 0.0;
    for (int k = 0; k <= N; ++k)
      for (int r = 0; r <= (k == N ? 0 : d); ++r) {
        w[x_index(k, r, 0)] = std::cos(phase(k, r));
        w[x_index(k, r, 1)] = -Om * std::sin(phase(k, r));
      }
    if (o_.free_period) w[t_index()] = T;
  }
  double objective(std::span<const double> w, bool) override {
    double J = 0.0;
    for (int k = 0; k < o_.n_intervals; ++k)
      for (int j = 1; j <= o_.degree; ++j) {
        const double e = w[x_index(k, j, 0)] - std::cos(phase(k, j)), u = w[u_index(k, j)];
        J += weight(j) * (0.5 * e * e + 0.5 * o_.rho * u * u);
      }
    return J;
  }
  void gradient(std::span<const double> w, bool, std::span<double> g) override {
    for (int i = 0; i < n_; ++i) g[i] = 0.0;
    for (int k = 0; k < o_.n_intervals; ++k)
      for (int j = 1; j <= o_.degree; ++j) {
        g[x_index(k, j, 0)] = weight(j) * (w[x_index(k, j, 0)] - std::cos(phase(k, j)));
        g[u_index(k, j)] = weight(j) * o_.rho * w[u_index(k, j)];
      }
  }
  void constraints(std::span<const double> w, bool, std::span<double> g) override {
    const int N = o_.n_intervals, d = o_.degree;
    const double a = period(w) / N, w2 = o_.omega * o_.omega;
    const auto& C = c_.differentiation();
    const auto& D = c_.continuity();
    for (int k = 0; k < N; ++k) {
      for (int j = 1; j <= d; ++j) {
        double s0 = 0.0, s1 = 0.0;
        for (int r = 0; r <= d; ++r) {
          s0 += C(r, j) * w[x_index(k, r, 0)];
          s1 += C(r, j) * w[x_index(k, r, 1)];
        }
        // Σ_r C(r,j) X_kr − h f(X_kj, U_kj) = 0, h = T/N (docs/ocp-formulation.md §1.4, multiplied
        // by h).
        g[row_collocation(k, j, 0)] = s0 - a * w[x_index(k, j, 1)];
        g[row_collocation(k, j, 1)] = s1 - a * (-w2 * w[x_index(k, j, 0)] + w[u_index(k, j)]);
      }
      for (int c = 0; c < 2; ++c) {
        double end = 0.0;
        for (int r = 0; r <= d; ++r) end += D[r] * w[x_index(k, r, c)];
        g[row_continuity(k, c)] = w[x_index(k + 1, 0, c)] - end;
      }
    }
    for (int c = 0; c < 2; ++c) g[row_periodicity(c)] = w[x_index(0, 0, c)] - w[x_index(N, 0, c)];
  }
  const ocp::TripletPattern& jacobian_pattern() const override { return jac_; }
  void jacobian(std::span<const double> w, bool, std::span<double> v) override {
    const int N = o_.n_intervals, d = o_.degree;
    const double a = period(w) / N, w2 = o_.omega * o_.omega;
    const auto& C = c_.differentiation();
    const auto& D = c_.continuity();
    std::size_t e = 0;
    for (int k = 0; k < N; ++k) {
      for (int j = 1; j <= d; ++j) {
        for (int r = 0; r <= d; ++r) v[e++] = C(r, j);
        v[e++] = -a;
        if (o_.free_period) v[e++] = -w[x_index(k, j, 1)] / N;
        for (int r = 0; r <= d; ++r) v[e++] = C(r, j);
        v[e++] = a * w2;
        v[e++] = -a;
        if (o_.free_period) v[e++] = -(-w2 * w[x_index(k, j, 0)] + w[u_index(k, j)]) / N;
      }
      for (int c = 0; c < 2; ++c) {
        v[e++] = 1.0;
        for (int r = 0; r <= d; ++r) v[e++] = -D[r];
      }
    }
    for (int c = 0; c < 2; ++c) v[e++] = 1.0, v[e++] = -1.0;
  }
  const ocp::TripletPattern& hessian_pattern() const override { return hess_; }
  void hessian(std::span<const double>, bool, double sigma, std::span<const double> l, bool,
               std::span<double> v) override {
    const int N = o_.n_intervals, d = o_.degree;
    const double w2 = o_.omega * o_.omega;
    std::size_t e = 0;
    for (int k = 0; k < N; ++k)
      for (int j = 1; j <= d; ++j) {
        v[e++] = sigma * weight(j);
        v[e++] = sigma * weight(j) * o_.rho;
        if (o_.free_period) {
          const double l0 = l[row_collocation(k, j, 0)], l1 = l[row_collocation(k, j, 1)];
          v[e++] = -l0 / N;      // (T, X_kj[1])
          v[e++] = l1 * w2 / N;  // (T, X_kj[0])
          v[e++] = -l1 / N;      // (T, U_kj)
        }
      }
  }

  std::string variable_name(int i) const override {
    const int N = o_.n_intervals, d = o_.degree;
    if (o_.free_period && i == t_index()) return "T";
    if (i >= N * nb_) return "x[" + std::to_string(N) + "]." + std::to_string(i - N * nb_);
    const int k = i / nb_, off = i % nb_;
    if (off < 2) return "x[" + std::to_string(k) + "]." + std::to_string(off);
    if (off < 2 * (d + 1))
      return "X[" + std::to_string(k) + "," + std::to_string(off / 2) + "]." +
             std::to_string(off % 2);
    return "U[" + std::to_string(k) + "," + std::to_string(off - 2 * (d + 1) + 1) + "]";
  }
  std::string constraint_name(int i) const override {
    const int N = o_.n_intervals, d = o_.degree;
    if (i < 2 * d * N)
      return "collocation[" + std::to_string(i / (2 * d)) + "," +
             std::to_string(i % (2 * d) / 2 + 1) + "]." + std::to_string(i % 2);
    i -= 2 * d * N;
    if (i < 2 * N) return "continuity[" + std::to_string(i / 2) + "]." + std::to_string(i % 2);
    return "periodicity." + std::to_string(i - 2 * N);
  }

 private:
  /// Quadrature weight of collocation point j: h b_j (fixed T: ∫dt) or b_j/N (free T: the time
  /// average ∫ds).
  double weight(int j) const {
    const double q = o_.free_period ? 1.0 / o_.n_intervals : o_.period / o_.n_intervals;
    return q * c_.quadrature_weights()[j - 1];
  }
  int row_collocation(int k, int j, int c) const { return k * 2 * o_.degree + 2 * (j - 1) + c; }
  int row_continuity(int k, int c) const { return 2 * o_.degree * o_.n_intervals + 2 * k + c; }
  int row_periodicity(int c) const {
    return 2 * o_.degree * o_.n_intervals + 2 * o_.n_intervals + c;
  }

  void add(ocp::TripletPattern& p, int r, int c) {
    p.rows.push_back(r);
    p.cols.push_back(c);
  }
  void build_patterns() {
    const int N = o_.n_intervals, d = o_.degree;
    const bool ft = o_.free_period;
    for (int k = 0; k < N; ++k) {
      for (int j = 1; j <= d; ++j) {
        const int r0 = row_collocation(k, j, 0), r1 = row_collocation(k, j, 1);
        for (int r = 0; r <= d; ++r) add(jac_, r0, x_index(k, r, 0));
        add(jac_, r0, x_index(k, j, 1));
        if (ft) add(jac_, r0, t_index());
        for (int r = 0; r <= d; ++r) add(jac_, r1, x_index(k, r, 1));
        add(jac_, r1, x_index(k, j, 0));
        add(jac_, r1, u_index(k, j));
        if (ft) add(jac_, r1, t_index());
      }
      for (int c = 0; c < 2; ++c) {
        add(jac_, row_continuity(k, c), x_index(k + 1, 0, c));
        for (int r = 0; r <= d; ++r) add(jac_, row_continuity(k, c), x_index(k, r, c));
      }
    }
    for (int c = 0; c < 2; ++c) {
      add(jac_, row_periodicity(c), x_index(0, 0, c));
      add(jac_, row_periodicity(c), x_index(N, 0, c));
    }
    for (int k = 0; k < N; ++k)
      for (int j = 1; j <= d; ++j) {
        add(hess_, x_index(k, j, 0), x_index(k, j, 0));
        add(hess_, u_index(k, j), u_index(k, j));
        if (ft) {
          add(hess_, t_index(), x_index(k, j, 1));
          add(hess_, t_index(), x_index(k, j, 0));
          add(hess_, t_index(), u_index(k, j));
        }
      }
  }

  Options o_;
  ocp::Collocation c_;
  int nb_ = 0, n_ = 0, m_ = 0;
  ocp::TripletPattern jac_, hess_;
};

}  // namespace awefarm::test
