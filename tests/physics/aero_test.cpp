#include "awefarm/physics/aero.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace awefarm::physics {
namespace {

// Reference values of docs/model-formulation.md §3.6 (hand-computed from its formulas, not from
// awebox).
const Eigen::Vector3d kU(30.0, 0.6, 1.5);
const Eigen::Vector3d kOmega(0.1, -0.2, 0.3);
const Eigen::Vector3d kDelta(0.01, -0.02, 0.03);
constexpr double kRho = 1.225;

KiteAero<double> unit_case(SideSlipSign sign, const AircraftParams& ac = ap2()) {
  return kite_aero_from_air_velocity<double>(ac, kU, kRho, Eigen::Matrix3d::Identity(), kOmega,
                                             kDelta, sign);
}

void expect_rel(double value, double ref, double rel, const char* what) {
  EXPECT_NEAR(value, ref, rel * std::abs(ref)) << what;
}

TEST(KiteAero, UnitVectorCommonQuantities) {
  const auto r = unit_case(SideSlipSign::head);
  expect_rel(r.alpha, 0.05, 1e-12, "alpha");
  expect_rel(r.beta, 0.02, 1e-12, "beta");
  expect_rel(r.beta_in, -0.02, 1e-12, "beta_in");
  expect_rel(r.airspeed, 30.04346850814666, 1e-12, "V");
  expect_rel(r.q_dyn, 552.8486250000001, 1e-12, "q_dyn");
  expect_rel(r.rates_hat(0), -0.009153403839687496, 1e-12, "p_hat");
  expect_rel(r.rates_hat(1), -0.0018155511748140488, 1e-12, "q_hat");
  expect_rel(r.rates_hat(2), -0.027460211519062486, 1e-12, "r_hat");
}

TEST(KiteAero, UnitVectorHeadSideSlip) {  // β_in = −β
  const auto r = unit_case(SideSlipSign::head);
  // coefficients given to 10 decimals in docs/model-formulation.md §3.6
  EXPECT_NEAR(r.c_force(0), 0.0018017989, 6e-11);
  EXPECT_NEAR(r.c_force(1), 0.0024525601, 6e-11);
  EXPECT_NEAR(r.c_force(2), -0.7715802743, 6e-11);
  EXPECT_NEAR(r.c_moment(0), -0.0017980997, 6e-11);
  EXPECT_NEAR(r.c_moment(1), -0.0195288153, 6e-11);
  EXPECT_NEAR(r.c_moment(2), 0.0002496754, 6e-11);
  // forces and moments given to 6 decimals
  EXPECT_NEAR(r.f_earth(0), -2.988366, 6e-7);
  EXPECT_NEAR(r.f_earth(1), 4.067683, 6e-7);
  EXPECT_NEAR(r.f_earth(2), 1279.701281, 6e-7);
  EXPECT_NEAR(r.m_body(0), 16.402269, 6e-7);
  EXPECT_NEAR(r.m_body(1), -17.666965, 6e-7);
  EXPECT_NEAR(r.m_body(2), -2.277540, 6e-7);
}

TEST(KiteAero, UnitVectorP22SideSlip) {  // β_in = +β
  const auto r = unit_case(SideSlipSign::p22);
  EXPECT_NEAR(r.beta_in, 0.02, 1e-14);
  EXPECT_NEAR(r.c_force(0), 0.0018017989, 6e-11);
  EXPECT_NEAR(r.c_force(1), -0.0050178799, 6e-11);
  EXPECT_NEAR(r.c_force(2), -0.7715802743, 6e-11);
  EXPECT_NEAR(r.c_moment(0), -0.0043155797, 6e-11);
  EXPECT_NEAR(r.c_moment(1), -0.0195288153, 6e-11);
  EXPECT_NEAR(r.c_moment(2), 0.0023878754, 6e-11);
  EXPECT_NEAR(r.f_earth(0), -2.988366, 6e-7);
  EXPECT_NEAR(r.f_earth(1), -8.322384, 6e-7);
  EXPECT_NEAR(r.f_earth(2), 1279.701281, 6e-7);
  EXPECT_NEAR(r.m_body(0), 39.366728, 6e-7);
  EXPECT_NEAR(r.m_body(1), -17.666965, 6e-7);
  EXPECT_NEAR(r.m_body(2), -21.782205, 6e-7);
}

TEST(KiteAero, ControlFrameAndForceLaw) {  // docs/model-formulation.md §3.6: F_control = q S C, F =
                                           // R D F_control
  const auto r = unit_case(SideSlipSign::p22);
  const double qs = r.q_dyn * 3.0;
  EXPECT_NEAR(r.f_control(2), qs * r.c_force(2), 1e-12);
  EXPECT_NEAR(r.f_earth(0), -r.f_control(0), 1e-12);
  EXPECT_NEAR(r.f_earth(2), -r.f_control(2), 1e-12);
  EXPECT_NEAR(r.m_control(1), qs * (3.0 / 5.5) * r.c_moment(1), 1e-12);
  EXPECT_NEAR(r.m_body(0), -qs * 5.5 * r.c_moment(0), 1e-12);
}

TEST(KiteAero, WindFrameCoefficients) {  // docs/model-formulation.md §3.1 outputs
  const auto r = unit_case(SideSlipSign::head);
  // orthonormal frame: |(CL, CD, CS)| = |(CX, CY, CZ)|
  EXPECT_NEAR(r.c_wind.norm(), r.c_force.norm(), 1e-12);
  // by hand for R = I: D̂ = u/V, L̂ = (−1.5, 0, 30)/|.|, Ŝ = L̂ × D̂; F/(qS) = (−CX, CY, −CZ)
  const Eigen::Vector3d c_e(-r.c_force(0), r.c_force(1), -r.c_force(2));
  const Eigen::Vector3d d_hat = kU.normalized();
  const Eigen::Vector3d l_hat = Eigen::Vector3d(-1.5, 0.0, 30.0).normalized();
  const Eigen::Vector3d s_hat = l_hat.cross(d_hat).normalized();
  EXPECT_NEAR(r.c_wind(0), c_e.dot(l_hat), 1e-12);
  EXPECT_NEAR(r.c_wind(1), c_e.dot(d_hat), 1e-12);
  EXPECT_NEAR(r.c_wind(2), c_e.dot(s_hat), 1e-12);
  EXPECT_GT(r.c_wind(0), 0.7);  // lift ≈ −CZ ≈ 0.77
  EXPECT_GT(r.c_wind(1), 0.0);  // drag along the apparent wind
  EXPECT_LT(r.c_wind(1), 0.05);
}

TEST(KiteAero, MomentFactorScalesOnlyDeflectionMomentTerms) {
  AircraftParams ac = ap2();
  ac.moment_factor = 2.0;
  const auto r1 = unit_case(SideSlipSign::head);
  const auto r2 = unit_case(SideSlipSign::head, ac);
  const double a = 0.05;
  // Cl δ terms: δa(−0.2489 − 0.0087α + 0.2383α²) + δr(0.00436 − 0.0013α)
  const double cl_delta =
      0.01 * (-0.2489 - 0.0087 * a + 0.2383 * a * a) + 0.03 * (0.00436 - 0.0013 * a);
  const double cm_delta = -0.02 * (-1.0427 - 0.0061 * a + 0.9974 * a * a);
  const double cn_delta =
      0.01 * (0.01903 - 0.1147 * a) + 0.03 * (-0.0404 - 0.0117 * a + 0.04089 * a * a);
  EXPECT_NEAR(r2.c_moment(0) - r1.c_moment(0), cl_delta, 1e-15);
  EXPECT_NEAR(r2.c_moment(1) - r1.c_moment(1), cm_delta, 1e-15);
  EXPECT_NEAR(r2.c_moment(2) - r1.c_moment(2), cn_delta, 1e-15);
  EXPECT_EQ(r2.c_force, r1.c_force);  // force coefficients unweighted
}

TEST(KiteAero, FullStateMatchesUnitVector) {
  // uniform wind 30 m/s at z = 0 (ρ = ρ_ref), kite velocity (0, −0.6, −1.5) → u = (30, 0.6, 1.5)
  WindParams wind;
  wind.model = WindModel::uniform;
  wind.u_ref = 30.0;
  const auto r = kite_aero<double>(ap2(), AtmosphereParams{}, wind, Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d(0.0, -0.6, -1.5), Eigen::Matrix3d::Identity(),
                                   kOmega, kDelta, 0.0, SideSlipSign::head);
  EXPECT_NEAR(r.f_earth(1), 4.067683, 6e-7);
  EXPECT_NEAR(r.m_body(2), -2.277540, 6e-7);
  EXPECT_DOUBLE_EQ(r.rho, 1.225);
}

TEST(KiteAero,
     ApparentVelocityWithInduction) {  // docs/model-formulation.md §3.2: (1 − a) u∞(z) e_x − q̇
  WindParams wind;                     // power law, u_ref 10, z_ref 100
  const Eigen::Vector3d q(50.0, 20.0, 200.0), dq(-3.0, 25.0, 4.0);
  const Eigen::Vector3d u = apparent_velocity<double>(wind, q, dq, 0.2);
  EXPECT_NEAR(u(0), 0.8 * wind_speed(wind, 200.0) + 3.0, 1e-12);
  EXPECT_NEAR(u(1), -25.0, 0.0);
  EXPECT_NEAR(u(2), -4.0, 0.0);
}

TEST(KiteAero, RotatedKiteRotatesForceKeepsCoefficients) {
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized())).toRotationMatrix();
  const auto r0 = unit_case(SideSlipSign::p22);
  const auto r1 = kite_aero_from_air_velocity<double>(ap2(), Eigen::Vector3d(R * kU), kRho, R,
                                                      kOmega, kDelta, SideSlipSign::p22);
  EXPECT_NEAR(r1.alpha, r0.alpha, 1e-13);
  EXPECT_NEAR(r1.beta, r0.beta, 1e-13);
  EXPECT_NEAR((r1.c_force - r0.c_force).norm(), 0.0, 1e-13);
  EXPECT_NEAR((r1.f_earth - R * r0.f_earth).norm(), 0.0, 1e-9);
  EXPECT_NEAR((r1.m_body - r0.m_body).norm(), 0.0, 1e-10);
}

