// The derivative checker passes correct derivatives and flags wrong ones.
#include "awefarm/ad/derivative_check.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "awefarm/ad/eigen.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::ad {
namespace {

template <class T>
std::vector<T> model(const std::vector<T>& x) {
  using std::exp;
  using std::sin;
  using std::sqrt;
  return {x[0] * x[1] + sin(x[2]), sqrt(1.0 + x[0] * x[0] + x[3] * x[3]),
          exp(0.1 * x[1]) * x[2] / (2.0 + x[3] * x[3])};
}

Function record_model(const std::vector<double>& x0) {
  Recorder rec;
  auto x = rec.independent(x0);
  return rec.finish(model(x));
}

const std::vector<double> kX{0.3, -1.2, 0.7, 2.5};
const std::vector<double> kW{1.0, -0.7, 2.0};

TEST(DerivativeCheck, PassesCorrectDerivatives) {
  Function f = record_model(kX);
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        auto r = model(std::vector<double>(x, x + 4));
        std::copy(r.begin(), r.end(), y);
      },
      kX, kW);
  EXPECT_TRUE(rep.passed()) << rep.to_string();
  EXPECT_TRUE(rep.hessian_checked);
  EXPECT_EQ(rep.jacobian.n_compared, 12u);
  EXPECT_EQ(rep.hessian.n_compared, 10u);
  EXPECT_LT(rep.jacobian.max_rel_error, 1e-7);
  EXPECT_LT(rep.hessian.max_rel_error, 1e-4);
  EXPECT_NE(rep.to_string().find("PASSED"), std::string::npos);
}

TEST(DerivativeCheck, FlagsAFunctionThatDiffersFromTheRecording) {
  Function f = record_model(kX);
  // the reference has 1.01 x0 x1 instead of x0 x1: wrong d/dx0, d/dx1 and d²/dx0dx1 of row 0
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        auto r = model(std::vector<double>(x, x + 4));
        std::copy(r.begin(), r.end(), y);
        y[0] += 0.01 * x[0] * x[1];
      },
      kX, kW);
  EXPECT_FALSE(rep.passed());
  EXPECT_FALSE(rep.jacobian.passed());
  EXPECT_FALSE(rep.hessian.passed());
  EXPECT_EQ(rep.jacobian.worst_row, 0u);
  EXPECT_EQ(rep.jacobian.n_failed, 2u);
  EXPECT_EQ(rep.hessian.worst_row, 1u);
  EXPECT_EQ(rep.hessian.worst_col, 0u);
  EXPECT_NE(rep.to_string().find("FAILED"), std::string::npos);
}

TEST(DerivativeCheck, FlagsAWrongSecondDerivativeOnly) {
  // the reference adds (x2 - 0.7)^3 to row 2: same value and gradient at x, other Hessian.
  Function f = record_model(kX);
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        auto r = model(std::vector<double>(x, x + 4));
        std::copy(r.begin(), r.end(), y);
        y[2] += 0.0 * x[2] + (x[2] - 0.7) * (x[2] - 0.7) * 0.5;
      },
      kX, kW);
  EXPECT_TRUE(rep.values.passed());
  EXPECT_TRUE(rep.jacobian.passed()) << rep.to_string();
  EXPECT_FALSE(rep.hessian.passed());
  EXPECT_EQ(rep.hessian.worst_row, 2u);
  EXPECT_EQ(rep.hessian.worst_col, 2u);
}

TEST(DerivativeCheck, FlagsIncompleteSparsityPattern) {
  Function f = record_model(kX);
  // the reference makes row 1 depend on x1 as well
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        auto r = model(std::vector<double>(x, x + 4));
        std::copy(r.begin(), r.end(), y);
        y[1] += 0.3 * (x[1] + 1.2);
      },
      kX, kW);
  EXPECT_FALSE(rep.passed());
  EXPECT_EQ(rep.jacobian_pattern_missing, 1u);
  ASSERT_EQ(rep.jacobian_missing_entries.size(), 1u);
  EXPECT_EQ(rep.jacobian_missing_entries[0], (std::pair<std::size_t, std::size_t>{1, 1}));
  EXPECT_EQ(rep.hessian_pattern_missing, 0u);
}

