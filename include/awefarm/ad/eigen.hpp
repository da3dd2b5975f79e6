#pragma once
/// @file eigen.hpp
/// Eigen support for awefarm::ad::Var: NumTraits and the mixed Var/double scalar products, so
/// that Eigen::Matrix<Var, 3, 1> and Matrix<Var, 3, 3> work with products, cross, dot, norm,
/// transpose, and with double matrices on either side (`R_double * v_var`).

#include <Eigen/Core>

#include "awefarm/ad/var.hpp"

namespace Eigen {

template <>
struct NumTraits<awefarm::ad::Var> : NumTraits<double> {
  using Real = awefarm::ad::Var;
  using NonInteger = awefarm::ad::Var;
  using Nested = awefarm::ad::Var;
  using Literal = awefarm::ad::Var;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 4,
    MulCost = 4
  };
  static inline Real epsilon() { return Real(NumTraits<double>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static inline Real highest() { return Real(NumTraits<double>::highest()); }
  static inline Real lowest() { return Real(NumTraits<double>::lowest()); }
  static inline int digits10() { return NumTraits<double>::digits10(); }
};

template <typename BinaryOp>
struct ScalarBinaryOpTraits<awefarm::ad::Var, double, BinaryOp> {
  using ReturnType = awefarm::ad::Var;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, awefarm::ad::Var, BinaryOp> {
  using ReturnType = awefarm::ad::Var;
};

}  // namespace Eigen
