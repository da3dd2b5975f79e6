#pragma once
/// @file var.hpp
/// The recording scalar of the AD layer. A Var is either a constant (no tape) or a value slot
/// on the tape that the Recorder of this thread is recording. Arithmetic on constants is plain
/// double arithmetic (constant folding); arithmetic involving a recorded Var appends one
/// operation to the active tape. See docs/ad.md.
///
/// Model code templated on the scalar type finds the functions by argument-dependent lookup:
/// @code
///   template <class T> T speed(const T& u, const T& v) { using std::sqrt; return sqrt(u*u + v*v);
///   }
/// @endcode
///
/// Comparisons (<, <=, >, >=, ==, !=) compare the current values and return bool, so a branch
/// in model code is recorded as it was taken at the recording point: the recorded Function is
/// then that branch everywhere. Record at a representative point, or write branch-free code.
///
/// Record-time simplifications: x+0, x-0, x*1, x/1 return x; x*0 and 0/x return the constant
/// 0 (also for non-finite x); x*x becomes square(x) and x+x becomes 2*x.

#include <cmath>
#include <cstdint>
#include <limits>

#include "awefarm/ad/detail/tape.hpp"

namespace awefarm::ad {

class Var;
namespace detail {
struct VarAccess;
}

/// A recording scalar: a value plus, when recorded, the index of its slot on the active tape.
/// Trivially copyable, 16 bytes. Default-constructed and double-constructed Vars are constants.
class Var {
 public:
  /// The constant 0.
  constexpr Var() noexcept = default;
  /// A constant (implicit, so that `x * 2.0` and `Var y = 1.0` work).
  constexpr Var(double constant) noexcept : value_(constant) {}  // NOLINT(runtime/explicit)

  /// The current value (the value at the recording point).
  constexpr double value() const noexcept { return value_; }
  /// True for a constant, false for a value recorded on a tape.
  constexpr bool is_constant() const noexcept { return tag_ == 0; }

  Var& operator+=(const Var& o);
  Var& operator-=(const Var& o);
  Var& operator*=(const Var& o);
  Var& operator/=(const Var& o);

