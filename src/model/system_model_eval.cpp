// Templated point functions of SystemModel (docs/model-formulation.md §3–§10), instantiated for
// double and ad::Var. Formulas carry their section of docs/model-formulation.md; docs/model.md
// explains the choices.
#include <array>
#include <cmath>
#include <numbers>

#include "awefarm/ad/eigen.hpp"
#include "awefarm/ad/forward_dual.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/model/system_model.hpp"
#include "awefarm/physics/aero.hpp"
#include "awefarm/physics/tether.hpp"

namespace awefarm::model {
namespace {

template <class S>
using A3 = std::array<S, 3>;
template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;

template <class S>
S dot(const A3<S>& a, const A3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// ------------------------------------------------------------------------------------------------
// Lagrangian energy terms (docs/model-formulation.md §5.1, §5.8). Each term involves an upper node
// n and its parent p (p = 0: the ground, fixed at the origin) and is evaluated on nested dual
// numbers to obtain d/dt(∂T/∂q̇) and ∂(T − V)/∂q exactly, as expressions of the recording scalar.

enum class TermKind { kite, main_tether, secondary, winch };

struct Term {
  TermKind kind;
  int n, p;
  bool potential = true;  ///< false where the P22 code drops the segment potential (§5.8.3)
};

template <class S>
struct TermArgs {
  A3<S> qn, vn, qp, vp;  ///< positions and velocities of the two nodes (qp = vp = 0 on the ground)
  S lt, dlt;             ///< main-tether length and speed
  S diam;                ///< segment diameter
  S ls;                  ///< secondary-tether length
};

template <class S>
S segment_length(const TermArgs<S>& a) {
  using std::sqrt;
  const A3<S> d{a.qn[0] - a.qp[0], a.qn[1] - a.qp[1], a.qn[2] - a.qp[2]};
  return sqrt(dot(d, d));
}

template <class S>
S term_kinetic(const Term& t, const TermArgs<S>& a, const SystemParams& P) {
  const bool head = P.options.tether_energy == TetherEnergy::head;
  switch (t.kind) {
    case TermKind::kite:  // ½ m_K |q̇|² (§5.1)
      return (0.5 * P.aircraft.m_k) * dot(a.vn, a.vn);
    case TermKind::main_tether: {
      // Rod with linear velocity profile; lower end moves with the reeled material,
      // v_0 = (q̇1·ê)ê, ê = q1/‖q1‖ (HEAD) or q1/l_t (P22) (§5.1, §5.8.1).
      const S len = head ? segment_length(a) : a.lt;
      const S m = P.tether.rho * physics::tether_cross_section(a.diam) * len;
      const A3<S> e{a.qn[0] / len, a.qn[1] / len, a.qn[2] / len};
      const S s = dot(a.vn, e);
      const A3<S> v0{s * e[0], s * e[1], s * e[2]};
      return (m / 6.0) * (dot(a.vn, a.vn) + dot(v0, v0) + dot(a.vn, v0));
    }
    case TermKind::secondary: {
      const S len = head ? segment_length(a) : a.ls;
      const S m = P.tether.rho * physics::tether_cross_section(a.diam) * len;
      return (m / 6.0) * (dot(a.vn, a.vn) + dot(a.vp, a.vp) + dot(a.vn, a.vp));
    }
    case TermKind::winch: {  // P22 ground station: ½ m_gs ((q̇1·q1)/l_t)² (§5.8.4)
      const S s = dot(a.vn, a.qn) / a.lt;
      return (0.5 * P.options.winch_mass) * s * s;
    }
  }
  return S(0.0);
}

template <class S>
S term_potential(const Term& t, const TermArgs<S>& a, const SystemParams& P) {
  if (!P.gravity || !t.potential) return S(0.0);
  const double g = P.atmosphere.g;
  const bool head = P.options.tether_energy == TetherEnergy::head;
  switch (t.kind) {
    case TermKind::kite:
      return (g * P.aircraft.m_k) * a.qn[2];
    case TermKind::main_tether: {  // g m (z_n + z_0)/2, z_0 = 0
      const S len = head ? segment_length(a) : a.lt;
      const S m = P.tether.rho * physics::tether_cross_section(a.diam) * len;
      return (0.5 * g) * m * a.qn[2];
    }
    case TermKind::secondary: {
      const S len = head ? segment_length(a) : a.ls;
      const S m = P.tether.rho * physics::tether_cross_section(a.diam) * len;
      return (0.5 * g) * m * (a.qn[2] + a.qp[2]);
    }
    case TermKind::winch:
      return S(0.0);
  }
  return S(0.0);
}

/// Energy terms of the system (docs/model-formulation.md §5.1; P22 rules §5.8.3–4).
std::vector<Term> energy_terms(const Architecture& arch, const SystemParams& P) {
  std::vector<Term> terms;
  const bool p22 = P.options.tether_energy == TetherEnergy::p22;
  for (int n = 1; n < arch.num_nodes(); ++n) {
    Term seg{n == 1 ? TermKind::main_tether : TermKind::secondary, n, arch.parent(n)};
    // P22: the potential of the segment below a kite is dropped (as coded in 2022).
    seg.potential = !(p22 && arch.is_kite(n));
    terms.push_back(seg);
    if (arch.is_kite(n)) terms.push_back(Term{TermKind::kite, n, arch.parent(n)});
  }
  if (p22 && P.options.winch_mass > 0) terms.push_back(Term{TermKind::winch, 1, 0});
  return terms;
}

template <class T>
struct PointAccess {
  const SystemModel& m;
  const T* xd;
  const T* x;
  const T* u;
  const T* z;
  const T* th;
  const T* p;
  PointAccess(const SystemModel& model, const T* in)
      : m(model),
        xd(in + model.layout().off_xdot()),
        x(in + model.layout().off_x()),
        u(in + model.layout().off_u()),
        z(in + model.layout().off_z()),
        th(in + model.layout().off_theta()),
        p(in + model.layout().off_p()) {}
  const SystemModel::Offsets& o() const { return m.offsets(); }
  static A3<T> a3(const T* v, int off) {
    if (off < 0) return {T(0.0), T(0.0), T(0.0)};
    return {v[off], v[off + 1], v[off + 2]};
  }
  A3<T> q(int n) const { return n == 0 ? A3<T>{T(0.0), T(0.0), T(0.0)} : a3(x, o().q[n]); }
  A3<T> dq(int n) const { return n == 0 ? A3<T>{T(0.0), T(0.0), T(0.0)} : a3(x, o().dq[n]); }
  A3<T> ddq(int n) const { return n == 0 ? A3<T>{T(0.0), T(0.0), T(0.0)} : a3(xd, o().dq[n]); }
  V3<T> v3(const A3<T>& a) const { return V3<T>(a[0], a[1], a[2]); }
  M3<T> R(int n) const {  // vec(R) column-major (model.md conventions)
    M3<T> r;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) r(k, c) = x[o().r[n] + 3 * c + k];
    return r;
  }
  M3<T> dR(int n) const {
    M3<T> r;
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) r(k, c) = xd[o().r[n] + 3 * c + k];
    return r;
  }
  T lt() const { return x[o().l_t]; }
  T dlt() const { return x[o().dl_t]; }
  T ddlt() const { return u[o().ddl_t]; }
  T diam(int n) const { return n == 1 ? th[o().diam_t] : th[o().diam_s]; }
  T ls() const { return o().l_s >= 0 ? th[o().l_s] : T(0.0); }
  T seg_len_var(int n) const { return n == 1 ? lt() : ls(); }  ///< ℓ_j (length variable)
  T gamma() const { return p[o().gamma]; }
  T induction() const { return m.params().options.averaged_induction ? th[o().a] : T(0.0); }
  /// Tether length used for mass and tension: ‖q_n − q_p‖ (HEAD) or ℓ_j (P22) (§4.1).
  T seg_len(int n) const {
    using std::sqrt;
    if (m.params().options.tether_energy == TetherEnergy::p22) return seg_len_var(n);
    const auto a = q(n), b = q(m.architecture().parent(n));
    const A3<T> d{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrt(dot(d, d));
  }
};

/// Lifts the term's inputs to nested duals: time tangent q → q̇ → q̈, l_t → l̇_t → l̈_t; the outer
/// tangent seeds component k of the velocity (seed_v) or the position (seed_q) of `node`.
template <class S, class T, class Lift>
TermArgs<S> lift_args(const PointAccess<T>& P, const Term& t, Lift lift) {
  TermArgs<S> a;
  const auto qn = P.q(t.n), vn = P.dq(t.n), an = P.ddq(t.n);
  const auto qp = P.q(t.p), vp = P.dq(t.p), ap = P.ddq(t.p);
  for (int k = 0; k < 3; ++k) {
    a.qn[k] = lift(qn[k], vn[k], t.n, k, false);
    a.vn[k] = lift(vn[k], an[k], t.n, k, true);
    a.qp[k] = lift(qp[k], vp[k], t.p, k, false);
    a.vp[k] = lift(vp[k], ap[k], t.p, k, true);
  }
  a.lt = lift(P.lt(), P.dlt(), -1, 0, false);
  a.dlt = lift(P.dlt(), P.ddlt(), -1, 0, false);
  const T d = t.kind == TermKind::kite || t.kind == TermKind::winch ? T(0.0) : P.diam(t.n);
  a.diam = lift(d, T(0.0), -1, 0, false);
  a.ls = lift(P.ls(), T(0.0), -1, 0, false);
  return a;
}

template <class T>
V3<T> to_v3(const A3<T>& a) {
  return V3<T>(a[0], a[1], a[2]);
}

}  // namespace

template <class T>
void SystemModel::residual(const T* in, T* out) const {
  using D1 = ad::Dual<T>;
  using D2 = ad::Dual<D1>;
  const PointAccess<T> P(*this, in);
  const auto& opt = params_.options;
  const int nn = arch_.num_nodes();
  int row = 0;

  // ---- generalized Lagrange terms d/dt(∂T/∂q̇) − ∂T/∂q + ∂V/∂q per node (§5.3) ----
  std::vector<A3<T>> lhs(nn, A3<T>{T(0.0), T(0.0), T(0.0)});
  for (const Term& t : energy_terms(arch_, params_)) {
    for (int node : {t.n, t.p}) {
      if (node == 0) continue;
      for (int k = 0; k < 3; ++k) {
        // d/dt ∂T/∂v_{node,k}: outer tangent on the velocity, inner tangent along time.
        const auto a2 =
            lift_args<D2>(P, t, [&](const T& v, const T& vdot, int nd, int kk, bool is_vel) {
              const T seed = (is_vel && nd == node && kk == k) ? T(1.0) : T(0.0);
              return D2(D1(v, vdot), D1(seed, T(0.0)));
            });
        const D2 kin = term_kinetic(t, a2, params_);
        // ∂(T − V)/∂q_{node,k}: one tangent on the position.
        const auto a1 = lift_args<D1>(P, t, [&](const T& v, const T&, int nd, int kk, bool is_vel) {
          return D1(v, (!is_vel && nd == node && kk == k) ? T(1.0) : T(0.0));
        });
        const D1 lag = term_kinetic(t, a1, params_) - term_potential(t, a1, params_);
        lhs[node][k] = lhs[node][k] + kin.d.d - lag.d;
      }
    }
  }

  // ---- generalized forces: aerodynamics, fictitious forces, tether drag, momentum (§5.3) ----
  std::vector<V3<T>> force(nn, V3<T>(T(0.0), T(0.0), T(0.0)));
  std::vector<V3<T>> moment(nn, V3<T>(T(0.0), T(0.0), T(0.0)));
  const T a_ind = P.induction();
  for (int k : arch_.kites()) {
    if (params_.aerodynamics) {
      V3<T> omega, delta;
      for (int i = 0; i < 3; ++i) {
        omega(i) = P.x[off_.omega[k] + i];
        delta(i) = P.x[off_.delta[k] + i];
      }
      const auto aero =
          physics::kite_aero(params_.aircraft, params_.atmosphere, params_.wind, to_v3(P.q(k)),
                             to_v3(P.dq(k)), P.R(k), omega, delta, a_ind, opt.beta_sign);
      force[k] += aero.f_earth;  // F_earth = R D F_control (§3.6)
      moment[k] += aero.m_body;  // M_body = D M_control
    }
    const T g = P.gamma();
    for (int i = 0; i < 3; ++i) {  // γ f_fict (earth), γ m_fict (body) (§11.2)
      force[k](i) += g * P.u[off_.f_fict[k] + i];
      moment[k](i) += g * P.u[off_.m_fict[k] + i];
    }
  }
  if (params_.tether_drag) {
    for (int n = 1; n < nn; ++n) {
      const int p = arch_.parent(n);
      const auto drag = physics::tether_drag_multi(params_.tether, params_.atmosphere, params_.wind,
                                                   to_v3(P.q(n)), to_v3(P.q(p)), to_v3(P.dq(n)),
                                                   to_v3(P.dq(p)), P.diam(n));
      force[n] += drag.upper;             // §4.2: upper share to the upper node
      if (p > 0) force[p] += drag.lower;  // the ground's share is discarded
    }
  }
  {  // Open-system momentum correction of the reeled main tether M_1 = ṁ q̇1 (§5.3, §5.8.5).
    using std::sqrt;
    const auto q1 = P.q(1), v1 = P.dq(1);
    const T rho_a = params_.tether.rho * physics::tether_cross_section(P.diam(1));
    const T mdot = opt.tether_energy == TetherEnergy::p22 ? rho_a * P.dlt()
                                                          : rho_a * dot(q1, v1) / sqrt(dot(q1, q1));
    for (int i = 0; i < 3; ++i) force[1](i) += mdot * v1[i];
  }

  // dynamics_translation: lhs + Σ λ ∂c/∂q − F = 0 (§5.2–5.3)
  for (int n = 1; n < nn; ++n) {
    const auto qn = P.q(n), qp = P.q(arch_.parent(n));
    A3<T> r = lhs[n];
    const T lam = P.z[off_.lambda[n]];
    for (int i = 0; i < 3; ++i) r[i] = r[i] + lam * (qn[i] - qp[i]);
    for (int c : arch_.children(n)) {
      const auto qc = P.q(c);
      const T lc = P.z[off_.lambda[c]];
      for (int i = 0; i < 3; ++i) r[i] = r[i] - lc * (qc[i] - qn[i]);
    }
    for (int i = 0; i < 3; ++i) out[row++] = r[i] - force[n](i);
  }

  // dynamics_constraint: c̈ + 2κċ + κ²c = 0 (§5.2)
  const double kap = opt.kappa;
  for (int n = 1; n < nn; ++n) {
    const int p = arch_.parent(n);
    const auto qn = P.q(n), qp = P.q(p), vn = P.dq(n), vp = P.dq(p), an = P.ddq(n), ap = P.ddq(p);
    const A3<T> d{qn[0] - qp[0], qn[1] - qp[1], qn[2] - qp[2]};
    const A3<T> dv{vn[0] - vp[0], vn[1] - vp[1], vn[2] - vp[2]};
    const A3<T> da{an[0] - ap[0], an[1] - ap[1], an[2] - ap[2]};
    const T l = P.seg_len_var(n);
    T c = 0.5 * (dot(d, d) - l * l);
    T cd = dot(d, dv);
    T cdd = dot(d, da) + dot(dv, dv);
    if (n == 1) {  // ℓ = l_t(t): ċ −= l_t l̇_t, c̈ −= l̇_t² + l_t l̈_t
      cd = cd - P.lt() * P.dlt();
      cdd = cdd - P.dlt() * P.dlt() - P.lt() * P.ddlt();
    }
    out[row++] = cdd + (2.0 * kap) * cd + (kap * kap) * c;
  }

  // rotation_dynamics: J ω̇ + ω × Jω − M − γ m_fict = 0 (§5.4)
  const Eigen::Matrix3d& J = params_.aircraft.j;
  for (int k : arch_.kites()) {
    V3<T> w, wd;
    for (int i = 0; i < 3; ++i) {
      w(i) = P.x[off_.omega[k] + i];
      wd(i) = P.xd[off_.omega[k] + i];
    }
    V3<T> Jw, Jwd;
    for (int i = 0; i < 3; ++i) {
      Jw(i) = J(i, 0) * w(0) + J(i, 1) * w(1) + J(i, 2) * w(2);
      Jwd(i) = J(i, 0) * wd(0) + J(i, 1) * wd(1) + J(i, 2) * wd(2);
    }
    const V3<T> gyro(w(1) * Jw(2) - w(2) * Jw(1), w(2) * Jw(0) - w(0) * Jw(2),
                     w(0) * Jw(1) - w(1) * Jw(0));
    for (int i = 0; i < 3; ++i) out[row++] = Jwd(i) + gyro(i) - moment[k](i);
  }

  // ref_frame_dynamics: Ṙ − R (skew(ω) + κ_r/2 (I − RᵀR)) = 0, column-major (§5.4)
  for (int k : arch_.kites()) {
    const M3<T> R = P.R(k), dR = P.dR(k);
    const T w0 = P.x[off_.omega[k]], w1 = P.x[off_.omega[k] + 1], w2 = P.x[off_.omega[k] + 2];
    M3<T> A;
    const M3<T> RtR = R.transpose() * R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        A(i, j) = (0.5 * opt.kappa_r) * ((i == j ? T(1.0) : T(0.0)) - RtR(i, j));
    A(0, 1) = A(0, 1) - w2;
    A(0, 2) = A(0, 2) + w1;
    A(1, 0) = A(1, 0) + w2;
    A(1, 2) = A(1, 2) - w0;
    A(2, 0) = A(2, 0) - w1;
    A(2, 1) = A(2, 1) + w0;
    const M3<T> RA = R * A;
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) out[row++] = dR(i, c) - RA(i, c);
  }

