#pragma once
// Consistent test points for S-AWES and M-AWES models: positions on the tether spheres,
// velocities satisfying ċ = 0, orthonormal rotation matrices; (ẋ, z) solved from the DAE.
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"

namespace awefarm::model::testing {

struct PointBuilder {
  const SystemModel& m;
  std::vector<double> v;
  explicit PointBuilder(const SystemModel& model) : m(model), v(model.layout().point_size(), 0.0) {}
  double* x() { return v.data() + m.layout().off_x(); }
  double* u() { return v.data() + m.layout().off_u(); }
  double* z() { return v.data() + m.layout().off_z(); }
  double* th() { return v.data() + m.layout().off_theta(); }
  double* p() { return v.data() + m.layout().off_p(); }
  void set3(double* base, int off, const Eigen::Vector3d& a) {
    for (int i = 0; i < 3; ++i) base[off + i] = a[i];
  }
  void set_R(int n, const Eigen::Matrix3d& R) {
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) x()[m.offsets().r[n] + 3 * c + k] = R(k, c);
  }
};

/// A random rotation: a flight-like attitude (e1 aft along −v, e3 roughly away from the
/// tether) perturbed by a small random rotation.
inline Eigen::Matrix3d attitude(const Eigen::Vector3d& vel, const Eigen::Vector3d& tether_dir,
                                std::mt19937_64& rng, double noise) {
  Eigen::Vector3d e1 = -vel.normalized();
  Eigen::Vector3d e3 = (tether_dir - tether_dir.dot(e1) * e1).normalized();
  Eigen::Vector3d e2 = e3.cross(e1);
  Eigen::Matrix3d R;
  R << e1, e2, e3;
  std::normal_distribution<double> nd(0, noise);
  const Eigen::Vector3d w(nd(rng), nd(rng), nd(rng));
  if (w.norm() > 0) R = R * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  return R;
}

/// Gravity only (aerodynamics and tether drag off), any altitude allowed: for the pendulum and
/// energy-conservation tests of the model and the simulator.
inline SystemParams no_forces(TetherEnergy energy) {
  SystemParams p;
  p.aerodynamics = false;
  p.tether_drag = false;
  p.options.tether_energy = energy;
  p.options.bounds.z_min = -1e4;
  return p;
}

/// Random consistent point (seeded): circular-orbit-like positions and velocities.
inline std::vector<double> random_point(const SystemModel& m, std::uint64_t seed, bool solve = true,
                                        const ModelFunctions* fns = nullptr) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  PointBuilder b(m);
  const auto& o = m.offsets();
  const auto& arch = m.architecture();
  const double lt = 300 + 200 * U(rng), elev = 0.4 + 0.5 * U(rng), azim = -0.5 + U(rng);
  const Eigen::Vector3d e(std::cos(elev) * std::cos(azim), std::cos(elev) * std::sin(azim),
                          std::sin(elev));
  const double dlt = -3 + 6 * U(rng);
  Eigen::Vector3d vt = Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
  vt -= vt.dot(e) * e;
  const bool single = arch.num_kites() == 1 && arch.num_nodes() == 2;
  vt = vt.normalized() * (single ? 25 + 10 * U(rng) : 2 * U(rng));
  const Eigen::Vector3d q1 = lt * e, v1 = vt + dlt * e;  // q1·v1 = l_t dl_t
  b.set3(b.x(), o.q[1], q1);
  b.set3(b.x(), o.dq[1], v1);
  b.x()[o.l_t] = lt;
  b.x()[o.dl_t] = dlt;
  const double ls = 15 + 10 * U(rng);
  if (o.l_s >= 0) b.th()[o.l_s] = ls;
  for (int k : arch.kites()) {
    Eigen::Vector3d qk = q1, vk = v1, dir = e;
    if (k != 1) {
      // Kite on the sphere of radius l_s about node 1, roughly in the plane normal to e.
      Eigen::Vector3d r(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
      r -= 0.8 * r.dot(e) * e;
      r = r.normalized();
      qk = q1 + ls * r;
      Eigen::Vector3d w =
          e * (20 + 10 * U(rng)) / ls + 0.2 * Eigen::Vector3d(U(rng), U(rng), U(rng));
      vk = v1 + w.cross(ls * r);  // (q_k − q1)·(v_k − v1) = 0
      dir = r;
    }
    b.set3(b.x(), o.q[k], qk);
    b.set3(b.x(), o.dq[k], vk);
    b.set_R(k, attitude(vk - Eigen::Vector3d(10, 0, 0), dir, rng, 0.05));
    b.set3(b.x(), o.omega[k], Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
    b.set3(b.x(), o.delta[k], 0.05 * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
    b.set3(b.u(), o.f_fict[k], 50 * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
    b.set3(b.u(), o.m_fict[k], 5 * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
    b.set3(b.u(), o.ddelta[k], 0.2 * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
  }
  b.u()[o.ddl_t] = -2 + 4 * U(rng);
  b.th()[o.diam_t] = 0.002 + 0.004 * U(rng);
  if (o.diam_s >= 0) b.th()[o.diam_s] = 0.001 + 0.002 * U(rng);
  b.th()[o.a] = 0.3 * U(rng);
  b.th()[o.radius] = 40 + 60 * U(rng);
  b.th()[o.elevation] = 0.5 + 0.4 * U(rng);
  b.th()[o.phi0] = U(rng) - 0.5;
  b.p()[o.gamma] = U(rng);
  for (int i = 0; i < m.layout().z.size(); ++i) b.z()[i] = 1 + 10 * U(rng);
  if (solve) {
    ModelFunctions local;
    if (!fns) {
      local = ModelFunctions::record(m);
      fns = &local;
    }
    solve_derivatives(m, fns->residual, b.v);
  }
  return b.v;
}

}  // namespace awefarm::model::testing