TEST(DerivativeCheck, FlagsWrongValues) {
  Function f = record_model(kX);
  auto rep = check_derivatives(
      f,
      [](const double* x, double* y) {
        auto r = model(std::vector<double>(x, x + 4));
        std::copy(r.begin(), r.end(), y);
        y[2] += 1e-3;
      },
      kX, kW);
  EXPECT_FALSE(rep.values.passed());
  EXPECT_TRUE(rep.jacobian.passed());
  EXPECT_FALSE(rep.passed());
}

TEST(DerivativeCheck, RejectsWrongSizes) {
  Function f = record_model(kX);
  auto ref = [](const double*, double*) {};
  EXPECT_THROW(check_derivatives(f, ref, std::vector<double>{1.0}, kW), InputError);
  EXPECT_THROW(check_derivatives(f, ref, kX, std::vector<double>{1.0}), InputError);
}

// ---------------------------------------------------------------- structured inputs on SO(3)

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a(2), a(1), a(2), 0, -a(0), -a(1), a(0), 0;
  return s;
}

Eigen::Matrix3d expm_so3(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  if (t < 1e-12) return Eigen::Matrix3d::Identity() + k;
  return Eigen::Matrix3d::Identity() + std::sin(t) / t * k + (1 - std::cos(t)) / (t * t) * k * k;
}

/// Inputs: R (9 entries, column-major) and a vector v (3): outputs R v and a quadratic in R.
template <class T>
std::vector<T> rotated(const std::vector<T>& x) {
  Eigen::Matrix<T, 3, 3> R;
  for (int i = 0; i < 9; ++i) R(i % 3, i / 3) = x[i];
  const Eigen::Matrix<T, 3, 1> v(x[9], x[10], x[11]);
  const Eigen::Matrix<T, 3, 1> rv = R * v;
  return {rv(0), rv(1), rv(2), R(2, 0) * R(2, 0) + R(0, 1) * v(2)};
}

/// Directions 0..2 rotate R by exp(h skew(e_i)); 3..5 move v.
void perturb(std::span<const double> x, std::size_t i, double h, std::span<double> out) {
  std::copy(x.begin(), x.end(), out.begin());
  if (i < 3) {
    Eigen::Matrix3d R;
    for (int k = 0; k < 9; ++k) R(k % 3, k / 3) = x[k];
    const Eigen::Matrix3d Rn = R * expm_so3(h * Eigen::Vector3d::Unit(static_cast<int>(i)));
    for (int k = 0; k < 9; ++k) out[k] = Rn(k % 3, k / 3);
  } else {
    out[9 + i - 3] += h;
  }
}

TEST(DerivativeCheck, PerturbationMapOnSo3) {
  const Eigen::Matrix3d R0 = expm_so3(Eigen::Vector3d(0.3, -0.4, 0.5));
  std::vector<double> x0(12);
  for (int k = 0; k < 9; ++k) x0[k] = R0(k % 3, k / 3);
  x0[9] = 1.0;
  x0[10] = -2.0;
  x0[11] = 0.5;
  Function f;
  {
    Recorder rec;
    f = rec.finish(rotated(rec.independent(x0)));
  }
  const std::vector<double> w{0.5, -1.0, 2.0, 1.5};
  auto reference = [](const double* x, double* y) {
    auto r = rotated(std::vector<double>(x, x + 12));
    std::copy(r.begin(), r.end(), y);
  };
  DerivativeCheckOptions opt;
  opt.perturb = perturb;
  opt.n_directions = 6;
  auto rep = check_derivatives(f, reference, x0, w, opt);
  EXPECT_TRUE(rep.directional);
  EXPECT_TRUE(rep.passed()) << rep.to_string();
  EXPECT_EQ(rep.jacobian.n_compared, 4u * 6u);
  EXPECT_EQ(rep.hessian.n_compared, 21u);

  // a reference that is wrong only in the R-dependence is caught along the rotations
  auto wrong = [](const double* x, double* y) {
    auto r = rotated(std::vector<double>(x, x + 12));
    std::copy(r.begin(), r.end(), y);
    y[3] += 0.05 * x[2];
  };
  auto bad = check_derivatives(f, wrong, x0, w, opt);
  EXPECT_FALSE(bad.jacobian.passed()) << bad.to_string();
  EXPECT_EQ(bad.jacobian.worst_row, 3u);
  EXPECT_LT(bad.jacobian.worst_col, 3u);  // a rotation direction
}

}  // namespace
}  // namespace awefarm::ad