  // trivial kinematics (§5.5)
  for (int n = 1; n < nn; ++n)
    for (int i = 0; i < 3; ++i) out[row++] = P.xd[off_.q[n] + i] - P.x[off_.dq[n] + i];
  for (int k : arch_.kites())
    for (int i = 0; i < 3; ++i) out[row++] = P.xd[off_.delta[k] + i] - P.u[off_.ddelta[k] + i];
  out[row++] = P.xd[off_.l_t] - P.dlt();
  out[row++] = P.xd[off_.dl_t] - P.ddlt();
  AWEFARM_DEMAND(row == num_residuals());
}

template <class T>
void SystemModel::path_constraint_values(const T* in, T* out) const {
  using std::cos;
  using std::sin;
  const PointAccess<T> P(*this, in);
  const auto& opt = params_.options;
  const auto& ac = params_.aircraft;
  int row = 0;
  // Tether stress with safety factor, every segment (paper Sec. IV-A, §4.4).
  if (opt.tether_stress)
    for (int n = 1; n < arch_.num_nodes(); ++n) {
      const T tension = P.z[off_.lambda[n]] * P.seg_len(n);
      out[row++] =
          physics::tether_stress_constraint(params_.tether, tension, P.diam(n), tension_scale_);
    }
  for (int k : arch_.kites()) {
    // Aerodynamic validity: α and β bounds (§3.7).
    const V3<T> u_air =
        physics::apparent_velocity(params_.wind, to_v3(P.q(k)), to_v3(P.dq(k)), P.induction());
    const auto g = physics::aero_validity(ac, u_air, P.R(k), hints_.airspeed);
    for (int i = 0; i < 4; ++i) out[row++] = g(i);
    // Rotation ("yaw" type, §10): angle between the tether direction (parent → kite) and the kite's
    // up axis e3 at most γ_max: −(q̂·e3 − cos γ_max ‖q̂‖)/s_L ≤ 0.
    using std::sqrt;
    const auto qk = P.q(k), qp = P.q(arch_.parent(k));
    const A3<T> qh{qk[0] - qp[0], qk[1] - qp[1], qk[2] - qp[2]};
    const M3<T> R = P.R(k);
    const T proj = qh[0] * R(0, 2) + qh[1] * R(1, 2) + qh[2] * R(2, 2);
    const double s_l = arch_.parent(k) == 0 ? hints_.l_t : hints_.l_s;
    out[row++] = -(proj - std::cos(opt.bounds.rotation_max_angle) * sqrt(dot(qh, qh))) / s_l;
  }
  if (opt.flight_cylinder) {
    // Flight cylinder (paper Sec. IV-B, eqs. (11)–(15), docs/model-formulation.md §9.1) on every
    // node.
    const T R = P.th[off_.radius], te = P.th[off_.elevation];
    const auto axes = ellipse_axes(R, te, ac.b_ref, opt.ellipse_margin);
    for (int n = 1; n < arch_.num_nodes(); ++n) {
      const auto q = P.q(n);
      out[row++] = ellipse_row(cylinder_point(q[0], q[1], q[2], te), axes);
    }
  }
  if (opt.no_overlap && arch_.num_kites() == 2) {
    // No-overlap half planes (paper eqs. (16)–(17)): the first kite keeps h_no ≥ 0, the second
    // −h_no ≥ 0 on reel-out (phase handling: path_constraint_bounds).
    const T te = P.th[off_.elevation], phi0 = P.th[off_.phi0];
    const double scale = hints_.l_s;
    int sign = 1;
    for (int k : arch_.kites()) {
      const auto q = P.q(k);
      out[row++] = (sign * no_overlap_value(cylinder_point(q[0], q[1], q[2], te), phi0)) / scale;
      sign = -sign;
    }
  }
  if (opt.no_overlap && arch_.num_kites() >= 3) {
    // Sector i = [φ0 + 2πi/N, φ0 + 2π(i+1)/N] of kite i (docs/model-formulation.md §9.2): two
    // half planes on reel-out, outside it on reel-in (phase handling: path_constraint_bounds).
    const T te = P.th[off_.elevation], phi0 = P.th[off_.phi0];
    const double scale = hints_.l_s;
    const int n = arch_.num_kites();
    for (int i = 0; i < n; ++i) {
      const auto q = P.q(arch_.kites()[i]);
      const auto p = cylinder_point(q[0], q[1], q[2], te);
      auto s = sector_rows(p, phi0, i, n);
      s.lower = s.lower / scale;
      s.upper = s.upper / scale;
      out[row++] = s.lower;
      out[row++] = s.upper;
      if (opt.no_overlap_reel_in == NoOverlapReelIn::reversed) out[row++] = outside_sector_row(s);
    }
  }
  const auto& bd = opt.bounds;
  if (opt.tether_force_limits) {  // F_min ≤ T_k ≤ F_max on kite segments (docs/model-formulation.md
                                  // §4.4)
    for (int k : arch_.kites()) {
      const T tension = P.z[off_.lambda[k]] * P.seg_len(k);
      out[row++] = (tension - bd.tether_force_max) / bd.tether_force_max;
      out[row++] = (bd.tether_force_min - tension) / bd.tether_force_max;
    }
  }
  if (opt.acceleration_limit) {  // ‖q̈‖²/a_max² − 1 ≤ 0 (docs/model-formulation.md §10)
    for (int n = 1; n < arch_.num_nodes(); ++n) {
      const auto a = P.ddq(n);
      out[row++] = dot(a, a) / (bd.acceleration_max * bd.acceleration_max) - 1.0;
    }
  }
  if (opt.airspeed_limits) {  // (V − V_max)/V_ref ≤ 0, (V_min − V)/V_ref ≤ 0
                              // (docs/model-formulation.md §10)
    using std::sqrt;
    for (int k : arch_.kites()) {
      const V3<T> u_air =
          physics::apparent_velocity(params_.wind, to_v3(P.q(k)), to_v3(P.dq(k)), P.induction());
      const T v = sqrt(u_air.dot(u_air));
      out[row++] = (v - bd.airspeed_max) / hints_.airspeed;
      out[row++] = (bd.airspeed_min - v) / hints_.airspeed;
    }
  }
  if (opt.anticollision) {  // 1 − ‖q_a − q_b‖²/(f b)² ≤ 0 (docs/model-formulation.md §10)
    const double dmin = bd.anticollision_factor * ac.b_ref;
    const auto& ks = arch_.kites();
    for (std::size_t a = 0; a < ks.size(); ++a)
      for (std::size_t b = a + 1; b < ks.size(); ++b) {
        const auto qa = P.q(ks[a]), qb = P.q(ks[b]);
        const A3<T> d{qa[0] - qb[0], qa[1] - qb[1], qa[2] - qb[2]};
        out[row++] = 1.0 - dot(d, d) / (dmin * dmin);
      }
  }
  if (bd.rated_power > 0)  // (λ10 l_t l̇_t − P_rated)/P_rated ≤ 0 (docs/model-formulation.md §10)
    out[row++] = (P.z[off_.lambda[1]] * P.lt() * P.dlt() - bd.rated_power) / bd.rated_power;
  AWEFARM_DEMAND(row == static_cast<int>(constraints_.size()));
}

