#include "awefarm/study/initial_guess.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/physics/wind.hpp"

namespace awefarm::study {

void CircularOrbitParams::validate() const {
  require(l_t > 0, "guess.l_t", l_t, "must be > 0 [m]");
  require(elevation > 0 && elevation < std::numbers::pi / 2, "guess.elevation_deg",
          elevation * 180 / std::numbers::pi, "must be in (0, 90)");
  require(cone > 0 && cone < std::numbers::pi / 2, "guess.cone_deg", cone * 180 / std::numbers::pi,
          "must be in (0, 90)");
  require(l_s > 0, "guess.l_s", l_s, "must be > 0 [m]");
  require(groundspeed > 0, "guess.groundspeed", groundspeed, "must be > 0 [m/s]");
  require(windings >= 1 && windings <= 10, "guess.windings", windings, "must be in [1, 10]");
  require(radius >= 0, "guess.radius", radius, "must be >= 0 [m] (0: automatic)");
  require(induction >= 0 && induction < 1, "guess.induction", induction, "must be in [0, 1)");
  require(diam_t > 0, "guess.diam_t", diam_t, "must be > 0 [m]");
  require(diam_s > 0, "guess.diam_s", diam_s, "must be > 0 [m]");
}

OrbitGeometry orbit_geometry(const model::Architecture& arch, const CircularOrbitParams& p) {
  // Hypotenuse l_t (S-AWES) or l_s (M-AWES); r0 = L sin(cone), h0 = L cos(cone)
  // (docs/ocp-formulation.md §4.1).
  const double L = arch.has_secondary_tethers() ? p.l_s : p.l_t;
  const double r0 = L * std::sin(p.cone), h0 = L * std::cos(p.cone);
  return {r0, h0, 2 * std::numbers::pi * r0 / p.groundspeed};
}

std::vector<double> circular_orbit_guess(const ocp::PeriodicOcp& ocp,
                                         const CircularOrbitParams& p) {
  p.validate();
  const auto& m = ocp.model();
  const auto& arch = m.architecture();
  const auto& o = m.offsets();
  const auto& L = m.layout();
  const auto& sc = ocp.scales();
  const int N = ocp.options().n_intervals, d = ocp.options().degree;
  const auto geo = orbit_geometry(arch, p);
  // `windings` loops of period geo.period per cycle T0.
  const double T0 = p.windings * geo.period, omega = 2 * std::numbers::pi * p.windings / T0;
  // Reel-out: the grid's share of the loop for one or two kites; for N ≥ 3 kites the share 1/N
  // of the loop, the width of each kite's sector (docs/ocp-formulation.md §4.3).
  const int nk = arch.num_kites();
  const double t_ro = nk >= 3 ? T0 / nk : T0 * ocp.n_reel_out() / N, t_ri = T0 - t_ro;
  const double s = p.clockwise ? 1.0 : -1.0;
  // Orbit frame (docs/ocp-formulation.md §4.2): axis n, ê_y, ê_z; ψ(t) = ω t; o(ψ) = ê_z cos ψ − s
  // ê_y sin ψ.
  const double be = p.elevation;
  const Eigen::Vector3d n(std::cos(be), 0, std::sin(be)), ey(0, 1, 0),
      ez(-std::sin(be), 0, std::cos(be));
  const Eigen::Vector3d base =
      arch.has_secondary_tethers() ? Eigen::Vector3d(p.l_t * n) : Eigen::Vector3d::Zero();

  std::vector<double> w(ocp.num_variables(), 0.0);
  auto set = [&](int idx, double si) { w[idx] = si / sc[idx]; };
  // θ
  auto set_theta = [&](int offset, double v) {  // offset −1: not in this architecture's θ
    if (offset >= 0) set(ocp.idx_theta(offset), v);
  };
  set_theta(o.diam_t, p.diam_t);
  set_theta(o.diam_s, p.diam_s);
  set_theta(o.l_s, p.l_s);
  set_theta(o.a, p.induction);
  const double margin = m.params().aircraft.b_ref;
  const double R0 = p.radius > 0 ? p.radius : 1.3 * (geo.r0 + margin) / std::sin(be) + margin;
  set_theta(o.radius, R0);
  set_theta(o.elevation, be);
  // No-overlap half-plane (paper eq. (13)): kite 2 sweeps ŷ ≤ 0 during reel-out for the
  // clockwise orbit, so φ0 = s π/2 makes ẑ cos φ0 − ŷ sin φ0 = −s ŷ ≥ 0. N ≥ 3 kites: kite i
  // sweeps the angles π/2 + s(ψ + 2πi/N) (measured from +ŷ towards +ẑ) on reel-out, so its sector
  // [φ0 + 2πi/N, φ0 + 2π(i+1)/N] starts at φ0 = π/2 (clockwise) or π/2 − 2π/N
  // (docs/ocp-formulation.md §4.3).
  set_theta(o.phi0, nk >= 3 ? std::numbers::pi / 2 - (p.clockwise ? 0.0 : 2 * std::numbers::pi / nk)
                            : s * std::numbers::pi / 2);
  set(ocp.idx_t_phase(0), t_ro);
  set(ocp.idx_t_phase(1), t_ri);

  // States at the collocation points.
  const auto& kites = arch.kites();
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      const double t = ocp.time(k, j, t_ro, t_ri);
      if (arch.has_secondary_tethers())
        for (int i = 0; i < 3; ++i) set(ocp.idx_x(k, j, o.q[1] + i), base[i]);  // dq10 = 0
      for (std::size_t kk = 0; kk < kites.size(); ++kk) {
        const int kite = kites[kk];
        // Kites 2π/N apart; for N ≥ 3 kite i leads by s 2πi/N so that it flies sector i
        // (the paper's pair by π either way).
        const double spacing = 2 * std::numbers::pi * kk / kites.size();
        const double psi = omega * t + (nk >= 3 ? s * spacing : spacing);
        const Eigen::Vector3d ov = ez * std::cos(psi) - s * ey * std::sin(psi);
        const Eigen::Vector3d dov = -ez * std::sin(psi) - s * ey * std::cos(psi);
        const Eigen::Vector3d q = base + geo.r0 * ov + geo.h0 * n;
        const Eigen::Vector3d v = geo.r0 * omega * dov;
        // Attitude (docs/ocp-formulation.md §4.5, 'aero_validity'): e1 along the apparent wind, e2
        // = e_n × e1 with e_n along the tether segment of the kite, e3 = e1 × e2.
        const double uinf = physics::wind_speed(m.params().wind, q.z());
        const Eigen::Vector3d e1 = (Eigen::Vector3d(uinf, 0, 0) - v).normalized();
        const Eigen::Vector3d en =
            (q - (arch.parent(kite) == 0 ? Eigen::Vector3d::Zero() : base)).normalized();
        const Eigen::Vector3d e2 = en.cross(e1).normalized();
        const Eigen::Vector3d e3 = e1.cross(e2);
        Eigen::Matrix3d R;
        R << e1, e2, e3;
        const Eigen::Vector3d w_body =
            R.transpose() * (s * omega * n);  // frame turns with the loop
        for (int i = 0; i < 3; ++i) {
          set(ocp.idx_x(k, j, o.q[kite] + i), q[i]);
          set(ocp.idx_x(k, j, o.dq[kite] + i), v[i]);
          set(ocp.idx_x(k, j, o.omega[kite] + i), w_body[i]);
        }
        for (int c = 0; c < 3; ++c)
          for (int i = 0; i < 3; ++i) set(ocp.idx_x(k, j, o.r[kite] + 3 * c + i), R(i, c));
      }
      set(ocp.idx_x(k, j, o.l_t), p.l_t);
      set(ocp.idx_x(k, j, o.dl_t), 0.0);
    }

