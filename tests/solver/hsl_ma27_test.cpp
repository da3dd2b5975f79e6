// The HSL path of the adapter (docs/solver.md, "HSL linear solvers") through the project's own
// library behind MA27's interface (src/kkt_ma27/ma27.cpp, dense Bunch–Kaufman): the routines on
// matrices of known inertia, then IPOPT solves with linear_solver ma27 loaded by path, against the
// known optima and against MUMPS.

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/solver/ipopt_solver.hpp"
#include "kkt_ma27/ma27.hpp"
#include "ocp/test_problems.hpp"

namespace awefarm::solver {
namespace {

using Ma27 = ma27::Routines;

Ma27 load() {
  void* h = dlopen(AWEFARM_MA27_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  EXPECT_NE(h, nullptr) << dlerror();
  Ma27 m;
  if (h == nullptr) return m;
  m.id = reinterpret_cast<ma27::Id>(dlsym(h, "ma27id_"));
  m.ad = reinterpret_cast<ma27::Ad>(dlsym(h, "ma27ad_"));
  m.bd = reinterpret_cast<ma27::Bd>(dlsym(h, "ma27bd_"));
  m.cd = reinterpret_cast<ma27::Cd>(dlsym(h, "ma27cd_"));
  return m;
}

/// A = Q diag(lambda) Qᵀ with Q a product of random Householder reflections: its inertia is
/// that of lambda (independent of the factorisation under test).
std::vector<double> with_eigenvalues(const std::vector<double>& lambda, std::mt19937& rng) {
  const int n = static_cast<int>(lambda.size());
  std::vector<double> a(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) a[i * n + i] = lambda[i];
  std::normal_distribution<double> g;
  for (int r = 0; r < 3; ++r) {
    std::vector<double> v(n);
    double nn = 0;
    for (auto& x : v) nn += (x = g(rng)) * x;
    for (auto& x : v) x /= std::sqrt(nn);
    // A ← H A H, H = I − 2vvᵀ.
    std::vector<double> av(n, 0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) av[i] += a[i * n + j] * v[j];
    double vav = 0;
    for (int i = 0; i < n; ++i) vav += v[i] * av[i];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        a[i * n + j] += -2 * v[i] * av[j] - 2 * av[i] * v[j] + 4 * vav * v[i] * v[j];
  }
  return a;
}

TEST(OwnMa27, InertiaAndSolutionOfIndefiniteMatricesAsIpoptCallsThem) {
  const Ma27 m = load();
  ASSERT_TRUE(m.complete());
  std::mt19937 rng(7);
  // A KKT-like spectrum: 5 positive, 4 negative eigenvalues of mixed magnitudes.
  const std::vector<double> lambda = {3.0, -2.0, 1e-3, -5e2, 7.0, -0.4, 2e2, 0.9, -11.0};
  int n = static_cast<int>(lambda.size());
  const auto dense = with_eigenvalues(lambda, rng);
  // Lower triangle in triplets, 1-based, the diagonal split into two duplicates (summed).
  std::vector<int> irn, icn;
  std::vector<double> val;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      irn.push_back(i + 1);
      icn.push_back(j + 1);
      val.push_back(i == j ? 0.5 * dense[i * n + j] : dense[i * n + j]);
      if (i == j) {
        irn.push_back(j + 1);  // the upper triangle's copy of a diagonal entry
        icn.push_back(i + 1);
        val.push_back(0.5 * dense[i * n + j]);
      }
    }
  int nz = static_cast<int>(val.size());
  int icntl[30];
  double cntl[5];
  m.id(icntl, cntl);
  int info[20], nsteps = 0, iflag = 0, liw = 2 * (2 * nz + 3 * n + 1);
  std::vector<int> iw(liw), ikeep(3 * n), iw1(2 * n);
  double ops = 0;
  m.ad(&n, &nz, irn.data(), icn.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag,
       icntl, cntl, info, &ops);
  ASSERT_EQ(info[0], 0);
  // Too little real workspace: −4 and the size needed (IPOPT enlarges and calls again).
  int la = nz;
  std::vector<double> a(la);
  std::copy(val.begin(), val.end(), a.begin());
  int maxfrt = 0;
  m.bd(&n, &nz, irn.data(), icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
       &maxfrt, iw1.data(), icntl, cntl, info);
  ASSERT_EQ(info[0], -4);
  la = info[1];
  a.assign(la, 0.0);
  std::copy(val.begin(), val.end(), a.begin());
  m.bd(&n, &nz, irn.data(), icn.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
       &maxfrt, iw1.data(), icntl, cntl, info);
  ASSERT_EQ(info[0], 0);
  EXPECT_EQ(info[14], 4);  // negative eigenvalues (Sylvester: those of lambda)
  // Solve A x = b for b = A·(1, 2, …, n).
  std::vector<double> x_true(n), b(n, 0.0), w(std::max(maxfrt, 1));
  for (int i = 0; i < n; ++i) x_true[i] = i + 1;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) b[i] += dense[i * n + j] * x_true[j];
  m.cd(&n, a.data(), &la, iw.data(), &liw, w.data(), &maxfrt, b.data(), iw1.data(), &nsteps, icntl,
       cntl);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(b[i], x_true[i], 1e-8 * n) << i;

