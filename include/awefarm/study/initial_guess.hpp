#pragma once
/// @file initial_guess.hpp
/// Cold-start initial guess: a uniform circular orbit with constant tether length built from a
/// few physical parameters (docs/ocp-formulation.md §4), consistent with the tether constraints and
/// with orthonormal rotation matrices, and made consistent with the DAE by the multipliers λ and
/// the fictitious force and moment it would need (γ = 1 homotopy start).

#include <vector>

#include "awefarm/ocp/periodic_ocp.hpp"

namespace awefarm::study {

struct CircularOrbitParams {
  double l_t = 400.0;                     ///< main-tether length [m]
  double elevation = 0.6981317007977318;  ///< orbit axis elevation β = initial θe [rad] (40°)
  double cone = 0.2617993877991494;       ///< half cone angle of the loop about its axis [rad]
  double l_s = 20.0;                      ///< secondary-tether length (M-AWES) [m]
  double groundspeed = 25.0;              ///< v_g [m/s]
  int windings = 1;       ///< loops per cycle (the cycle lasts `windings` loop periods)
  bool clockwise = true;  ///< loop sense seen from the ground station (docs/ocp-formulation.md §4)
  double radius = 0.0;    ///< initial ground-circle radius R [m] (0: fit the loop + margin)
  double induction = 0.1;  ///< initial a [-]
  double diam_t = 0.004;   ///< [m]
  double diam_s = 0.003;   ///< [m]
  /// @throws InputError naming the field for non-physical values.
  void validate() const;
};

/// Loop radius r0, loop height h0 and the period of one loop [m], [m], [s].
struct OrbitGeometry {
  double r0, h0, period;
};
OrbitGeometry orbit_geometry(const model::Architecture& arch, const CircularOrbitParams& p);

/// The initial point (scaled NLP variables of `ocp`) for the orbit `p`.
std::vector<double> circular_orbit_guess(const ocp::PeriodicOcp& ocp, const CircularOrbitParams& p);

}  // namespace awefarm::study
