#pragma once
// Internal representation of a recorded Function (src/ad only).

#include <cstdint>
#include <vector>

#include "awefarm/ad/detail/tape.hpp"
#include "awefarm/ad/function.hpp"

namespace awefarm::ad::detail {

/// Directions [lo, hi) of a slot's row that can be non-zero (multiples of the vector width).
struct DirRange {
  std::uint16_t lo = 0;
  std::uint16_t hi = 0;
};

/// One compressed sweep: seed directions and where to read each recovered entry.
/// Rows are only ever written inside their ranges, so the entries outside stay zero (the
/// Workspace buffers of a plan are zero-initialised and used by this plan only).
struct SweepPlan {
  std::uint32_t directions = 0;             ///< number of seed directions (colours)
  std::uint32_t stride = 0;                 ///< directions rounded up to the vector width
  std::vector<double> seeds;                ///< n_in x stride seed matrix (0/1)
  std::vector<std::uint32_t> jac_offsets;   ///< per Jacobian entry: slot * stride + direction
  std::vector<std::uint32_t> hess_offsets;  ///< per Hessian entry: slot * stride + direction
  std::vector<DirRange> t_range;            ///< per slot: non-zero directions of its tangent
  std::vector<DirRange> a_range;  ///< per slot: non-zero directions of its adjoint tangent
};

/// Bits of Op-level "first touch" flags of the reverse sweep: the operand's adjoint is
/// assigned rather than accumulated (saves clearing the adjoint buffers).
inline constexpr std::uint8_t kAssignA = 1;
inline constexpr std::uint8_t kAssignB = 2;

struct FunctionData {
  std::uint32_t n_in = 0;
  std::uint32_t n_out = 0;
  std::uint32_t n_slots = 0;
  std::vector<Op> ops;               // slot of ops[k] is n_in + k
  std::vector<std::uint8_t> assign;  // per op: kAssignA | kAssignB
  std::vector<std::uint32_t> out_slot;
  std::vector<std::uint8_t> out_first;  // 1 if out_slot[i] is a non-input slot seen first at i
  SparsityPattern jac;
  SparsityPattern hess;
  SweepPlan plan_jac;
  SweepPlan plan_hess;
  SweepPlan plan_all;
};

/// Simplifies the tape (dead code, common subexpressions), analyses sparsity and builds the
/// colourings. `outputs` are slots of `tape` (constant outputs already pushed as kConst).
FunctionData build_function(const Tape& tape, const std::vector<std::uint32_t>& outputs);

}  // namespace awefarm::ad::detail
