// PeriodicOcp: the named constraint sets and the taped blocks that evaluate their rows (one
// block per point function and place; docs/ocp-formulation.md §1), and the sparsity patterns of
// the Jacobian and the Lagrangian Hessian assembled from the blocks' own patterns.
#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include "awefarm/core/error.hpp"
#include "awefarm/ocp/periodic_ocp.hpp"
#include "periodic_ocp_block.hpp"
#include "point_tapes.hpp"

namespace awefarm::ocp {

using namespace detail;

namespace {
std::uint64_t key(int r, int c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(r)) << 32) |
         static_cast<std::uint32_t>(c);
}
}  // namespace

int PeriodicOcp::add_row(int set, std::string name, double lb, double ub) {
  const int row = static_cast<int>(g_names_.size());
  g_names_.push_back(std::move(name));
  g_lb_.push_back(lb);
  g_ub_.push_back(ub);
  sets_[set].rows.push_back(row);
  return row;
}

std::string PeriodicOcp::constraint_name(int i) const {
  return i >= 0 && i < n_g_ ? g_names_[i] : "g[" + std::to_string(i) + "]";
}

void PeriodicOcp::build_blocks() {
  const auto& o = model_.offsets();
  const int N = opt_.n_intervals, d = opt_.degree;
  tapes_.push_back(record_collocation(model_));           // 0
  tapes_.push_back(record_quadrature(model_));            // 1
  tapes_.push_back(record_global(opt_.packing_density));  // 2
  tapes_.push_back(record_path_constraints(model_));      // 3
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
          if (n_slack_ > 0) slack_row_.push_back(b->out_row.back());  // slack (k, j, r)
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
          // Rows of one phase only (N ≥ 3 kites) are free in the other; the paper's no-overlap
          // rows get their reel-in bounds from bounds().
          const auto [lb, ub] =
              cons[c].phase == model::ConstraintPhase::no_overlap
                  ? std::pair{cons[c].lb, cons[c].ub}
                  : path_constraint_bounds(cons[c], k >= n_ro_, model_.params().options);
          const int row = add_row(kPath, fmt::format("path[{},{}].{}", k, j, cons[c].name), lb, ub);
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
  // The dynamics slacks' entries −1 in their collocation rows.
  const int first_slack = n_w_ - n_slack_;
  for (int e = 0; e < n_slack_; ++e)
    slack_jac_.push_back(jac_index(slack_row_[e], first_slack + e));
  // Diagonal entries for the quadratic terms (tracking and regularisation).
  grad_diag_.assign(n_w_, -1);
  for (int i = off_glob_; i < n_w_; ++i) grad_diag_[i] = hess_index(i, i);
  g_cache_.assign(n_g_, 0.0);
  jac_cache_.assign(jac_pattern_.nnz(), 0.0);
  grad_cache_.assign(n_w_, 0.0);
}

}  // namespace awefarm::ocp