  // A singular matrix (one zero eigenvalue): MA27's rank-deficiency warning 3, INFO(2) = rank.
  auto singular = lambda;
  singular[2] = 0.0;
  const auto ds = with_eigenvalues(singular, rng);
  std::vector<int> ir2, ic2;
  std::vector<double> v2;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      ir2.push_back(i + 1);
      ic2.push_back(j + 1);
      v2.push_back(ds[i * n + j]);
    }
  int nz2 = static_cast<int>(v2.size());
  m.ad(&n, &nz2, ir2.data(), ic2.data(), iw.data(), &liw, ikeep.data(), iw1.data(), &nsteps, &iflag,
       icntl, cntl, info, &ops);
  la = info[4];
  a.assign(la, 0.0);
  std::copy(v2.begin(), v2.end(), a.begin());
  m.bd(&n, &nz2, ir2.data(), ic2.data(), a.data(), &la, iw.data(), &liw, ikeep.data(), &nsteps,
       &maxfrt, iw1.data(), icntl, cntl, info);
  EXPECT_EQ(info[0], 3);
  EXPECT_EQ(info[1], n - 1);
}

IpoptSettings own_ma27() {
  IpoptSettings s;
  s.linear_solver = LinearSolver::ma27;
  s.hsl_library = AWEFARM_MA27_LIBRARY;
  return s;
}

TEST(OwnMa27, IpoptSolvesHs071ThroughTheLibraryLoadedByPath) {
  EXPECT_EQ(hsl_library_for(LinearSolver::ma27, AWEFARM_MA27_LIBRARY), AWEFARM_MA27_LIBRARY);
  test::Hs071 nlp;
  const SolveResult r = solve(nlp, own_ma27());
  ASSERT_TRUE(r.succeeded()) << r.brief_report();
  // HS071's optimum (Hock & Schittkowski 1981).
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
  EXPECT_NEAR(r.w[1], 4.7429994, 1e-6);
  // The library does not offer MA57: refused before the solve, naming the library.
  IpoptSettings ma57 = own_ma27();
  ma57.linear_solver = LinearSolver::ma57;
  try {
    solve(nlp, ma57);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.linear_solver");
    EXPECT_NE(
        e.rule().find(std::string(AWEFARM_MA27_LIBRARY) + " does not define its routine ma57id"),
        std::string::npos)
        << e.rule();
  }
}

// A nonconvex periodic OCP (the free-period oscillator: IPOPT corrects the inertia of its KKT
// matrices): the same optimum as with MUMPS, and the closed form's T* = 2π/ω.
TEST(OwnMa27, TheFreePeriodOscillatorReachesMumpsOptimum) {
  test::OscillatorOcp::Options o;
  o.free_period = true;
  o.n_intervals = 20;
  o.period = 5.0;
  test::OscillatorOcp a(o), b(o);
  const SolveResult mumps = solve(a, IpoptSettings{});
  const SolveResult own = solve(b, own_ma27());
  ASSERT_TRUE(mumps.succeeded()) << mumps.brief_report();
  ASSERT_TRUE(own.succeeded()) << own.brief_report();
  EXPECT_NEAR(own.objective, mumps.objective, 1e-8 * std::max(1.0, std::abs(mumps.objective)));
  EXPECT_NEAR(own.w[b.t_index()], 2 * std::numbers::pi, 1e-4);
}

}  // namespace
}  // namespace awefarm::solver
