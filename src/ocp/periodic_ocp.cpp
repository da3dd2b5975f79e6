#include "awefarm/ocp/periodic_ocp.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "awefarm/ad/eigen.hpp"
#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/ocp/intervals.hpp"

namespace awefarm::ocp {

namespace {
constexpr int kObjectiveRow = -1;
constexpr int kNoRow = -2;
// Objective weight groups of block outputs.
enum Group : int { kGroupNone = 0, kGroupPowerDensity, kGroupPower, kGroupBeta };
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t key(int r, int c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(r)) << 32) |
         static_cast<std::uint32_t>(c);
}
}  // namespace

namespace {
constexpr EnumNames<ObjectiveKind, 2> kObjectiveKinds{
    {{ObjectiveKind::power_density, "power_density"},
     {ObjectiveKind::average_power, "average_power"}}};
}  // namespace

std::string to_string(ObjectiveKind k) { return std::string(enum_name(kObjectiveKinds, k)); }
ObjectiveKind objective_kind_from_string(const std::string& s, const std::string& field) {
  return enum_from_name(kObjectiveKinds, s, field);
}

std::pair<double, double> path_constraint_bounds(const model::ConstraintInfo& c, bool reel_in,
                                                 const model::ModelOptions& options) {
  if (c.phase == model::ConstraintPhase::no_overlap && reel_in)
    return {-kInf, options.no_overlap_reel_in == model::NoOverlapReelIn::reversed ? 0.0 : kInf};
  return {c.lb, c.ub};
}

void OcpOptions::validate() const {
  require_interval_count(n_intervals, "ocp.n_intervals");
  require(degree >= 1 && degree <= Collocation::kMaxDegree, "ocp.degree", degree,
          "must be in [1, 9]");
  require(reel_out_fraction > 0 && reel_out_fraction < 1, "ocp.reel_out_fraction",
          reel_out_fraction, "must be in (0, 1)");
  require(packing_density > 0 && packing_density <= 1, "ocp.packing_density", packing_density,
          "must be in (0, 1]");
  require(phase_time_min > 0, "ocp.phase_time_min", phase_time_min, "must be > 0 [s]");
  require(phase_time_max > phase_time_min, "ocp.phase_time_max", phase_time_max,
          "must be > ocp.phase_time_min");
  require(threads >= 0, "ocp.threads", threads, "must be >= 0");
}

/// One taped function evaluated at one place of the NLP: input i of the tape is
/// offset_i + Σ_t coef_t w[var_t]; output o goes to constraint row out_row[o] (or the objective)
/// times out_c[o]. The transfer lists map tape derivative entries to global ones.
struct PeriodicOcp::Block {
  const ad::Function* f = nullptr;
  int tape = 0;               ///< index of the tape (for per-thread workspaces)
  std::vector<int> in_begin;  ///< n_in + 1 term ranges
  std::vector<int> term_w;
  std::vector<double> term_c;
  std::vector<double> offset;  ///< per input
  int gamma_input = -1;        ///< input that carries γ (offset updated per stage)
  std::vector<int> out_row, out_group;
  std::vector<double> out_c;
  std::vector<int> jt_src, jt_dst;  ///< Jacobian nz → global Jacobian nz
  std::vector<double> jt_c;
  std::vector<int> gt_src, gt_dst;  ///< Jacobian nz of objective outputs → gradient index
  std::vector<double> gt_c;
  std::vector<int> ht_src, ht_dst;  ///< Hessian nz → global Hessian nz
  std::vector<double> ht_c;
  std::vector<double> x_in, f_out, jac, hes, wts;

  void add_input(std::initializer_list<std::pair<int, double>> terms, double off = 0.0) {
    add_input_terms(std::vector<std::pair<int, double>>(terms), off);
  }
  void add_input_terms(const std::vector<std::pair<int, double>>& terms, double off = 0.0) {
    if (in_begin.empty()) in_begin.push_back(0);
    for (const auto& [w, c] : terms) {
      term_w.push_back(w);
      term_c.push_back(c);
    }
    in_begin.push_back(static_cast<int>(term_w.size()));
    offset.push_back(off);
  }
  void gather(std::span<const double> w) {
    const int n = static_cast<int>(offset.size());
    for (int i = 0; i < n; ++i) {
      double v = offset[i];
      for (int t = in_begin[i]; t < in_begin[i + 1]; ++t) v += term_c[t] * w[term_w[t]];
      x_in[i] = v;
    }
  }
};

PeriodicOcp::~PeriodicOcp() = default;

PeriodicOcp::PeriodicOcp(const model::SystemModel& model, const model::ModelFunctions& functions,
                         OcpOptions options)
    : model_(model), fn_(functions), opt_(options), coll_(options.degree) {
  opt_.validate();
  const auto& L = model_.layout();
  nx_ = L.x.size();
  nu_ = L.u.size();
  nz_ = L.z.size();
  nth_ = L.theta.size();
  np_ = L.p.size();
  n_ro_ = static_cast<int>(std::lround(opt_.n_intervals * opt_.reel_out_fraction));
  require(n_ro_ >= 1 && n_ro_ < opt_.n_intervals, "ocp.reel_out_fraction", opt_.reel_out_fraction,
          "must leave at least one interval in each phase");
  build_variables();
  build_blocks();
  build_patterns();
  // One workspace per (thread, tape): evaluation is allocation-free and thread-safe.
  threads_ = opt_.threads > 0 ? opt_.threads : omp_get_max_threads();
  const int threads = threads_;
  const ad::Function* tapes[4] = {&tapes_[0], &tapes_[1], &tapes_[2], &tapes_[3]};
  workspaces_.resize(threads);
  for (auto& per_thread : workspaces_)
    for (const auto* f : tapes) per_thread.push_back(f->make_workspace());
  set_stage(StageSettings{});
}

ad::Workspace& PeriodicOcp::workspace(int tape) { return workspaces_[omp_get_thread_num()][tape]; }

// ------------------------------------------------------------------------------------------
// Variables

int PeriodicOcp::idx_theta(const std::string& name) const {
  return model_.layout().theta.offset(name);
}

const PeriodicOcp::ConstraintSetInfo& PeriodicOcp::constraint_set(const std::string& name) const {
  for (const auto& c : sets_)
    if (c.name == name) return c;
  throw std::out_of_range("PeriodicOcp: no constraint set \"" + name + "\"");
}

