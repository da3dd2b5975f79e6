#pragma once
/// @file forward_dual.hpp
/// Forward-mode dual numbers over any scalar S (double, ad::Var, or another Dual), for
/// derivatives that must themselves become part of a recorded model: Dual<Dual<Var>> evaluates a
/// Lagrangian energy term and yields d/dt(∂T/∂q̇) and ∂T/∂q as ordinary Var expressions on the
/// tape (SystemModel::residual, src/model/system_model_eval.cpp). With S = Var, zero tangents are
/// constant Vars and fold away.

#include <cmath>

namespace awefarm::ad {

template <class S>
struct Dual {
  S v{};  ///< value
  S d{};  ///< tangent (directional derivative)
  Dual() = default;
  Dual(double c) : v(c), d(0.0) {}  // NOLINT(runtime/explicit): constants mix freely
  Dual(S value, S tangent) : v(value), d(tangent) {}
  template <class U = S, class = std::enable_if_t<!std::is_same_v<U, double>>>
  Dual(const S& value) : v(value), d(0.0) {}  // NOLINT(runtime/explicit)
};

template <class S>
Dual<S> operator+(const Dual<S>& a, const Dual<S>& b) {
  return {a.v + b.v, a.d + b.d};
}
template <class S>
Dual<S> operator-(const Dual<S>& a, const Dual<S>& b) {
  return {a.v - b.v, a.d - b.d};
}
template <class S>
Dual<S> operator-(const Dual<S>& a) {
  return {-a.v, -a.d};
}
template <class S>
Dual<S> operator*(const Dual<S>& a, const Dual<S>& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
template <class S>
Dual<S> operator/(const Dual<S>& a, const Dual<S>& b) {
  const S q = a.v / b.v;
  return {q, (a.d - q * b.d) / b.v};
}
template <class S>
Dual<S> operator+(const Dual<S>& a, double b) {
  return {a.v + b, a.d};
}
template <class S>
Dual<S> operator+(double a, const Dual<S>& b) {
  return {a + b.v, b.d};
}
template <class S>
Dual<S> operator-(const Dual<S>& a, double b) {
  return {a.v - b, a.d};
}
template <class S>
Dual<S> operator-(double a, const Dual<S>& b) {
  return {a - b.v, -b.d};
}
template <class S>
Dual<S> operator*(const Dual<S>& a, double b) {
  return {a.v * b, a.d * b};
}
template <class S>
Dual<S> operator*(double a, const Dual<S>& b) {
  return {a * b.v, a * b.d};
}
template <class S>
Dual<S> operator/(const Dual<S>& a, double b) {
  return {a.v / b, a.d / b};
}
template <class S>
Dual<S> operator/(double a, const Dual<S>& b) {
  const S q = a / b.v;
  return {q, -q * b.d / b.v};
}
template <class S>
Dual<S>& operator+=(Dual<S>& a, const Dual<S>& b) {
  return a = a + b;
}
template <class S>
Dual<S>& operator-=(Dual<S>& a, const Dual<S>& b) {
  return a = a - b;
}
template <class S>
Dual<S>& operator*=(Dual<S>& a, const Dual<S>& b) {
  return a = a * b;
}

template <class S>
Dual<S> sqrt(const Dual<S>& a) {
  using std::sqrt;
  const S r = sqrt(a.v);
  return {r, a.d / (2.0 * r)};
}
template <class S>
Dual<S> pow(const Dual<S>& a, double p) {
  using std::pow;
  return {pow(a.v, p), p * pow(a.v, p - 1.0) * a.d};
}
template <class S>
Dual<S> sin(const Dual<S>& a) {
  using std::cos;
  using std::sin;
  return {sin(a.v), cos(a.v) * a.d};
}
template <class S>
Dual<S> cos(const Dual<S>& a) {
  using std::cos;
  using std::sin;
  return {cos(a.v), -sin(a.v) * a.d};
}

}  // namespace awefarm::ad
