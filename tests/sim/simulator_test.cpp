// IDAS simulator against independent references (issue 3): the compound spherical pendulum's
// period, energy and invariant conservation of a force-free M-AWES, the RK4 reference of
// tests/model/dynamics_test.cpp on full model points, and exact reel-out kinematics under
// piecewise-constant controls.
#include "awefarm/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/sim/initial_state.hpp"
#include "model/test_points.hpp"

namespace awefarm::sim {
namespace {

using model::Architecture;
using model::ModelFunctions;
using model::SystemModel;
using model::SystemParams;
using model::TetherEnergy;

using model::testing::no_forces;

/// Classical RK4 with ẋ from the index-1 DAE at every stage (as in tests/model/dynamics_test).
void rk4_step(const SystemModel& m, const ModelFunctions& f, std::vector<double>& pt, double dt,
              ad::Workspace& ws) {
  const int nx = m.layout().x.size(), ox = m.layout().off_x(), od = m.layout().off_xdot();
  std::vector<double> x0(pt.begin() + ox, pt.begin() + ox + nx), k[4];
  const double c[4] = {0, 0.5, 0.5, 1};
  for (int s = 0; s < 4; ++s) {
    for (int i = 0; i < nx; ++i) pt[ox + i] = x0[i] + (s ? c[s] * dt * k[s - 1][i] : 0.0);
    model::solve_derivatives(m, f.residual, pt, ws, 1e-7);
    k[s].assign(pt.begin() + od, pt.begin() + od + nx);
  }
  for (int i = 0; i < nx; ++i)
    pt[ox + i] = x0[i] + dt / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
  model::solve_derivatives(m, f.residual, pt, ws, 1e-7);
}

class IdasPendulum : public ::testing::TestWithParam<TetherEnergy> {};

TEST_P(IdasPendulum, SmallAnglePeriodMatchesTheCompoundPendulum) {
  // S-AWES hanging from the ground station in still air, fixed tether length: a spherical
  // pendulum. Rod m_t (linear velocity profile) + kite m_K:
  // ω² = g (m_K + m_t/2)/(L (m_K + m_t/3)) with tether gravity (HEAD, docs/model-formulation.md
  // §5.1) and ω² = g m_K/(L (m_K + m_t/3)) in the 2022 code, which drops the segment's potential
  // (§5.8.3).
  const TetherEnergy energy = GetParam();
  SystemModel m(Architecture::single(), no_forces(energy));
  const auto f = ModelFunctions::record(m);
  model::testing::PointBuilder b(m);
  const auto& o = m.offsets();
  const double L = 50, th0 = 0.05, d = 0.01;
  b.set3(b.x(), o.q[1], Eigen::Vector3d(L * std::sin(th0), 0, -L * std::cos(th0)));
  b.set_R(1, Eigen::Matrix3d::Identity());
  b.x()[o.l_t] = L;
  b.th()[o.diam_t] = d;
  b.z()[0] = 1;
  const double mk = m.params().aircraft.m_k;
  const double mt = m.params().tether.rho * std::numbers::pi / 4 * d * d * L;
  const double g = m.params().atmosphere.g;
  const double w2 = energy == TetherEnergy::head ? g * (mk + mt / 2) / (L * (mk + mt / 3))
                                                 : g * mk / (L * (mk + mt / 3));
  const double period = 2 * std::numbers::pi / std::sqrt(w2);
  SimulationOptions opt;
  opt.t_end = 2.3 * period;
  opt.output_step = 0.005;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  const auto tr = simulate(m, f, b.v, {}, opt);  // (ẋ, z) from IDACalcIC
  // Upward zero crossings of x, linearly interpolated (x is nearly linear at a crossing).
  std::vector<double> crossings;
  for (int i = 1; i < tr.size(); ++i) {
    const double a = tr.x(i - 1, o.q[1]), c = tr.x(i, o.q[1]);
    if ((a > 0) != (c > 0))
      crossings.push_back(tr.times[i] - (tr.times[i] - tr.times[i - 1]) * c / (c - a));
  }
  ASSERT_GE(crossings.size(), 5u);
  const double measured = crossings[4] - crossings[0];  // two full periods
  // Finite amplitude θ0 lengthens the period by the factor 1 + θ0²/16 (= 1 + 1.56e-4; the next
  // term, 11θ0⁴/3072, is 2e-8); measured: 1.56e-4 for both profiles.
  std::printf("[measured] %s: period %.6f s, formula %.6f s, ratio - 1 = %.3g; %s\n",
              std::string(to_string(energy)).c_str(), measured / 2, period,
              measured / (2 * period) - 1, tr.stats.brief_report().c_str());
  EXPECT_NEAR(measured / (2 * period * (1 + th0 * th0 / 16)), 1.0, 1e-5)
      << "measured " << measured / 2 << " s, formula " << period << " s";
  // The tether mass matters: the bare point-mass period is further away than the tolerance.
  EXPECT_GT(std::abs(2 * std::numbers::pi * std::sqrt(L / g) / period - 1), 5e-3);
  // The tether stays taut (λ > 0) and its length is kept.
  for (int i = 0; i < tr.size(); ++i) {
    EXPECT_GT(tr.z(i, 0), 0.0);
    EXPECT_LT(std::abs(tr.invariants(i, 0)) / (L * L), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, IdasPendulum,
                         ::testing::Values(TetherEnergy::head, TetherEnergy::p22),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(IdasDualKite, ConservesEnergyAndConstraintsOver20Seconds) {
  // M-AWES with aerodynamics, drag and gravity off and a fixed tether length is conservative
  // (docs/model-formulation.md §5.1: no non-conservative force, no reeling work): E = T + V is
  // constant and the invariants stay 0 (docs/model-formulation.md §5.6) up to the integration
  // error.
  for (auto energy : {TetherEnergy::head, TetherEnergy::p22}) {
    auto params = no_forces(energy);
    params.gravity = false;
    SystemModel m(Architecture::dual(), params);
    const auto f = ModelFunctions::record(m);
    InitialState s;
    s.tether_length = 300;
    s.elevation = 0.6;
    s.azimuth = 0.2;
    s.ground_speed = 2.0;
    s.heading = 0.7;
    s.secondary_length = 20;
    s.cone_angle = 1.3;
    s.loop_rate = 1.3;  // kites at ~25 m/s
    const auto pt = initial_point(m, f, s);
    struct Drift {
      double de = 0, c = 0, dc = 0, r = 0;
    } drift[2];
    Trajectory tr;
    for (int run = 0; run < 2; ++run) {
      SimulationOptions opt;
      opt.t_end = 20;
      opt.output_step = 0.05;
      opt.rtol = opt.atol = run == 0 ? 1e-8 : 1e-11;
      tr = simulate(m, f, pt, {}, opt);
      const double e0 = tr.energy[0];
      EXPECT_GT(e0, 1e4) << "kites circling at ~25 m/s";
      auto& d = drift[run];
      for (int i = 0; i < tr.size(); ++i) {
        d.de = std::max(d.de, std::abs(tr.energy[i] - e0) / e0);
        for (int j = 0; j < 3; ++j) {
          const double len = j == 0 ? s.tether_length : s.secondary_length;
          d.c = std::max(d.c, std::abs(tr.invariants(i, 2 * j)) / (len * len));
          d.dc = std::max(d.dc, std::abs(tr.invariants(i, 2 * j + 1)) / len);
        }
        for (int k = 6; k < m.num_invariants(); ++k)
          d.r = std::max(d.r, std::abs(tr.invariants(i, k)));
      }
      std::printf(
          "[measured] %s rtol %g: dE/E %.3g, |c|/l^2 %.3g, |dc|/l %.3g m/s, |RtR-I| %.3g; "
          "%s\n",
          std::string(to_string(energy)).c_str(), opt.rtol, d.de, d.c, d.dc, d.r,
          tr.stats.brief_report().c_str());
    }
    // Measured at rtol = atol = 1e-11 (docs/simulation.md): ΔE/E ≈ 4e-9, |c|/ℓ² ≈ 4e-10,
    // |ċ|/ℓ ≈ 2e-8 m/s, |RᵀR − I| ≈ 1e-9; the bounds leave a factor of ~10.
    EXPECT_LT(drift[1].de, 4e-8) << to_string(energy);
    EXPECT_LT(drift[1].c, 4e-9) << to_string(energy);
    EXPECT_LT(drift[1].dc, 2e-7) << to_string(energy);
    EXPECT_LT(drift[1].r, 1.5e-8) << to_string(energy);
    // The drift is integration error: it falls with the tolerance (measured ~1000x from 1e-8 to
    // 1e-11); a modelling error (a non-conservative term) would not.
    EXPECT_GT(drift[0].de / drift[1].de, 100.0) << to_string(energy);
    EXPECT_GT(drift[0].c / drift[1].c, 100.0) << to_string(energy);
    // The kites really loop: the first kite's velocity turns around within 20 s.
    const int dq2 = m.offsets().dq[2];
    double min_dot = 1;
    const Eigen::Vector3d v0 = tr.x.row(0).segment<3>(dq2).transpose();
    for (int i = 0; i < tr.size(); ++i)
      min_dot = std::min(min_dot, v0.normalized().dot(tr.x.row(i).segment<3>(dq2).normalized()));
    EXPECT_LT(min_dot, -0.9);
  }
}

struct Rk4Case {
  const char* name;
  Architecture arch;
  std::uint64_t seed;
};

TEST(IdasVersusRk4, FullModelAgreesOverAShortHorizon) {
  // Aerodynamics, tether drag, gravity, fictitious forces (γ random) and reeling all on: IDAS at
  // tight tolerances and RK4 at dt = 1 ms (error ~1e-10 relative) solve the same ODE.
  for (const auto& c :
       {Rk4Case{"S-AWES", Architecture::single(), 3}, Rk4Case{"M-AWES", Architecture::dual(), 7}}) {
    SystemModel m(c.arch, SystemParams{});
    const auto f = ModelFunctions::record(m);
    auto pt = model::testing::random_point(m, c.seed, true, &f);
    const double horizon = 0.5, dt = 1e-3;
    SimulationOptions opt;
    opt.t_end = horizon;
    opt.output_step = horizon;
    opt.rtol = 1e-10;
    opt.atol = 1e-10;
    const auto tr = simulate(m, f, pt, {}, opt);
    auto ws = f.residual.make_workspace();
    for (int s = 0; s < static_cast<int>(std::lround(horizon / dt)); ++s)
      rk4_step(m, f, pt, dt, ws);
    const auto& L = m.layout();
    const auto scales = L.x.scales();
    double worst = 0;
    int wi = 0;
    for (int i = 0; i < L.x.size(); ++i) {
      // Error relative to the variable's magnitude (or its default scale if that is larger).
      const double ref = pt[L.off_x() + i];
      const double err = std::abs(tr.x(1, i) - ref) / std::max(std::abs(ref), scales[i]);
      if (err > worst) worst = err, wi = i;
    }
    const double lambda_err = std::abs(tr.z(1, 0) - pt[L.off_z()]) / std::abs(pt[L.off_z()]);
    std::printf("[measured] %s: worst state error %.3g (%s), lambda error %.3g; %s\n", c.name,
                worst, L.x.component_name(wi).c_str(), lambda_err, tr.stats.brief_report().c_str());
    // Measured: 5e-10 (S-AWES), 3e-9 (M-AWES); λ 3e-11, 6e-9 (docs/simulation.md).
    EXPECT_LT(worst, 3e-8) << c.name << ": worst state " << L.x.component_name(wi) << " "
                           << tr.stats.brief_report();
    EXPECT_LT(lambda_err, 1e-7) << c.name;
    // The motion over the horizon is not trivial: the first kite moved by metres.
    const int q = m.offsets().q[m.architecture().kites()[0]];
    EXPECT_GT((tr.x.row(1).segment<3>(q) - tr.x.row(0).segment<3>(q)).norm(), 5.0) << c.name;
  }
}

TEST(IdasControls, PiecewiseConstantReelAccelerationGivesExactKinematics) {
  // l̈_t = u_ddl_t (docs/model-formulation.md §5.5) is integrated exactly by BDF for
  // piecewise-constant u only if the integrator restarts at every switch: l_t(t) is piecewise
  // quadratic in closed form.
  SystemModel m(Architecture::single(), SystemParams{});
  const auto f = ModelFunctions::record(m);
  InitialState s;
  s.tether_length = 300;
  s.elevation = 0.5;
  s.ground_speed = 30;
  s.angle_of_attack = 0.05;
  const int nu = m.layout().u.size(), iu = m.offsets().ddl_t;
  std::vector<double> u0(nu, 0.0), u1(nu, 0.0), u2(nu, 0.0);
  u1[iu] = 2.0;
  u2[iu] = -1.0;
  const auto pt = initial_point(m, f, s, u0);
  SimulationOptions opt;
  opt.t_end = 3.0;
  opt.output_step = 0.25;
  opt.rtol = 1e-9;
  opt.atol = 1e-9;
  const auto tr =
      simulate(m, f, pt, Controls::piecewise_constant({0.0, 1.0, 2.0}, {u0, u1, u2}), opt);
  EXPECT_EQ(tr.stats.restarts, 2);
  auto exact_l = [&](double t) {  // l0 on [0,1]; +t²; then v = 2, a = −1 after t = 2
    if (t <= 1) return 300.0;
    if (t <= 2) return 300.0 + (t - 1) * (t - 1);
    const double tau = t - 2;
    return 301.0 + 2 * tau - 0.5 * tau * tau;
  };
  for (int i = 0; i < tr.size(); ++i) {
    EXPECT_NEAR(tr.x(i, m.offsets().l_t), exact_l(tr.times[i]), 1e-6) << "t = " << tr.times[i];
    EXPECT_DOUBLE_EQ(tr.u(i, iu), tr.times[i] < 1 ? 0.0 : tr.times[i] < 2 ? 2.0 : -1.0);
  }
  // A control callback gives the same answer.
  const auto tc = simulate(m, f, pt,
                           Controls::function(
                               [&](double t, std::span<double> u) {
                                 std::fill(u.begin(), u.end(), 0.0);
                                 u[iu] = t < 1 ? 0.0 : t < 2 ? 2.0 : -1.0;
                               },
                               {1.0, 2.0}),
                           opt);
  EXPECT_NEAR(tc.x(tc.size() - 1, m.offsets().l_t), exact_l(3.0), 1e-6);
}

}  // namespace
}  // namespace awefarm::sim
