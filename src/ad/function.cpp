// Evaluation sweeps of a recorded Function: values (+ first partials), forward tangents of the
// seed directions, and the reverse sweep of the adjoint and its directional derivatives
// (forward-over-reverse second order). See docs/ad.md.
#include "awefarm/ad/function.hpp"

#include <cmath>
#include <cstring>

#include "awefarm/core/error.hpp"
#include "function_data.hpp"

namespace awefarm::ad {

using detail::FunctionData;
using detail::Op;
using detail::OpCode;
using detail::SweepPlan;

namespace {

/// Four doubles (one AVX register; two SSE2 registers on the default target). Direction rows
/// are 32-byte aligned and their ranges multiples of 4, so whole vectors are loaded and stored.
typedef double V4 __attribute__((vector_size(32), may_alias));
#pragma GCC diagnostic ignored "-Wpsabi"  // V4 never crosses a non-inlined call

[[gnu::always_inline]] inline V4 ld(const double* p) { return *reinterpret_cast<const V4*>(p); }
[[gnu::always_inline]] inline void st(double* p, V4 v) { *reinterpret_cast<V4*>(p) = v; }
[[gnu::always_inline]] inline V4 bc(double x) { return V4{x, x, x, x}; }

/// Values of all slots; with Partials, also d result/d a and d result/d b of every operation.
template <bool Partials>
void forward(const FunctionData& d, const double* x, double* __restrict v, double* __restrict pd) {
  // A function of no inputs may get an empty span (x == nullptr): memcpy(…, nullptr, 0) is
  // undefined behaviour (UBSan, scripts/sanitize.sh).
  if (d.n_in > 0) std::memcpy(v, x, sizeof(double) * d.n_in);
  const std::uint32_t n_in = d.n_in;
  const Op* ops = d.ops.data();
  const std::size_t n_ops = d.ops.size();
  for (std::size_t k = 0; k < n_ops; ++k) {
    const Op& op = ops[k];
    const double a = v[op.a];
    double r = 0.0, p0 = 0.0, p1 = 0.0;
    switch (op.code) {
      case OpCode::kConst:
        r = op.c;
        break;
      case OpCode::kAdd:
        r = a + v[op.b];
        p0 = 1.0;
        p1 = 1.0;
        break;
      case OpCode::kSub:
        r = a - v[op.b];
        p0 = 1.0;
        p1 = -1.0;
        break;
      case OpCode::kMul: {
        const double b = v[op.b];
        r = a * b;
        p0 = b;
        p1 = a;
        break;
      }
      case OpCode::kDiv: {
        const double b = v[op.b];
        r = a / b;
        p0 = 1.0 / b;
        p1 = -r * p0;
        break;
      }
      case OpCode::kPow: {
        const double b = v[op.b];
        r = std::pow(a, b);
        if (Partials) {
          p0 = b * std::pow(a, b - 1.0);
          p1 = r == 0.0 ? 0.0 : r * std::log(a);
        }
        break;
      }
      case OpCode::kAtan2: {
        const double b = v[op.b];
        r = std::atan2(a, b);
        if (Partials) {
          const double s = 1.0 / (a * a + b * b);
          p0 = b * s;
          p1 = -a * s;
        }
        break;
      }
      case OpCode::kAddC:
        r = a + op.c;
        p0 = 1.0;
        break;
      case OpCode::kMulC:
        r = a * op.c;
        p0 = op.c;
        break;
      case OpCode::kCSub:
        r = op.c - a;
        p0 = -1.0;
        break;
      case OpCode::kDivC:
        r = a / op.c;
        p0 = 1.0 / op.c;
        break;
      case OpCode::kCDiv:
        r = op.c / a;
        p0 = -r / a;
        break;
      case OpCode::kPowC:
        r = std::pow(a, op.c);
        if (Partials) p0 = a != 0.0 ? op.c * r / a : op.c * std::pow(a, op.c - 1.0);
        break;
      case OpCode::kCPow:
        r = std::pow(op.c, a);
        if (Partials) p0 = r * std::log(op.c);
        break;
      case OpCode::kNeg:
        r = -a;
        p0 = -1.0;
        break;
      case OpCode::kSquare:
        r = a * a;
        p0 = 2.0 * a;
        break;
      case OpCode::kSqrt:
        r = std::sqrt(a);
        p0 = 0.5 / r;
        break;
      case OpCode::kExp:
        r = std::exp(a);
        p0 = r;
        break;
      case OpCode::kLog:
        r = std::log(a);
        p0 = 1.0 / a;
        break;
      case OpCode::kSin:
        r = std::sin(a);
        if (Partials) p0 = std::cos(a);
        break;
      case OpCode::kCos:
        r = std::cos(a);
        if (Partials) p0 = -std::sin(a);
        break;
      case OpCode::kTan:
        r = std::tan(a);
        p0 = 1.0 + r * r;
        break;
      case OpCode::kAtan:
        r = std::atan(a);
        p0 = 1.0 / (1.0 + a * a);
        break;
      case OpCode::kTanh:
        r = std::tanh(a);
        p0 = 1.0 - r * r;
        break;
      case OpCode::kAbs:
        r = std::fabs(a);
        p0 = a > 0.0 ? 1.0 : (a < 0.0 ? -1.0 : 0.0);
        break;
    }
    v[n_in + k] = r;
    if (Partials) {
      pd[2 * k] = p0;
      pd[2 * k + 1] = p1;
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define AWEFARM_AD_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define AWEFARM_AD_CLONES
#endif

/// Tangents of all non-input slots for the plan's seed directions (slot-major rows of
/// `stride`; input rows hold the seeds from make_workspace() on). Only the directions of each
/// row's range are written; the rest stay zero.
AWEFARM_AD_CLONES void forward_tangents(const FunctionData& d, const SweepPlan& plan,
                                        const double* __restrict pd, double* __restrict t) {
  const std::size_t S = plan.stride;
  if (S == 0) return;
  const std::size_t n_ops = d.ops.size();
  const detail::DirRange* range = plan.t_range.data() + d.n_in;
  for (std::size_t k = 0; k < n_ops; ++k) {
    const std::size_t lo = range[k].lo, hi = range[k].hi;
    if (lo == hi) continue;
    const Op& op = d.ops[k];
    double* __restrict tc = t + (d.n_in + k) * S;
    const double p0 = pd[2 * k];
    const double* __restrict ta = t + std::size_t{op.a} * S;
    if (detail::is_binary(op.code)) {
      const double p1 = pd[2 * k + 1];
      const double* __restrict tb = t + std::size_t{op.b} * S;
      const V4 b0 = bc(p0), b1 = bc(p1);
      for (std::size_t j = lo; j < hi; j += 4) st(tc + j, b0 * ld(ta + j) + b1 * ld(tb + j));
    } else {
      const V4 b0 = bc(p0);
      for (std::size_t j = lo; j < hi; j += 4) st(tc + j, b0 * ld(ta + j));
    }
  }
}

// dst (=|+=) p * c over [lo, hi)
inline void upd1(double* __restrict dst, bool assign, double p, const double* __restrict c,
                 std::size_t lo, std::size_t hi) {
  const V4 vp = bc(p);
  if (assign) {
    for (std::size_t j = lo; j < hi; j += 4) st(dst + j, vp * ld(c + j));
  } else {
    for (std::size_t j = lo; j < hi; j += 4) st(dst + j, ld(dst + j) + vp * ld(c + j));
  }
}
// dst (=|+=) p * c + r * t over [lo, hi)
inline void upd2(double* __restrict dst, bool assign, double p, const double* __restrict c,
                 double r, const double* __restrict t, std::size_t lo, std::size_t hi) {
  const V4 vp = bc(p), vr = bc(r);
  if (assign) {
    for (std::size_t j = lo; j < hi; j += 4) st(dst + j, vp * ld(c + j) + vr * ld(t + j));
  } else {
    for (std::size_t j = lo; j < hi; j += 4)
      st(dst + j, ld(dst + j) + vp * ld(c + j) + vr * ld(t + j));
  }
}
// dst (=|+=) p * c + r * t + u * v over [lo, hi)
inline void upd3(double* __restrict dst, bool assign, double p, const double* __restrict c,
                 double r, const double* __restrict t, double u, const double* __restrict v,
                 std::size_t lo, std::size_t hi) {
  const V4 vp = bc(p), vr = bc(r), vu = bc(u);
  if (assign) {
    for (std::size_t j = lo; j < hi; j += 4)
      st(dst + j, vp * ld(c + j) + vr * ld(t + j) + vu * ld(v + j));
  } else {
    for (std::size_t j = lo; j < hi; j += 4)
      st(dst + j, ld(dst + j) + vp * ld(c + j) + vr * ld(t + j) + vu * ld(v + j));
  }
}
inline void upd_scalar(double& dst, bool assign, double value) {
  if (assign) {
    dst = value;
  } else {
    dst += value;
  }
}

/// Reverse sweep of the adjoints (weights w on the outputs) and of their derivatives along the
/// plan's seed directions: at the end, row j of `at` holds (sum_i w_i H_i S)[j, :]. Each row
/// is written inside its a_range only (reads outside a row's range see its zeros).
AWEFARM_AD_CLONES void reverse(const FunctionData& d, const SweepPlan& plan, const double* w,
                               const double* __restrict v, const double* __restrict pd,
                               const double* __restrict t, double* __restrict ab,
                               double* __restrict at) {
  const std::size_t S = plan.stride;
  const std::uint32_t n_in = d.n_in;
  const detail::DirRange* ar = plan.a_range.data();
  if (n_in > 0) std::memset(ab, 0, sizeof(double) * n_in);  // ab may be null without inputs
  for (std::size_t j = 0; j < n_in; ++j)
    for (std::size_t q = ar[j].lo; q < ar[j].hi; ++q) at[j * S + q] = 0.0;
  for (std::size_t i = 0; i < d.n_out; ++i) {
    const std::uint32_t s = d.out_slot[i];
    if (d.out_first[i]) {
      ab[s] = w[i];
      for (std::size_t q = ar[s].lo; q < ar[s].hi; ++q) at[s * S + q] = 0.0;
    } else {
      ab[s] += w[i];
    }
  }
  for (std::size_t k = d.ops.size(); k-- > 0;) {
    const Op& op = d.ops[k];
    if (op.code == OpCode::kConst) continue;
    const std::size_t s = n_in + k;
    const double cb = ab[s];
    const double* __restrict cs = at + s * S;
    const double p0 = pd[2 * k];
    const bool asg_a = d.assign[k] & detail::kAssignA;
    double* __restrict aa = at + std::size_t{op.a} * S;
    const double* __restrict ta = t + std::size_t{op.a} * S;
    const std::size_t alo = ar[op.a].lo, ahi = ar[op.a].hi;
    const double va = v[op.a];
    const double r = v[s];
    if (detail::is_binary(op.code)) {
      const double p1 = pd[2 * k + 1];
      const bool asg_b = d.assign[k] & detail::kAssignB;
      double* __restrict bb = at + std::size_t{op.b} * S;
      const double* __restrict tb = t + std::size_t{op.b} * S;
      const std::size_t blo = ar[op.b].lo, bhi = ar[op.b].hi;
      upd_scalar(ab[op.a], asg_a, p0 * cb);
      upd_scalar(ab[op.b], asg_b, p1 * cb);
      switch (op.code) {
        case OpCode::kAdd:
        case OpCode::kSub:
          upd1(aa, asg_a, p0, cs, alo, ahi);
          upd1(bb, asg_b, p1, cs, blo, bhi);
          break;
        case OpCode::kMul:
          upd2(aa, asg_a, p0, cs, cb, tb, alo, ahi);
          upd2(bb, asg_b, p1, cs, cb, ta, blo, bhi);
          break;
        default: {
          double faa = 0.0, fab = 0.0, fbb = 0.0;
          const double vb = v[op.b];
          if (op.code == OpCode::kDiv) {
            fab = -p0 * p0;
            fbb = -2.0 * p1 * p0;
          } else if (op.code == OpCode::kPow) {
            faa = vb * (vb - 1.0) * std::pow(va, vb - 2.0);
            const double la = r == 0.0 ? 0.0 : std::log(va);
            fab = std::pow(va, vb - 1.0) * (1.0 + vb * la);
            fbb = p1 * la;
          } else {  // atan2
            const double q = 1.0 / (va * va + vb * vb);
            faa = -2.0 * va * vb * q * q;
            fbb = -faa;
            fab = (va * va - vb * vb) * q * q;
          }
          upd3(aa, asg_a, p0, cs, cb * faa, ta, cb * fab, tb, alo, ahi);
          upd3(bb, asg_b, p1, cs, cb * fab, ta, cb * fbb, tb, blo, bhi);
          break;
        }
      }
      continue;
    }
    upd_scalar(ab[op.a], asg_a, p0 * cb);
    double faa = 0.0;
    switch (op.code) {
      case OpCode::kAddC:
      case OpCode::kMulC:
      case OpCode::kCSub:
      case OpCode::kDivC:
      case OpCode::kNeg:
      case OpCode::kAbs:
        upd1(aa, asg_a, p0, cs, alo, ahi);
        continue;
      case OpCode::kCDiv:
        faa = -2.0 * p0 / va;
        break;
      case OpCode::kPowC:
        faa = va != 0.0 ? (op.c - 1.0) * p0 / va : op.c * (op.c - 1.0) * std::pow(va, op.c - 2.0);
        break;
      case OpCode::kCPow:
        faa = p0 * std::log(op.c);
        break;
      case OpCode::kSquare:
        faa = 2.0;
        break;
      case OpCode::kSqrt:
        faa = -2.0 * p0 * p0 * p0;
        break;
      case OpCode::kExp:
        faa = r;
        break;
      case OpCode::kLog:
        faa = -p0 * p0;
        break;
      case OpCode::kSin:
      case OpCode::kCos:
        faa = -r;
        break;
      case OpCode::kTan:
        faa = 2.0 * r * p0;
        break;
      case OpCode::kAtan:
        faa = -2.0 * va * p0 * p0;
        break;
      case OpCode::kTanh:
        faa = -2.0 * r * p0;
        break;
      default:
        break;
    }
    upd2(aa, asg_a, p0, cs, cb * faa, ta, alo, ahi);
  }
}

/// The 32-byte aligned start of a buffer allocated with 4 doubles of slack.
double* aligned(std::vector<double>& v) {
  const auto p = reinterpret_cast<std::uintptr_t>(v.data());
  return reinterpret_cast<double*>((p + 31) & ~std::uintptr_t{31});
}

void gather(const std::vector<std::uint32_t>& offsets, const double* src, std::span<double> dst) {
  for (std::size_t e = 0; e < offsets.size(); ++e) dst[e] = src[offsets[e]];
}

const FunctionData& empty_data() {
  static const FunctionData empty{};
  return empty;
}

}  // namespace

Function::Function() : data_(std::shared_ptr<const FunctionData>(&empty_data(), [](auto*) {})) {}
Function::Function(std::shared_ptr<const FunctionData> data) : data_(std::move(data)) {}

std::size_t Function::n_in() const { return data_->n_in; }
std::size_t Function::n_out() const { return data_->n_out; }
std::size_t Function::n_ops() const { return data_->ops.size(); }
const SparsityPattern& Function::jacobian_pattern() const { return data_->jac; }
const SparsityPattern& Function::hessian_pattern() const { return data_->hess; }
std::size_t Function::jacobian_colours() const { return data_->plan_jac.directions; }
std::size_t Function::hessian_colours() const { return data_->plan_hess.directions; }
std::size_t Function::combined_colours() const { return data_->plan_all.directions; }

Workspace Function::make_workspace() const {
  const FunctionData& d = *data_;
  Workspace ws;
  ws.owner_ = &d;
  ws.values_.assign(d.n_slots, 0.0);
  ws.partials_.assign(2 * d.ops.size(), 0.0);
  ws.adjoints_.assign(d.n_slots, 0.0);
  const SweepPlan* plans[3] = {&d.plan_jac, &d.plan_hess, &d.plan_all};
  for (int p = 0; p < 3; ++p) {
    const std::size_t size = std::size_t{d.n_slots} * plans[p]->stride;
    auto& b = ws.plans_[p];
    b.tangents.assign(size + 4, 0.0);
    std::copy(plans[p]->seeds.begin(), plans[p]->seeds.end(), aligned(b.tangents));
    if (p > 0) b.adjoint_tangents.assign(size + 4, 0.0);
  }
  return ws;
}

void Function::check_workspace(const Workspace& ws) const {
  if (ws.owner_ != data_.get())
    throw InternalError("awefarm::ad::Function: workspace was not made by this function");
}

void Function::eval(std::span<const double> x, std::span<double> f, Workspace& ws) const {
  const FunctionData& d = *data_;
  check_workspace(ws);
  AWEFARM_DEMAND(x.size() == d.n_in && f.size() == d.n_out);
  double* v = ws.values_.data();
  forward<false>(d, x.data(), v, nullptr);
  for (std::size_t i = 0; i < d.n_out; ++i) f[i] = v[d.out_slot[i]];
}

void Function::eval_jacobian(std::span<const double> x, std::span<double> f, std::span<double> jac,
                             Workspace& ws) const {
  const FunctionData& d = *data_;
  check_workspace(ws);
  AWEFARM_DEMAND(x.size() == d.n_in && f.size() == d.n_out && jac.size() == d.jac.nnz());
  double* v = ws.values_.data();
  forward<true>(d, x.data(), v, ws.partials_.data());
  for (std::size_t i = 0; i < d.n_out; ++i) f[i] = v[d.out_slot[i]];
  double* t = aligned(ws.plans_[0].tangents);
  forward_tangents(d, d.plan_jac, ws.partials_.data(), t);
  gather(d.plan_jac.jac_offsets, t, jac);
}

void Function::eval_hessian(std::span<const double> x, std::span<const double> w,
                            std::span<double> hess, Workspace& ws) const {
  const FunctionData& d = *data_;
  check_workspace(ws);
  AWEFARM_DEMAND(x.size() == d.n_in && w.size() == d.n_out && hess.size() == d.hess.nnz());
  forward<true>(d, x.data(), ws.values_.data(), ws.partials_.data());
  auto& b = ws.plans_[1];
  forward_tangents(d, d.plan_hess, ws.partials_.data(), aligned(b.tangents));
  reverse(d, d.plan_hess, w.data(), ws.values_.data(), ws.partials_.data(), aligned(b.tangents),
          ws.adjoints_.data(), aligned(b.adjoint_tangents));
  gather(d.plan_hess.hess_offsets, aligned(b.adjoint_tangents), hess);
}

void Function::eval_all(std::span<const double> x, std::span<const double> w, std::span<double> f,
                        std::span<double> jac, std::span<double> hess, Workspace& ws) const {
  const FunctionData& d = *data_;
  check_workspace(ws);
  AWEFARM_DEMAND(x.size() == d.n_in && w.size() == d.n_out && f.size() == d.n_out &&
                 jac.size() == d.jac.nnz() && hess.size() == d.hess.nnz());
  double* v = ws.values_.data();
  forward<true>(d, x.data(), v, ws.partials_.data());
  for (std::size_t i = 0; i < d.n_out; ++i) f[i] = v[d.out_slot[i]];
  auto& b = ws.plans_[2];
  forward_tangents(d, d.plan_all, ws.partials_.data(), aligned(b.tangents));
  gather(d.plan_all.jac_offsets, aligned(b.tangents), jac);
  reverse(d, d.plan_all, w.data(), v, ws.partials_.data(), aligned(b.tangents), ws.adjoints_.data(),
          aligned(b.adjoint_tangents));
  gather(d.plan_all.hess_offsets, aligned(b.adjoint_tangents), hess);
}

}  // namespace awefarm::ad