int PeriodicOcp::add_row(int set, std::string name, double lb, double ub) {
  const int row = static_cast<int>(g_names_.size());
  g_names_.push_back(std::move(name));
  g_lb_.push_back(lb);
  g_ub_.push_back(ub);
  sets_[set].rows.push_back(row);
  return row;
}

double PeriodicOcp::time(int k, int j, double t_ro, double t_ri) const {
  const int N = opt_.n_intervals;
  const double h_ro = t_ro / n_ro_, h_ri = t_ri / (N - n_ro_);
  const double start = k < n_ro_ ? k * h_ro : t_ro + (k - n_ro_) * h_ri;
  return start + coll_.nodes()(j) * (k < n_ro_ ? h_ro : h_ri);
}

namespace {
/// Lagrange basis value ℓ_r(t) on the nodes `nodes` (any count ≥ 1).
double lagrange(const std::vector<double>& nodes, int r, double t) {
  double v = 1.0;
  for (std::size_t m = 0; m < nodes.size(); ++m)
    if (static_cast<int>(m) != r) v *= (t - nodes[m]) / (nodes[r] - nodes[m]);
  return v;
}

/// Resampling between grids of N and Nf intervals (n_ro and nf_ro of them in reel-out): the
/// phase-normalised time s ∈ [0, 1] of the target's (k, τ) → the source interval that holds it
/// and the local time there. Intervals are (k, k + 1] in the source (Radau points lie in (0, 1]).
std::pair<int, double> locate_in_source(int k, double tau, int n_ro, int N, int nf_ro, int Nf) {
  const bool ro = k < n_ro;
  const int n = ro ? n_ro : N - n_ro, nf = ro ? nf_ro : Nf - nf_ro;
  const double s = ((ro ? k : k - n_ro) + tau) / n;
  const double pos = s * nf;
  const int kl = std::clamp(static_cast<int>(std::ceil(pos - 1e-9)) - 1, 0, nf - 1);
  return {(ro ? 0 : nf_ro) + kl, pos - kl};
}
}  // namespace

std::vector<double> PeriodicOcp::resample_from(const PeriodicOcp& from,
                                               std::span<const double> w_from) const {
  if (from.nx_ != nx_ || from.nz_ != nz_ || from.nu_ != nu_ || from.nth_ != nth_ ||
      from.off_glob_ != off_glob_ || static_cast<int>(w_from.size()) != from.n_w_)
    throw std::invalid_argument(
        "PeriodicOcp::resample_from: the two transcriptions have different models");
  std::vector<double> w(n_w_, 0.0);
  const auto si = [&](int i) { return w_from[i] * from.scale_[i]; };
  for (int i = 0; i < off_glob_; ++i) w[i] = si(i) / scale_[i];  // θ, phase times, integrals
  const int N = opt_.n_intervals, Nf = from.opt_.n_intervals, d = opt_.degree,
            df = from.opt_.degree;
  std::vector<double> nodes_x(df + 1), nodes_z(df);
  for (int r = 0; r <= df; ++r) nodes_x[r] = from.coll_.nodes()(r);
  for (int r = 1; r <= df; ++r) nodes_z[r - 1] = from.coll_.nodes()(r);
  const auto locate = [&](int k, double tau) {
    return locate_in_source(k, tau, n_ro_, N, from.n_ro_, Nf);
  };
  for (int k = 0; k < N; ++k) {
    const int kc = locate(k, 0.5).first;
    for (int i = 0; i < nu_; ++i) w[idx_u(k, i)] = si(from.idx_u(kc, i)) / scale_[idx_u(k, i)];
    for (int j = 1; j <= d; ++j) {
      const auto [kf, t] = locate(k, coll_.nodes()(j));
      for (int i = 0; i < nx_; ++i) {
        double v = lagrange(nodes_x, 0, t) * si(from.idx_node_x(kf, i));
        for (int r = 1; r <= df; ++r) v += lagrange(nodes_x, r, t) * si(from.idx_x(kf, r, i));
        w[idx_x(k, j, i)] = v / scale_[idx_x(k, j, i)];
      }
      for (int i = 0; i < nz_; ++i) {
        double v = 0;
        for (int r = 1; r <= df; ++r) v += lagrange(nodes_z, r - 1, t) * si(from.idx_z(kf, r, i));
        w[idx_z(k, j, i)] = v / scale_[idx_z(k, j, i)];
      }
    }
  }
  return w;
}

