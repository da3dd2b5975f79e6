// Whole functions: Rosenbrock, known sparsity, random compositions against finite differences,
// simplifications, consistency of the entry points, concurrent evaluation.
#include "awefarm/ad/function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <thread>
#include <utility>

#include "ad/ad_test_util.hpp"

namespace awefarm::ad {
namespace {

template <class T>
T rosenbrock(const std::vector<T>& x) {
  T s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    s += 100.0 * (x[i + 1] - x[i] * x[i]) * (x[i + 1] - x[i] * x[i]) + (1.0 - x[i]) * (1.0 - x[i]);
  return s;
}

TEST(Function, RosenbrockGradientAndHessian) {
  const std::size_t n = 6;
  std::vector<double> x0{-1.2, 1.0, 0.3, -0.4, 0.8, 1.1};
  Function f;
  {
    Recorder rec;
    auto x = rec.independent(x0);
    f = rec.finish({rosenbrock(x)});
  }
  auto d = test::dense_eval(f, x0, {1.0});
  EXPECT_NEAR(d.f[0], rosenbrock(x0), 1e-12);
  for (std::size_t i = 0; i < n; ++i) {
    double g = 0.0;
    if (i + 1 < n) g += -400.0 * x0[i] * (x0[i + 1] - x0[i] * x0[i]) - 2.0 * (1.0 - x0[i]);
    if (i > 0) g += 200.0 * (x0[i] - x0[i - 1] * x0[i - 1]);
    EXPECT_NEAR(d.jac[i], g, 1e-11 * (1 + std::fabs(g))) << i;
    for (std::size_t j = 0; j < n; ++j) {
      double h = 0.0;
      if (i == j) {
        if (i + 1 < n) h += 1200.0 * x0[i] * x0[i] - 400.0 * x0[i + 1] + 2.0;
        if (i > 0) h += 200.0;
      } else if (j == i + 1) {
        h = -400.0 * x0[i];
      } else if (i == j + 1) {
        h = -400.0 * x0[j];
      }
      EXPECT_NEAR(d.hess[i * n + j], h, 1e-10 * (1 + std::fabs(h))) << i << "," << j;
    }
  }
  // Hessian pattern: tridiagonal lower triangle, row-major
  const auto& hp = f.hessian_pattern();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> got, want;
  for (std::size_t e = 0; e < hp.nnz(); ++e) got.emplace_back(hp.rows[e], hp.cols[e]);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (i > 0) want.emplace_back(i, i - 1);
    want.emplace_back(i, i);
  }
  EXPECT_EQ(got, want);
  EXPECT_LE(f.hessian_colours(), 3u);  // a tridiagonal matrix needs 3 colours
}

TEST(Function, KnownSparsityPatterns) {
  // f0 = x0 * x1, f1 = sin(x2) + 3 x4, f2 = x3 / x0, f3 = exp(x1) * x1, f4 = 2 (constant),
  // f5 = x4 (input directly)
  Function f;
  {
    Recorder rec;
    auto x = rec.inputs(5);
    f = rec.finish(
        {x[0] * x[1], sin(x[2]) + 3.0 * x[4], x[3] / x[0], exp(x[1]) * x[1], Var(2.0), x[4]});
  }
  using P = std::pair<std::uint32_t, std::uint32_t>;
  auto pairs = [](const SparsityPattern& p) {
    std::vector<P> v;
    for (std::size_t e = 0; e < p.nnz(); ++e) v.emplace_back(p.rows[e], p.cols[e]);
    return v;
  };
  EXPECT_EQ(pairs(f.jacobian_pattern()),
            (std::vector<P>{{0, 0}, {0, 1}, {1, 2}, {1, 4}, {2, 0}, {2, 3}, {3, 1}, {5, 4}}));
  EXPECT_EQ(f.jacobian_pattern().n_rows, 6u);
  EXPECT_EQ(f.jacobian_pattern().n_cols, 5u);
  // Hessian: x0x1 -> (1,0); sin -> (2,2); x3/x0 -> (0,0), (3,0); exp(x1)x1 -> (1,1)
  EXPECT_EQ(pairs(f.hessian_pattern()), (std::vector<P>{{0, 0}, {1, 0}, {1, 1}, {2, 2}, {3, 0}}));
  for (std::size_t e = 0; e < f.hessian_pattern().nnz(); ++e)
    EXPECT_GE(f.hessian_pattern().rows[e], f.hessian_pattern().cols[e]);

  const std::vector<double> x{0.5, -0.7, 1.1, 2.0, 3.0};
  const std::vector<double> w{1.0, -2.0, 0.5, 1.5, 7.0, 9.0};
  auto d = test::dense_eval(f, x, w);
  EXPECT_DOUBLE_EQ(d.f[4], 2.0);
  EXPECT_DOUBLE_EQ(d.f[5], 3.0);
  const double h00 = w[2] * 2.0 * x[3] / (x[0] * x[0] * x[0]);
  EXPECT_NEAR(d.hess[0 * 5 + 0], h00, 1e-12);
  EXPECT_NEAR(d.hess[1 * 5 + 0], w[0], 1e-14);
  EXPECT_NEAR(d.hess[1 * 5 + 1], w[3] * std::exp(x[1]) * (x[1] + 2.0), 1e-12);
  EXPECT_NEAR(d.hess[2 * 5 + 2], -w[1] * std::sin(x[2]), 1e-12);
  EXPECT_NEAR(d.hess[3 * 5 + 0], -w[2] / (x[0] * x[0]), 1e-12);
}

TEST(Function, DeadCodeAndCommonSubexpressionsAreRemoved) {
  Function f;
  {
    Recorder rec;
    auto x = rec.inputs(2);
    Var unused = exp(x[0]) * sin(x[1]);  // never reaches an output
    (void)unused;
    Var a = x[0] * x[1];
    Var b = x[1] * x[0];  // same product (commutative)
    Var c = sin(x[0]);
    Var d = sin(x[0]);
    f = rec.finish({a + b, c * d});
  }
  // ops: mul, add(mul,mul)->x2? (a + b with a==b after CSE is still an add), sin, square/mul
  EXPECT_LE(f.n_ops(), 4u);
  auto d = test::dense_eval(f, {0.3, 0.4}, {1.0, 1.0});
  EXPECT_NEAR(d.f[0], 2 * 0.3 * 0.4, 1e-15);
  EXPECT_NEAR(d.f[1], std::sin(0.3) * std::sin(0.3), 1e-15);
  EXPECT_NEAR(d.jac[0 * 2 + 0], 2 * 0.4, 1e-15);
  EXPECT_NEAR(d.hess[0 * 2 + 0], 2 * std::cos(0.6), 1e-14);  // d²/dx² sin² = 2 cos 2x
  EXPECT_NEAR(d.hess[1 * 2 + 0], 2.0, 1e-15);
}

// ---------------------------------------------------------------- random compositions

/// A random expression DAG, evaluated with any scalar (double or Var), reproducible by seed.
struct RandomProgram {
  struct Node {
    int kind;
    int a, b;
    double c;
  };
  std::size_t n_in = 0;
  std::vector<Node> nodes;
  std::vector<int> outputs;

