#pragma once
/// @file nlp.hpp
/// The interface between the transcription (ocp/) and the NLP solver adapter (solver/): a
/// sparse nonlinear program
///     min f(w)  s.t.  g_lb ≤ g(w) ≤ g_ub,  w_lb ≤ w ≤ w_ub,
/// with exact first derivatives and the exact Hessian of the Lagrangian
/// σ f + Σ λ_i g_i (IPOPT's structure-then-values contract: patterns are fixed, values are
/// filled per call in pattern order). Implementations may cache on `new_w`.

#include <span>
#include <string>
#include <vector>

namespace awefarm::ocp {

/// Coordinate (triplet) sparsity pattern, 0-based.
struct TripletPattern {
  std::vector<int> rows, cols;
  std::size_t nnz() const { return rows.size(); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
                      std::span<double> g_ub) const = 0;
  virtual void initial_point(std::span<double> w) const = 0;

  virtual double objective(std::span<const double> w, bool new_w) = 0;
  virtual void gradient(std::span<const double> w, bool new_w, std::span<double> grad) = 0;
  virtual void constraints(std::span<const double> w, bool new_w, std::span<double> g) = 0;
  /// Pattern of dg/dw (num_constraints × num_variables); duplicates are summed by the solver.
  virtual const TripletPattern& jacobian_pattern() const = 0;
  virtual void jacobian(std::span<const double> w, bool new_w, std::span<double> values) = 0;
  /// Lower triangle (row ≥ col) of ∇²(σ f + λᵀg); duplicates are summed by the solver.
  virtual const TripletPattern& hessian_pattern() const = 0;
  virtual void hessian(std::span<const double> w, bool new_w, double sigma,
                       std::span<const double> lambda, bool new_lambda,
                       std::span<double> values) = 0;

  /// Readable names for diagnostics ("x[12].q21[2]", "collocation[3,2].dynamics_constraint10").
  virtual std::string variable_name(int i) const { return "w[" + std::to_string(i) + "]"; }
  virtual std::string constraint_name(int i) const { return "g[" + std::to_string(i) + "]"; }
};

}  // namespace awefarm::ocp
