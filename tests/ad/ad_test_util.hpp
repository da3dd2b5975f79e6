#pragma once
// Helpers shared by the tests of the AD layer.

#include <vector>

#include "awefarm/ad/function.hpp"

namespace awefarm::ad::test {

/// Dense evaluation of a Function: values, Jacobian (row-major m x n) and full symmetric
/// Lagrangian Hessian (n x n), all through eval_all.
struct Dense {
  std::vector<double> f, jac, hess;
};

inline Dense dense_eval(const Function& fn, const std::vector<double>& x,
                        const std::vector<double>& w) {
  const std::size_t n = fn.n_in(), m = fn.n_out();
  Workspace ws = fn.make_workspace();
  std::vector<double> f(m), jv(fn.jacobian_pattern().nnz()), hv(fn.hessian_pattern().nnz());
  fn.eval_all(x, w, f, jv, hv, ws);
  Dense d{f, std::vector<double>(m * n, 0.0), std::vector<double>(n * n, 0.0)};
  const auto& jp = fn.jacobian_pattern();
  for (std::size_t e = 0; e < jp.nnz(); ++e) d.jac[jp.rows[e] * n + jp.cols[e]] = jv[e];
  const auto& hp = fn.hessian_pattern();
  for (std::size_t e = 0; e < hp.nnz(); ++e) {
    d.hess[hp.rows[e] * n + hp.cols[e]] = hv[e];
    d.hess[hp.cols[e] * n + hp.rows[e]] = hv[e];
  }
  return d;
}

}  // namespace awefarm::ad::test