 private:
  friend struct detail::VarAccess;
  double value_ = 0.0;
  std::uint32_t slot_ = 0;
  std::uint32_t tag_ = 0;  // 0: constant, else the tag of the tape that holds slot_
};

/// The current value of a Var (and, for generic code, of a double).
constexpr double value(const Var& v) noexcept { return v.value(); }
constexpr double value(double v) noexcept { return v; }

namespace detail {

struct VarAccess {
  static Var make(double value, std::uint32_t slot, std::uint32_t tag) {
    Var v;
    v.value_ = value;
    v.slot_ = slot;
    v.tag_ = tag;
    return v;
  }
  static std::uint32_t slot(const Var& v) { return v.slot_; }
  static std::uint32_t tag(const Var& v) { return v.tag_; }
};

inline Tape& tape_of(const Var& v) {
  Tape* t = active_tape;
  if (t == nullptr || t->tag != VarAccess::tag(v)) throw_foreign_var();
  return *t;
}

/// Records code(a) (or code(a, c) with constant c); `a` must be recorded.
inline Var record_unary(OpCode code, const Var& a, double c, double result) {
  Tape& t = tape_of(a);
  return VarAccess::make(result, t.push(code, VarAccess::slot(a), 0, c), t.tag);
}

/// Records code(a, b); both must be recorded on the same tape.
inline Var record_binary(OpCode code, const Var& a, const Var& b, double result) {
  Tape& t = tape_of(a);
  if (VarAccess::tag(b) != t.tag) throw_foreign_var();
  return VarAccess::make(result, t.push(code, VarAccess::slot(a), VarAccess::slot(b), 0.0), t.tag);
}

inline bool same_slot(const Var& a, const Var& b) {
  return VarAccess::slot(a) == VarAccess::slot(b) && VarAccess::tag(a) == VarAccess::tag(b);
}

inline Var add_c(const Var& a, double c) {
  if (c == 0.0) return a;
  return record_unary(OpCode::kAddC, a, c, a.value() + c);
}
inline Var mul_c(const Var& a, double c) {
  if (c == 1.0) return a;
  if (c == 0.0) return Var(0.0);
  if (c == -1.0) return record_unary(OpCode::kNeg, a, 0.0, -a.value());
  return record_unary(OpCode::kMulC, a, c, a.value() * c);
}

}  // namespace detail

// ---------------------------------------------------------------- arithmetic

inline Var operator+(const Var& a) { return a; }

inline Var operator-(const Var& a) {
  if (a.is_constant()) return Var(-a.value());
  return detail::record_unary(detail::OpCode::kNeg, a, 0.0, -a.value());
}

inline Var operator+(const Var& a, const Var& b) {
  if (a.is_constant()) {
    if (b.is_constant()) return Var(a.value() + b.value());
    return detail::add_c(b, a.value());
  }
  if (b.is_constant()) return detail::add_c(a, b.value());
  if (detail::same_slot(a, b))
    return detail::record_unary(detail::OpCode::kMulC, a, 2.0, 2.0 * a.value());
  return detail::record_binary(detail::OpCode::kAdd, a, b, a.value() + b.value());
}

inline Var operator-(const Var& a, const Var& b) {
  if (a.is_constant()) {
    if (b.is_constant()) return Var(a.value() - b.value());
    if (a.value() == 0.0) return -b;
    return detail::record_unary(detail::OpCode::kCSub, b, a.value(), a.value() - b.value());
  }
  if (b.is_constant()) return detail::add_c(a, -b.value());
  return detail::record_binary(detail::OpCode::kSub, a, b, a.value() - b.value());
}

inline Var operator*(const Var& a, const Var& b) {
  if (a.is_constant()) {
    if (b.is_constant()) return Var(a.value() * b.value());
    return detail::mul_c(b, a.value());
  }
  if (b.is_constant()) return detail::mul_c(a, b.value());
  if (detail::same_slot(a, b))
    return detail::record_unary(detail::OpCode::kSquare, a, 0.0, a.value() * a.value());
  return detail::record_binary(detail::OpCode::kMul, a, b, a.value() * b.value());
}

inline Var operator/(const Var& a, const Var& b) {
  if (a.is_constant()) {
    if (b.is_constant()) return Var(a.value() / b.value());
    if (a.value() == 0.0) return Var(0.0);
    return detail::record_unary(detail::OpCode::kCDiv, b, a.value(), a.value() / b.value());
  }
  if (b.is_constant()) {
    if (b.value() == 1.0) return a;
    return detail::record_unary(detail::OpCode::kDivC, a, b.value(), a.value() / b.value());
  }
  return detail::record_binary(detail::OpCode::kDiv, a, b, a.value() / b.value());
}

// Mixed overloads so that `x * 2` (int) and `2.0 * x` pick an exact overload.
inline Var operator+(const Var& a, double b) { return a + Var(b); }
inline Var operator+(double a, const Var& b) { return Var(a) + b; }
inline Var operator-(const Var& a, double b) { return a - Var(b); }
inline Var operator-(double a, const Var& b) { return Var(a) - b; }
inline Var operator*(const Var& a, double b) { return a * Var(b); }
inline Var operator*(double a, const Var& b) { return Var(a) * b; }
inline Var operator/(const Var& a, double b) { return a / Var(b); }
inline Var operator/(double a, const Var& b) { return Var(a) / b; }

inline Var& Var::operator+=(const Var& o) { return *this = *this + o; }
inline Var& Var::operator-=(const Var& o) { return *this = *this - o; }
inline Var& Var::operator*=(const Var& o) { return *this = *this * o; }
inline Var& Var::operator/=(const Var& o) { return *this = *this / o; }

// ---------------------------------------------------------------- comparisons (on values)

inline bool operator==(const Var& a, const Var& b) { return a.value() == b.value(); }
inline bool operator!=(const Var& a, const Var& b) { return a.value() != b.value(); }
inline bool operator<(const Var& a, const Var& b) { return a.value() < b.value(); }
inline bool operator<=(const Var& a, const Var& b) { return a.value() <= b.value(); }
inline bool operator>(const Var& a, const Var& b) { return a.value() > b.value(); }
inline bool operator>=(const Var& a, const Var& b) { return a.value() >= b.value(); }
inline bool operator==(const Var& a, double b) { return a.value() == b; }
inline bool operator!=(const Var& a, double b) { return a.value() != b; }
inline bool operator<(const Var& a, double b) { return a.value() < b; }
inline bool operator<=(const Var& a, double b) { return a.value() <= b; }
inline bool operator>(const Var& a, double b) { return a.value() > b; }
inline bool operator>=(const Var& a, double b) { return a.value() >= b; }
inline bool operator==(double a, const Var& b) { return a == b.value(); }
inline bool operator!=(double a, const Var& b) { return a != b.value(); }
inline bool operator<(double a, const Var& b) { return a < b.value(); }
inline bool operator<=(double a, const Var& b) { return a <= b.value(); }
inline bool operator>(double a, const Var& b) { return a > b.value(); }
inline bool operator>=(double a, const Var& b) { return a >= b.value(); }

inline bool isfinite(const Var& a) { return std::isfinite(a.value()); }
inline bool isnan(const Var& a) { return std::isnan(a.value()); }
inline bool isinf(const Var& a) { return std::isinf(a.value()); }

// ---------------------------------------------------------------- elementary functions

namespace detail {
inline Var unary(OpCode code, const Var& a, double result) {
  if (a.is_constant()) return Var(result);
  return record_unary(code, a, 0.0, result);
}
}  // namespace detail

/// x². Recorded as one operation (cheaper than x*x with two distinct operands).
inline Var square(const Var& a) {
  return detail::unary(detail::OpCode::kSquare, a, a.value() * a.value());
}
inline Var sqrt(const Var& a) {
  return detail::unary(detail::OpCode::kSqrt, a, std::sqrt(a.value()));
}
inline Var exp(const Var& a) { return detail::unary(detail::OpCode::kExp, a, std::exp(a.value())); }
inline Var log(const Var& a) { return detail::unary(detail::OpCode::kLog, a, std::log(a.value())); }
inline Var sin(const Var& a) { return detail::unary(detail::OpCode::kSin, a, std::sin(a.value())); }
inline Var cos(const Var& a) { return detail::unary(detail::OpCode::kCos, a, std::cos(a.value())); }
inline Var tan(const Var& a) { return detail::unary(detail::OpCode::kTan, a, std::tan(a.value())); }
inline Var atan(const Var& a) {
  return detail::unary(detail::OpCode::kAtan, a, std::atan(a.value()));
}
inline Var tanh(const Var& a) {
  return detail::unary(detail::OpCode::kTanh, a, std::tanh(a.value()));
}
/// |x|; its derivative is sign(x) (0 at 0), its second derivative 0.
inline Var abs(const Var& a) {
  return detail::unary(detail::OpCode::kAbs, a, std::fabs(a.value()));
}
inline Var fabs(const Var& a) { return abs(a); }

/// a^c for a constant exponent (c = 0, 1, 2 are simplified to 1, a, square(a)).
inline Var pow(const Var& a, double c) {
  if (a.is_constant()) return Var(std::pow(a.value(), c));
  if (c == 0.0) return Var(1.0);
  if (c == 1.0) return a;
  if (c == 2.0) return square(a);
  return detail::record_unary(detail::OpCode::kPowC, a, c, std::pow(a.value(), c));
}
/// c^a for a constant base.
inline Var pow(double c, const Var& a) {
  if (a.is_constant()) return Var(std::pow(c, a.value()));
  return detail::record_unary(detail::OpCode::kCPow, a, c, std::pow(c, a.value()));
}
/// a^b; the derivative with respect to b needs a > 0.
inline Var pow(const Var& a, const Var& b) {
  if (b.is_constant()) return pow(a, b.value());
  if (a.is_constant()) return pow(a.value(), b);
  return detail::record_binary(detail::OpCode::kPow, a, b, std::pow(a.value(), b.value()));
}

namespace detail {
/// A constant lifted onto the tape of `like` (for rare mixed operations).
inline Var lift(double c, const Var& like) {
  Tape& t = tape_of(like);
  return VarAccess::make(c, t.push(OpCode::kConst, 0, 0, c), t.tag);
}
}  // namespace detail

/// atan2(y, x), the angle of the point (x, y).
inline Var atan2(const Var& y, const Var& x) {
  const double r = std::atan2(y.value(), x.value());
  if (y.is_constant() && x.is_constant()) return Var(r);
  if (y.is_constant())
    return detail::record_binary(detail::OpCode::kAtan2, detail::lift(y.value(), x), x, r);
  if (x.is_constant())
    return detail::record_binary(detail::OpCode::kAtan2, y, detail::lift(x.value(), y), r);
  return detail::record_binary(detail::OpCode::kAtan2, y, x, r);
}
inline Var atan2(const Var& y, double x) { return atan2(y, Var(x)); }
inline Var atan2(double y, const Var& x) { return atan2(Var(y), x); }

}  // namespace awefarm::ad
