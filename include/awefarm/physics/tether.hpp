#pragma once
/// @file tether.hpp
/// Straight-tether segment properties, 'multi' tether drag and the stress constraint
/// (docs/model-formulation.md §4.1, §4.2, §4.4). Templated on the scalar type T; no branches on T
/// values.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/physics/atmosphere.hpp"
#include "awefarm/physics/params.hpp"
#include "awefarm/physics/wind.hpp"

namespace awefarm::physics {

/// Smoothing of the element air speed sqrt(w·w + ε) [m^2/s^2] (docs/model-formulation.md §4.2,
/// §11.1).
inline constexpr double kTetherSpeedEps = 1e-12;
/// Smoothing of the perpendicular element length sqrt(Δ·Δ − ℓ_par² + ε) [m^2]
/// (docs/model-formulation.md §11.1).
inline constexpr double kTetherPerpLengthEps = 1e-12;

/// Cross-section A = π d²/4 [m^2] (docs/model-formulation.md §4.1). @param diameter [m]
template <class T>
T tether_cross_section(const T& diameter) {
  return (std::numbers::pi / 4.0) * diameter * diameter;
}

/// Segment mass m_j = ρ_t A_j L_j [kg] (docs/model-formulation.md §4.1).
/// @param diameter [m] @param length [m] (HEAD: ‖q_n − q_p‖, P22: the length variable)
template <class T>
T tether_segment_mass(const TetherParams& tether, const T& diameter, const T& length) {
  return tether.rho * tether_cross_section(diameter) * length;
}

/// Tension T_j = λ_j L_j [N] (docs/model-formulation.md §4.1, §5.2). @param lambda multiplier [N/m]
/// @param length [m]
template <class T>
T tether_tension(const T& lambda, const T& length) {
  return lambda * length;
}

/// Stress σ_j = T_j / A_j [Pa] (docs/model-formulation.md §4.1).
template <class T>
T tether_stress(const T& tension, const T& diameter) {
  return tension / tether_cross_section(diameter);
}

/// Stress constraint g = (T_j − A_j σ_max/SF)/T_char ≤ 0 (docs/model-formulation.md §4.4, awebox
/// HEAD form).
/// @param tension [N] @param diameter [m] @param t_char positive scaling [N]
/// @throws InputError if t_char <= 0
template <class T>
T tether_stress_constraint(const TetherParams& tether, const T& tension, const T& diameter,
                           double t_char) {
  require(t_char > 0.0 && std::isfinite(t_char), "tether_stress.t_char", t_char, "must be > 0");
  return (tension - tether.allowed_stress() * tether_cross_section(diameter)) / t_char;
}

/// Stress constraint in the P22 form T_j/(A_max σ_max/SF) − A_j/A_max ≤ 0 with
/// A_max = π d_max²/4 (docs/model-formulation.md §4.4; same feasible set as
/// tether_stress_constraint).
template <class T>
T tether_stress_constraint_p22(const TetherParams& tether, const T& tension, const T& diameter) {
  const double a_max = tether_cross_section(tether.diameter_max);
  return tension / (a_max * tether.allowed_stress()) - tether_cross_section(diameter) / a_max;
}

/// Drag shares of one tether segment on its two end nodes [N], earth frame.
template <class T>
struct TetherDrag {
  Eigen::Matrix<T, 3, 1> upper;  ///< D_upper, added to the generalized force of the upper node
  Eigen::Matrix<T, 3, 1> lower;  ///< D_lower, lower node (discarded when it is the ground)
};

/// 'multi' tether drag with N_e = tether.n_elements elements (docs/model-formulation.md §4.2):
/// element e spans s ∈ [e/N_e, (e+1)/N_e] of the straight segment; with its midpoint q̄, mean
/// velocity v̄, relative wind w = u_w(q̄_z) − v̄ (no induction), |w|_ε = sqrt(w·w + 1e-12),
/// ℓ_perp = sqrt(Δ·Δ − (Δ·w/|w|_ε)² + 1e-12), D_e = ½ ρ(q̄_z) C_D d |w|_ε ℓ_perp w, and
/// D_upper = Σ s̄_e D_e, D_lower = Σ (1 − s̄_e) D_e, s̄_e = (e + ½)/N_e.
/// @param q_upper, q_lower end positions, earth frame [m] (main tether: q_lower = 0)
/// @param v_upper, v_lower end velocities [m/s] (main tether: v_lower = 0, no reel-out speed)
/// @param diameter segment diameter d [m]
template <class T>
TetherDrag<T> tether_drag_multi(const TetherParams& tether, const AtmosphereParams& atm,
                                const WindParams& wind, const Eigen::Matrix<T, 3, 1>& q_upper,
                                const Eigen::Matrix<T, 3, 1>& q_lower,
                                const Eigen::Matrix<T, 3, 1>& v_upper,
                                const Eigen::Matrix<T, 3, 1>& v_lower, const T& diameter) {
  using std::sqrt;
  using V3 = Eigen::Matrix<T, 3, 1>;
  const int n_e = tether.n_elements;
  AWEFARM_DEMAND(n_e >= 1);  // TetherParams::validate() guarantees this
  TetherDrag<T> out;
  for (int k = 0; k < 3; ++k) {
    out.upper(k) = T(0.0);
    out.lower(k) = T(0.0);
  }
  const V3 dq = q_upper - q_lower;
  const V3 dv = v_upper - v_lower;
  for (int e = 0; e < n_e; ++e) {
    const double s_a = static_cast<double>(e) / n_e;
    const double s_b = static_cast<double>(e + 1) / n_e;
    const double s_mid = 0.5 * (s_a + s_b);  // s̄_e = (e + ½)/N_e
    V3 q_mid, v_mid, delta;
    for (int k = 0; k < 3; ++k) {
      q_mid(k) = q_lower(k) + s_mid * dq(k);  // (q_a + q_b)/2
      v_mid(k) = v_lower(k) + s_mid * dv(k);  // (v_a + v_b)/2
      delta(k) = (s_b - s_a) * dq(k);         // Δ = q_b − q_a
    }
    const T u_inf = wind_speed(wind, q_mid(2));
    V3 w;  // relative wind at the element midpoint
    w(0) = u_inf - v_mid(0);
    w(1) = -v_mid(1);
    w(2) = -v_mid(2);
    const T w_sq = w(0) * w(0) + w(1) * w(1) + w(2) * w(2);
    const T w_norm = sqrt(w_sq + kTetherSpeedEps);
    const T l_par = (delta(0) * w(0) + delta(1) * w(1) + delta(2) * w(2)) / w_norm;
    const T d_sq = delta(0) * delta(0) + delta(1) * delta(1) + delta(2) * delta(2);
    const T l_perp = sqrt(d_sq - l_par * l_par + kTetherPerpLengthEps);
    const T factor = 0.5 * isa_density(atm, q_mid(2)) * tether.cd * diameter * w_norm * l_perp;
    for (int k = 0; k < 3; ++k) {
      const T d_e = factor * w(k);
      out.upper(k) = out.upper(k) + s_mid * d_e;
      out.lower(k) = out.lower(k) + (1.0 - s_mid) * d_e;
    }
  }
  return out;
}

}  // namespace awefarm::physics
