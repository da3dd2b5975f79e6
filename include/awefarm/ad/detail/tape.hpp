#pragma once
/// @file tape.hpp
/// Internal recording tape of the AD layer (not part of the public API; see docs/ad.md).

#include <cstdint>
#include <vector>

namespace awefarm::ad::detail {

/// Elementary operation codes. "C" marks an operand that is a constant stored in Op::c
/// (AddC: a + c, MulC: a * c, CSub: c - a, DivC: a / c, CDiv: c / a, PowC: a^c, CPow: c^a).
enum class OpCode : std::uint8_t {
  kConst,
  kAdd,
  kSub,
  kMul,
  kDiv,
  kPow,
  kAtan2,
  kAddC,
  kMulC,
  kCSub,
  kDivC,
  kCDiv,
  kPowC,
  kCPow,
  kNeg,
  kSquare,
  kSqrt,
  kExp,
  kLog,
  kSin,
  kCos,
  kTan,
  kAtan,
  kTanh,
  kAbs,
};

/// True for the operations with two tape operands (a and b).
constexpr bool is_binary(OpCode code) {
  return code == OpCode::kAdd || code == OpCode::kSub || code == OpCode::kMul ||
         code == OpCode::kDiv || code == OpCode::kPow || code == OpCode::kAtan2;
}

/// One recorded operation; its result is the value slot n_in + (position on the tape).
struct Op {
  double c = 0.0;       ///< constant operand (or the value of a kConst)
  std::uint32_t a = 0;  ///< first operand slot
  std::uint32_t b = 0;  ///< second operand slot (binary operations only)
  OpCode code = OpCode::kConst;
};

/// The tape being recorded by one Recorder.
struct Tape {
  std::uint32_t tag = 0;   ///< non-zero id stored in every Var of this tape
  std::uint32_t n_in = 0;  ///< number of inputs (slots 0..n_in-1)
  std::vector<Op> ops;

  std::uint32_t push(OpCode code, std::uint32_t a, std::uint32_t b, double c) {
    ops.push_back(Op{c, a, b, code});
    return n_in + static_cast<std::uint32_t>(ops.size() - 1);
  }
};

/// The tape that recording operations on this thread append to (nullptr: none).
inline thread_local Tape* active_tape = nullptr;

/// Throws InternalError: a Var of another (or a finished) recording was used.
[[noreturn]] void throw_foreign_var();

}  // namespace awefarm::ad::detail
