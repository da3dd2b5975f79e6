// Record-time analysis of a tape: dead-code and common-subexpression elimination, sparsity of
// the Jacobian and the Lagrangian Hessian, colourings and compressed-recovery plans.
#include <algorithm>
#include <bit>
#include <cstring>
#include <unordered_map>

#include "awefarm/core/error.hpp"
#include "colouring.hpp"
#include "function_data.hpp"

namespace awefarm::ad::detail {

namespace {

struct OpKey {
  OpCode code;
  std::uint32_t a, b;
  std::uint64_t c;
  bool operator==(const OpKey&) const = default;
};
struct OpKeyHash {
  std::size_t operator()(const OpKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.code) * 0x9E3779B97F4A7C15ull;
    h ^=
        (static_cast<std::uint64_t>(k.a) << 32 | k.b) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.c + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

bool is_commutative(OpCode c) { return c == OpCode::kAdd || c == OpCode::kMul; }

/// Operations with a non-zero second derivative.
bool is_nonlinear(OpCode c) {
  switch (c) {
    case OpCode::kConst:
    case OpCode::kAdd:
    case OpCode::kSub:
    case OpCode::kAddC:
    case OpCode::kMulC:
    case OpCode::kCSub:
    case OpCode::kDivC:
    case OpCode::kNeg:
    case OpCode::kAbs:
      return false;
    default:
      return true;
  }
}

/// Dense bit sets over the inputs, one row of `words` 64-bit words per set.
class BitRows {
 public:
  BitRows(std::size_t rows, std::size_t bits) : words_((bits + 63) / 64), data_(rows * words_, 0) {}
  std::uint64_t* row(std::size_t r) { return data_.data() + r * words_; }
  const std::uint64_t* row(std::size_t r) const { return data_.data() + r * words_; }
  std::size_t words() const { return words_; }
  void set(std::size_t r, std::size_t bit) { row(r)[bit / 64] |= std::uint64_t{1} << (bit % 64); }
  bool test(std::size_t r, std::size_t bit) const { return (row(r)[bit / 64] >> (bit % 64)) & 1u; }
  void or_into(std::size_t dst, const std::uint64_t* src) {
    std::uint64_t* d = row(dst);
    for (std::size_t i = 0; i < words_; ++i) d[i] |= src[i];
  }
  template <class F>
  void for_each(const std::uint64_t* r, F&& f) const {
    for (std::size_t i = 0; i < words_; ++i) {
      std::uint64_t w = r[i];
      while (w != 0) {
        f(static_cast<std::uint32_t>(i * 64 + std::countr_zero(w)));
        w &= w - 1;
      }
    }
  }