  // Multipliers and fictitious inputs that make the guess satisfy the DAE at γ = 1: λ from the
  // least-squares force balance without fictitious inputs, then f_fict, m_fict absorb the rest
  // (averaged over the interval: controls are piecewise constant).
  const int nz = L.z.size();
  const int n_trans = 3 * (arch.num_nodes() - 1);
  const auto& F = m;  // residual in double
  std::vector<double> r(m.num_residuals()), r2(m.num_residuals());
  for (int k = 0; k < N; ++k) {
    std::vector<Eigen::Vector3d> f_sum(arch.num_nodes(), Eigen::Vector3d::Zero()),
        m_sum(arch.num_nodes(), Eigen::Vector3d::Zero());
    for (int j = 1; j <= d; ++j) {
      auto pt = ocp.point(w, k, j);
      pt[L.off_p() + o.gamma] = 1.0;
      for (int i = 0; i < nz; ++i) pt[L.off_z() + i] = 0.0;
      F.residual(pt.data(), r.data());
      // Translational rows are affine in λ: column i = residual(λ = e_i) − residual(0).
      Eigen::MatrixXd A(n_trans, nz);
      for (int i = 0; i < nz; ++i) {
        pt[L.off_z() + i] = 1.0;
        F.residual(pt.data(), r2.data());
        for (int row = 0; row < n_trans; ++row) A(row, i) = r2[row] - r[row];
        pt[L.off_z() + i] = 0.0;
      }
      Eigen::VectorXd b(n_trans);
      for (int row = 0; row < n_trans; ++row) b[row] = -r[row];
      Eigen::VectorXd lam = A.colPivHouseholderQr().solve(b);
      for (int i = 0; i < nz; ++i) {
        const double v = std::max(lam[i], 1e-3 * sc[ocp.idx_z(k, j, i)]);
        pt[L.off_z() + i] = v;
        set(ocp.idx_z(k, j, i), v);
      }
      F.residual(pt.data(), r.data());
      // Row order (docs/model-formulation.md §5.7): translation per node, constraints, rotation per
      // kite.
      const int row_rot = n_trans + (arch.num_nodes() - 1);
      for (std::size_t kk = 0; kk < kites.size(); ++kk) {
        const int kite = kites[kk];
        const int tr = 3 * (kite - 1);
        for (int i = 0; i < 3; ++i) {
          f_sum[kite][i] += r[tr + i];  // F = … − γ f_fict ⇒ f_fict = F|_0
          m_sum[kite][i] += r[row_rot + 3 * static_cast<int>(kk) + i];
        }
      }
    }
    for (int kite : kites)
      for (int i = 0; i < 3; ++i) {
        set(ocp.idx_u(k, o.f_fict[kite] + i), f_sum[kite][i] / d);
        set(ocp.idx_u(k, o.m_fict[kite] + i), m_sum[kite][i] / d);
      }
  }
  return w;
}

}  // namespace awefarm::study
