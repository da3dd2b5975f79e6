#pragma once
/// @file model_functions.hpp
/// The model's point functions recorded once on the AD tape (sparse Jacobian and Lagrangian
/// Hessian available, thread-safe evaluation with per-thread workspaces), and the solution of
/// the index-1 DAE for (ẋ, z) at a given (x, u, θ, p).

#include <span>
#include <vector>

#include "awefarm/ad/function.hpp"
#include "awefarm/model/system_model.hpp"

namespace awefarm::model {

struct ModelFunctions {
  ad::Function residual;     ///< F: point → n_x + n_z rows
  ad::Function constraints;  ///< path constraints: point → model.path_constraints().size()
  ad::Function integrands;   ///< point → kNumIntegrands
  ad::Function invariants;   ///< point → model.num_invariants()

  /// Records all functions (the model is branch-free, so the recording point is immaterial).
  static ModelFunctions record(const SystemModel& model);
};

/// Solves F(ẋ, x, u, z, θ, p) = 0 for ẋ and z in place in `point` (layout().point_size()), the
/// other entries fixed. F is affine in (ẋ, z) (docs/model-formulation.md §5: index-1 in q̈, λ), so
/// Newton converges in one step; two are taken and the residual is checked.
/// @throws SolverError if the system is singular or the residual stays above `tol`.
void solve_derivatives(const SystemModel& model, const ad::Function& residual,
                       std::span<double> point, double tol = 1e-8);
/// The same with a caller-owned workspace of `residual` (no allocation of tape memory).
void solve_derivatives(const SystemModel& model, const ad::Function& residual,
                       std::span<double> point, ad::Workspace& ws, double tol = 1e-8);

}  // namespace awefarm::model
