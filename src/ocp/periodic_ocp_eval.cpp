// PeriodicOcp: the Nlp callbacks. Every block is evaluated at its points (in parallel with
// OpenMP when OcpOptions::threads > 1, each thread with its own tape workspaces) and scattered
// into the objective, the constraints and their derivatives through the blocks' index maps;
// first-order values are cached per point w.
#include <omp.h>

#include <algorithm>

#include "awefarm/ocp/periodic_ocp.hpp"
#include "periodic_ocp_block.hpp"

namespace awefarm::ocp {

using namespace detail;

ad::Workspace& PeriodicOcp::workspace(int tape) { return workspaces_[omp_get_thread_num()][tape]; }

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
  // Dynamics slacks: F − s in their collocation rows.
  for (int e = 0, i = n_w_ - n_slack_; e < n_slack_; ++e, ++i) {
    g_cache_[slack_row_[e]] -= w[i];
    jac_cache_[slack_jac_[e]] -= 1.0;
  }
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
      b.wts[o] = r >= 0               ? lambda[r] * b.out_c[o]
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

}  // namespace awefarm::ocp
