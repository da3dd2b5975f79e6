// Derivatives of the physics templates recorded with awefarm::ad, checked against central finite
// differences of the same templates instantiated with double (STYLE.md "Tests").

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <vector>

#include "awefarm/ad/ad.hpp"
#include "awefarm/physics/aero.hpp"
#include "awefarm/physics/tether.hpp"

namespace awefarm::physics {
namespace {

using ad::Var;

constexpr std::size_t kAeroIn = 22;  // q(3) dq(3) vec(R)(9, column-major) ω(3) δ(3) a(1)
constexpr std::size_t kAeroOut = 17;

/// Aero outputs as one vector: F_earth, M_body, α, β, V, q_dyn, validity (4), (CL, CD, CS).
template <class T>
std::vector<T> aero_outputs(const T* x, SideSlipSign sign) {
  Vec3<T> q, dq, omega, delta;
  Mat3<T> R;
  for (int k = 0; k < 3; ++k) {
    q(k) = x[k];
    dq(k) = x[3 + k];
    omega(k) = x[15 + k];
    delta(k) = x[18 + k];
  }
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) R(r, c) = x[6 + 3 * c + r];
  WindParams wind;  // power law, P22 smoothing
  const auto res =
      kite_aero<T>(ap2(), AtmosphereParams{}, wind, q, dq, R, omega, delta, x[21], sign);
  const auto g = aero_validity<T>(ap2(), res.u_air_E, R, 25.0);
  std::vector<T> out;
  for (int k = 0; k < 3; ++k) out.push_back(res.f_earth(k));
  for (int k = 0; k < 3; ++k) out.push_back(res.m_body(k));
  out.push_back(res.alpha);
  out.push_back(res.beta);
  out.push_back(res.airspeed);
  out.push_back(res.q_dyn);
  for (int k = 0; k < 4; ++k) out.push_back(g(k));
  for (int k = 0; k < 3; ++k) out.push_back(res.c_wind(k));
  return out;
}

std::vector<double> aero_point() {
  // kite at 250 m flying crosswind, slightly rotated body frame, non-trivial rates/deflections
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.9, -0.4).normalized()).toRotationMatrix();
  std::vector<double> x = {120.0, 40.0, 250.0, -8.0, 22.0, 3.0};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) x.push_back(R(r, c));
  for (double v : {0.3, -0.4, 0.8, 0.05, -0.03, 0.02, 0.15}) x.push_back(v);
  return x;
}

ad::DerivativeCheckReport check_aero(SideSlipSign sign, SideSlipSign reference_sign) {
  const std::vector<double> x0 = aero_point();
  EXPECT_EQ(x0.size(), kAeroIn);
  ad::Recorder rec;
  const std::vector<Var> x = rec.independent(x0);
  const std::vector<Var> y = aero_outputs<Var>(x.data(), sign);
  EXPECT_EQ(y.size(), kAeroOut);
  const ad::Function f = rec.finish(y);
  const ad::ReferenceFunction ref = [reference_sign](const double* xin, double* fout) {
    const auto v = aero_outputs<double>(xin, reference_sign);
    for (std::size_t i = 0; i < v.size(); ++i) fout[i] = v[i];
  };
  std::vector<double> w(kAeroOut);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.5 + 0.25 * static_cast<double>(i % 5);
  return ad::check_derivatives(f, ref, x0, w);
}

TEST(PhysicsDerivatives, KiteAeroP22) {
  const auto report = check_aero(SideSlipSign::p22, SideSlipSign::p22);
  EXPECT_TRUE(report.passed()) << report.to_string();
  EXPECT_TRUE(report.hessian_checked);
  EXPECT_GT(report.jacobian.n_compared, 100u);
}

TEST(PhysicsDerivatives, KiteAeroHead) {
  const auto report = check_aero(SideSlipSign::head, SideSlipSign::head);
  EXPECT_TRUE(report.passed()) << report.to_string();
}

TEST(PhysicsDerivatives, CheckerSeesTheSideSlipSign) {
  // the recorded P22 function against the HEAD reference must fail: the check can fail
  EXPECT_FALSE(check_aero(SideSlipSign::p22, SideSlipSign::head).passed());
}

/// Tether drag: inputs q_u(3) q_l(3) v_u(3) v_l(3) d(1), outputs D_upper(3) D_lower(3).
template <class T>
std::vector<T> drag_outputs(const T* x) {
  Vec3<T> qu, ql, vu, vl;
  for (int k = 0; k < 3; ++k) {
    qu(k) = x[k];
    ql(k) = x[3 + k];
    vu(k) = x[6 + k];
    vl(k) = x[9 + k];
  }
  TetherParams tether;
  WindParams wind;
  const auto d = tether_drag_multi<T>(tether, AtmosphereParams{}, wind, qu, ql, vu, vl, x[12]);
  std::vector<T> out;
  for (int k = 0; k < 3; ++k) out.push_back(d.upper(k));
  for (int k = 0; k < 3; ++k) out.push_back(d.lower(k));
  // segment mass and stress constraint ride along
  const T len = sqrt((qu(0) - ql(0)) * (qu(0) - ql(0)) + (qu(1) - ql(1)) * (qu(1) - ql(1)) +
                     (qu(2) - ql(2)) * (qu(2) - ql(2)));
  out.push_back(tether_segment_mass(tether, x[12], len));
  out.push_back(tether_stress_constraint(tether, tether_tension(T(3.0), len), x[12], 1000.0));
  return out;
}

TEST(PhysicsDerivatives, TetherDragMulti) {
  const std::vector<double> x0 = {300.0, 20.0, 400.0, 40.0, -10.0, 60.0, 5.0,
                                  10.0,  -2.0, 1.0,   2.0,  0.5,   0.004};
  ad::Recorder rec;
  const std::vector<Var> x = rec.independent(x0);
  const ad::Function f = rec.finish(drag_outputs<Var>(x.data()));
  const ad::ReferenceFunction ref = [](const double* xin, double* fout) {
    const auto v = drag_outputs<double>(xin);
    for (std::size_t i = 0; i < v.size(); ++i) fout[i] = v[i];
  };
  const std::vector<double> w = {1.0, -0.5, 0.7, 0.3, 1.1, -0.9, 0.2, 0.4};
  const auto report = ad::check_derivatives(f, ref, x0, w);
  EXPECT_TRUE(report.passed()) << report.to_string();
  EXPECT_GT(report.jacobian.n_compared, 50u);
}

}  // namespace
}  // namespace awefarm::physics
