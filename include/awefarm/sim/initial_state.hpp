#pragma once
/// @file initial_state.hpp
/// A consistent initial point of the DAE from a compact physical description (tether length,
/// elevation, azimuth, ground speed; for M-AWES the secondary-tether cone and loop rate): the
/// positions lie on the tether spheres (c_j = 0), the velocities satisfy ċ_j = 0, the rotation
/// matrices are orthonormal (docs/model-formulation.md §5.6), and (ẋ, z) are solved from F = 0.

#include <span>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"

namespace awefarm::sim {

/// Initial flight state (SI units, angles in rad). Earth frame: x downwind, z up
/// (docs/model-formulation.md §2.2).
struct InitialState {
  double tether_length = 400.0;  ///< main-tether length l_t = ‖q1‖ [m]
  double elevation = 0.5;        ///< elevation of node 1 above the ground plane [rad]
  double azimuth = 0.0;          ///< azimuth of node 1 from the wind direction +x [rad]
  /// Speed of node 1 (the kite of S-AWES, the juncture of M-AWES) across the tether [m/s].
  double ground_speed = 30.0;
  /// Direction of that velocity in the tangent plane, from the azimuthal direction
  /// (−sin φ, cos φ, 0) towards "up" (elevation direction) [rad].
  double heading = 0.0;
  double reel_speed = 0.0;  ///< l̇_t [m/s] (q̇1 gets the radial part l̇_t q1/l_t)
  /// Angle of attack the kites start with relative to the apparent wind [rad] (body e1 along
  /// the apparent wind rotated by α about e2; e3 towards the tether direction away from the
  /// parent node).
  double angle_of_attack = 0.0;
  // ---- M-AWES only ----
  double secondary_length = 20.0;  ///< l_s [m]
  /// Half-angle of the cone swept by the secondary tethers around the main-tether direction
  /// [rad] (π/2: the kites fly in the plane normal to the main tether).
  double cone_angle = 1.2;
  double loop_rate = 1.0;  ///< angular rate of the kites about node 1, about +q1 [rad/s]
  double phase = 0.0;      ///< angle of the first kite on its circle [rad] (others evenly spaced)
  // ---- parameters θ ----
  double diam_t = 0.004;   ///< main-tether diameter [m]
  double diam_s = 0.002;   ///< secondary-tether diameter [m]
  double induction = 0.0;  ///< average induction factor a [-] (paper Sec. III-B)

  /// @throws InputError ("initial.<field>") for non-physical values.
  void validate() const;
};

/// Builds the point [ẋ, x, u, z, θ, p]: x from `s`, u = `u0` (layout().u order; empty: zeros),
/// θ from `s` (ellipse entries at neutral values: they do not enter F), p: γ = 0 (no
/// fictitious forces), and (ẋ, z) solved with model::solve_derivatives.
/// @throws InputError for invalid `s` or a u0 of the wrong size;
/// @throws SolverError if the DAE cannot be solved for (ẋ, z) at this point.
std::vector<double> initial_point(const model::SystemModel& model, const model::ModelFunctions& fns,
                                  const InitialState& s, std::span<const double> u0 = {});

}  // namespace awefarm::sim