  RandomProgram(unsigned seed, std::size_t n_in_, std::size_t n_nodes, std::size_t n_out)
      : n_in(n_in_) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> kind(0, 15);
    std::uniform_real_distribution<double> cst(0.5, 1.5);
    for (std::size_t k = 0; k < n_nodes; ++k) {
      const int avail = static_cast<int>(n_in + k);
      // prefer recent values so that the composition gets deep
      std::uniform_int_distribution<int> pick(std::max(0, avail - 12), avail - 1);
      std::uniform_int_distribution<int> any(0, avail - 1);
      nodes.push_back(Node{kind(rng), pick(rng), any(rng), cst(rng)});
    }
    std::uniform_int_distribution<int> last(static_cast<int>(n_in + n_nodes / 2),
                                            static_cast<int>(n_in + n_nodes - 1));
    for (std::size_t i = 0; i < n_out; ++i) outputs.push_back(last(rng));
  }

  template <class T>
  std::vector<T> run(const std::vector<T>& x) const {
    using std::atan;
    using std::atan2;
    using std::cos;
    using std::exp;
    using std::log;
    using std::pow;
    using std::sin;
    using std::sqrt;
    using std::tanh;
    std::vector<T> v(x);
    // bounded building blocks keep values in a moderate range
    for (const Node& n : nodes) {
      const T& a = v[n.a];
      const T& b = v[n.b];
      T r;
      switch (n.kind) {
        case 0:
          r = a + b;
          break;
        case 1:
          r = a - n.c * b;
          break;
        case 2:
          r = a * b;
          break;
        case 3:
          r = a / (1.5 + b * b);
          break;
        case 4:
          r = sin(a) * n.c;
          break;
        case 5:
          r = cos(a + b);
          break;
        case 6:
          r = sqrt(1.0 + a * a);
          break;
        case 7:
          r = exp(-a * a * n.c);
          break;
        case 8:
          r = log(1.0 + b * b) - a;
          break;
        case 9:
          r = tanh(a * b);
          break;
        case 10:
          r = atan(a) + 0.5 * b;
          break;
        case 11:
          r = atan2(a, 2.0 + b * b);
          break;
        case 12:
          r = pow(1.0 + a * a, 0.75);
          break;
        case 13:
          r = pow(1.2 + sin(a), 0.5 + 0.1 * cos(b));
          break;
        case 14:
          r = n.c / (2.0 + a * a) + b;
          break;
        default:
          r = 0.5 * a * a - b;
          break;
      }
      v.push_back(r);
    }
    std::vector<T> out;
    for (int o : outputs) out.push_back(v[o]);
    return out;
  }
};