template <class T>
void SystemModel::integrands(const T* in, T* out) const {
  using std::sqrt;
  const PointAccess<T> P(*this, in);
  // Power P = λ10 l_t l̇_t (§7).
  out[kPower] = P.z[off_.lambda[1]] * P.lt() * P.dlt();
  // Force of the averaged induction model (§8; paper: main tether).
  if (params_.options.induction_force == InductionForce::main_tether) {
    out[kInductionForce] = P.z[off_.lambda[1]] * P.seg_len(1);
  } else {
    T f(0.0);
    for (int k : arch_.kites()) f = f + P.z[off_.lambda[k]] * P.seg_len(k);
    out[kInductionForce] = f;
  }
  // Swept-area integrand Σ_k ½ ρ(z_k) u∞(z_k)² b ‖q̇_k‖ (paper eq. for A_s,k; no (1 − a)).
  T area(0.0), beta2(0.0);
  for (int k : arch_.kites()) {
    const auto q = P.q(k), v = P.dq(k);
    const T uinf = physics::wind_speed(params_.wind, q[2]);
    const T rho = physics::isa_density(params_.atmosphere, q[2]);
    area = area + (0.5 * params_.aircraft.b_ref) * rho * uinf * uinf * sqrt(dot(v, v));
    const V3<T> u_air = physics::apparent_velocity(params_.wind, to_v3(q), to_v3(v), P.induction());
    const M3<T> R = P.R(k);
    const T u1 = u_air.dot(R.col(0)), u2 = u_air.dot(R.col(1));
    const T beta = u2 / sqrt(u1 * u1 + physics::kAlphaBetaEps);
    beta2 = beta2 + beta * beta;
  }
  out[kSweptArea] = area;
  out[kBetaSquared] = beta2 / static_cast<double>(arch_.num_kites());
}

