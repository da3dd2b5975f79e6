#include "awefarm/model/model_functions.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>

#include "awefarm/ad/eigen.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::model {
namespace {

template <class Fn>
ad::Function record_one(const SystemModel& model, int n_out, Fn fn) {
  std::vector<double> x0(model.layout().point_size(), 0.5);
  ad::Recorder rec;
  auto in = rec.independent(x0);
  std::vector<ad::Var> out(n_out);
  fn(in.data(), out.data());
  return rec.finish(out);
}

}  // namespace

ModelFunctions ModelFunctions::record(const SystemModel& model) {
  ModelFunctions f;
  f.residual = record_one(model, model.num_residuals(),
                          [&](const ad::Var* in, ad::Var* out) { model.residual(in, out); });
  f.constraints =
      record_one(model, static_cast<int>(model.path_constraints().size()),
                 [&](const ad::Var* in, ad::Var* out) { model.path_constraint_values(in, out); });
  f.integrands = record_one(model, kNumIntegrands,
                            [&](const ad::Var* in, ad::Var* out) { model.integrands(in, out); });
  f.invariants = record_one(model, model.num_invariants(),
                            [&](const ad::Var* in, ad::Var* out) { model.invariants(in, out); });
  return f;
}

void solve_derivatives(const SystemModel& model, const ad::Function& residual,
                       std::span<double> point, double tol) {
  auto ws = residual.make_workspace();
  solve_derivatives(model, residual, point, ws, tol);
}

void solve_derivatives(const SystemModel& model, const ad::Function& residual,
                       std::span<double> point, ad::Workspace& ws, double tol) {
  const auto& L = model.layout();
  AWEFARM_DEMAND(static_cast<int>(point.size()) == L.point_size());
  const int nx = L.x.size(), nz = L.z.size(), n = nx + nz;
  // Unknown columns: ẋ (0..nx−1) and z (off_z..off_z+nz−1).
  std::vector<int> col_to_unknown(L.point_size(), -1);
  for (int i = 0; i < nx; ++i) col_to_unknown[L.off_xdot() + i] = i;
  for (int i = 0; i < nz; ++i) col_to_unknown[L.off_z() + i] = nx + i;
  const auto& pat = residual.jacobian_pattern();
  std::vector<double> f(n), jac(pat.nnz());
  for (int it = 0; it < 3; ++it) {
    residual.eval_jacobian(point, f, jac, ws);
    Eigen::Map<Eigen::VectorXd> fv(f.data(), n);
    if (it > 0 && fv.lpNorm<Eigen::Infinity>() <= tol) return;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t e = 0; e < pat.nnz(); ++e) {
      const int c = col_to_unknown[pat.cols[e]];
      if (c >= 0) A(pat.rows[e], c) += jac[e];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
    if (!lu.isInvertible())
      throw SolverError("singular", fmt::format("DAE not index 1 at this point: d F/d(xdot, z) has "
                                                "rank {} < {}",
                                                lu.rank(), n));
    const Eigen::VectorXd step = lu.solve(-fv);
    for (int i = 0; i < nx; ++i) point[L.off_xdot() + i] += step[i];
    for (int i = 0; i < nz; ++i) point[L.off_z() + i] += step[nx + i];
  }
  residual.eval(point, f, ws);
  const double r = Eigen::Map<Eigen::VectorXd>(f.data(), n).lpNorm<Eigen::Infinity>();
  if (!(r <= tol))
    throw SolverError("not_converged", fmt::format("DAE residual {:.3g} after solving for "
                                                   "(xdot, z), tolerance {:.3g}",
                                                   r, tol));
}

}  // namespace awefarm::model