 private:
  std::size_t words_;
  std::vector<std::uint64_t> data_;
};

/// H |= X x Y + Y x X.
void add_outer(BitRows& h, const BitRows& sets, const std::uint64_t* x, const std::uint64_t* y) {
  sets.for_each(x, [&](std::uint32_t i) { h.or_into(i, y); });
  sets.for_each(y, [&](std::uint32_t j) { h.or_into(j, x); });
}

using Dirs = std::vector<std::vector<std::uint32_t>>;  // seed directions of each input

bool has_dir(const std::vector<std::uint32_t>& dirs, std::uint32_t d) {
  return std::find(dirs.begin(), dirs.end(), d) != dirs.end();
}

/// Direction d of column `col` is recoverable in a row with columns `row_cols` if no other
/// column of the row is seeded in d.
bool unique_in_row(const Dirs& dirs, const std::vector<std::uint32_t>& row_cols, std::uint32_t col,
                   std::uint32_t d) {
  for (std::uint32_t l : row_cols)
    if (l != col && has_dir(dirs[l], d)) return false;
  return true;
}

/// Builds the seeds and the direct-recovery offsets of a plan; false if some requested entry
/// cannot be recovered directly with these seeds.
bool build_plan(const Dirs& dirs, std::uint32_t n_dirs, std::uint32_t n_in,
                const std::vector<std::uint32_t>& out_slot, const SparsityPattern* jac,
                const std::vector<std::vector<std::uint32_t>>& jac_rows,
                const SparsityPattern* hess,
                const std::vector<std::vector<std::uint32_t>>& hess_full_rows, SweepPlan& plan) {
  plan = SweepPlan{};
  plan.directions = n_dirs;
  plan.stride = (n_dirs + 3) / 4 * 4;
  plan.seeds.assign(static_cast<std::size_t>(n_in) * plan.stride, 0.0);
  for (std::uint32_t j = 0; j < n_in; ++j)
    for (std::uint32_t d : dirs[j]) plan.seeds[static_cast<std::size_t>(j) * plan.stride + d] = 1.0;
  if (jac != nullptr) {
    for (std::size_t e = 0; e < jac->nnz(); ++e) {
      const std::uint32_t i = jac->rows[e], j = jac->cols[e];
      bool found = false;
      for (std::uint32_t d : dirs[j]) {
        if (unique_in_row(dirs, jac_rows[i], j, d)) {
          plan.jac_offsets.push_back(out_slot[i] * plan.stride + d);
          found = true;
          break;
        }
      }
      if (!found) return false;
    }
  }
  if (hess != nullptr) {
    for (std::size_t e = 0; e < hess->nnz(); ++e) {
      const std::uint32_t r = hess->rows[e], c = hess->cols[e];
      bool found = false;
      for (std::uint32_t d : dirs[c]) {  // (H S)[r, d] holds H[r, c] alone
        if (unique_in_row(dirs, hess_full_rows[r], c, d)) {
          plan.hess_offsets.push_back(r * plan.stride + d);
          found = true;
          break;
        }
      }
      if (found) continue;
      for (std::uint32_t d : dirs[r]) {  // (H S)[c, d] holds H[c, r] alone
        if (unique_in_row(dirs, hess_full_rows[c], r, d)) {
          plan.hess_offsets.push_back(c * plan.stride + d);
          found = true;
          break;
        }
      }
      if (!found) return false;
    }
  }
  return true;
}

Dirs single_dirs(const std::vector<std::uint32_t>& colour, std::uint32_t& n_dirs) {
  Dirs dirs(colour.size());
  n_dirs = 0;
  for (std::size_t j = 0; j < colour.size(); ++j) {
    dirs[j] = {colour[j]};
    n_dirs = std::max(n_dirs, colour[j] + 1);
  }
  return dirs;
}

Graph graph_from_bits(const BitRows& adj, std::uint32_t n) {
  Graph g(n);
  for (std::uint32_t v = 0; v < n; ++v)
    adj.for_each(adj.row(v), [&](std::uint32_t w) {
      if (w != v) g[v].push_back(w);
    });
  return g;
}

/// Per-slot ranges of possibly non-zero directions of the tangents (forward: union of the
/// operands) and of the adjoint tangents (reverse: union over the uses of the result's adjoint
/// tangent and, for nonlinear uses, of the tangents involved).
void compute_ranges(const FunctionData& d, SweepPlan& plan) {
  const std::size_t S = plan.stride;
  const std::size_t words = (S + 63) / 64;
  std::vector<std::uint64_t> mt(d.n_slots * words, 0), ma(d.n_slots * words, 0);
  auto row = [&](std::vector<std::uint64_t>& m, std::size_t s) { return m.data() + s * words; };
  auto unite = [&](std::uint64_t* dst, const std::uint64_t* src) {
    for (std::size_t i = 0; i < words; ++i) dst[i] |= src[i];
  };
  for (std::uint32_t j = 0; j < d.n_in; ++j)
    for (std::size_t q = 0; q < S; ++q)
      if (plan.seeds[j * S + q] != 0.0) row(mt, j)[q / 64] |= std::uint64_t{1} << (q % 64);
  for (std::size_t k = 0; k < d.ops.size(); ++k) {
    const Op& op = d.ops[k];
    if (op.code == OpCode::kConst) continue;
    std::uint64_t* dst = row(mt, d.n_in + k);
    unite(dst, row(mt, op.a));
    if (is_binary(op.code)) unite(dst, row(mt, op.b));
  }
  for (std::size_t k = d.ops.size(); k-- > 0;) {
    const Op& op = d.ops[k];
    if (op.code == OpCode::kConst) continue;
    const std::size_t s = d.n_in + k;
    const bool nl = is_nonlinear(op.code);
    unite(row(ma, op.a), row(ma, s));
    if (nl) unite(row(ma, op.a), row(mt, s));
    if (is_binary(op.code)) {
      unite(row(ma, op.b), row(ma, s));
      if (nl) unite(row(ma, op.b), row(mt, s));
    }
  }
  auto to_range = [&](const std::uint64_t* m) {
    int lo = -1, hi = -1;
    for (std::size_t i = 0; i < words; ++i) {
      if (m[i] == 0) continue;
      if (lo < 0) lo = static_cast<int>(i * 64 + std::countr_zero(m[i]));
      hi = static_cast<int>(i * 64 + 63 - std::countl_zero(m[i]));
    }
    if (lo < 0) return DirRange{};
    return DirRange{static_cast<std::uint16_t>(lo / 4 * 4),
                    static_cast<std::uint16_t>((hi + 4) / 4 * 4)};
  };
  plan.t_range.resize(d.n_slots);
  plan.a_range.resize(d.n_slots);
  for (std::size_t s = 0; s < d.n_slots; ++s) {
    plan.t_range[s] = to_range(row(mt, s));
    plan.a_range[s] = to_range(row(ma, s));
  }
}

}  // namespace

FunctionData build_function(const Tape& tape, const std::vector<std::uint32_t>& outputs) {
  const std::uint32_t n_in = tape.n_in;
  const std::size_t n_old = n_in + tape.ops.size();

  // --- dead-code elimination: mark the slots that reach an output
  std::vector<char> live(n_old, 0);
  for (std::uint32_t o : outputs) live[o] = 1;
  for (std::size_t k = tape.ops.size(); k-- > 0;) {
    if (!live[n_in + k]) continue;
    const Op& op = tape.ops[k];
    if (op.code == OpCode::kConst) continue;
    live[op.a] = 1;
    if (is_binary(op.code)) live[op.b] = 1;
  }

  // --- rebuild with common-subexpression elimination
  FunctionData d;
  d.n_in = n_in;
  d.n_out = static_cast<std::uint32_t>(outputs.size());
  std::vector<std::uint32_t> remap(n_old);
  for (std::uint32_t j = 0; j < n_in; ++j) remap[j] = j;
  std::unordered_map<OpKey, std::uint32_t, OpKeyHash> seen;
  for (std::size_t k = 0; k < tape.ops.size(); ++k) {
    if (!live[n_in + k]) continue;
    Op op = tape.ops[k];
    if (op.code == OpCode::kConst) {
      op.a = op.b = 0;
    } else {
      op.a = remap[op.a];
      op.b = is_binary(op.code) ? remap[op.b] : 0;
      if (is_commutative(op.code) && op.a > op.b) std::swap(op.a, op.b);
    }
    std::uint64_t cbits;
    std::memcpy(&cbits, &op.c, sizeof cbits);
    const OpKey key{op.code, op.a, op.b, cbits};
    auto it = seen.find(key);
    if (it != seen.end()) {
      remap[n_in + k] = it->second;
    } else {
      d.ops.push_back(op);
      const auto slot = static_cast<std::uint32_t>(n_in + d.ops.size() - 1);
      seen.emplace(key, slot);
      remap[n_in + k] = slot;
    }
  }
  d.n_slots = static_cast<std::uint32_t>(n_in + d.ops.size());
  d.out_slot.resize(outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) d.out_slot[i] = remap[outputs[i]];

  // --- first-touch flags of the reverse sweep
  std::vector<char> touched(d.n_slots, 0);
  std::fill(touched.begin(), touched.begin() + n_in, 1);
  d.out_first.assign(d.n_out, 0);
  for (std::size_t i = 0; i < d.n_out; ++i) {
    const std::uint32_t s = d.out_slot[i];
    d.out_first[i] = !touched[s];
    touched[s] = 1;
  }
  d.assign.assign(d.ops.size(), 0);
  for (std::size_t k = d.ops.size(); k-- > 0;) {
    const Op& op = d.ops[k];
    AWEFARM_DEMAND(touched[n_in + k]);  // every kept slot reaches an output
    if (op.code == OpCode::kConst) continue;
    if (!touched[op.a]) d.assign[k] |= kAssignA;
    touched[op.a] = 1;
    if (is_binary(op.code)) {
      if (!touched[op.b]) d.assign[k] |= kAssignB;
      touched[op.b] = 1;
    }
  }

  // --- sparsity: input dependencies of every slot, nonlinear interactions
  BitRows dep(d.n_slots, n_in);
  BitRows h(n_in, n_in);
  for (std::uint32_t j = 0; j < n_in; ++j) dep.set(j, j);
  std::vector<std::uint64_t> uni(dep.words());
  for (std::size_t k = 0; k < d.ops.size(); ++k) {
    const Op& op = d.ops[k];
    const std::size_t s = n_in + k;
    if (op.code == OpCode::kConst) continue;
    const std::uint64_t* da = dep.row(op.a);
    dep.or_into(s, da);
    if (is_binary(op.code)) dep.or_into(s, dep.row(op.b));
    if (!is_nonlinear(op.code)) continue;
    if (!is_binary(op.code)) {
      add_outer(h, dep, da, da);
    } else if (op.code == OpCode::kMul) {
      add_outer(h, dep, da, dep.row(op.b));
    } else if (op.code == OpCode::kDiv) {
      add_outer(h, dep, dep.row(op.b), dep.row(s));
    } else {  // pow, atan2: everything with everything
      add_outer(h, dep, dep.row(s), dep.row(s));
    }
  }

  // --- patterns (row-major)
  d.jac.n_rows = d.n_out;
  d.jac.n_cols = n_in;
  std::vector<std::vector<std::uint32_t>> jac_rows(d.n_out);
  for (std::uint32_t i = 0; i < d.n_out; ++i) {
    dep.for_each(dep.row(d.out_slot[i]), [&](std::uint32_t j) {
      d.jac.rows.push_back(i);
      d.jac.cols.push_back(j);
      jac_rows[i].push_back(j);
    });
  }
  d.hess.n_rows = d.hess.n_cols = n_in;
  std::vector<std::vector<std::uint32_t>> hess_rows(n_in);
  for (std::uint32_t r = 0; r < n_in; ++r) {
    h.for_each(h.row(r), [&](std::uint32_t c) {
      hess_rows[r].push_back(c);
      if (c <= r) {
        d.hess.rows.push_back(r);
        d.hess.cols.push_back(c);
      }
    });
  }

  // --- colourings
  const Graph h_graph = graph_from_bits(h, n_in);
  BitRows cig(n_in, n_in);  // column intersection graph of the Jacobian
  for (std::uint32_t i = 0; i < d.n_out; ++i) {
    const std::uint64_t* r = dep.row(d.out_slot[i]);
    dep.for_each(r, [&](std::uint32_t j) { cig.or_into(j, r); });
  }
  const Graph j_graph = graph_from_bits(cig, n_in);
  BitRows both(n_in, n_in);
  for (std::uint32_t v = 0; v < n_in; ++v) {
    both.or_into(v, h.row(v));
    both.or_into(v, cig.row(v));
  }
  const Graph u_graph = graph_from_bits(both, n_in);
  constexpr int kRandomOrders = 8;

  // Jacobian alone: distance-1 colouring of the column intersection graph.
  Dirs best_j;
  std::uint32_t best_j_n = ~0u;
  for (const auto& order : candidate_orders(j_graph, kRandomOrders)) {
    std::uint32_t nd = 0;
    Dirs dirs = single_dirs(greedy_colouring(j_graph, order), nd);
    if (nd < best_j_n) {
      best_j_n = nd;
      best_j = std::move(dirs);
    }
  }
  if (n_in == 0) best_j_n = 0;
  AWEFARM_DEMAND(build_plan(best_j, best_j_n, n_in, d.out_slot, &d.jac, jac_rows, nullptr,
                            hess_rows, d.plan_jac));

  // Hessian alone: star colouring, verified by the recovery; distance-2 as fallback.
  auto best_star = [&](const Graph& g, bool need_jac, Dirs& best, std::uint32_t& best_n) {
    best_n = ~0u;
    for (const auto& order : candidate_orders(g, kRandomOrders)) {
      for (int kind = 0; kind < 2; ++kind) {
        std::uint32_t nd = 0;
        Dirs dirs =
            single_dirs(kind == 0 ? star_colouring(g, order) : distance2_colouring(g, order), nd);
        if (nd >= best_n) continue;
        SweepPlan probe;
        if (build_plan(dirs, nd, n_in, d.out_slot, need_jac ? &d.jac : nullptr, jac_rows, &d.hess,
                       hess_rows, probe)) {
          best_n = nd;
          best = std::move(dirs);
        }
      }
    }
    if (n_in == 0) best_n = 0;
  };
  Dirs best_h;
  std::uint32_t best_h_n = 0;
  best_star(h_graph, false, best_h, best_h_n);
  AWEFARM_DEMAND(build_plan(best_h, best_h_n, n_in, d.out_slot, nullptr, jac_rows, &d.hess,
                            hess_rows, d.plan_hess));

  // Both: a star colouring of the union graph, or the Hessian and Jacobian seeds side by side.
  Dirs best_u;
  std::uint32_t best_u_n = 0;
  best_star(u_graph, true, best_u, best_u_n);
  if (best_u_n <= best_h_n + best_j_n) {
    AWEFARM_DEMAND(build_plan(best_u, best_u_n, n_in, d.out_slot, &d.jac, jac_rows, &d.hess,
                              hess_rows, d.plan_all));
  } else {
    Dirs cat(n_in);
    for (std::uint32_t j = 0; j < n_in; ++j) cat[j] = {best_h[j][0], best_h_n + best_j[j][0]};
    AWEFARM_DEMAND(build_plan(cat, best_h_n + best_j_n, n_in, d.out_slot, &d.jac, jac_rows, &d.hess,
                              hess_rows, d.plan_all));
  }
  AWEFARM_DEMAND(d.plan_all.stride <= 65532);
  compute_ranges(d, d.plan_jac);
  compute_ranges(d, d.plan_hess);
  compute_ranges(d, d.plan_all);
  return d;
}

}  // namespace awefarm::ad::detail
