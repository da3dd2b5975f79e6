#pragma once
// The AP2 S-AWES power-optimal orbit of scenarios/ap2_single_power.toml (awebox's AP2 example
// settings as far as the options allow) on a given grid: shared by the orbit and verification
// tests.
#include <numbers>
#include <string>

#include "awefarm/study/orbit.hpp"

namespace awefarm::study::testing {

inline OrbitProblem ap2_single_problem(int intervals, const std::string& name) {
  constexpr double kDeg = std::numbers::pi / 180;
  OrbitProblem p;
  p.name = name;
  p.architecture = model::ArchitectureKind::single;
  p.system.aircraft.delta_limits = physics::DeflectionLimitSet::ap2_settings;
  p.system.wind.u_ref = 10;
  p.system.tether.diameter = 0.002;
  auto& o = p.system.options;
  o.averaged_induction = false;
  o.flight_cylinder = false;
  o.no_overlap = false;
  o.beta_sign = physics::SideSlipSign::head;
  o.tether_energy = model::TetherEnergy::head;
  o.bounds.dl_t_min = -15;
  o.bounds.dl_t_max = 20;
  o.bounds.ddl_t_max = 2.4;
  o.bounds.omega_max = 50 * kDeg;
  o.bounds.rotation_max_angle = 40 * kDeg;
  p.ocp.n_intervals = intervals;
  p.ocp.objective = ocp::ObjectiveKind::average_power;
  p.ocp.phase_time_min = 5;
  p.ocp.phase_time_max = 50;
  p.fixed_tether_diameter = true;
  p.guess.l_t = 200;
  p.guess.elevation = 45 * kDeg;
  p.guess.cone = 15 * kDeg;
  p.guess.groundspeed = 15;
  p.guess.diam_t = 0.002;
  return p;
}

}  // namespace awefarm::study::testing