PeriodicOcp::Duals PeriodicOcp::resample_duals_from(const PeriodicOcp& from,
                                                    std::span<const double> lambda_from,
                                                    std::span<const double> z_l_from,
                                                    std::span<const double> z_u_from) const {
  const int nres = model_.num_residuals(), ng = static_cast<int>(model_.path_constraints().size());
  const int N = opt_.n_intervals, Nf = from.opt_.n_intervals, d = opt_.degree,
            df = from.opt_.degree;
  const int per_point = nres + ng;
  if (from.nx_ != nx_ || from.nz_ != nz_ || from.nu_ != nu_ || from.nth_ != nth_ ||
      from.off_glob_ != off_glob_ || from.model_.num_residuals() != nres ||
      static_cast<int>(from.model_.path_constraints().size()) != ng ||
      static_cast<int>(lambda_from.size()) != from.n_g_ ||
      static_cast<int>(z_l_from.size()) != from.n_w_ ||
      static_cast<int>(z_u_from.size()) != from.n_w_)
    throw std::invalid_argument(
        "PeriodicOcp::resample_duals_from: the two transcriptions have different models or the "
        "multipliers have the wrong sizes");
  const int n_point_rows = N * d * per_point, n_point_rows_f = Nf * df * per_point;
  AWEFARM_DEMAND(n_g_ - n_point_rows == from.n_g_ - n_point_rows_f);
  Duals out;
  out.lambda.assign(n_g_, 0.0);
  out.z_l.assign(n_w_, 0.0);
  out.z_u.assign(n_w_, 0.0);
  // Global rows (integrals, induction) and the bounds of the globals: copied (SI for bounds:
  // z_scaled = z_SI · scale).
  for (int r = 0; r < n_g_ - n_point_rows; ++r)
    out.lambda[n_point_rows + r] = lambda_from[n_point_rows_f + r];
  for (int i = 0; i < off_glob_; ++i) {
    const double f = scale_[i] / from.scale_[i];
    out.z_l[i] = z_l_from[i] * f;
    out.z_u[i] = z_u_from[i] * f;
  }
  std::vector<double> nodes_z(df);
  for (int r = 1; r <= df; ++r) nodes_z[r - 1] = from.coll_.nodes()(r);
  const auto& b = coll_.quadrature_weights();
  const auto& bf = from.coll_.quadrature_weights();
  // Interval lengths relative to the phase duration (the phase durations are copied).
  const auto h_rel = [](int k, int n_ro, int n) { return 1.0 / (k < n_ro ? n_ro : n - n_ro); };
  const auto locate = [&](int k, double tau) {
    return locate_in_source(k, tau, n_ro_, N, from.n_ro_, Nf);
  };
  const auto row = [](int k, int j, int r, int deg, int pp) {
    return (k * deg + (j - 1)) * pp + r;
  };
  for (int k = 0; k < N; ++k) {
    const double h = h_rel(k, n_ro_, N);
    {
      const int kc = locate(k, 0.5).first;
      const double f = h / h_rel(kc, from.n_ro_, Nf);
      for (int i = 0; i < nu_; ++i) {
        const int t = idx_u(k, i), s = from.idx_u(kc, i);
        out.z_l[t] = z_l_from[s] * f * scale_[t] / from.scale_[s];
        out.z_u[t] = z_u_from[s] * f * scale_[t] / from.scale_[s];
      }
    }
    for (int j = 1; j <= d; ++j) {
      const auto [kf, t] = locate(k, coll_.nodes()(j));
      const double hf = h_rel(kf, from.n_ro_, Nf);
      const double w_to = h * b(j - 1);
      // Nearest source collocation point.
      int rn = 1;
      for (int r = 2; r <= df; ++r)
        if (std::abs(nodes_z[r - 1] - t) < std::abs(nodes_z[rn - 1] - t)) rn = r;
      const double f_near = w_to / (hf * bf(rn - 1));
      for (int r = 0; r < nres; ++r) {
        double v = 0;
        for (int q = 1; q <= df; ++q)
          v += lagrange(nodes_z, q - 1, t) * lambda_from[row(kf, q, r, df, per_point)] /
               (hf * bf(q - 1));
        out.lambda[row(k, j, r, d, per_point)] = v * w_to;
      }
      for (int c = 0; c < ng; ++c)
        out.lambda[row(k, j, nres + c, d, per_point)] =
            lambda_from[row(kf, rn, nres + c, df, per_point)] * f_near;
      for (int i = 0; i < nx_ + nz_; ++i) {
        const int tv = i < nx_ ? idx_x(k, j, i) : idx_z(k, j, i - nx_);
        const int sv = i < nx_ ? from.idx_x(kf, rn, i) : from.idx_z(kf, rn, i - nx_);
        const double f = f_near * scale_[tv] / from.scale_[sv];
        out.z_l[tv] = z_l_from[sv] * f;
        out.z_u[tv] = z_u_from[sv] * f;
      }
    }
  }
  return out;
}

void PeriodicOcp::build_variables() {
  const auto& L = model_.layout();
  const int N = opt_.n_intervals, d = opt_.degree;
  index_ = VariableIndex(nth_, nx_, nu_, nz_, N, d);
  off_glob_ = index_.globals();
  n_w_ = index_.size();
  scale_.assign(n_w_, 1.0);
  w_lb_.assign(n_w_, -kInf);
  w_ub_.assign(n_w_, kInf);
  const auto th_s = L.theta.scales(), th_l = L.theta.lower(), th_u = L.theta.upper();
  for (int i = 0; i < nth_; ++i) {
    scale_[idx_theta(i)] = th_s[i];
    w_lb_[idx_theta(i)] = th_l[i];
    w_ub_[idx_theta(i)] = th_u[i];
  }
  const double t_scale = model_.hints().loop_period;
  for (int ph = 0; ph < 2; ++ph) {
    scale_[idx_t_phase(ph)] = t_scale;
    w_lb_[idx_t_phase(ph)] = opt_.phase_time_min;
    w_ub_[idx_t_phase(ph)] = opt_.phase_time_max;
  }
  // Integral scales from characteristic magnitudes (conditioning only).
  const auto& P = model_.params();
  const double tension = 10 * P.aircraft.m_k * P.atmosphere.g * model_.architecture().num_kites();
  const double u_ref = std::max(1.0, P.wind.u_ref);
  scale_[idx_integral(0)] = tension * u_ref / 3 * t_scale;  // I_E [J]
  scale_[idx_integral(1)] = tension * t_scale;              // I_F [N s]
  scale_[idx_integral(2)] = 0.5 * 1.2 * u_ref * u_ref * P.aircraft.b_ref * model_.hints().airspeed *
                            t_scale * model_.architecture().num_kites();
  const auto xs = L.x.scales(), xl = L.x.lower(), xu = L.x.upper();
  const auto zs = L.z.scales(), zl = L.z.lower(), zu = L.z.upper();
  const auto us = L.u.scales(), ul = L.u.lower(), uu = L.u.upper();
  const int dl_t = model_.offsets().dl_t;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nu_; ++i) {
      scale_[idx_u(k, i)] = us[i];
      w_lb_[idx_u(k, i)] = ul[i];
      w_ub_[idx_u(k, i)] = uu[i];
    }
    for (int j = 1; j <= d; ++j) {
      for (int i = 0; i < nx_; ++i) {
        scale_[idx_x(k, j, i)] = xs[i];
        w_lb_[idx_x(k, j, i)] = xl[i];
        w_ub_[idx_x(k, j, i)] = xu[i];
      }
      for (int i = 0; i < nz_; ++i) {
        scale_[idx_z(k, j, i)] = zs[i];
        w_lb_[idx_z(k, j, i)] = zl[i];
        w_ub_[idx_z(k, j, i)] = zu[i];
      }
      // Phase fix on l̇_t (docs/ocp-formulation.md §1.7, paper h_no third row): the switch node
      // X_{n_ro−1,d} and the cycle end X_{N−1,d} (= x_0) have l̇_t = 0; reel-out points ≥ 0, reel-in
      // ≤ 0.
      dl_t_vars_.push_back(idx_x(k, j, dl_t));
      const bool node_zero = j == d && (k == n_ro_ - 1 || k == N - 1);
      dl_t_code_.push_back(node_zero ? 2 : (k < n_ro_ ? 0 : 1));
    }
  }
  // Regularised controls.
  const auto& o = model_.offsets();
  for (int k = 0; k < N; ++k) {
    for (int kite : model_.architecture().kites()) {
      for (int i = 0; i < 3; ++i) {
        diag_fict_.push_back(idx_u(k, o.f_fict[kite] + i));
        diag_fict_.push_back(idx_u(k, o.m_fict[kite] + i));
        diag_ctrl_.push_back(idx_u(k, o.ddelta[kite] + i));
      }
    }
    diag_ctrl_.push_back(idx_u(k, o.ddl_t));
  }
  // Scaled bounds.
  for (int i = 0; i < n_w_; ++i) {
    w_lb_[i] /= scale_[i];
    w_ub_[i] /= scale_[i];
  }
  w0_.assign(n_w_, 0.0);
  for (int i = 0; i < n_w_; ++i) w0_[i] = std::clamp(0.0, w_lb_[i], w_ub_[i]);
  stage_.w_ref = w0_;
}

