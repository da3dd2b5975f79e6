#include "awefarm/sim/initial_state.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/physics/aero.hpp"
#include "awefarm/physics/wind.hpp"

namespace awefarm::sim {

void InitialState::validate() const {
  constexpr double kPi = std::numbers::pi;
  require(std::isfinite(tether_length) && tether_length > 0, "initial.tether_length", tether_length,
          "must be > 0 [m]");
  require(std::isfinite(elevation) && std::abs(elevation) < kPi / 2, "initial.elevation", elevation,
          "must be in (-90, 90) deg");
  require(std::isfinite(azimuth), "initial.azimuth", azimuth, "must be finite");
  require(std::isfinite(ground_speed) && ground_speed >= 0, "initial.ground_speed", ground_speed,
          "must be >= 0 [m/s]");
  require(std::isfinite(heading), "initial.heading", heading, "must be finite");
  require(std::isfinite(reel_speed), "initial.reel_speed", reel_speed, "must be finite [m/s]");
  require(std::isfinite(angle_of_attack) && std::abs(angle_of_attack) < kPi / 4,
          "initial.angle_of_attack", angle_of_attack, "must be in (-45, 45) deg");
  require(std::isfinite(secondary_length) && secondary_length > 0, "initial.secondary_length",
          secondary_length, "must be > 0 [m]");
  require(std::isfinite(cone_angle) && cone_angle > 0 && cone_angle <= kPi / 2,
          "initial.cone_angle", cone_angle, "must be in (0, 90] deg");
  require(std::isfinite(loop_rate), "initial.loop_rate", loop_rate, "must be finite [rad/s]");
  require(std::isfinite(phase), "initial.phase", phase, "must be finite");
  require(std::isfinite(diam_t) && diam_t > 0, "tether.diameter", diam_t, "must be > 0 [m]");
  require(std::isfinite(diam_s) && diam_s > 0, "tether.secondary_diameter", diam_s,
          "must be > 0 [m]");
  require(std::isfinite(induction) && induction >= 0 && induction < 1, "initial.induction",
          induction, "must be in [0, 1)");
}

std::vector<double> initial_point(const model::SystemModel& m, const model::ModelFunctions& fns,
                                  const InitialState& s, std::span<const double> u0) {
  s.validate();
  const auto& L = m.layout();
  const auto& o = m.offsets();
  const auto& arch = m.architecture();
  if (!u0.empty() && static_cast<int>(u0.size()) != L.u.size())
    throw InputError("controls", fmt::format("{} entries", u0.size()),
                     fmt::format("expected n_u = {} entries", L.u.size()));
  std::vector<double> pt(L.point_size(), 0.0);
  double* x = pt.data() + L.off_x();
  double* th = pt.data() + L.off_theta();
  auto set3 = [](double* base, int off, const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) base[off + i] = v[i];
  };
  using Eigen::Vector3d;
  const double ce = std::cos(s.elevation), se = std::sin(s.elevation);
  const double ca = std::cos(s.azimuth), sa = std::sin(s.azimuth);
  // Spherical basis at node 1: radial e_r, azimuthal e_az, elevation e_el (orthonormal).
  const Vector3d e_r(ce * ca, ce * sa, se), e_az(-sa, ca, 0), e_el(-se * ca, -se * sa, ce);
  const double lt = s.tether_length;
  const Vector3d q1 = lt * e_r;
  // ċ_main = q1·q̇1 − l_t l̇_t = 0 (docs/model-formulation.md §5.2): the radial speed equals the reel
  // speed.
  const Vector3d v1 = s.ground_speed * (std::cos(s.heading) * e_az + std::sin(s.heading) * e_el) +
                      s.reel_speed * e_r;
  set3(x, o.q[1], q1);
  set3(x, o.dq[1], v1);
  x[o.l_t] = lt;
  x[o.dl_t] = s.reel_speed;
  th[o.diam_t] = s.diam_t;
  if (o.l_s >= 0) th[o.l_s] = s.secondary_length;
  if (o.diam_s >= 0) th[o.diam_s] = s.diam_s;
  th[o.a] = s.induction;
  th[o.radius] = std::max(L.theta.block("ell_radius").lb[0], 50.0);
  th[o.elevation] = std::clamp(s.elevation, L.theta.block("ell_elevation").lb[0],
                               L.theta.block("ell_elevation").ub[0]);
  th[o.phi0] = 0.0;

  const int nk = arch.num_kites();
  int kite_index = 0;
  for (int k : arch.kites()) {
    Vector3d qk = q1, vk = v1, dir = e_r, omega_E = Vector3d::Zero();
    if (k != 1) {
      AWEFARM_DEMAND(arch.parent(k) == 1);  // the CLI's architectures: kites on node 1
      // Cone about e_r: Δ = l_s (cos ψ e_r + sin ψ (cos φ e_az + sin φ e_el)); rigid rotation
      // about e_r with the loop rate keeps ‖Δ‖ = l_s, so Δ·Δ̇ = 0 (ċ_j = 0,
      // docs/model-formulation.md §5.2).
      const double phi = s.phase + 2 * std::numbers::pi * kite_index / nk;
      const double psi = s.cone_angle;
      const Vector3d d =
          s.secondary_length *
          (std::cos(psi) * e_r + std::sin(psi) * (std::cos(phi) * e_az + std::sin(phi) * e_el));
      omega_E = s.loop_rate * e_r;
      qk = q1 + d;
      vk = v1 + omega_E.cross(d);
      dir = d.normalized();
    }
    ++kite_index;
    set3(x, o.q[k], qk);
    set3(x, o.dq[k], vk);
    // Attitude (docs/model-formulation.md §3.1: e1 aft, e2 right wing, e3 up): e1 along the
    // apparent wind (§3.2), e3 towards `dir` orthogonal to e1, then rotated by α about e2 (§3.3).
    const Vector3d u_air = physics::apparent_velocity<double>(m.params().wind, qk, vk, s.induction);
    Vector3d e1 = u_air.norm() > 1e-6 ? u_air.normalized() : -e_az;
    Vector3d e3 = dir - dir.dot(e1) * e1;
    if (e3.norm() < 1e-6)
      throw InputError("initial", "apparent wind along the tether",
                       "the kite attitude is undefined: give a ground speed or heading that "
                       "moves the kite across the wind");
    e3.normalize();
    const double a = s.angle_of_attack;
    const Vector3d e1a = std::cos(a) * e1 - std::sin(a) * e3;
    const Vector3d e3a = std::sin(a) * e1 + std::cos(a) * e3;
    const Vector3d e2 = e3a.cross(e1a);
    Eigen::Matrix3d R;
    R << e1a, e2, e3a;
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) x[o.r[k] + 3 * c + i] = R(i, c);  // column-major vec(R)
    set3(x, o.omega[k], R.transpose() * omega_E);  // body rates of the rigid loop (§5.4)
  }
  if (!u0.empty()) std::copy(u0.begin(), u0.end(), pt.begin() + L.off_u());
  pt[L.off_p() + o.gamma] = 0.0;
  for (int i = 0; i < L.z.size(); ++i) pt[L.off_z() + i] = 1.0;
  model::solve_derivatives(m, fns.residual, pt);
  return pt;
}

}  // namespace awefarm::sim
