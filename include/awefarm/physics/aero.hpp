#pragma once
/// @file aero.hpp
/// Kite aerodynamics of the 6-DOF stability-derivative model (docs/model-formulation.md §3.1–§3.7;
/// paper Sec. III, De Schutter et al. 2019 / Malz et al. 2019 for the model). Templated on the
/// scalar type T (double or an AD scalar): smooth formulas only, no branches on T values.
///
/// Frames (docs/model-formulation.md §3.1): earth E (x downwind, z up); body B with R_EB = [e1 e2
/// e3] (e1 aft, e2 right wing, e3 up), v_E = R_EB v_B; control frame C = D·B, D = diag(−1, 1, −1).

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "awefarm/physics/atmosphere.hpp"
#include "awefarm/physics/params.hpp"
#include "awefarm/physics/wind.hpp"

namespace awefarm::physics {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Smoothing of the α/β denominator sqrt((u·e1)² + ε) [m^2/s^2] (docs/model-formulation.md §3.3,
/// §11.1).
inline constexpr double kAlphaBetaEps = 1e-16;

/// Smoothing of the wind-frame unit vectors v/sqrt(v·v + ε) (docs/model-formulation.md §3.1,
/// §11.1).
inline constexpr double kWindFrameEps = 1e-16;

namespace detail {

template <class T>
Vec3<T> cross3(const Vec3<T>& a, const Vec3<T>& b) {
  Vec3<T> c;
  c(0) = a(1) * b(2) - a(2) * b(1);
  c(1) = a(2) * b(0) - a(0) * b(2);
  c(2) = a(0) * b(1) - a(1) * b(0);
  return c;
}

template <class T>
T dot3(const Vec3<T>& a, const Vec3<T>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

template <class T>
Vec3<T> column(const Mat3<T>& m, int k) {
  Vec3<T> c;
  c(0) = m(0, k);
  c(1) = m(1, k);
  c(2) = m(2, k);
  return c;
}

/// D v with D = diag(−1, 1, −1) (body <-> control, docs/model-formulation.md §3.1).
template <class T>
Vec3<T> flip_d(const Vec3<T>& v) {
  Vec3<T> w;
  w(0) = -v(0);
  w(1) = v(1);
  w(2) = -v(2);
  return w;
}

/// Σ_k c_k α^k by Horner's rule; `c` must be non-empty.
template <class T>
T alpha_polynomial(const std::vector<double>& c, const T& alpha) {
  T acc = T(c.back());
  for (auto k = c.size() - 1; k-- > 0;) acc = acc * alpha + c[k];
  return acc;
}

}  // namespace detail

/// Everything the aerodynamic model computes for one kite at one instant (docs/model-formulation.md
/// §3.2–§3.6).
template <class T>
struct KiteAero {
  Vec3<T> u_air_E;  ///< apparent (effective) air velocity u_k, earth frame [m/s]
  T airspeed;       ///< V = ‖u_k‖ [m/s]
  T rho;            ///< air density at the kite [kg/m^3]
  T q_dyn;          ///< dynamic pressure ½ ρ V² [Pa]
  T alpha;          ///< angle of attack (u·e3)/sqrt((u·e1)² + ε) [rad]
  T beta;     ///< side slip (u·e2)/sqrt((u·e1)² + ε) [rad] (awebox β, before the sign option)
  T beta_in;  ///< side-slip input of the coefficient model, ∓β [rad]
  Vec3<T> rates_hat;  ///< non-dimensional rates (p̂, q̂, r̂) [-]
  Vec3<T> c_force;    ///< (CX, CY, CZ), control frame [-]
  Vec3<T> c_moment;   ///< (Cl, Cm, Cn), control frame [-]
  Vec3<T> f_control;  ///< aerodynamic force, control frame [N]
  Vec3<T> f_earth;    ///< aerodynamic force F_earth = R_EB D F_control [N]
  Vec3<T> m_control;  ///< aerodynamic moment about the CoM, control frame [N m]
  Vec3<T> m_body;     ///< aerodynamic moment M_body = D M_control [N m]
  /// Wind-frame coefficients (CL, CD, CS) = F_earth·(L̂, D̂, Ŝ)/(q_dyn S) [-] (outputs only,
  /// docs/model-formulation.md §3.1): D̂ = u/|u|, L̂ = (u × e2)/|u × e2|, Ŝ = (L̂ × D̂)/|L̂ × D̂|, each
  /// |v| smoothed as sqrt(v·v + 1e-16).
  Vec3<T> c_wind;
};

/// Apparent air velocity u_k = (1 − a) u∞(z_k) e_x − q̇_k [m/s] (docs/model-formulation.md §3.2;
/// paper eq. for u_a,k). Pass a = 0 without an induction model.
/// @param q_E  kite position, earth frame [m] (only the altitude q_E(2) is used)
/// @param dq_E kite velocity, earth frame [m/s]
/// @param a    average induction factor [-]
template <class T>
Vec3<T> apparent_velocity(const WindParams& wind, const Vec3<T>& q_E, const Vec3<T>& dq_E,
                          const T& a) {
  Vec3<T> u_air_E;
  u_air_E(0) = (1.0 - a) * wind_speed(wind, q_E(2)) - dq_E(0);
  u_air_E(1) = -dq_E(1);
  u_air_E(2) = -dq_E(2);
  return u_air_E;
}

/// Stability-derivative coefficients (docs/model-formulation.md §3.5):
/// C = Σ_i w_{C,i} input_i Σ_k c_k α^k, with w = moment_factor for C ∈ {Cl, Cm, Cn} and
/// i ∈ {δa, δe, δr}, else 1.
/// @param inputs values of the nine AeroInput inputs in enum order (inputs[0] is ignored, = 1)
/// @param alpha  angle of attack [rad]
/// @param coeff  which coefficient
template <class T>
T stability_coefficient(const AircraftParams& ac, AeroCoefficient coeff,
                        const std::array<T, kNumAeroInputs>& inputs, const T& alpha) {
  T sum = T(0.0);
  const bool is_moment =
      coeff == AeroCoefficient::cl || coeff == AeroCoefficient::cm || coeff == AeroCoefficient::cn;
  for (int i = 0; i < kNumAeroInputs; ++i) {
    const auto& list = ac.stab(coeff, static_cast<AeroInput>(i));
    if (list.empty()) continue;  // input not listed: no contribution (branch on data, not on T)
    T term = detail::alpha_polynomial(list, alpha);
    if (i != static_cast<int>(AeroInput::one)) term = term * inputs[i];
    const bool is_deflection = i >= static_cast<int>(AeroInput::delta_a);
    if (is_moment && is_deflection) term = ac.moment_factor * term;
    sum = sum + term;
  }
  return sum;
}

/// Aerodynamics from a given apparent velocity and density (docs/model-formulation.md §3.3–§3.6).
/// @param u_air_E apparent air velocity u_k, earth frame [m/s]
/// @param rho     air density at the kite [kg/m^3]
/// @param R_EB    body→earth rotation (columns e1, e2, e3) [-]
/// @param omega_B angular velocity, body frame [rad/s]
/// @param delta   deflections [aileron, elevator, rudder] [rad]
/// @param sign    side-slip input convention (HEAD −β, P22 +β)
template <class T>
KiteAero<T> kite_aero_from_air_velocity(const AircraftParams& ac, const Vec3<T>& u_air_E,
                                        const T& rho, const Mat3<T>& R_EB, const Vec3<T>& omega_B,
                                        const Vec3<T>& delta, SideSlipSign sign) {
  using std::sqrt;
  KiteAero<T> out;
  out.u_air_E = u_air_E;
  out.rho = rho;
  // docs/model-formulation.md §3.2: exact norm, q_dyn = ½ ρ ‖u‖²
  const T v_sq = detail::dot3(u_air_E, u_air_E);
  out.airspeed = sqrt(v_sq);
  out.q_dyn = 0.5 * rho * v_sq;

  // docs/model-formulation.md §3.3: small-angle ratios with the smooth |u·e1|
  const T u1 = detail::dot3(u_air_E, detail::column(R_EB, 0));
  const T u2 = detail::dot3(u_air_E, detail::column(R_EB, 1));
  const T u3 = detail::dot3(u_air_E, detail::column(R_EB, 2));
  const T denom = sqrt(u1 * u1 + kAlphaBetaEps);
  out.alpha = u3 / denom;
  out.beta = u2 / denom;
  out.beta_in =
      sign == SideSlipSign::head ? T(-out.beta) : out.beta;  // docs/model-formulation.md §3.5

  // docs/model-formulation.md §3.4: ω_c = D ω, p̂ = ω_c1 b/(2V), q̂ = ω_c2 c/(2V), r̂ = ω_c3 b/(2V)
  const Vec3<T> omega_c = detail::flip_d(omega_B);
  const T half_inv_v = 0.5 / out.airspeed;
  out.rates_hat(0) = omega_c(0) * ac.b_ref * half_inv_v;
  out.rates_hat(1) = omega_c(1) * ac.c_ref * half_inv_v;
  out.rates_hat(2) = omega_c(2) * ac.b_ref * half_inv_v;

  // docs/model-formulation.md §3.5: coefficient model
  const std::array<T, kNumAeroInputs> inputs = {
      T(1.0),           out.alpha, out.beta_in, out.rates_hat(0), out.rates_hat(1),
      out.rates_hat(2), delta(0),  delta(1),    delta(2)};
  out.c_force(0) = stability_coefficient(ac, AeroCoefficient::cx, inputs, out.alpha);
  out.c_force(1) = stability_coefficient(ac, AeroCoefficient::cy, inputs, out.alpha);
  out.c_force(2) = stability_coefficient(ac, AeroCoefficient::cz, inputs, out.alpha);
  out.c_moment(0) = stability_coefficient(ac, AeroCoefficient::cl, inputs, out.alpha);
  out.c_moment(1) = stability_coefficient(ac, AeroCoefficient::cm, inputs, out.alpha);
  out.c_moment(2) = stability_coefficient(ac, AeroCoefficient::cn, inputs, out.alpha);

  // docs/model-formulation.md §3.6: F_control = q S C_F, F_earth = R D F_control;
  //                M_control = q S [b Cl, c Cm, b Cn], M_body = D M_control
  const T qs = out.q_dyn * ac.s_ref;
  for (int k = 0; k < 3; ++k) out.f_control(k) = qs * out.c_force(k);
  out.m_control(0) = qs * ac.b_ref * out.c_moment(0);
  out.m_control(1) = qs * ac.c_ref * out.c_moment(1);
  out.m_control(2) = qs * ac.b_ref * out.c_moment(2);
  const Vec3<T> f_body = detail::flip_d(out.f_control);
  for (int r = 0; r < 3; ++r)
    out.f_earth(r) = R_EB(r, 0) * f_body(0) + R_EB(r, 1) * f_body(1) + R_EB(r, 2) * f_body(2);
  out.m_body = detail::flip_d(out.m_control);

  // docs/model-formulation.md §3.1: wind-frame outputs, each normalization smoothed
  const auto unit = [](const Vec3<T>& v) -> Vec3<T> {
    const T inv = 1.0 / sqrt(detail::dot3(v, v) + kWindFrameEps);
    Vec3<T> w;
    for (int k = 0; k < 3; ++k) w(k) = v(k) * inv;
    return w;
  };
  const Vec3<T> d_hat = unit(u_air_E);
  const Vec3<T> l_hat = unit(detail::cross3(u_air_E, detail::column(R_EB, 1)));
  const Vec3<T> s_hat = unit(detail::cross3(l_hat, d_hat));
  const T inv_qs = 1.0 / qs;
  out.c_wind(0) = detail::dot3(out.f_earth, l_hat) * inv_qs;
  out.c_wind(1) = detail::dot3(out.f_earth, d_hat) * inv_qs;
  out.c_wind(2) = detail::dot3(out.f_earth, s_hat) * inv_qs;
  return out;
}

/// Full kite aerodynamics at a state (docs/model-formulation.md §3.2–§3.6): u_k from the wind at
/// the kite altitude and the induction factor a, ρ from the ISA at the kite altitude.
/// @param q_E     kite position, earth frame [m]
/// @param dq_E    kite velocity, earth frame [m/s]
/// @param R_EB    body→earth rotation [-]
/// @param omega_B angular velocity, body frame [rad/s]
/// @param delta   deflections [aileron, elevator, rudder] [rad]
/// @param a       average induction factor [-] (0 without induction model)
/// @param sign    side-slip input convention
template <class T>
KiteAero<T> kite_aero(const AircraftParams& ac, const AtmosphereParams& atm, const WindParams& wind,
                      const Vec3<T>& q_E, const Vec3<T>& dq_E, const Mat3<T>& R_EB,
                      const Vec3<T>& omega_B, const Vec3<T>& delta, const T& a, SideSlipSign sign) {
  const Vec3<T> u_air_E = apparent_velocity(wind, q_E, dq_E, a);
  const T rho = isa_density(atm, q_E(2));
  return kite_aero_from_air_velocity(ac, u_air_E, rho, R_EB, omega_B, delta, sign);
}

/// Aerodynamic validity (flight-envelope) inequalities g ≤ 0 (docs/model-formulation.md §3.7):
///   [ (u·e3 − α_max u·e1)/(V_ref|α_max|),  (−u·e3 + α_min u·e1)/(V_ref|α_min|),
///     (u·e2 − β_max u·e1)/(V_ref|β_max|),  (−u·e2 + β_min u·e1)/(V_ref|β_min|) ]
/// i.e. α_min ≤ α ≤ α_max, β_min ≤ β ≤ β_max for the ratios of §3.3 (awebox β, no sign option).
/// @param u_air_E apparent air velocity [m/s]
/// @param R_EB    body→earth rotation [-]
/// @param v_ref   positive normalization speed [m/s]
/// @throws InputError if v_ref <= 0
template <class T>
Eigen::Matrix<T, 4, 1> aero_validity(const AircraftParams& ac, const Vec3<T>& u_air_E,
                                     const Mat3<T>& R_EB, double v_ref) {
  require(v_ref > 0.0 && std::isfinite(v_ref), "aero_validity.v_ref", v_ref, "must be > 0");
  const T u1 = detail::dot3(u_air_E, detail::column(R_EB, 0));
  const T u2 = detail::dot3(u_air_E, detail::column(R_EB, 1));
  const T u3 = detail::dot3(u_air_E, detail::column(R_EB, 2));
  Eigen::Matrix<T, 4, 1> g;
  g(0) = (u3 - ac.alpha_max * u1) / (v_ref * std::abs(ac.alpha_max));
  g(1) = (-u3 + ac.alpha_min * u1) / (v_ref * std::abs(ac.alpha_min));
  g(2) = (u2 - ac.beta_max * u1) / (v_ref * std::abs(ac.beta_max));
  g(3) = (-u2 + ac.beta_min * u1) / (v_ref * std::abs(ac.beta_min));
  return g;
}

}  // namespace awefarm::physics