// ------------------------------------------------------------------------------------------
// Blocks

namespace {

/// Tape of a point function with ẋ from the collocation polynomial: inputs
/// [S (n_x), h, x, u, z, θ, p] → fn(S/h, x, u, z, θ, p).
template <class Fn>
ad::Function record_with_polynomial_xdot(const model::SystemModel& m, int n_out, Fn fn) {
  const auto& L = m.layout();
  const int nx = L.x.size();
  const int n_in = nx + 1 + (L.point_size() - L.off_x());
  std::vector<double> x0(n_in, 0.5);
  x0[nx] = 0.3;  // h
  ad::Recorder rec;
  auto in = rec.independent(x0);
  std::vector<ad::Var> pt(L.point_size());
  for (int i = 0; i < nx; ++i) pt[L.off_xdot() + i] = in[i] / in[nx];  // ẋ = S/h
  for (int i = L.off_x(); i < L.point_size(); ++i) pt[i] = in[nx + 1 + (i - L.off_x())];
  std::vector<ad::Var> out(n_out);
  fn(pt.data(), out.data());
  return rec.finish(out);
}

/// Collocation residual tape: inputs [S (n_x), h, x, u, z, θ, p] → F(S/h, x, u, z, θ, p).
ad::Function record_collocation(const model::SystemModel& m) {
  return record_with_polynomial_xdot(m, m.num_residuals(),
                                     [&](const ad::Var* in, ad::Var* out) { m.residual(in, out); });
}

/// Quadrature tape: inputs [h, x, u, z, θ, p] → h · integrands.
ad::Function record_quadrature(const model::SystemModel& m) {
  const auto& L = m.layout();
  const int n_in = 1 + (L.point_size() - L.off_x());
  std::vector<double> x0(n_in, 0.5);
  ad::Recorder rec;
  auto in = rec.independent(x0);
  std::vector<ad::Var> pt(L.point_size(), ad::Var(0.0));
  for (int i = L.off_x(); i < L.point_size(); ++i) pt[i] = in[1 + (i - L.off_x())];
  std::vector<ad::Var> q(model::kNumIntegrands);
  m.integrands(pt.data(), q.data());
  for (auto& v : q) v = in[0] * v;
  return rec.finish(q);
}

/// Inputs of the global tape (SI).
enum GlobalInput : int {
  kInEnergy,     ///< I_E [J]
  kInTension,    ///< I_F [N s]
  kInSweptArea,  ///< I_A [N m]
  kInTro,        ///< T_ro [s]
  kInTri,        ///< T_ri [s]
  kInInduction,  ///< a [-]
  kInRadius,     ///< R [m]
  kNumGlobalInputs
};
/// Outputs of the global tape.
enum GlobalOutput : int {
  kOutEnergy,     ///< I_E (the integral-definition rows subtract the quadrature)
  kOutTension,    ///< I_F
  kOutSweptArea,  ///< I_A
  kOutInduction,  ///< F̄ − 4a(1 − a) I_A with F̄ = I_F/T (paper Sec. III-B) [N]
  kOutPowerDensity,  ///< −ρ_c P̄/(πR²) with P̄ = I_E/T (the paper's OCP objective, Sec. IV-C) [W/m²]
  kOutPower,  ///< −P̄ [W]
  kNumGlobalOutputs
};

/// Global tape: the induction relation and the two objectives from the integrals, the phase
/// durations, a and R.
ad::Function record_global(double packing) {
  std::vector<double> x0(kNumGlobalInputs, 1.0);
  x0[kInInduction] = 0.1;
  x0[kInRadius] = 20;
  ad::Recorder rec;
  const auto v = rec.independent(x0);
  const ad::Var &I_E = v[kInEnergy], &I_F = v[kInTension], &I_A = v[kInSweptArea];
  const ad::Var &a = v[kInInduction], &R = v[kInRadius];
  const ad::Var T = v[kInTro] + v[kInTri];
  const ad::Var induction = I_F / T - 4.0 * a * (1.0 - a) * I_A;
  const ad::Var power_density = -(packing / std::numbers::pi) * I_E / (T * R * R);
  const ad::Var power = -I_E / T;
  std::vector<ad::Var> out(kNumGlobalOutputs);
  out[kOutEnergy] = I_E;
  out[kOutTension] = I_F;
  out[kOutSweptArea] = I_A;
  out[kOutInduction] = induction;
  out[kOutPowerDensity] = power_density;
  out[kOutPower] = power;
  return rec.finish(out);
}

}  // namespace

