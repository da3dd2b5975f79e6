#include "awefarm/ad/derivative_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "awefarm/core/error.hpp"

namespace awefarm::ad {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr std::size_t kMaxMissingListed = 10;

/// Records one comparison ad vs fd with allowed error tol * (|fd| + scale).
void compare(DerivativeComparison& c, std::size_t row, std::size_t col, double ad, double fd,
             double scale) {
  const double err = std::fabs(ad - fd);
  const double allowed = c.tolerance * (std::fabs(fd) + scale);
  double ratio = err / allowed;
  if (std::isnan(err)) ratio = std::numeric_limits<double>::infinity();
  ++c.n_compared;
  if (!(ratio <= 1.0)) ++c.n_failed;
  c.max_abs_error = std::max(c.max_abs_error, std::isnan(err) ? INFINITY : err);
  const double mag = std::max({std::fabs(ad), std::fabs(fd), scale});
  if (mag > 0.0)
    c.max_rel_error = std::max(c.max_rel_error, std::isnan(err) ? INFINITY : err / mag);
  if (ratio > c.worst_ratio || c.n_compared == 1) {
    c.worst_ratio = ratio;
    c.worst_row = row;
    c.worst_col = col;
    c.worst_ad = ad;
    c.worst_fd = fd;
  }
}

std::string describe(const char* name, const DerivativeComparison& c, const char* col_name) {
  return fmt::format(
      "  {:<9} {}: {} compared, {} failed, tolerance {:.3g}; max abs error {:.3g}, max rel error "
      "{:.3g}; worst ({}, {} {}): ad {:.12g} vs fd {:.12g} (error/allowed {:.3g})\n",
      name, c.passed() ? "ok" : "FAILED", c.n_compared, c.n_failed, c.tolerance, c.max_abs_error,
      c.max_rel_error, c.worst_row, col_name, c.worst_col, c.worst_ad, c.worst_fd, c.worst_ratio);
}

}  // namespace

bool DerivativeCheckReport::passed() const {
  return values.passed() && jacobian.passed() && hessian.passed() &&
         jacobian_pattern_missing == 0 && hessian_pattern_missing == 0;
}

std::string DerivativeCheckReport::to_string() const {
  std::string s = fmt::format("derivative check {}{}\n", passed() ? "PASSED" : "FAILED",
                              directional ? " (directional, perturbation map)" : "");
  const char* col = directional ? "direction" : "col";
  s += describe("values", values, "output");
  s += describe("jacobian", jacobian, col);
  if (hessian_checked) {
    s += describe("hessian", hessian, col);
  } else {
    s += "  hessian   not checked\n";
  }
  if (!directional) {
    s += fmt::format("  pattern   jacobian: {} significant entries missing",
                     jacobian_pattern_missing);
    for (const auto& [r, c] : jacobian_missing_entries) s += fmt::format(" ({}, {})", r, c);
    s += fmt::format("; hessian: {} missing", hessian_pattern_missing);
    for (const auto& [r, c] : hessian_missing_entries) s += fmt::format(" ({}, {})", r, c);
    s += "\n";
  }
  return s;
}

