#include "awefarm/ocp/nlp_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "awefarm/core/error.hpp"

namespace awefarm::ocp {

namespace {

/// Compares one dense column `provided` against `fd`; `in_pattern[i]` says whether row i is
/// structurally present. Rows below `first_row` are skipped (Hessian lower triangle).
void compare_column(NlpDerivativeComparison& c, int col, const std::vector<double>& provided,
                    const std::vector<double>& fd, const std::vector<char>& in_pattern, double tol,
                    int first_row = 0) {
  for (int i = first_row; i < static_cast<int>(fd.size()); ++i) {
    const double scale = std::max({1.0, std::fabs(provided[i]), std::fabs(fd[i])});
    const double err = std::fabs(provided[i] - fd[i]) / scale;
    const bool missing = !in_pattern[i] && std::fabs(fd[i]) > tol * std::max(1.0, std::fabs(fd[i]));
    if (!in_pattern[i] && !missing) continue;
    ++c.n_compared;
    if (missing) ++c.n_missing_in_pattern;
    if (err > tol || missing) ++c.n_failed;
    if (err > c.max_error || (missing && c.worst_row < 0)) {
      c.max_error = std::max(c.max_error, err);
      c.worst_row = i;
      c.worst_col = col;
      c.worst_provided = provided[i];
      c.worst_fd = fd[i];
    }
  }
}

std::string describe(const char* what, const NlpDerivativeComparison& c) {
  return fmt::format("{}: {} compared, {} failed ({} missing in pattern), max error {:.2e}", what,
                     c.n_compared, c.n_failed, c.n_missing_in_pattern, c.max_error);
}

}  // namespace

bool NlpCheckReport::passed() const {
  return gradient.passed() && jacobian.passed() && (!hessian_checked || hessian.passed());
}

std::string NlpCheckReport::to_string() const {
  std::string s = describe("gradient", gradient);
  if (gradient.worst_col >= 0)
    s += fmt::format(" at w[{}] (provided {:.8g}, fd {:.8g})", gradient.worst_col,
                     gradient.worst_provided, gradient.worst_fd);
  s += '\n';
  s += describe("jacobian", jacobian);
  if (!worst_jacobian_entry.empty())
    s += fmt::format(" at {} (provided {:.8g}, fd {:.8g})", worst_jacobian_entry,
                     jacobian.worst_provided, jacobian.worst_fd);
  if (hessian_checked) {
    s += '\n';
    s += describe("hessian", hessian);
    if (!worst_hessian_entry.empty())
      s += fmt::format(" at {} (provided {:.8g}, fd {:.8g})", worst_hessian_entry,
                       hessian.worst_provided, hessian.worst_fd);
  }
  return s;
}

NlpCheckReport check_nlp_derivatives(Nlp& nlp, std::span<const double> w0,
                                     const NlpCheckOptions& options) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  if (static_cast<int>(w0.size()) != n)
    throw InputError("nlp_check.w", "size " + std::to_string(w0.size()),
                     "expected num_variables = " + std::to_string(n));
  if (!options.lambda.empty() && static_cast<int>(options.lambda.size()) != m)
    throw InputError("nlp_check.lambda", "size " + std::to_string(options.lambda.size()),
                     "expected num_constraints = " + std::to_string(m));
  require(options.step > 0, "nlp_check.step", options.step, "must be > 0");
  require(options.tolerance > 0, "nlp_check.tolerance", options.tolerance, "must be > 0");

  const double tol = options.tolerance;
  NlpCheckReport report;
  std::vector<double> w(w0.begin(), w0.end());
  auto step_of = [&](int j) { return options.step * std::max(1.0, std::fabs(w0[j])); };

  // Provided first derivatives at w0.
  std::vector<double> grad(n);
  nlp.gradient(w0, true, grad);
  const TripletPattern& jp = nlp.jacobian_pattern();
  std::vector<double> jv(jp.nnz());
  nlp.jacobian(w0, true, jv);
  // Column-wise view of the Jacobian pattern (duplicates summed).
  std::vector<std::vector<int>> jac_by_col(n);
  for (std::size_t e = 0; e < jp.nnz(); ++e) {
    AWEFARM_DEMAND(jp.rows[e] >= 0 && jp.rows[e] < m && jp.cols[e] >= 0 && jp.cols[e] < n);
    jac_by_col[jp.cols[e]].push_back(static_cast<int>(e));
  }