void PeriodicOcp::build_blocks() {
  const auto& o = model_.offsets();
  const int N = opt_.n_intervals, d = opt_.degree;
  tapes_.push_back(record_collocation(model_));           // 0
  tapes_.push_back(record_quadrature(model_));            // 1
  tapes_.push_back(record_global(opt_.packing_density));  // 2
  tapes_.push_back(record_with_polynomial_xdot(
      model_, static_cast<int>(model_.path_constraints().size()),
      [&](const ad::Var* in, ad::Var* out) { model_.path_constraint_values(in, out); }));  // 3
  const auto& C = coll_.differentiation();
  const auto& bq = coll_.quadrature_weights();
  const auto& cons = model_.path_constraints();
  const int ng = static_cast<int>(cons.size());
  // The constraint sets; rows are numbered in build order (per collocation point its DAE rows,
  // then its path rows; then the integrals and the induction equality).
  enum Set : int { kCollocation, kPath, kIntegrals, kInduction };
  sets_ = {{"collocation", {}}, {"path", {}}, {"integrals", {}}, {"averaged_induction", {}}};
  // Period reference for the β term.
  const double t_ref = model_.hints().loop_period;

  auto add_point_inputs = [&](Block& b, int k, int j) {
    for (int i = 0; i < nx_; ++i) b.add_input({{idx_x(k, j, i), scale_[idx_x(k, j, i)]}});
    for (int i = 0; i < nu_; ++i) b.add_input({{idx_u(k, i), scale_[idx_u(k, i)]}});
    for (int i = 0; i < nz_; ++i) b.add_input({{idx_z(k, j, i), scale_[idx_z(k, j, i)]}});
    for (int i = 0; i < nth_; ++i) b.add_input({{idx_theta(i), scale_[idx_theta(i)]}});
    for (int i = 0; i < np_; ++i) {
      if (i == o.gamma) b.gamma_input = static_cast<int>(b.offset.size());
      b.add_input({}, 0.0);
    }
  };
  auto h_input = [&](Block& b, int k) {
    const int ph = k < n_ro_ ? 0 : 1;
    const double n_ph = ph == 0 ? n_ro_ : N - n_ro_;
    b.add_input({{idx_t_phase(ph), scale_[idx_t_phase(ph)] / n_ph}});
  };

  // S = Σ_r C_rj X_kr (X_k0 = node state) and h: ẋ = S/h inside the tape.
  auto add_xdot_inputs = [&](Block& b, int k, int j) {
    for (int i = 0; i < nx_; ++i) {
      std::vector<std::pair<int, double>> terms;
      for (int r = 0; r <= d; ++r) {
        const int w = r == 0 ? idx_node_x(k, i) : idx_x(k, r, i);
        terms.emplace_back(w, C(r, j) * scale_[w]);
      }
      b.add_input_terms(terms);
    }
    h_input(b, k);
  };
  for (int k = 0; k < N; ++k) {
    for (int j = 1; j <= d; ++j) {
      // (1) collocation residual
      {
        auto b = std::make_unique<Block>();
        b->f = &tapes_[0];
        b->tape = 0;
        add_xdot_inputs(*b, k, j);
        add_point_inputs(*b, k, j);
        for (int r = 0; r < model_.num_residuals(); ++r) {
          b->out_row.push_back(add_row(
              kCollocation, fmt::format("collocation[{},{}].{}", k, j, model_.residual_names()[r]),
              0.0, 0.0));
          b->out_c.push_back(1.0);
          b->out_group.push_back(kGroupNone);
        }
        blocks_.push_back(std::move(b));
      }
      // (2) path constraints at the collocation point (ẋ from the polynomial, as in (1))
      {
        auto b = std::make_unique<Block>();
        b->f = &tapes_[3];
        b->tape = 3;
        add_xdot_inputs(*b, k, j);
        add_point_inputs(*b, k, j);
        for (int c = 0; c < ng; ++c) {
          const int row = add_row(kPath, fmt::format("path[{},{}].{}", k, j, cons[c].name),
                                  cons[c].lb, cons[c].ub);
          b->out_row.push_back(row);
          b->out_c.push_back(1.0);
          b->out_group.push_back(kGroupNone);
          if (cons[c].phase == model::ConstraintPhase::no_overlap) {
            no_overlap_rows_.push_back(row);
            no_overlap_cons_.push_back(c);
            no_overlap_reel_in_.push_back(k >= n_ro_ ? 1 : 0);
          }
        }
        blocks_.push_back(std::move(b));
      }
    }
  }
  // Rows of the integral definitions and the induction equality.
  const int row_e = add_row(kIntegrals, "integral.energy", 0.0, 0.0);
  const int row_f = add_row(kIntegrals, "integral.tension", 0.0, 0.0);
  const int row_a = add_row(kIntegrals, "integral.swept_area", 0.0, 0.0);
  const int row_ind = add_row(kInduction, "averaged_induction", 0.0, 0.0);
  induction_row_ = row_ind;
  n_g_ = static_cast<int>(g_names_.size());
  const double s_e = scale_[idx_integral(0)], s_f = scale_[idx_integral(1)],
               s_a = scale_[idx_integral(2)];
  // (3) quadrature contributions
  for (int k = 0; k < N; ++k) {
    for (int j = 1; j <= d; ++j) {
      auto b = std::make_unique<Block>();
      b->f = &tapes_[1];
      b->tape = 1;
      h_input(*b, k);
      add_point_inputs(*b, k, j);
      const double bj = bq(j - 1);
      const bool ro = k < n_ro_;
      b->out_row = {row_e, ro ? row_f : kNoRow, ro ? row_a : kNoRow, kObjectiveRow};
      b->out_c = {-bj / s_e, -bj / s_f, -bj / s_a, bj / t_ref};
      b->out_group = {kGroupNone, kGroupNone, kGroupNone, kGroupBeta};
      blocks_.push_back(std::move(b));
    }
  }
  // (4) global block
  {
    auto b = std::make_unique<Block>();
    b->f = &tapes_[2];
    b->tape = 2;
    // Inputs in GlobalInput order: SI values of the integrals, phase durations, a and R.
    const auto si = [&](int w) { return std::pair{w, scale_[w]}; };
    const std::array<int, kNumGlobalInputs> inputs = {idx_integral(VariableIndex::kEnergy),
                                                      idx_integral(VariableIndex::kTension),
                                                      idx_integral(VariableIndex::kSweptArea),
                                                      idx_t_phase(0),
                                                      idx_t_phase(1),
                                                      idx_theta(o.a),
                                                      idx_theta(o.radius)};
    for (int w : inputs) b->add_input({si(w)});
    // Outputs in GlobalOutput order. Induction row scaled by a tension scale; objective terms
    // normalised to O(1).
    const double f_ref = s_f / model_.hints().loop_period;
    const double p_ref = s_e / model_.hints().loop_period;
    const double pd_ref = p_ref / (std::numbers::pi * 50.0 * 50.0);
    b->out_row = {row_e, row_f, row_a, row_ind, kObjectiveRow, kObjectiveRow};
    b->out_c = {1.0 / s_e, 1.0 / s_f, 1.0 / s_a, 1.0 / f_ref, 1.0 / pd_ref, 1.0 / p_ref};
    b->out_group = {kGroupNone, kGroupNone,         kGroupNone,
                    kGroupNone, kGroupPowerDensity, kGroupPower};
    static_assert(kNumGlobalOutputs == 6);
    blocks_.push_back(std::move(b));
  }
  // Buffers.
  for (auto& b : blocks_) {
    b->x_in.assign(b->f->n_in(), 0.0);
    b->f_out.assign(b->f->n_out(), 0.0);
    b->jac.assign(b->f->jacobian_pattern().nnz(), 0.0);
    b->hes.assign(b->f->hessian_pattern().nnz(), 0.0);
    b->wts.assign(b->f->n_out(), 0.0);
    AWEFARM_DEMAND(static_cast<int>(b->offset.size()) == static_cast<int>(b->f->n_in()));
    AWEFARM_DEMAND(b->out_row.size() == b->f->n_out());
  }
}

