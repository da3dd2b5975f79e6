// Derivatives of every elementary operation against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <ostream>

#include "ad/ad_test_util.hpp"
#include "awefarm/ad/function.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::ad {
namespace {

struct Unary {
  const char* name;
  std::function<Var(const Var&)> f;
  std::function<double(double)> v, d1, d2;
  double x;
};

void PrintTo(const Unary& u, std::ostream* os) { *os << u.name; }

class UnaryTest : public ::testing::TestWithParam<Unary> {};

TEST_P(UnaryTest, ValueFirstAndSecondDerivative) {
  const Unary& u = GetParam();
  Function fn;
  {
    Recorder rec;
    auto x = rec.independent(std::vector<double>{u.x});
    fn = rec.finish({u.f(x[0])});
  }
  ASSERT_EQ(fn.n_in(), 1u);
  ASSERT_EQ(fn.n_out(), 1u);
  // evaluate at a point different from the recording point
  for (double x : {u.x, u.x * 0.7 + 0.05}) {
    const double w = 1.3;
    auto d = test::dense_eval(fn, {x}, {w});
    EXPECT_NEAR(d.f[0], u.v(x), 1e-14 * (1 + std::fabs(u.v(x)))) << u.name << " at " << x;
    EXPECT_NEAR(d.jac[0], u.d1(x), 1e-13 * (1 + std::fabs(u.d1(x)))) << u.name << " at " << x;
    EXPECT_NEAR(d.hess[0], w * u.d2(x), 1e-12 * (1 + std::fabs(u.d2(x)))) << u.name << " at " << x;
    // the separate entry points agree with eval_all
    Workspace ws = fn.make_workspace();
    std::vector<double> f(1), j(fn.jacobian_pattern().nnz()), h(fn.hessian_pattern().nnz());
    fn.eval(std::vector<double>{x}, f, ws);
    EXPECT_EQ(f[0], d.f[0]);
    fn.eval_jacobian(std::vector<double>{x}, f, j, ws);
    if (!j.empty()) EXPECT_EQ(j[0], d.jac[0]);
    fn.eval_hessian(std::vector<double>{x}, std::vector<double>{w}, h, ws);
    if (!h.empty()) EXPECT_EQ(h[0], d.hess[0]);
  }
}

const double kC = 2.7;

INSTANTIATE_TEST_SUITE_P(
    AllFunctions, UnaryTest,
    ::testing::Values(
        Unary{"neg", [](const Var& x) { return -x; }, [](double x) { return -x; },
              [](double) { return -1.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"add_c", [](const Var& x) { return x + kC; }, [](double x) { return x + kC; },
              [](double) { return 1.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"c_sub", [](const Var& x) { return kC - x; }, [](double x) { return kC - x; },
              [](double) { return -1.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"mul_c", [](const Var& x) { return kC * x; }, [](double x) { return kC * x; },
              [](double) { return kC; }, [](double) { return 0.0; }, 0.8},
        Unary{"div_c", [](const Var& x) { return x / kC; }, [](double x) { return x / kC; },
              [](double) { return 1.0 / kC; }, [](double) { return 0.0; }, 0.8},
        Unary{"c_div", [](const Var& x) { return kC / x; }, [](double x) { return kC / x; },
              [](double x) { return -kC / (x * x); },
              [](double x) { return 2.0 * kC / (x * x * x); }, 0.8},
        Unary{"self_mul", [](const Var& x) { return x * x; }, [](double x) { return x * x; },
              [](double x) { return 2.0 * x; }, [](double) { return 2.0; }, 0.8},
        Unary{"self_add", [](const Var& x) { return x + x; }, [](double x) { return 2 * x; },
              [](double) { return 2.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"self_sub", [](const Var& x) { return x - x; }, [](double) { return 0.0; },
              [](double) { return 0.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"self_div", [](const Var& x) { return x / x; }, [](double) { return 1.0; },
              [](double) { return 0.0; }, [](double) { return 0.0; }, 0.8},
        Unary{"square", [](const Var& x) { return square(x); }, [](double x) { return x * x; },
              [](double x) { return 2.0 * x; }, [](double) { return 2.0; }, -0.8},
        Unary{"sqrt", [](const Var& x) { return sqrt(x); }, [](double x) { return std::sqrt(x); },
              [](double x) { return 0.5 / std::sqrt(x); },
              [](double x) { return -0.25 / (x * std::sqrt(x)); }, 0.8},
        Unary{"exp", [](const Var& x) { return exp(x); }, [](double x) { return std::exp(x); },
              [](double x) { return std::exp(x); }, [](double x) { return std::exp(x); }, 0.8},
        Unary{"log", [](const Var& x) { return log(x); }, [](double x) { return std::log(x); },
              [](double x) { return 1.0 / x; }, [](double x) { return -1.0 / (x * x); }, 0.8},
        Unary{"sin", [](const Var& x) { return sin(x); }, [](double x) { return std::sin(x); },
              [](double x) { return std::cos(x); }, [](double x) { return -std::sin(x); }, 0.8},
        Unary{"cos", [](const Var& x) { return cos(x); }, [](double x) { return std::cos(x); },
              [](double x) { return -std::sin(x); }, [](double x) { return -std::cos(x); }, 0.8},
        Unary{"tan", [](const Var& x) { return tan(x); }, [](double x) { return std::tan(x); },
              [](double x) { return 1.0 / (std::cos(x) * std::cos(x)); },
              [](double x) { return 2.0 * std::tan(x) / (std::cos(x) * std::cos(x)); }, 0.8},
        Unary{"atan", [](const Var& x) { return atan(x); }, [](double x) { return std::atan(x); },
              [](double x) { return 1.0 / (1.0 + x * x); },
              [](double x) { return -2.0 * x / ((1.0 + x * x) * (1.0 + x * x)); }, 0.8},
        Unary{"tanh", [](const Var& x) { return tanh(x); }, [](double x) { return std::tanh(x); },
              [](double x) { return 1.0 / (std::cosh(x) * std::cosh(x)); },
              [](double x) { return -2.0 * std::tanh(x) / (std::cosh(x) * std::cosh(x)); }, 0.8},
        Unary{"abs_neg", [](const Var& x) { return abs(x); }, [](double x) { return std::fabs(x); },
              [](double x) { return x > 0 ? 1.0 : -1.0; }, [](double) { return 0.0; }, -0.8},
        Unary{"fabs_pos", [](const Var& x) { return fabs(x); },
              [](double x) { return std::fabs(x); }, [](double x) { return x > 0 ? 1.0 : -1.0; },
              [](double) { return 0.0; }, 0.8},
        Unary{"pow_c", [](const Var& x) { return pow(x, 3.5); },
              [](double x) { return std::pow(x, 3.5); },
              [](double x) { return 3.5 * std::pow(x, 2.5); },
              [](double x) { return 3.5 * 2.5 * std::pow(x, 1.5); }, 0.8},
        Unary{"pow_int", [](const Var& x) { return pow(x, 3); }, [](double x) { return x * x * x; },
              [](double x) { return 3 * x * x; }, [](double x) { return 6 * x; }, -0.8},
        Unary{"pow_2", [](const Var& x) { return pow(x, 2.0); }, [](double x) { return x * x; },
              [](double x) { return 2 * x; }, [](double) { return 2.0; }, -0.8},
        Unary{"c_pow", [](const Var& x) { return pow(kC, x); },
              [](double x) { return std::pow(kC, x); },
              [](double x) { return std::pow(kC, x) * std::log(kC); },
              [](double x) { return std::pow(kC, x) * std::log(kC) * std::log(kC); }, 0.8},
        Unary{"atan2_yc", [](const Var& y) { return atan2(y, kC); },
              [](double y) { return std::atan2(y, kC); },
              [](double y) { return kC / (y * y + kC * kC); },
              [](double y) { return -2.0 * y * kC / ((y * y + kC * kC) * (y * y + kC * kC)); },
              0.8},
        Unary{"atan2_cx", [](const Var& x) { return atan2(kC, x); },
              [](double x) { return std::atan2(kC, x); },
              [](double x) { return -kC / (x * x + kC * kC); },
              [](double x) { return 2.0 * x * kC / ((x * x + kC * kC) * (x * x + kC * kC)); },
              -0.8},
        Unary{"compound",
              [](const Var& x) {
                Var y = x;
                y += 1.0;
                y *= x;
                y -= 0.5;
                y /= x;
                return y;
              },
              [](double x) { return ((x + 1) * x - 0.5) / x; },
              [](double x) { return 1.0 + 0.5 / (x * x); },
              [](double x) { return -1.0 / (x * x * x); }, 0.8}),
    [](const ::testing::TestParamInfo<Unary>& info) { return std::string(info.param.name); });

struct Binary {
  const char* name;
  std::function<Var(const Var&, const Var&)> f;
  // value, gradient (2), Hessian (aa, ab, bb)
  std::function<void(double, double, double*)> closed;
  double a, b;
};

void PrintTo(const Binary& b, std::ostream* os) { *os << b.name; }

class BinaryTest : public ::testing::TestWithParam<Binary> {};

TEST_P(BinaryTest, GradientAndHessian) {
  const Binary& p = GetParam();
  Function fn;
  {
    Recorder rec;
    auto x = rec.independent(std::vector<double>{p.a, p.b});
    fn = rec.finish({p.f(x[0], x[1])});
  }
  for (double s : {1.0, 1.1}) {
    const double a = p.a * s, b = p.b / s;
    double ref[6];
    p.closed(a, b, ref);
    auto d = test::dense_eval(fn, {a, b}, {1.0});
    EXPECT_NEAR(d.f[0], ref[0], 1e-14 * (1 + std::fabs(ref[0]))) << p.name;
    EXPECT_NEAR(d.jac[0], ref[1], 1e-13 * (1 + std::fabs(ref[1]))) << p.name;
    EXPECT_NEAR(d.jac[1], ref[2], 1e-13 * (1 + std::fabs(ref[2]))) << p.name;
    EXPECT_NEAR(d.hess[0], ref[3], 1e-12 * (1 + std::fabs(ref[3]))) << p.name;
    EXPECT_NEAR(d.hess[1], ref[4], 1e-12 * (1 + std::fabs(ref[4]))) << p.name;
    EXPECT_NEAR(d.hess[2], ref[4], 1e-12 * (1 + std::fabs(ref[4]))) << p.name;
    EXPECT_NEAR(d.hess[3], ref[5], 1e-12 * (1 + std::fabs(ref[5]))) << p.name;
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllFunctions, BinaryTest,
    ::testing::Values(Binary{"add", [](const Var& a, const Var& b) { return a + b; },
                             [](double a, double b, double* r) {
                               double v[6] = {a + b, 1, 1, 0, 0, 0};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3},
                      Binary{"sub", [](const Var& a, const Var& b) { return a - b; },
                             [](double a, double b, double* r) {
                               double v[6] = {a - b, 1, -1, 0, 0, 0};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3},
                      Binary{"mul", [](const Var& a, const Var& b) { return a * b; },
                             [](double a, double b, double* r) {
                               double v[6] = {a * b, b, a, 0, 1, 0};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3},
                      Binary{"div", [](const Var& a, const Var& b) { return a / b; },
                             [](double a, double b, double* r) {
                               double v[6] = {a / b, 1 / b,        -a / (b * b),
                                              0,     -1 / (b * b), 2 * a / (b * b * b)};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3},
                      Binary{"pow", [](const Var& a, const Var& b) { return pow(a, b); },
                             [](double a, double b, double* r) {
                               const double p = std::pow(a, b), l = std::log(a);
                               double v[6] = {p,
                                              b * std::pow(a, b - 1),
                                              p * l,
                                              b * (b - 1) * std::pow(a, b - 2),
                                              std::pow(a, b - 1) * (1 + b * l),
                                              p * l * l};
                               std::copy(v, v + 6, r);
                             },
                             1.7, -1.3},
                      Binary{"atan2", [](const Var& y, const Var& x) { return atan2(y, x); },
                             [](double y, double x, double* r) {
                               const double s = x * x + y * y;
                               double v[6] = {std::atan2(y, x),
                                              x / s,
                                              -y / s,
                                              -2 * x * y / (s * s),
                                              (y * y - x * x) / (s * s),
                                              2 * x * y / (s * s)};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3},
                      Binary{"hypot_like",
                             [](const Var& a, const Var& b) { return sqrt(a * a + b * b); },
                             [](double a, double b, double* r) {
                               const double n = std::sqrt(a * a + b * b), n3 = n * n * n;
                               double v[6] = {n, a / n, b / n, b * b / n3, -a * b / n3, a * a / n3};
                               std::copy(v, v + 6, r);
                             },
                             0.7, -1.3}),
    [](const ::testing::TestParamInfo<Binary>& info) { return std::string(info.param.name); });

TEST(Var, ConstantsFoldWithoutTape) {
  Var a = 2.0, b = 3.0;
  Var c = sqrt(a * b + 1.0) - pow(a, b) / exp(Var(0.0));
  EXPECT_TRUE(c.is_constant());
  EXPECT_DOUBLE_EQ(value(c), std::sqrt(7.0) - 8.0);
}

TEST(Var, ComparisonsUseValues) {
  Recorder rec;
  auto x = rec.independent(std::vector<double>{1.5, -2.0});
  EXPECT_TRUE(x[0] > x[1]);
  EXPECT_TRUE(x[0] >= 1.5);
  EXPECT_TRUE(-3.0 < x[1]);
  EXPECT_FALSE(x[0] == x[1]);
  EXPECT_TRUE(x[0] != 0.0);
  EXPECT_TRUE(isfinite(x[0]));
}

TEST(Var, SimplificationsKeepTheTapeSmall) {
  Recorder rec;
  auto x = rec.independent(std::vector<double>{1.5, -2.0});
  Var y = x[0] * 1.0 + 0.0;  // -> x0
  Var z = x[1] * 0.0;        // -> constant 0
  EXPECT_FALSE(y.is_constant());
  EXPECT_TRUE(z.is_constant());
  Function f = rec.finish({y, z, x[1] / 1.0});
  EXPECT_EQ(f.n_ops(), 1u);  // only the kConst of the constant output
  auto d = test::dense_eval(f, {4.0, 5.0}, {1, 1, 1});
  EXPECT_EQ(d.f, (std::vector<double>{4.0, 0.0, 5.0}));
  EXPECT_EQ(f.jacobian_pattern().nnz(), 2u);
  EXPECT_EQ(f.hessian_pattern().nnz(), 0u);
}

TEST(Var, ForeignVarsAreRejected) {
  std::vector<Var> outer;
  Function f;
  {
    Recorder rec;
    outer = rec.independent(std::vector<double>{1.0});
    {
      Recorder inner;
      auto y = inner.inputs(1);
      EXPECT_THROW((void)(outer[0] * 2.0), InternalError);
      EXPECT_THROW((void)(outer[0] + y[0]), InternalError);
      Function g = inner.finish({y[0] * 3.0});
      EXPECT_EQ(g.n_in(), 1u);
    }
    // the outer recording is active again
    f = rec.finish({outer[0] * 2.0});
  }
  EXPECT_THROW((void)(outer[0] * 2.0), InternalError);  // finished
  EXPECT_EQ(f.n_in(), 1u);
}

TEST(Recorder, InputsMustComeFirst) {
  Recorder rec;
  auto x = rec.inputs(2);
  Var y = x[0] * x[1];
  EXPECT_THROW(rec.inputs(1), InternalError);
  Function f = rec.finish({y});
  EXPECT_THROW(rec.finish({y}), InternalError);
  EXPECT_EQ(f.n_in(), 2u);
}

TEST(Function, EmptyFunctionEvaluates) {
  Function f;
  EXPECT_EQ(f.n_in(), 0u);
  EXPECT_EQ(f.n_out(), 0u);
  Workspace ws = f.make_workspace();
  std::vector<double> none;
  EXPECT_NO_THROW(f.eval_all(none, none, none, none, none, ws));
}

TEST(Function, RejectsForeignWorkspaceAndWrongSizes) {
  Function f, g;
  {
    Recorder rec;
    auto x = rec.inputs(2);
    f = rec.finish({x[0] * x[1]});
  }
  {
    Recorder rec;
    auto x = rec.inputs(2);
    g = rec.finish({x[0] * x[1]});
  }
  Workspace wg = g.make_workspace();
  std::vector<double> x{1, 2}, y(1);
  EXPECT_THROW(f.eval(x, y, wg), InternalError);
  Workspace wf = f.make_workspace();
  std::vector<double> x3{1, 2, 3};
  EXPECT_THROW(f.eval(x3, y, wf), InternalError);
  EXPECT_NO_THROW(f.eval(x, y, wf));
  EXPECT_EQ(y[0], 2.0);
}

}  // namespace
}  // namespace awefarm::ad
