#pragma once
/// @file atmosphere.hpp
/// International standard atmosphere (troposphere), docs/model-formulation.md §2.1, paper eq. for
/// ρ(z). Templated on the scalar type T (double or an AD scalar); no branches on T values.

#include <cmath>

#include "awefarm/physics/params.hpp"

namespace awefarm::physics {

/// ISA temperature T(z) = T_0 − T_L z [K] (docs/model-formulation.md §2.1).
/// @param z altitude above the ground station [m]
template <class T>
T isa_temperature(const AtmosphereParams& atm, const T& z) {
  return atm.t_ref - atm.lapse_rate * z;
}

/// ISA density ρ(z) = ρ_0 (T(z)/T_0)^(g/(T_L R) − 1) [kg/m^3] (docs/model-formulation.md §2.1;
/// paper Sec. III-A).
/// @param z altitude [m] (valid below ≈ 44 km, where T(z) > 0)
template <class T>
T isa_density(const AtmosphereParams& atm, const T& z) {
  using std::pow;
  const T theta = isa_temperature(atm, z) / atm.t_ref;  // T(z)/T_0 [-]
  return atm.rho_ref * pow(theta, atm.density_exponent());
}

/// ISA pressure p(z) = ρ(z) R T(z) [Pa] (docs/model-formulation.md §2.1, output only).
template <class T>
T isa_pressure(const AtmosphereParams& atm, const T& z) {
  return isa_density(atm, z) * atm.r_gas * isa_temperature(atm, z);
}

/// Dynamic viscosity by Sutherland's law μ(z) = μ_0 (T_0 + C_S)/(T + C_S) (T/T_0)^1.5
/// [kg/(m s)] (docs/model-formulation.md §2.1; unused with a constant tether C_D).
template <class T>
T isa_viscosity(const AtmosphereParams& atm, const T& z) {
  using std::pow;
  const T temp = isa_temperature(atm, z);
  return atm.mu_ref * (atm.t_ref + atm.c_sutherland) / (temp + atm.c_sutherland) *
         pow(temp / atm.t_ref, 1.5);
}

}  // namespace awefarm::physics