void PeriodicOcp::build_patterns() {
  std::unordered_map<std::uint64_t, int> jmap, hmap;
  auto jac_index = [&](int r, int c) {
    auto [it, ins] = jmap.try_emplace(key(r, c), static_cast<int>(jac_pattern_.rows.size()));
    if (ins) {
      jac_pattern_.rows.push_back(r);
      jac_pattern_.cols.push_back(c);
    }
    return it->second;
  };
  auto hess_index = [&](int r, int c) {
    if (r < c) std::swap(r, c);
    auto [it, ins] = hmap.try_emplace(key(r, c), static_cast<int>(hess_pattern_.rows.size()));
    if (ins) {
      hess_pattern_.rows.push_back(r);
      hess_pattern_.cols.push_back(c);
    }
    return it->second;
  };
  for (auto& bp : blocks_) {
    Block& b = *bp;
    const auto& jp = b.f->jacobian_pattern();
    for (std::size_t e = 0; e < jp.nnz(); ++e) {
      const int o = static_cast<int>(jp.rows[e]), c = static_cast<int>(jp.cols[e]);
      const int row = b.out_row[o];
      if (row == kNoRow) continue;
      for (int t = b.in_begin[c]; t < b.in_begin[c + 1]; ++t) {
        if (row == kObjectiveRow) {
          b.gt_src.push_back(static_cast<int>(e));
          b.gt_dst.push_back(b.term_w[t]);
          b.gt_c.push_back(b.out_c[o] * b.term_c[t]);
        } else {
          b.jt_src.push_back(static_cast<int>(e));
          b.jt_dst.push_back(jac_index(row, b.term_w[t]));
          b.jt_c.push_back(b.out_c[o] * b.term_c[t]);
        }
      }
    }
    // H_w = Mᵀ H M with the tape's lower triangle (see the chain rule in the header).
    const auto& hp = b.f->hessian_pattern();
    for (std::size_t e = 0; e < hp.nnz(); ++e) {
      const int c1 = static_cast<int>(hp.rows[e]), c2 = static_cast<int>(hp.cols[e]);
      if (c1 == c2) {
        for (int t1 = b.in_begin[c1]; t1 < b.in_begin[c1 + 1]; ++t1)
          for (int t2 = b.in_begin[c1]; t2 < b.in_begin[c1 + 1]; ++t2) {
            if (b.term_w[t1] < b.term_w[t2]) continue;
            b.ht_src.push_back(static_cast<int>(e));
            b.ht_dst.push_back(hess_index(b.term_w[t1], b.term_w[t2]));
            b.ht_c.push_back(b.term_c[t1] * b.term_c[t2]);
          }
      } else {
        for (int t1 = b.in_begin[c1]; t1 < b.in_begin[c1 + 1]; ++t1)
          for (int t2 = b.in_begin[c2]; t2 < b.in_begin[c2 + 1]; ++t2) {
            const double f = b.term_w[t1] == b.term_w[t2] ? 2.0 : 1.0;
            b.ht_src.push_back(static_cast<int>(e));
            b.ht_dst.push_back(hess_index(b.term_w[t1], b.term_w[t2]));
            b.ht_c.push_back(f * b.term_c[t1] * b.term_c[t2]);
          }
      }
    }
  }
  // Diagonal entries for the quadratic terms (tracking and regularisation).
  grad_diag_.assign(n_w_, -1);
  for (int i = off_glob_; i < n_w_; ++i) grad_diag_[i] = hess_index(i, i);
  g_cache_.assign(n_g_, 0.0);
  row_scale_.assign(n_g_, 1.0);
  jac_cache_.assign(jac_pattern_.nnz(), 0.0);
  grad_cache_.assign(n_w_, 0.0);
}

// ------------------------------------------------------------------------------------------
// Stage control

void PeriodicOcp::set_stage(const StageSettings& s) {
  stage_.settings = s;
  for (auto& b : blocks_)
    if (b->gamma_input >= 0) b->offset[b->gamma_input] = s.gamma;
  // Quadratic weights per variable: tracking on X and Z, regularisation of controls.
  const int N = opt_.n_intervals, d = opt_.degree;
  stage_.weights.assign(n_w_, 0.0);
  const auto& bq = coll_.quadrature_weights();
  const double nn = static_cast<double>(N) * model_.architecture().num_nodes();
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      for (int i = 0; i < nx_; ++i)
        stage_.weights[idx_x(k, j, i)] = s.tracking_weight * bq(j - 1) / nn;
      for (int i = 0; i < nz_; ++i)
        stage_.weights[idx_z(k, j, i)] = s.tracking_weight * bq(j - 1) / nn;
    }
  const double nk = static_cast<double>(N) * model_.architecture().num_kites();
  for (int i : diag_fict_) stage_.weights[i] = s.fictitious_weight / nk;
  for (int i : diag_ctrl_) stage_.weights[i] = s.control_weight / nk;
  cache_valid_ = false;
}

