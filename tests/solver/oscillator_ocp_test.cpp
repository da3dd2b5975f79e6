// A periodic OCP with a closed-form optimum, transcribed with the Radau tables and solved with
// IPOPT: the forced harmonic oscillator of tests/ocp/test_problems.hpp (derivation there).
//   fixed T:  min ∫₀ᵀ ½(x0 − cos Ωt)² + ½ρu² dt, Ω = 2π/T  →  J* = (T/4) ρκ²/(1 + ρκ²),
//             x0* = X* cos Ωt, X* = 1/(1 + ρκ²), u* = κ x0*, κ = ω² − Ω²;
//   free T:   min of the time average  →  T* = 2π/ω, x0* = cos ωt, u* = 0, J* = 0.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "awefarm/ocp/nlp_check.hpp"
#include "awefarm/solver/ipopt_solver.hpp"
#include "ocp/test_problems.hpp"

namespace awefarm::solver {
namespace {

using test::OscillatorOcp;

/// Max deviation of the solution from the closed form at all collocation points and nodes.
struct Deviation {
  double x0 = 0.0, x1 = 0.0, u = 0.0;
};
Deviation deviation_from_closed_form(const OscillatorOcp& p, const std::vector<double>& w,
                                     double T) {
  const auto& o = p.options();
  const double X = p.optimal_amplitude(T), kap = p.kappa(T), Om = 2 * std::numbers::pi / T;
  Deviation dev;
  for (int k = 0; k < o.n_intervals; ++k)
    for (int r = 0; r <= o.degree; ++r) {
      const double ph = p.phase(k, r);
      dev.x0 = std::max(dev.x0, std::fabs(w[p.x_index(k, r, 0)] - X * std::cos(ph)));
      dev.x1 = std::max(dev.x1, std::fabs(w[p.x_index(k, r, 1)] + Om * X * std::sin(ph)));
      if (r > 0) dev.u = std::max(dev.u, std::fabs(w[p.u_index(k, r)] - kap * X * std::cos(ph)));
    }
  return dev;
}

TEST(OscillatorOcp, ClosedFormNumbers) {
  // ω = 1, Ω = 1.5 (T = 4π/3), ρ = 0.5: κ = −1.25, ρκ² = 0.78125,
  // X* = 1/1.78125 = 0.561403508…, J* = (π/3)·0.78125/1.78125 = 0.459327…
  OscillatorOcp p(OscillatorOcp::Options{});
  EXPECT_NEAR(p.kappa(p.options().period), -1.25, 1e-14);
  EXPECT_NEAR(p.optimal_amplitude(p.options().period), 1.0 / 1.78125, 1e-14);
  EXPECT_NEAR(p.optimal_objective_fixed(), std::numbers::pi / 3 * 0.78125 / 1.78125, 1e-14);
}

TEST(OscillatorOcp, FixedPeriodReachesTheClosedFormOptimum) {
  for (int degree : {3, 4, 5}) {
    OscillatorOcp::Options o;
    o.degree = degree;
    o.n_intervals = 20;
    OscillatorOcp p(o);
    std::vector<double> w0(p.num_variables());
    p.initial_point(w0);
    ASSERT_TRUE(ocp::check_nlp_derivatives(p, w0).passed());
    const SolveResult r = solve(p, IpoptSettings{});
    ASSERT_TRUE(r.succeeded()) << r.brief_report();
    // Discretisation error of Radau IIA with d = 3..5 and h Ω ≈ 0.31: below 1e-6.
    EXPECT_NEAR(r.objective, p.optimal_objective_fixed(), 1e-6 * p.optimal_objective_fixed())
        << "d = " << degree;
    const Deviation dev = deviation_from_closed_form(p, r.w, o.period);
    // Measured (N = 20): d = 3: x 6.1e-6, u 3.6e-4; d = 4: x 8.2e-8, u 8.1e-6; d = 5: x 1.1e-9,
    // u 1.4e-7 (u, recovered through the differentiation matrix, converges an order slower).
    // Bounds: 3x the measured error.
    const double x_tol = degree == 3 ? 2e-5 : degree == 4 ? 3e-7 : 5e-9;
    const double u_tol = degree == 3 ? 1e-3 : degree == 4 ? 3e-5 : 5e-7;
    EXPECT_LT(dev.x0, x_tol) << degree;
    EXPECT_LT(dev.x1, x_tol) << degree;
    EXPECT_LT(dev.u, u_tol) << degree;
    // Linear-quadratic: IPOPT needs only a few Newton steps.
    EXPECT_LT(r.iterations, 10) << r.brief_report();
  }
}

TEST(OscillatorOcp, FixedPeriodConvergesWithTheGrid) {
  // Objective error vs the closed form shrinks as the grid is refined (d = 2, so that the
  // error is well above the solver tolerance on both grids).
  double err[2];
  for (int i = 0; i < 2; ++i) {
    OscillatorOcp::Options o;
    o.degree = 2;
    o.n_intervals = i == 0 ? 10 : 20;
    OscillatorOcp p(o);
    const SolveResult r = solve(p, IpoptSettings{});
    ASSERT_TRUE(r.succeeded()) << r.brief_report();
    err[i] = deviation_from_closed_form(p, r.w, o.period).x0;
  }
  EXPECT_GT(err[0], 1e-8);
  // Radau IIA with d = 2: order 3 at the nodes, stage order 2 → at least h² (factor 4).
  EXPECT_GT(err[0] / err[1], 4.0) << err[0] << " " << err[1];
}

TEST(OscillatorOcp, FreePeriodFindsTheResonance) {
  for (double omega : {1.0, 2.5}) {
    OscillatorOcp::Options o;
    o.omega = omega;
    o.free_period = true;
    o.period = 0.8 * 2 * std::numbers::pi / omega;  // initial guess, 20 % short
    o.period_lb = 0.5 * 2 * std::numbers::pi / omega;
    o.period_ub = 1.5 * 2 * std::numbers::pi / omega;
    OscillatorOcp p(o);
    std::vector<double> w0(p.num_variables());
    p.initial_point(w0);
    ASSERT_TRUE(ocp::check_nlp_derivatives(p, w0).passed());
    const SolveResult r = solve(p, IpoptSettings{});
    ASSERT_TRUE(r.succeeded()) << r.brief_report();
    const double T = r.w[p.t_index()];
    EXPECT_NEAR(T, 2 * std::numbers::pi / omega, 1e-6) << r.brief_report();
    EXPECT_LT(r.objective, 1e-10);
    const Deviation dev = deviation_from_closed_form(p, r.w, T);  // X* = 1, u* = 0
    EXPECT_LT(dev.x0, 1e-6);
    EXPECT_LT(dev.u, 1e-6);
  }
}

TEST(OscillatorOcp, WarmStartFromTheOptimumConvergesInVeryFewIterations) {
  OscillatorOcp::Options o;
  o.free_period = true;
  o.period = 5.0;
  OscillatorOcp p(o);
  const SolveResult cold = solve(p, IpoptSettings{});
  ASSERT_TRUE(cold.succeeded()) << cold.brief_report();
  IpoptSettings s;
  s.mu_init = 1e-9;
  const WarmStart warm = warm_start_from(cold);
  const SolveResult r = solve(p, s, &warm);
  ASSERT_TRUE(r.succeeded()) << r.brief_report();
  EXPECT_LE(r.iterations, 2) << "cold: " << cold.iterations;
  EXPECT_NEAR(r.w[p.t_index()], cold.w[p.t_index()], 1e-8);
}

TEST(OscillatorOcp, TimeSplitIsReported) {
  OscillatorOcp::Options o;
  o.n_intervals = 100;
  OscillatorOcp p(o);
  const SolveResult r = solve(p, IpoptSettings{});
  ASSERT_TRUE(r.succeeded()) << r.brief_report();
  EXPECT_GT(r.callback_times.n_jacobian, 0);
  EXPECT_GT(r.callback_times.n_hessian, 0);
  EXPECT_GT(r.solver_time(), 0.0);
  EXPECT_LT(r.callback_times.total(), r.wall_time);
}

}  // namespace
}  // namespace awefarm::solver