  // Gradient and Jacobian, column by column.
  std::vector<double> g_plus(m), g_minus(m), fd(m), prov(m);
  std::vector<char> in_pattern(m);
  std::vector<double> gfd(1), gprov(1);
  const std::vector<char> always(1, 1);
  for (int j = 0; j < n; ++j) {
    const double h = step_of(j);
    w[j] = w0[j] + h;
    const double f_plus = nlp.objective(w, true);
    nlp.constraints(w, true, g_plus);
    w[j] = w0[j] - h;
    const double f_minus = nlp.objective(w, true);
    nlp.constraints(w, true, g_minus);
    w[j] = w0[j];
    gfd[0] = (f_plus - f_minus) / (2 * h);
    gprov[0] = grad[j];
    compare_column(report.gradient, j, gprov, gfd, always, tol);
    // The gradient comparison uses row 0; its column is the variable.
    for (int i = 0; i < m; ++i) fd[i] = (g_plus[i] - g_minus[i]) / (2 * h);
    std::fill(prov.begin(), prov.end(), 0.0);
    std::fill(in_pattern.begin(), in_pattern.end(), 0);
    for (int e : jac_by_col[j]) {
      prov[jp.rows[e]] += jv[e];
      in_pattern[jp.rows[e]] = 1;
    }
    compare_column(report.jacobian, j, prov, fd, in_pattern, tol);
  }
  if (report.jacobian.worst_row >= 0)
    report.worst_jacobian_entry = nlp.constraint_name(report.jacobian.worst_row) + " / " +
                                  nlp.variable_name(report.jacobian.worst_col);

  if (options.check_hessian) {
    report.hessian_checked = true;
    std::vector<double> lambda = options.lambda;
    if (lambda.empty()) {
      std::mt19937 rng(options.seed);
      std::uniform_real_distribution<double> dist(-1.0, 1.0);
      lambda.resize(m);
      for (double& l : lambda) l = dist(rng);
    }
    // ∇L(w) = σ ∇f + Jᵀ λ from the provided derivatives.
    std::vector<double> jwork(jp.nnz());
    auto lagrangian_gradient = [&](std::span<const double> x, std::vector<double>& out) {
      nlp.gradient(x, true, out);
      for (double& v : out) v *= options.sigma;
      nlp.jacobian(x, false, jwork);
      for (std::size_t e = 0; e < jp.nnz(); ++e) out[jp.cols[e]] += lambda[jp.rows[e]] * jwork[e];
    };
    const TripletPattern& hp = nlp.hessian_pattern();
    std::vector<double> hv(hp.nnz());
    nlp.hessian(w0, true, options.sigma, lambda, true, hv);
    std::vector<std::vector<int>> hess_by_col(n);
    for (std::size_t e = 0; e < hp.nnz(); ++e) {
      AWEFARM_DEMAND(hp.rows[e] >= 0 && hp.rows[e] < n && hp.cols[e] >= 0 && hp.cols[e] < n);
      AWEFARM_DEMAND(hp.rows[e] >= hp.cols[e]);  // lower triangle (nlp.hpp)
      hess_by_col[hp.cols[e]].push_back(static_cast<int>(e));
    }
    std::vector<double> l_plus(n), l_minus(n), hfd(n), hprov(n);
    std::vector<char> h_in(n);
    for (int j = 0; j < n; ++j) {
      const double h = step_of(j);
      w[j] = w0[j] + h;
      lagrangian_gradient(w, l_plus);
      w[j] = w0[j] - h;
      lagrangian_gradient(w, l_minus);
      w[j] = w0[j];
      for (int i = 0; i < n; ++i) hfd[i] = (l_plus[i] - l_minus[i]) / (2 * h);
      std::fill(hprov.begin(), hprov.end(), 0.0);
      std::fill(h_in.begin(), h_in.end(), 0);
      for (int e : hess_by_col[j]) {
        hprov[hp.rows[e]] += hv[e];
        h_in[hp.rows[e]] = 1;
      }
      compare_column(report.hessian, j, hprov, hfd, h_in, tol, /*first_row=*/j);
    }
    if (report.hessian.worst_row >= 0)
      report.worst_hessian_entry = nlp.variable_name(report.hessian.worst_row) + " / " +
                                   nlp.variable_name(report.hessian.worst_col);
  }
  // Leave the caches at w0.
  nlp.objective(w0, true);
  std::vector<double> g0(m);
  nlp.constraints(w0, false, g0);
  return report;
}

}  // namespace awefarm::ocp