class RandomComposition : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomComposition, MatchesFiniteDifferences) {
  const unsigned seed = GetParam();
  const RandomProgram prog(seed, 7, 60, 5);
  std::mt19937 rng(seed + 1000);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x0(prog.n_in), x1(prog.n_in), w(5);
  for (auto& v : x0) v = u(rng);
  for (auto& v : x1) v = u(rng);
  for (auto& v : w) v = u(rng);
  Function f;
  {
    Recorder rec;
    auto x = rec.independent(x0);
    f = rec.finish(prog.run(x));
  }
  const std::size_t n = prog.n_in, m = 5;
  // at a point other than the recording point
  auto d = test::dense_eval(f, x1, w);
  const auto f1 = prog.run(x1);
  for (std::size_t i = 0; i < m; ++i) EXPECT_NEAR(d.f[i], f1[i], 1e-13 * (1 + std::fabs(f1[i])));
  // Jacobian: central differences
  const double h = 1e-6;
  for (std::size_t j = 0; j < n; ++j) {
    auto xp = x1, xm = x1;
    xp[j] += h;
    xm[j] -= h;
    const auto fp = prog.run(xp), fm = prog.run(xm);
    for (std::size_t i = 0; i < m; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      EXPECT_NEAR(d.jac[i * n + j], fd, 1e-7 * (1 + std::fabs(fd))) << "seed " << seed;
    }
  }
  // Hessian: central differences of the AD gradient w^T J (checked above)
  auto grad = [&](const std::vector<double>& x) {
    auto dd = test::dense_eval(f, x, w);
    std::vector<double> g(n, 0.0);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < n; ++j) g[j] += w[i] * dd.jac[i * n + j];
    return g;
  };
  for (std::size_t j = 0; j < n; ++j) {
    auto xp = x1, xm = x1;
    xp[j] += h;
    xm[j] -= h;
    const auto gp = grad(xp), gm = grad(xm);
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      EXPECT_NEAR(d.hess[i * n + j], fd, 1e-6 * (1 + std::fabs(fd))) << "seed " << seed;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomComposition, ::testing::Range(1u, 21u));

