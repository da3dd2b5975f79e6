#pragma once
/// @file wind.hpp
/// Free-stream wind profiles u∞(z), docs/model-formulation.md §2.2, paper eq. for u∞(z). Templated
/// on T.

#include <Eigen/Core>
#include <cmath>

#include "awefarm/core/error.hpp"
#include "awefarm/physics/params.hpp"

namespace awefarm::physics {

/// Smoothed altitude z̃ = sqrt(z² + ε_z) [m], a smooth |z| (docs/model-formulation.md §2.2, §11.1).
template <class T>
T smoothed_altitude(const WindParams& wind, const T& z) {
  using std::sqrt;
  return sqrt(z * z + wind.eps_z);
}

/// Free-stream wind speed u∞(z) [m/s] along +x (docs/model-formulation.md §2.2):
/// power: u_ref (z̃/z_ref)^c_f (paper); log: u_ref log(z̃/z0)/log(z_ref/z0) (the base of the
/// logarithm cancels, awebox writes log10); uniform: u_ref.
/// @param z altitude [m]
template <class T>
T wind_speed(const WindParams& wind, const T& z) {
  using std::log;
  using std::pow;
  switch (wind.model) {  // branch on an option, not on a T value
    case WindModel::power:
      return wind.u_ref * pow(smoothed_altitude(wind, z) / wind.z_ref, wind.exp_ref);
    case WindModel::log:
      return wind.u_ref * log(smoothed_altitude(wind, z) / wind.z0) /
             std::log(wind.z_ref / wind.z0);
    case WindModel::uniform:
      return T(wind.u_ref);
  }
  AWEFARM_DEMAND(false);  // unreachable: all enumerators handled
  return T(0.0);
}

/// Wind vector u_w(z) = u∞(z) e_x [m/s] in the earth frame (docs/model-formulation.md §2.2).
template <class T>
Eigen::Matrix<T, 3, 1> wind_velocity(const WindParams& wind, const T& z) {
  Eigen::Matrix<T, 3, 1> u_w_E;
  u_w_E(0) = wind_speed(wind, z);
  u_w_E(1) = T(0.0);
  u_w_E(2) = T(0.0);
  return u_w_E;
}

}  // namespace awefarm::physics