void PeriodicOcp::set_reference(std::vector<double> w_ref) {
  AWEFARM_DEMAND(static_cast<int>(w_ref.size()) == n_w_);
  stage_.w_ref = std::move(w_ref);
  // Controls regularise towards zero, whatever the reference.
  for (int i : diag_fict_) stage_.w_ref[i] = 0.0;
  for (int i : diag_ctrl_) stage_.w_ref[i] = 0.0;
  cache_valid_ = false;
}

void PeriodicOcp::fix_theta(int theta_index, double value) {
  AWEFARM_DEMAND(theta_index >= 0 && theta_index < nth_);
  const int i = idx_theta(theta_index);
  w_lb_[i] = w_ub_[i] = value / scale_[i];
  w0_[i] = value / scale_[i];
}

void PeriodicOcp::equilibrate_rows(std::span<const double> w) {
  std::fill(row_scale_.begin(), row_scale_.end(), 1.0);
  cache_valid_ = false;
  evaluate_first_order(w);
  std::vector<double> mx(n_g_, 0.0);
  for (std::size_t e = 0; e < jac_cache_.size(); ++e) {
    const int r = jac_pattern_.rows[e];
    mx[r] = std::max(mx[r], std::abs(jac_cache_[e]));
  }
  for (int r = 0; r < n_g_; ++r)
    row_scale_[r] = mx[r] > 0 ? 1.0 / std::clamp(mx[r], 1e-6, 1e6) : 1.0;
  cache_valid_ = false;
}

void PeriodicOcp::set_initial_point(std::vector<double> w0) {
  AWEFARM_DEMAND(static_cast<int>(w0.size()) == n_w_);
  w0_ = std::move(w0);
}

double PeriodicOcp::objective_weight(int group) const {
  switch (group) {
    case kGroupPowerDensity:
      return opt_.objective == ObjectiveKind::power_density &&
                     !stage_.settings.power_instead_of_density
                 ? stage_.settings.power_weight
                 : 0.0;
    case kGroupPower:
      return opt_.objective == ObjectiveKind::average_power ||
                     stage_.settings.power_instead_of_density
                 ? stage_.settings.power_weight
                 : 0.0;
    case kGroupBeta:
      return stage_.settings.beta_weight;
    default:
      return 0.0;
  }
}

// ------------------------------------------------------------------------------------------
// Nlp

void PeriodicOcp::bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
                         std::span<double> g_ub) const {
  std::copy(w_lb_.begin(), w_lb_.end(), w_lb.begin());
  std::copy(w_ub_.begin(), w_ub_.end(), w_ub.begin());
  for (int r = 0; r < n_g_; ++r) {  // row scales are positive: bounds scale with them
    g_lb[r] = g_lb_[r] * row_scale_[r];
    g_ub[r] = g_ub_[r] * row_scale_[r];
  }
  if (stage_.settings.phase_fix) {
    for (std::size_t e = 0; e < dl_t_vars_.size(); ++e) {
      const int i = dl_t_vars_[e];
      if (dl_t_code_[e] == 0) w_lb[i] = std::max(w_lb[i], 0.0);
      if (dl_t_code_[e] == 1) w_ub[i] = std::min(w_ub[i], 0.0);
      if (dl_t_code_[e] == 2) w_lb[i] = w_ub[i] = 0.0;
    }
  }
  // No-overlap rows during reel-in: reversed (paper eq. (14)) or dropped (awebox).
  const auto& cons = model_.path_constraints();
  for (std::size_t e = 0; e < no_overlap_rows_.size(); ++e) {
    if (!no_overlap_reel_in_[e]) continue;
    const int r = no_overlap_rows_[e];
    const auto [lb, ub] =
        path_constraint_bounds(cons[no_overlap_cons_[e]], true, model_.params().options);
    g_lb[r] = lb;
    g_ub[r] = ub;
  }
  if (stage_.settings.freeze_cylinder) {
    for (int r : {idx_theta(model_.offsets().radius), idx_theta(model_.offsets().elevation)})
      w_lb[r] = w_ub[r] = w0_[r];
  }
  if (!stage_.settings.induction) {
    const int a = idx_theta(model_.offsets().a);
    w_lb[a] = w_ub[a] = w0_[a];
    g_lb[induction_row_] = -kInf;
    g_ub[induction_row_] = kInf;
  }
}

void PeriodicOcp::initial_point(std::span<double> w) const {
  std::copy(w0_.begin(), w0_.end(), w.begin());
}

void PeriodicOcp::evaluate_first_order(std::span<const double> w) {
  if (cache_valid_ && std::equal(w.begin(), w.end(), w_cache_.begin())) return;
  w_cache_.assign(w.begin(), w.end());
  const int nb = static_cast<int>(blocks_.size());
  const int threads = threads_;
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) if (threads > 1)
  for (int bi = 0; bi < nb; ++bi) {
    Block& b = *blocks_[bi];
    b.gather(w);
    b.f->eval_jacobian(b.x_in, b.f_out, b.jac, workspace(b.tape));
  }
  std::fill(g_cache_.begin(), g_cache_.end(), 0.0);
  std::fill(jac_cache_.begin(), jac_cache_.end(), 0.0);
  std::fill(grad_cache_.begin(), grad_cache_.end(), 0.0);
  double f = 0.0;
  for (auto& bp : blocks_) {
    const Block& b = *bp;
    for (std::size_t o = 0; o < b.out_row.size(); ++o) {
      if (b.out_row[o] >= 0)
        g_cache_[b.out_row[o]] += b.out_c[o] * b.f_out[o];
      else if (b.out_row[o] == kObjectiveRow)
        f += objective_weight(b.out_group[o]) * b.out_c[o] * b.f_out[o];
    }
    for (std::size_t e = 0; e < b.jt_src.size(); ++e)
      jac_cache_[b.jt_dst[e]] += b.jt_c[e] * b.jac[b.jt_src[e]];
    const auto& jp = b.f->jacobian_pattern();
    for (std::size_t e = 0; e < b.gt_src.size(); ++e) {
      const int o = static_cast<int>(jp.rows[b.gt_src[e]]);
      grad_cache_[b.gt_dst[e]] += objective_weight(b.out_group[o]) * b.gt_c[e] * b.jac[b.gt_src[e]];
    }
  }
  for (int r = 0; r < n_g_; ++r) g_cache_[r] *= row_scale_[r];
  for (std::size_t e = 0; e < jac_cache_.size(); ++e)
    jac_cache_[e] *= row_scale_[jac_pattern_.rows[e]];
  for (int i = off_glob_; i < n_w_; ++i) {
    if (stage_.weights[i] == 0.0) continue;
    const double dv = w[i] - stage_.w_ref[i];
    f += stage_.weights[i] * dv * dv;
    grad_cache_[i] += 2 * stage_.weights[i] * dv;
  }
  f_cache_ = f;
  cache_valid_ = true;
}

