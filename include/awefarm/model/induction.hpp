#pragma once
/// @file induction.hpp
/// The averaged induction relation of paper Sec. III-B, one implementation for the OCP's row
/// (T = ad::Var) and for the check after a solve (T = double); docs/model-formulation.md §8.

namespace awefarm::model {

/// Momentum balance F̄_t − 4a(1 − a) Σ_k A_s,k with F̄_t = I_F/T (paper eq. (9)) and
/// Σ_k A_s,k = I_A (paper eq. (8)): `force_integral` I_F = ∫₀^T_ro F_t dt [N s], `period`
/// T = T_ro + T_ri [s], the induction factor a [-], `area_integral` I_A [N] (the swept area
/// weighted by the dynamic pressure, so both terms are forces). Zero on a consistent orbit.
template <class T>
T induction_balance(const T& force_integral, const T& period, const T& a, const T& area_integral) {
  return force_integral / period - 4.0 * a * (1.0 - a) * area_integral;
}

}  // namespace awefarm::model