TEST(Function, EntryPointsAgree) {
  const RandomProgram prog(77, 12, 200, 9);
  std::vector<double> x0(12), w(9);
  for (std::size_t i = 0; i < 12; ++i) x0[i] = 0.1 * static_cast<double>(i) - 0.5;
  for (std::size_t i = 0; i < 9; ++i) w[i] = 1.0 - 0.2 * static_cast<double>(i);
  Function f;
  {
    Recorder rec;
    f = rec.finish(prog.run(rec.independent(x0)));
  }
  Workspace ws = f.make_workspace();
  std::vector<double> fa(9), fb(9), fc(9), ja(f.jacobian_pattern().nnz()), jb(ja.size());
  std::vector<double> ha(f.hessian_pattern().nnz()), hb(ha.size());
  f.eval_all(x0, w, fa, ja, ha, ws);
  f.eval_jacobian(x0, fb, jb, ws);
  f.eval_hessian(x0, w, hb, ws);
  f.eval(x0, fc, ws);
  for (std::size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(fa[i], fb[i]);
    EXPECT_EQ(fa[i], fc[i]);
  }
  for (std::size_t e = 0; e < ja.size(); ++e)
    EXPECT_NEAR(ja[e], jb[e], 1e-13 * (1 + std::fabs(ja[e])));
  for (std::size_t e = 0; e < ha.size(); ++e)
    EXPECT_NEAR(ha[e], hb[e], 1e-12 * (1 + std::fabs(ha[e])));
}

TEST(Function, ReusedWorkspaceEqualsFreshWorkspace) {
  const RandomProgram prog(31, 16, 300, 11);
  std::vector<double> xa(16), xb(16), w(11);
  for (std::size_t i = 0; i < 16; ++i) {
    xa[i] = std::sin(1.0 + static_cast<double>(i));
    xb[i] = std::cos(2.0 * static_cast<double>(i));
  }
  for (std::size_t i = 0; i < 11; ++i) w[i] = 0.3 * static_cast<double>(i) - 1.0;
  Function f;
  {
    Recorder rec;
    f = rec.finish(prog.run(rec.independent(xa)));
  }
  const std::size_t nj = f.jacobian_pattern().nnz(), nh = f.hessian_pattern().nnz();
  std::vector<double> fv(11), j1(nj), j2(nj), h1(nh), h2(nh), j3(nj), h3(nh);
  Workspace used = f.make_workspace();
  f.eval_all(xa, w, fv, j1, h1, used);
  f.eval_hessian(xa, w, h1, used);
  f.eval_jacobian(xa, fv, j1, used);
  // now at xb on the used workspace, against fresh workspaces
  f.eval_jacobian(xb, fv, j1, used);
  f.eval_hessian(xb, w, h1, used);
  f.eval_all(xb, w, fv, j3, h3, used);
  Workspace fresh1 = f.make_workspace(), fresh2 = f.make_workspace();
  f.eval_jacobian(xb, fv, j2, fresh1);
  f.eval_hessian(xb, w, h2, fresh2);
  EXPECT_EQ(j1, j2);
  EXPECT_EQ(h1, h2);
  Workspace fresh3 = f.make_workspace();
  f.eval_all(xb, w, fv, j2, h2, fresh3);
  EXPECT_EQ(j3, j2);
  EXPECT_EQ(h3, h2);
}