template <class T>
void SystemModel::outputs(const T* in, T* out) const {
  const PointAccess<T> P(*this, in);
  int row = 0;
  for (int n = 1; n < arch_.num_nodes(); ++n) out[row++] = P.z[off_.lambda[n]] * P.seg_len(n);
  for (int k : arch_.kites()) {
    V3<T> omega, delta;
    for (int i = 0; i < 3; ++i) {
      omega(i) = P.x[off_.omega[k] + i];
      delta(i) = P.x[off_.delta[k] + i];
    }
    const auto aero = physics::kite_aero(params_.aircraft, params_.atmosphere, params_.wind,
                                         to_v3(P.q(k)), to_v3(P.dq(k)), P.R(k), omega, delta,
                                         P.induction(), params_.options.beta_sign);
    out[row++] = aero.airspeed;
    out[row++] = aero.alpha;
    out[row++] = aero.beta;
    out[row++] = aero.c_wind(0);
    out[row++] = aero.c_wind(1);
    out[row++] = aero.q_dyn;
  }
  T pw[kNumIntegrands];
  integrands(in, pw);
  out[row++] = pw[kPower];
  AWEFARM_DEMAND(row == static_cast<int>(output_names_.size()));
}

template <class T>
void SystemModel::invariants(const T* in, T* out) const {
  const PointAccess<T> P(*this, in);
  int row = 0;
  for (int n = 1; n < arch_.num_nodes(); ++n) {
    const int p = arch_.parent(n);
    const auto qn = P.q(n), qp = P.q(p), vn = P.dq(n), vp = P.dq(p);
    const A3<T> d{qn[0] - qp[0], qn[1] - qp[1], qn[2] - qp[2]};
    const A3<T> dv{vn[0] - vp[0], vn[1] - vp[1], vn[2] - vp[2]};
    const T l = P.seg_len_var(n);
    out[row++] = 0.5 * (dot(d, d) - l * l);
    out[row++] = n == 1 ? dot(d, dv) - P.lt() * P.dlt() : dot(d, dv);
  }
  for (int k : arch_.kites()) {
    const M3<T> R = P.R(k);
    const M3<T> E = R.transpose() * R;
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < 3; ++i) out[row++] = E(i, c) - (i == c ? T(1.0) : T(0.0));
  }
}