double PeriodicOcp::objective(std::span<const double> w, bool) {
  evaluate_first_order(w);
  return f_cache_;
}
void PeriodicOcp::gradient(std::span<const double> w, bool, std::span<double> grad) {
  evaluate_first_order(w);
  std::copy(grad_cache_.begin(), grad_cache_.end(), grad.begin());
}
void PeriodicOcp::constraints(std::span<const double> w, bool, std::span<double> g) {
  evaluate_first_order(w);
  std::copy(g_cache_.begin(), g_cache_.end(), g.begin());
}
void PeriodicOcp::jacobian(std::span<const double> w, bool, std::span<double> values) {
  evaluate_first_order(w);
  std::copy(jac_cache_.begin(), jac_cache_.end(), values.begin());
}

void PeriodicOcp::hessian(std::span<const double> w, bool, double sigma,
                          std::span<const double> lambda, bool, std::span<double> values) {
  const int nb = static_cast<int>(blocks_.size());
  const int threads = threads_;
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads) if (threads > 1)
  for (int bi = 0; bi < nb; ++bi) {
    Block& b = *blocks_[bi];
    bool any = false;
    for (std::size_t o = 0; o < b.out_row.size(); ++o) {
      const int r = b.out_row[o];
      b.wts[o] = r >= 0               ? lambda[r] * row_scale_[r] * b.out_c[o]
                 : r == kObjectiveRow ? sigma * objective_weight(b.out_group[o]) * b.out_c[o]
                                      : 0.0;
      any = any || b.wts[o] != 0.0;
    }
    if (!any) {
      std::fill(b.hes.begin(), b.hes.end(), 0.0);
      continue;
    }
    b.gather(w);
    b.f->eval_hessian(b.x_in, b.wts, b.hes, workspace(b.tape));
  }
  std::fill(values.begin(), values.end(), 0.0);
  for (auto& bp : blocks_) {
    const Block& b = *bp;
    for (std::size_t e = 0; e < b.ht_src.size(); ++e)
      values[b.ht_dst[e]] += b.ht_c[e] * b.hes[b.ht_src[e]];
  }
  for (int i = off_glob_; i < n_w_; ++i)
    if (stage_.weights[i] != 0.0) values[grad_diag_[i]] += 2 * sigma * stage_.weights[i];
}

std::string PeriodicOcp::variable_name(int i) const {
  const auto& L = model_.layout();
  if (i < nth_) return "theta." + L.theta.component_name(i);
  if (i < nth_ + 2) return i == nth_ ? "T_ro" : "T_ri";
  if (i < off_glob_) {
    const char* n[] = {"I_E", "I_F", "I_A"};
    return n[i - nth_ - 2];
  }
  const int per = index_.per_interval();
  const int k = (i - off_glob_) / per, r = (i - off_glob_) % per;
  if (r < nu_) return fmt::format("u[{}].{}", k, L.u.component_name(r));
  const int j = (r - nu_) / (nx_ + nz_) + 1, q = (r - nu_) % (nx_ + nz_);
  if (q < nx_) return fmt::format("x[{},{}].{}", k, j, L.x.component_name(q));
  return fmt::format("z[{},{}].{}", k, j, L.z.component_name(q - nx_));
}

std::string PeriodicOcp::constraint_name(int i) const {
  return i >= 0 && i < n_g_ ? g_names_[i] : "g[" + std::to_string(i) + "]";
}

std::vector<double> PeriodicOcp::point(std::span<const double> w, int k, int j) const {
  const auto& L = model_.layout();
  std::vector<double> p(L.point_size(), 0.0);
  const int d = opt_.degree;
  const int ph = k < n_ro_ ? 0 : 1;
  const double h =
      w[idx_t_phase(ph)] * scale_[idx_t_phase(ph)] / (ph == 0 ? n_ro_ : opt_.n_intervals - n_ro_);
  const auto& C = coll_.differentiation();
  for (int i = 0; i < nx_; ++i) {
    double s = 0;
    for (int r = 0; r <= d; ++r) {
      const int wi = r == 0 ? idx_node_x(k, i) : idx_x(k, r, i);
      s += C(r, j) * w[wi] * scale_[wi];
    }
    p[L.off_xdot() + i] = s / h;
    p[L.off_x() + i] = w[idx_x(k, j, i)] * scale_[idx_x(k, j, i)];
  }
  for (int i = 0; i < nu_; ++i) p[L.off_u() + i] = w[idx_u(k, i)] * scale_[idx_u(k, i)];
  for (int i = 0; i < nz_; ++i) p[L.off_z() + i] = w[idx_z(k, j, i)] * scale_[idx_z(k, j, i)];
  for (int i = 0; i < nth_; ++i) p[L.off_theta() + i] = w[idx_theta(i)] * scale_[idx_theta(i)];
  p[L.off_p() + model_.offsets().gamma] = stage_.settings.gamma;
  return p;
}

PeriodicOcp::Summary PeriodicOcp::summary(std::span<const double> w) const {
  Summary s;
  s.t_ro = w[idx_t_phase(0)] * scale_[idx_t_phase(0)];
  s.t_ri = w[idx_t_phase(1)] * scale_[idx_t_phase(1)];
  s.period = s.t_ro + s.t_ri;
  const double e = w[idx_integral(0)] * scale_[idx_integral(0)];
  s.average_power = e / s.period;
  const double R =
      w[idx_theta(model_.offsets().radius)] * scale_[idx_theta(model_.offsets().radius)];
  s.power_density = model::power_density(s.average_power, R, opt_.packing_density);
  s.induction_force = w[idx_integral(1)] * scale_[idx_integral(1)] / s.period;
  s.swept_area = w[idx_integral(2)] * scale_[idx_integral(2)];
  return s;
}

}  // namespace awefarm::ocp
