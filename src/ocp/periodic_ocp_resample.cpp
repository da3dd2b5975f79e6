// PeriodicOcp: a primal point and the multipliers of another grid of the same model carried to
// this one (mesh refinement and its warm start, docs/solver.md).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "awefarm/core/error.hpp"
#include "awefarm/ocp/periodic_ocp.hpp"

namespace awefarm::ocp {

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

PeriodicOcp::Duals PeriodicOcp::rescale_duals_from(PeriodicOcp& from, std::span<const double> w_si,
                                                   std::span<const double> lambda_from,
                                                   std::span<const double> z_l_from,
                                                   std::span<const double> z_u_from) {
  const auto& pa = from.jacobian_pattern();
  const auto& pb = jacobian_pattern();
  if (from.n_w_ != n_w_ || from.n_g_ != n_g_ || static_cast<int>(w_si.size()) != n_w_ ||
      static_cast<int>(lambda_from.size()) != n_g_ || static_cast<int>(z_l_from.size()) != n_w_ ||
      static_cast<int>(z_u_from.size()) != n_w_ || pa.rows != pb.rows || pa.cols != pb.cols)
    throw std::invalid_argument(
        "PeriodicOcp::rescale_duals_from: the two transcriptions differ in structure or the "
        "vectors have the wrong sizes");
  // The same point in both scalings, evaluated in the same stage.
  from.set_stage(stage_.settings);
  std::vector<double> wa(n_w_), wb(n_w_);
  for (int i = 0; i < n_w_; ++i) {
    wa[i] = w_si[i] / from.scale_[i];
    wb[i] = w_si[i] / scale_[i];
  }
  std::vector<double> ja(pa.nnz()), jb(pb.nnz()), ga(n_w_), gb(n_w_);
  from.jacobian(wa, true, ja);
  jacobian(wb, true, jb);
  from.gradient(wa, false, ga);
  gradient(wb, false, gb);
  // J_X[r, c] = ∂g_r/∂w_c^SI · s_c^X / c_r^X, so c_r^B / c_r^A = J_A / J_B · s_c^B / s_c^A.
  std::vector<double> row_ratio(n_g_, 1.0), largest(n_g_, 0.0);
  for (std::size_t e = 0; e < pb.nnz(); ++e) {
    const int r = pb.rows[e], c = pb.cols[e];
    if (std::abs(jb[e]) > largest[r] && ja[e] != 0 && std::isfinite(ja[e] / jb[e])) {
      largest[r] = std::abs(jb[e]);
      row_ratio[r] = ja[e] / jb[e] * scale_[c] / from.scale_[c];
    }
  }
  // f_X = f / σ_X: σ_B / σ_A from the energy integral's gradient entry (1 where it is 0).
  const int ie = idx_integral(VariableIndex::kEnergy);
  double sigma_ratio = 1.0;  // σ_B / σ_A
  if (gb[ie] != 0 && ga[ie] != 0) sigma_ratio = ga[ie] / gb[ie] * scale_[ie] / from.scale_[ie];
  Duals out;
  out.lambda.resize(n_g_);
  out.z_l.resize(n_w_);
  out.z_u.resize(n_w_);
  for (int r = 0; r < n_g_; ++r) out.lambda[r] = lambda_from[r] * row_ratio[r] / sigma_ratio;
  for (int i = 0; i < n_w_; ++i) {
    const double f = scale_[i] / from.scale_[i] / sigma_ratio;
    out.z_l[i] = z_l_from[i] * f;
    out.z_u[i] = z_u_from[i] * f;
  }
  return out;
}

}  // namespace awefarm::ocp