template <class T>
T SystemModel::mechanical_energy(const T* in) const {
  const PointAccess<T> P(*this, in);
  T e(0.0);
  for (const Term& t : energy_terms(arch_, params_)) {
    const auto a = lift_args<T>(P, t, [](const T& v, const T&, int, int, bool) { return v; });
    e = e + term_kinetic(t, a, params_) + term_potential(t, a, params_);
  }
  const Eigen::Matrix3d& J = params_.aircraft.j;
  for (int k : arch_.kites()) {  // ½ ωᵀ J ω
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        e = e + (0.5 * J(i, j)) * P.x[off_.omega[k] + i] * P.x[off_.omega[k] + j];
  }
  return e;
}

#define AWEFARM_SYSTEM_MODEL_INSTANTIATE(T)                                 \
  template void SystemModel::residual<T>(const T*, T*) const;               \
  template void SystemModel::path_constraint_values<T>(const T*, T*) const; \
  template void SystemModel::integrands<T>(const T*, T*) const;             \
  template void SystemModel::outputs<T>(const T*, T*) const;                \
  template void SystemModel::invariants<T>(const T*, T*) const;             \
  template T SystemModel::mechanical_energy<T>(const T*) const;
AWEFARM_SYSTEM_MODEL_INSTANTIATE(double)
AWEFARM_SYSTEM_MODEL_INSTANTIATE(ad::Var)

}  // namespace awefarm::model
