// Eigen 3-vector / 3x3 code on Var: cross, dot, norm, R v, transpose, mixed double matrices.
#include "awefarm/ad/eigen.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "ad/ad_test_util.hpp"
#include "awefarm/ad/derivative_check.hpp"
#include "awefarm/ad/function.hpp"

namespace awefarm::ad {
namespace {

/// A model-like function templated on the scalar: rotation from Euler angles, apparent wind,
/// lift direction, a quadratic drag polar. Inputs: 3 angles, 3 velocity components, 1 alpha.
template <class T>
std::vector<T> kite_like(const std::vector<T>& x) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  using Vec = Eigen::Matrix<T, 3, 1>;
  using Mat = Eigen::Matrix<T, 3, 3>;
  const T cr = cos(x[0]), sr = sin(x[0]), cp = cos(x[1]), sp = sin(x[1]), cy = cos(x[2]),
          sy = sin(x[2]);
  Mat R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  const Vec v(x[3], x[4], x[5]);
  const Eigen::Vector3d wind(8.0, 0.5, 0.0);
  const Vec va = v - wind.cast<T>();
  const Vec vb = R.transpose() * va;  // body-frame apparent wind
  const T speed = va.norm();
  const Vec e_lift = va.cross(R.col(1)).normalized();
  const T cl = 0.1 + 5.0 * x[6];
  const T cd = 0.02 + 0.05 * cl * cl;
  const T q = 0.5 * 1.225 * speed * speed;
  const Vec force = q * (cl * e_lift - cd * va / speed);
  const Eigen::Matrix3d inertia = Eigen::Vector3d(10.0, 20.0, 25.0).asDiagonal();
  const Vec omega_like = inertia * vb;  // double matrix times Var vector
  const Mat rrt = R * R.transpose();    // identity up to rounding
  return {force(0),  force(1),   force(2), vb.dot(va),     omega_like(2),
          rrt(0, 0), (R * v)(1), speed,    R.determinant()};
}

TEST(Eigen, VarMatricesRecordAndDifferentiate) {
  const std::vector<double> x0{0.1, -0.2, 0.3, 20.0, 3.0, -1.0, 0.08};
  Function f;
  {
    Recorder rec;
    auto x = rec.independent(x0);
    f = rec.finish(kite_like(x));
  }
  EXPECT_EQ(f.n_in(), 7u);
  EXPECT_EQ(f.n_out(), 9u);
  // values equal the double instantiation
  auto d = test::dense_eval(f, x0, std::vector<double>(9, 1.0));
  const auto ref = kite_like(x0);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(d.f[i], ref[i], 1e-12 * (1 + std::fabs(ref[i])));
  EXPECT_NEAR(d.f[5], 1.0, 1e-14);
  EXPECT_NEAR(d.f[8], 1.0, 1e-14);
  // |va| = speed depends only on the velocity inputs
  const auto& jp = f.jacobian_pattern();
  for (std::size_t e = 0; e < jp.nnz(); ++e) {
    if (jp.rows[e] == 7) {
      EXPECT_GE(jp.cols[e], 3u);
      EXPECT_LE(jp.cols[e], 5u);
    }
  }
  // derivatives against finite differences, at another point
  const std::vector<double> x1{0.15, -0.1, 0.25, 18.0, 2.0, -0.5, 0.1};
  const std::vector<double> w{1.0, -0.5, 0.25, 0.01, 0.02, 1.0, 0.3, -0.2, 0.7};
  auto report = check_derivatives(
      f,
      [](const double* x, double* y) {
        const auto r = kite_like(std::vector<double>(x, x + 7));
        std::copy(r.begin(), r.end(), y);
      },
      x1, w);
  EXPECT_TRUE(report.passed()) << report.to_string();
}

TEST(Eigen, MixedScalarExpressions) {
  Recorder rec;
  auto x = rec.independent(std::vector<double>{1.0, 2.0, 3.0});
  Eigen::Matrix<Var, 3, 1> v(x[0], x[1], x[2]);
  const Eigen::Vector3d c(0.5, -1.0, 2.0);
  Eigen::Matrix<Var, 3, 1> a = v * 2.0 + c.cast<Var>();
  Eigen::Matrix<Var, 3, 1> b = 3.0 * v;
  Var s = a.dot(b) + v.squaredNorm() + v.sum();
  EXPECT_DOUBLE_EQ(value(s), (2.5 * 3 + 3.0 * 6 + 8.0 * 9) + 14.0 + 6.0);
  Function f = rec.finish({s});
  auto d = test::dense_eval(f, {1.0, 2.0, 3.0}, {1.0});
  // s = sum_i (2 v_i + c_i) 3 v_i + v_i² + v_i: ds/dv_i = 12 v_i + 3 c_i + 2 v_i + 1
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d.jac[i], 14.0 * (i + 1) + 3 * c(i) + 1.0, 1e-13);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(d.hess[i * 3 + i], 14.0, 1e-13);
  EXPECT_EQ(f.hessian_pattern().nnz(), 3u);  // diagonal only
}

}  // namespace
}  // namespace awefarm::ad
