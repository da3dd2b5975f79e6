// Mesh continuation (issue 4/5): PeriodicOcp::resample_from carries a solution of one grid to
// another. Exact for trajectories the collocation polynomials represent exactly, the identity on
// the same grid, and refused between different models.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "awefarm/ocp/periodic_ocp.hpp"

namespace awefarm::ocp {
namespace {

/// Phase-normalised time s ∈ [0, 1] of point (k, τ) and its phase.
std::pair<int, double> phase_time(const PeriodicOcp& o, int k, double tau) {
  const int N = o.options().n_intervals, nro = o.n_reel_out();
  return k < nro ? std::pair{0, (k + tau) / nro} : std::pair{1, (k - nro + tau) / (N - nro)};
}

/// A periodic test trajectory, linear in s in each phase (up on reel-out, down on reel-in), so
/// that it is continuous at both phase switches: f(0, 1) = f(1, 0), f(1, 1) = f(0, 0).
double f(int i, int phase, double s) {
  const double c = 1.0 + 0.1 * i, d = 0.3 + 0.01 * i;
  return phase == 0 ? c + d * s : c + d * (1 - s);
}

class Resample : public ::testing::Test {
 protected:
  model::SystemModel m{model::Architecture::single(), model::SystemParams{}};
  model::ModelFunctions fns = model::ModelFunctions::record(m);
  PeriodicOcp make(int n) {
    OcpOptions o;
    o.n_intervals = n;
    o.degree = 4;
    return PeriodicOcp(m, fns, o);
  }
  /// w (scaled) with every state and algebraic component following f; controls f at the midpoint.
  std::vector<double> fill(const PeriodicOcp& o, int nx, int nz, int nu) {
    std::vector<double> w(o.num_variables(), 0.5);
    const auto& sc = o.scales();
    for (int k = 0; k < o.options().n_intervals; ++k) {
      const auto [pm, sm] = phase_time(o, k, 0.5);
      for (int i = 0; i < nu; ++i) w[o.idx_u(k, i)] = f(i, pm, sm) / sc[o.idx_u(k, i)];
      for (int j = 1; j <= o.options().degree; ++j) {
        const auto [p, s] = phase_time(o, k, o.collocation().nodes()(j));
        for (int i = 0; i < nx; ++i) w[o.idx_x(k, j, i)] = f(i, p, s) / sc[o.idx_x(k, j, i)];
        for (int i = 0; i < nz; ++i) w[o.idx_z(k, j, i)] = f(100 + i, p, s) / sc[o.idx_z(k, j, i)];
      }
    }
    return w;
  }
};

TEST_F(Resample, LinearTrajectoryIsCarriedExactlyToAFinerGrid) {
  const int nx = m.layout().x.size(), nz = m.layout().z.size(), nu = m.layout().u.size();
  const auto coarse = make(6), fine = make(14);
  auto wc = fill(coarse, nx, nz, nu);
  for (int i = 0; i < coarse.idx_u(0, 0); ++i) wc[i] = 0.3 + 0.01 * i;  // θ, T, integrals
  const auto wf = fine.resample_from(coarse, wc);
  const auto& sc = fine.scales();
  double worst_x = 0, worst_z = 0;
  for (int k = 0; k < 14; ++k)
    for (int j = 1; j <= 4; ++j) {
      const auto [p, s] = phase_time(fine, k, fine.collocation().nodes()(j));
      for (int i = 0; i < nx; ++i)
        worst_x = std::max(
            worst_x, std::abs(wf[fine.idx_x(k, j, i)] * sc[fine.idx_x(k, j, i)] - f(i, p, s)));
      for (int i = 0; i < nz; ++i)
        worst_z = std::max(worst_z, std::abs(wf[fine.idx_z(k, j, i)] * sc[fine.idx_z(k, j, i)] -
                                             f(100 + i, p, s)));
    }
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_z, 1e-12);
  // Controls: the coarse interval that holds the fine interval's midpoint.
  for (int k = 0; k < 14; ++k) {
    const auto [p, s] = phase_time(fine, k, 0.5);
    const int n_c = p == 0 ? coarse.n_reel_out() : 6 - coarse.n_reel_out();
    const int kc = (p == 0 ? 0 : coarse.n_reel_out()) + static_cast<int>(s * n_c);
    const auto [pc, sc_mid] = phase_time(coarse, kc, 0.5);
    EXPECT_NEAR(wf[fine.idx_u(k, 0)] * sc[fine.idx_u(k, 0)], f(0, pc, sc_mid), 1e-12) << k;
  }
  // θ, phase durations and integrals in SI units.
  for (int i = 0; i < coarse.idx_u(0, 0); ++i)
    EXPECT_NEAR(wf[i] * sc[i], wc[i] * coarse.scales()[i], 1e-12) << i;
}

TEST_F(Resample, SameGridIsTheIdentity) {
  const auto o = make(8);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> w(o.num_variables());
  for (auto& v : w) v = U(rng);
  const auto r = o.resample_from(o, w);
  double worst = 0;
  for (std::size_t i = 0; i < w.size(); ++i) worst = std::max(worst, std::abs(r[i] - w[i]));
  EXPECT_LT(worst, 1e-13);
}

// Multipliers: a quadrature-weighted density λ_kj = h_k b_j g(t_kj) with g linear in the
// phase-normalised time (what collocation multipliers approximate: the costate times the
// quadrature weight) is carried exactly on the DAE rows, and to within the nearest source point
// on the path rows and the bounds; global rows and bounds are copied.
TEST_F(Resample, MultiplierDensitiesAreCarriedToAFinerGrid) {
  const auto coarse = make(6), fine = make(14);
  const int nres = m.num_residuals(), ng = static_cast<int>(m.path_constraints().size());
  const int d = 4, pp = nres + ng;
  const auto& b = coarse.collocation().quadrature_weights();
  const auto g = [](int r, int phase, double s) { return (1.0 + 0.01 * r) * f(0, phase, s); };
  const auto h = [](const PeriodicOcp& o, int k) {
    const int N = o.options().n_intervals, nro = o.n_reel_out();
    return 1.0 / (k < nro ? nro : N - nro);
  };
  std::vector<double> lam(coarse.num_constraints(), 0.0), zl(coarse.num_variables(), 0.0),
      zu(coarse.num_variables(), 0.0);
  for (int k = 0; k < 6; ++k)
    for (int j = 1; j <= d; ++j) {
      const auto [p, s] = phase_time(coarse, k, coarse.collocation().nodes()(j));
      for (int r = 0; r < pp; ++r)
        lam[(k * d + j - 1) * pp + r] = h(coarse, k) * b(j - 1) * g(r, p, s);
      zl[coarse.idx_x(k, j, 0)] = h(coarse, k) * b(j - 1) * 2.0;  // constant density
    }
  const int n_glob_rows = coarse.num_constraints() - 6 * d * pp;
  for (int r = 0; r < n_glob_rows; ++r) lam[6 * d * pp + r] = 3.0 + r;
  zu[0] = 7.0;  // a θ bound
  const auto du = fine.resample_duals_from(coarse, lam, zl, zu);
  ASSERT_EQ(du.lambda.size(), static_cast<std::size_t>(fine.num_constraints()));
  double worst_dae = 0, worst_path = 0, worst_zl = 0;
  for (int k = 0; k < 14; ++k)
    for (int j = 1; j <= d; ++j) {
      const auto [p, s] = phase_time(fine, k, fine.collocation().nodes()(j));
      const double w = h(fine, k) * b(j - 1);
      for (int r = 0; r < nres; ++r)
        worst_dae =
            std::max(worst_dae, std::abs(du.lambda[(k * d + j - 1) * pp + r] / w - g(r, p, s)));
      for (int r = nres; r < pp; ++r)
        worst_path =
            std::max(worst_path, std::abs(du.lambda[(k * d + j - 1) * pp + r] / w - g(r, p, s)));
      worst_zl = std::max(worst_zl, std::abs(du.z_l[fine.idx_x(k, j, 0)] / w - 2.0));
    }
  EXPECT_LT(worst_dae, 1e-12);
  // Nearest point: |dg/ds| ≤ 0.3 (1 + 0.01 pp); the nearest of the Radau points τ = 0.088,
  // 0.409, 0.788, 1 is at most 0.19 of a coarse interval away.
  const int n_min = std::min(coarse.n_reel_out(), 6 - coarse.n_reel_out());
  EXPECT_GT(worst_path, 0.0);
  EXPECT_LT(worst_path, 0.3 * (1 + 0.01 * pp) * 0.19 / n_min);
  EXPECT_LT(worst_zl, 1e-12);
  for (int r = 0; r < n_glob_rows; ++r) EXPECT_DOUBLE_EQ(du.lambda[14 * d * pp + r], 3.0 + r);
  EXPECT_NEAR(du.z_u[0], 7.0 * fine.scales()[0] / coarse.scales()[0], 1e-12);
  // The same grid: the identity.
  const auto same = coarse.resample_duals_from(coarse, lam, zl, zu);
  for (std::size_t i = 0; i < lam.size(); ++i) EXPECT_NEAR(same.lambda[i], lam[i], 1e-13) << i;
  for (std::size_t i = 0; i < zl.size(); ++i) EXPECT_NEAR(same.z_l[i], zl[i], 1e-13) << i;
}

TEST_F(Resample, DifferentModelsAreRefused) {
  model::SystemModel dual(model::Architecture::dual(), model::SystemParams{});
  const auto dfns = model::ModelFunctions::record(dual);
  OcpOptions o;
  o.n_intervals = 6;
  PeriodicOcp d(dual, dfns, o);
  const auto s = make(6);
  EXPECT_THROW((void)s.resample_from(d, std::vector<double>(d.num_variables(), 0.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace awefarm::ocp