TEST(Function, DenseHessianWithManyColours) {
  // (sum_i c_i x_i)^2 + sum_i sin(x_i): a dense Hessian needs one colour per input (> 64)
  const std::size_t n = 70;
  std::vector<double> x0(n), w{0.5, 2.0};
  for (std::size_t i = 0; i < n; ++i) x0[i] = 0.01 * static_cast<double>(i);
  Function f;
  {
    Recorder rec;
    auto x = rec.independent(x0);
    Var s = 0.0, t = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s += (1.0 + 0.1 * static_cast<double>(i)) * x[i];
      t += sin(x[i]);
    }
    f = rec.finish({s * s, t});
  }
  EXPECT_EQ(f.hessian_pattern().nnz(), n * (n + 1) / 2);
  EXPECT_EQ(f.hessian_colours(), n);
  auto d = test::dense_eval(f, x0, w);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      const double ci = 1.0 + 0.1 * static_cast<double>(i), cj = 1.0 + 0.1 * static_cast<double>(j);
      const double h = w[0] * 2.0 * ci * cj + (i == j ? -w[1] * std::sin(x0[i]) : 0.0);
      EXPECT_NEAR(d.hess[i * n + j], h, 1e-12 * (1 + std::fabs(h))) << i << "," << j;
    }
  }
}

TEST(Function, SharedAcrossThreadsGivesSerialResults) {
  const RandomProgram prog(5, 20, 400, 15);
  std::vector<double> x0(20);
  for (std::size_t i = 0; i < 20; ++i) x0[i] = std::sin(static_cast<double>(i));
  Function f;
  {
    Recorder rec;
    f = rec.finish(prog.run(rec.independent(x0)));
  }
  const std::size_t n_points = 64;
  auto point = [&](std::size_t p) {
    std::vector<double> x(20);
    for (std::size_t i = 0; i < 20; ++i) x[i] = std::cos(0.37 * static_cast<double>(p + 3 * i));
    return x;
  };
  std::vector<double> w(15, 0.7);
  const std::size_t nj = f.jacobian_pattern().nnz(), nh = f.hessian_pattern().nnz();
  auto run = [&](std::size_t begin, std::size_t step, std::vector<std::vector<double>>& out) {
    Workspace ws = f.make_workspace();
    std::vector<double> fv(15), jv(nj), hv(nh);
    for (int rep = 0; rep < 20; ++rep) {
      for (std::size_t p = begin; p < n_points; p += step) {
        f.eval_all(point(p), w, fv, jv, hv, ws);
        std::vector<double> all(fv);
        all.insert(all.end(), jv.begin(), jv.end());
        all.insert(all.end(), hv.begin(), hv.end());
        out[p] = all;
      }
    }
  };
  std::vector<std::vector<double>> serial(n_points), parallel(n_points);
  run(0, 1, serial);
  std::thread t1([&] { run(0, 2, parallel); });
  std::thread t2([&] { run(1, 2, parallel); });
  t1.join();
  t2.join();
  for (std::size_t p = 0; p < n_points; ++p) EXPECT_EQ(serial[p], parallel[p]) << "point " << p;
}

TEST(Recorder, IndependentRecordingsOnTwoThreads) {
  auto record = [](double scale, Function& out) {
    Recorder rec;
    auto x = rec.independent(std::vector<double>{1.0, 2.0});
    Var y = x[0];
    for (int i = 0; i < 2000; ++i) y = sin(y * scale + x[1]);
    out = rec.finish({y});
  };
  Function a, b;
  std::thread t1([&] { record(0.5, a); });
  std::thread t2([&] { record(0.25, b); });
  t1.join();
  t2.join();
  Function a2, b2;
  record(0.5, a2);
  record(0.25, b2);
  auto da = test::dense_eval(a, {0.3, 0.2}, {1.0}), da2 = test::dense_eval(a2, {0.3, 0.2}, {1.0});
  auto db = test::dense_eval(b, {0.3, 0.2}, {1.0}), db2 = test::dense_eval(b2, {0.3, 0.2}, {1.0});
  EXPECT_EQ(da.jac, da2.jac);
  EXPECT_EQ(db.hess, db2.hess);
  EXPECT_NE(da.f, db.f);
}

}  // namespace
}  // namespace awefarm::ad