DerivativeCheckReport check_derivatives(const Function& f, const ReferenceFunction& reference,
                                        std::span<const double> x, std::span<const double> w,
                                        const DerivativeCheckOptions& options) {
  const std::size_t n = f.n_in(), m = f.n_out();
  if (x.size() != n)
    throw InputError("derivative_check.x", std::to_string(x.size()),
                     fmt::format("needs {} entries (the function's inputs)", n));
  if (w.size() != m)
    throw InputError("derivative_check.w", std::to_string(w.size()),
                     fmt::format("needs {} entries (the function's outputs)", m));
  if (!reference) throw InputError("derivative_check.reference: no reference function given");
  const bool directional = static_cast<bool>(options.perturb);
  const std::size_t n_dir = directional ? options.n_directions : n;
  if (directional && n_dir == 0)
    throw InputError("derivative_check.n_directions", "0", "must be > 0 with a perturbation map");

  DerivativeCheckReport rep;
  rep.directional = directional;
  const double hj = options.jacobian_step, hh = options.hessian_step;
  rep.values.tolerance = 1e-10;
  rep.jacobian.tolerance = options.jacobian_tolerance > 0.0
                               ? options.jacobian_tolerance
                               : options.tolerance_factor * (hj * hj + kEps / hj);
  rep.hessian.tolerance = options.hessian_tolerance > 0.0
                              ? options.hessian_tolerance
                              : options.tolerance_factor * (hh * hh + kEps / (hh * hh));

  // --- AD derivatives at x (dense)
  Workspace ws = f.make_workspace();
  const SparsityPattern& jp = f.jacobian_pattern();
  const SparsityPattern& hp = f.hessian_pattern();
  std::vector<double> f_ad(m), jac(jp.nnz()), hess(hp.nnz());
  f.eval_all(x, w, f_ad, jac, hess, ws);
  std::vector<double> jd(m * n, 0.0), hd(n * n, 0.0);
  std::vector<char> in_jac(m * n, 0), in_hess(n * n, 0);
  for (std::size_t e = 0; e < jp.nnz(); ++e) {
    jd[jp.rows[e] * n + jp.cols[e]] = jac[e];
    in_jac[jp.rows[e] * n + jp.cols[e]] = 1;
  }
  for (std::size_t e = 0; e < hp.nnz(); ++e) {
    const std::size_t r = hp.rows[e], c = hp.cols[e];
    hd[r * n + c] = hd[c * n + r] = hess[e];
    in_hess[r * n + c] = in_hess[c * n + r] = 1;
  }
  std::vector<double> grad(n, 0.0);  // gradient of the Lagrangian w^T F
  for (std::size_t e = 0; e < jp.nnz(); ++e) grad[jp.cols[e]] += w[jp.rows[e]] * jac[e];

  // --- values
  std::vector<double> f_ref(m), fp(m), fm(m);
  reference(x.data(), f_ref.data());
  for (std::size_t i = 0; i < m; ++i) compare(rep.values, i, 0, f_ad[i], f_ref[i], 1.0);
  double lag0 = 0.0;
  for (std::size_t i = 0; i < m; ++i) lag0 += w[i] * f_ref[i];

  std::vector<double> xa(x.begin(), x.end()), xb(x.begin(), x.end());
  std::vector<double> tmp(n);
  // Point reached by step a along direction i (and then b along j when j < n_dir).
  auto step_point = [&](std::size_t i, double a, std::size_t j, double b,
                        std::vector<double>& out) {
    if (!directional) {
      std::copy(x.begin(), x.end(), out.begin());
      out[i] += a;
      if (j < n_dir) out[j] += b;
      return;
    }
    options.perturb(x, i, a, out);
    if (j < n_dir) {
      tmp = out;
      options.perturb(tmp, j, b, out);
    }
  };
  auto step_of = [&](double rel, std::size_t i) {
    return directional ? rel : rel * std::max(1.0, std::fabs(x[i]));
  };

  // --- Jacobian columns / directional derivatives
  std::vector<double> dir(n);
  for (std::size_t i = 0; i < n_dir; ++i) {
    const double h = step_of(hj, i);
    step_point(i, h, n_dir, 0.0, xa);
    step_point(i, -h, n_dir, 0.0, xb);
    reference(xa.data(), fp.data());
    reference(xb.data(), fm.data());
    for (std::size_t k = 0; k < n; ++k) dir[k] = directional ? (xa[k] - xb[k]) / (2.0 * h) : 0.0;
    if (!directional) dir[i] = 1.0;
    const double xscale = directional ? 1.0 : std::max(1.0, std::fabs(x[i]));
    for (std::size_t r = 0; r < m; ++r) {
      const double fd = (fp[r] - fm[r]) / (2.0 * h);
      double ad = 0.0;
      if (directional) {
        for (std::size_t k = 0; k < n; ++k) ad += jd[r * n + k] * dir[k];
      } else {
        ad = jd[r * n + i];
      }
      const std::size_t before = rep.jacobian.n_failed;
      compare(rep.jacobian, r, i, ad, fd, std::max(1.0, std::fabs(f_ref[r])) / xscale);
      if (!directional && !in_jac[r * n + i] && rep.jacobian.n_failed > before) {
        ++rep.jacobian_pattern_missing;
        if (rep.jacobian_missing_entries.size() < kMaxMissingListed)
          rep.jacobian_missing_entries.emplace_back(r, i);
      }
    }
  }

  // --- Lagrangian Hessian: second differences of w^T F
  if (options.check_hessian) {
    rep.hessian_checked = true;
    auto lagrangian = [&](const std::vector<double>& xp) {
      reference(xp.data(), fp.data());
      double s = 0.0;
      for (std::size_t r = 0; r < m; ++r) s += w[r] * fp[r];
      return s;
    };
    std::vector<double> xpp(n), xpm(n), xmp(n), xmm(n), vi(n), vj(n);
    const double lscale = std::max(1.0, std::fabs(lag0));
    for (std::size_t j = 0; j < n_dir; ++j) {
      for (std::size_t i = j; i < n_dir; ++i) {  // row i >= col j
        const double h1 = step_of(hh, i), h2 = step_of(hh, j);
        step_point(i, h1, j, h2, xpp);
        step_point(i, h1, j, -h2, xpm);
        step_point(i, -h1, j, h2, xmp);
        step_point(i, -h1, j, -h2, xmm);
        const double fd = (lagrangian(xpp) - lagrangian(xpm) - lagrangian(xmp) + lagrangian(xmm)) /
                          (4.0 * h1 * h2);
        double ad = 0.0;
        if (!directional) {
          ad = hd[i * n + j];
        } else {
          // d²L/dh_i dh_j = v_i^T H v_j + grad^T d²x/dh_i dh_j for the composite map.
          step_point(i, h1, j, 0.0, xa);
          step_point(i, -h1, j, 0.0, xb);
          for (std::size_t k = 0; k < n; ++k) vi[k] = (xa[k] - xb[k]) / (2.0 * h1);
          step_point(i, 0.0, j, h2, xa);
          step_point(i, 0.0, j, -h2, xb);
          for (std::size_t k = 0; k < n; ++k) vj[k] = (xa[k] - xb[k]) / (2.0 * h2);
          for (std::size_t k = 0; k < n; ++k) {
            double hv = 0.0;
            for (std::size_t l = 0; l < n; ++l) hv += hd[k * n + l] * vj[l];
            const double x2 = (xpp[k] - xpm[k] - xmp[k] + xmm[k]) / (4.0 * h1 * h2);
            ad += vi[k] * hv + grad[k] * x2;
          }
        }
        const double scale =
            directional
                ? lscale
                : lscale / (std::max(1.0, std::fabs(x[i])) * std::max(1.0, std::fabs(x[j])));
        const std::size_t before = rep.hessian.n_failed;
        compare(rep.hessian, i, j, ad, fd, scale);
        if (!directional && !in_hess[i * n + j] && rep.hessian.n_failed > before) {
          ++rep.hessian_pattern_missing;
          if (rep.hessian_missing_entries.size() < kMaxMissingListed)
            rep.hessian_missing_entries.emplace_back(i, j);
        }
      }
    }
  }
  return rep;
}

}  // namespace awefarm::ad
