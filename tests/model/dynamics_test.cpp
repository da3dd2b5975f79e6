// Physical invariants of the DAE (issue 3): spherical pendulum period and energy conservation,
// integrated with classical RK4 on ẋ solved from the index-1 DAE at every stage (independent of
// the IDAS simulator).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"
#include "test_points.hpp"

namespace awefarm::model {
namespace {

/// Advances the state part of `pt` by RK4 with fixed u, θ, p; (ẋ, z) consistent on return.
void rk4_step(const SystemModel& m, const ModelFunctions& f, std::vector<double>& pt, double dt,
              ad::Workspace& ws) {
  const int nx = m.layout().x.size(), ox = m.layout().off_x(), od = m.layout().off_xdot();
  std::vector<double> x0(pt.begin() + ox, pt.begin() + ox + nx), k[4];
  const double c[4] = {0, 0.5, 0.5, 1};
  for (int s = 0; s < 4; ++s) {
    for (int i = 0; i < nx; ++i) pt[ox + i] = x0[i] + (s ? c[s] * dt * k[s - 1][i] : 0.0);
    solve_derivatives(m, f.residual, pt, ws, 1e-7);
    k[s].assign(pt.begin() + od, pt.begin() + od + nx);
  }
  for (int i = 0; i < nx; ++i)
    pt[ox + i] = x0[i] + dt / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
  solve_derivatives(m, f.residual, pt, ws, 1e-7);
}

using testing::no_forces;

class Pendulum : public ::testing::TestWithParam<TetherEnergy> {};

TEST_P(Pendulum, SmallAnglePeriodMatchesTheCompoundPendulum) {
  // S-AWES in still air with gravity, fixed tether length: a spherical pendulum hanging from the
  // ground station. Rod of mass m_t with linear velocity profile and the kite m_K at its end:
  // ω² = g (m_K + m_t/2)/(L (m_K + m_t/3)) with tether gravity (HEAD), and
  // ω² = g m_K/(L (m_K + m_t/3)) in the 2022 code, which drops the kite segment's potential.
  const TetherEnergy energy = GetParam();
  SystemModel m(Architecture::single(), no_forces(energy));
  const auto f = ModelFunctions::record(m);
  testing::PointBuilder b(m);
  const auto& o = m.offsets();
  const double L = 50, th0 = 0.05, d = 0.01;
  b.set3(b.x(), o.q[1], Eigen::Vector3d(L * std::sin(th0), 0, -L * std::cos(th0)));
  b.set_R(1, Eigen::Matrix3d::Identity());
  b.x()[o.l_t] = L;
  b.th()[o.diam_t] = d;
  b.z()[0] = 1;
  solve_derivatives(m, f.residual, b.v);
  const double mk = m.params().aircraft.m_k;
  const double mt = m.params().tether.rho * std::numbers::pi / 4 * d * d * L;
  const double g = m.params().atmosphere.g;
  const double w2 = energy == TetherEnergy::head ? g * (mk + mt / 2) / (L * (mk + mt / 3))
                                                 : g * mk / (L * (mk + mt / 3));
  const double period = 2 * std::numbers::pi / std::sqrt(w2);
  // Time of the second upward zero crossing of x (one full period after the first crossing).
  const double dt = 0.01;
  auto ws = f.residual.make_workspace();
  double t = 0, prev = b.x()[o.q[1]];
  std::vector<double> crossings;
  while (t < 2.6 * period && crossings.size() < 3) {
    rk4_step(m, f, b.v, dt, ws);
    t += dt;
    const double xq = b.x()[o.q[1]];
    if ((prev > 0) != (xq > 0)) crossings.push_back(t - dt * xq / (xq - prev));
    prev = xq;
  }
  ASSERT_EQ(crossings.size(), 3u);
  const double measured = crossings[2] - crossings[0];
  EXPECT_NEAR(measured / period, 1.0, 1e-3) << "measured " << measured << " s, formula " << period;
  // The tether mass matters: the bare point-mass period differs by more than the tolerance.
  EXPECT_GT(std::abs(2 * std::numbers::pi * std::sqrt(L / g) / period - 1), 5e-3);
}

INSTANTIATE_TEST_SUITE_P(Profiles, Pendulum,
                         ::testing::Values(TetherEnergy::head, TetherEnergy::p22));

TEST(Dynamics, DualKiteConservesEnergyAndConstraints) {
  // M-AWES with aerodynamics, drag and gravity off and a fixed tether length is conservative:
  // over 20 s the energy and the tether constraints drift only by the integration error, which
  // falls with the fourth power of the step (a modelling error would not).
  for (auto energy : {TetherEnergy::head, TetherEnergy::p22}) {
    auto params = no_forces(energy);
    params.gravity = false;
    SystemModel m(Architecture::dual(), params);
    const auto f = ModelFunctions::record(m);
    auto ws = f.residual.make_workspace();
    testing::PointBuilder b(m);
    b.v = testing::random_point(m, 5, false);
    const auto& o = m.offsets();
    // Fixed length, no reeling, no fictitious inputs.
    const Eigen::Vector3d q1(b.x()[o.q[1]], b.x()[o.q[1] + 1], b.x()[o.q[1] + 2]);
    Eigen::Vector3d v1(b.x()[o.dq[1]], b.x()[o.dq[1] + 1], b.x()[o.dq[1] + 2]);
    const Eigen::Vector3d e = q1.normalized();
    for (int k : m.architecture().kites()) {
      Eigen::Vector3d vk(b.x()[o.dq[k]], b.x()[o.dq[k] + 1], b.x()[o.dq[k] + 2]);
      b.set3(b.x(), o.dq[k], vk - v1.dot(e) * e);
    }
    v1 -= v1.dot(e) * e;
    b.set3(b.x(), o.dq[1], v1);
    b.x()[o.l_t] = q1.norm();
    b.x()[o.dl_t] = 0;
    b.u()[o.ddl_t] = 0;
    b.p()[o.gamma] = 0;
    solve_derivatives(m, f.residual, b.v, ws);
    std::vector<double> c(m.num_invariants());
    m.invariants(b.v.data(), c.data());
    for (double ci : c) ASSERT_NEAR(ci, 0.0, 1e-9);
    const auto start = b.v;
    const double e0 = m.mechanical_energy(b.v.data());
    EXPECT_GT(e0, 1e4);  // a real test: kites circling at ~25 m/s
    double drift[2], cdrift[2];
    for (int run = 0; run < 2; ++run) {
      const double dt = run == 0 ? 0.005 : 0.0025;
      b.v = start;
      double max_de = 0, max_c = 0;
      for (int s = 0; s < static_cast<int>(std::lround(20.0 / dt)); ++s) {
        rk4_step(m, f, b.v, dt, ws);
        max_de = std::max(max_de, std::abs(m.mechanical_energy(b.v.data()) - e0));
        m.invariants(b.v.data(), c.data());
        for (double ci : c) max_c = std::max(max_c, std::abs(ci));
      }
      drift[run] = max_de / e0;
      cdrift[run] = max_c;
    }
    EXPECT_LT(drift[1], 1e-6) << to_string(energy) << ": E0 = " << e0;
    EXPECT_LT(cdrift[1], 1e-4) << to_string(energy);
    EXPECT_GT(drift[0] / drift[1], 8.0) << to_string(energy) << ": drift not O(dt^4)";
    EXPECT_GT(cdrift[0] / cdrift[1], 8.0) << to_string(energy);
  }
}

}  // namespace
}  // namespace awefarm::model