TEST(AeroValidity, InequalitiesByHand) {  // docs/model-formulation.md §3.7
  const double v_ref = 20.0;
  const auto g = aero_validity<double>(ap2(), kU, Eigen::Matrix3d::Identity(), v_ref);
  const double a_max = 9.0 * M_PI / 180, a_min = -6.0 * M_PI / 180, b_max = 20.0 * M_PI / 180;
  EXPECT_NEAR(g(0), (1.5 - a_max * 30.0) / (v_ref * a_max), 1e-13);
  EXPECT_NEAR(g(1), (-1.5 + a_min * 30.0) / (v_ref * -a_min), 1e-13);
  EXPECT_NEAR(g(2), (0.6 - b_max * 30.0) / (v_ref * b_max), 1e-13);
  EXPECT_NEAR(g(3), (-0.6 - b_max * 30.0) / (v_ref * b_max), 1e-13);
  EXPECT_LT(g.maxCoeff(), 0.0);
  // α = 0.2 rad > 9°: only the first inequality is violated
  const auto g_stall = aero_validity<double>(ap2(), Eigen::Vector3d(30.0, 0.0, 6.0),
                                             Eigen::Matrix3d::Identity(), v_ref);
  EXPECT_GT(g_stall(0), 0.0);
  EXPECT_LT(g_stall(1), 0.0);
  EXPECT_THROW(aero_validity<double>(ap2(), kU, Eigen::Matrix3d::Identity(), 0.0), InputError);
}

}  // namespace
}  // namespace awefarm::physics
