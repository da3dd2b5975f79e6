// Concurrent IPOPT solves with and without the opt-in serialised dmumps_c (docs/solver.md
// "Threads"). This file is built twice (tests/CMakeLists.txt): plain, as every other test, and
// as solver_mumps_serialisation_optin_test with awefarm::mumps_serialised and
// AWEFARM_EXPECT_MUMPS_SERIALISED=1. Without any serialisation these solves crashed inside
// MUMPS (DMUMPS_LOAD).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "awefarm/solver/ipopt_solver.hpp"
#include "ocp/test_problems.hpp"

#ifndef AWEFARM_EXPECT_MUMPS_SERIALISED
#define AWEFARM_EXPECT_MUMPS_SERIALISED 0
#endif

namespace awefarm::solver {
namespace {

constexpr bool kOptIn = AWEFARM_EXPECT_MUMPS_SERIALISED != 0;

TEST(MumpsSerialisation, ModeIsTheLinkedOne) { EXPECT_EQ(mumps_calls_serialised(), kOptIn); }

TEST(MumpsSerialisation, MumpsWorkIsCountedOnlyWithTheOptIn) {
  test::Hs071 nlp;
  const SolveResult r = solve(nlp, IpoptSettings{});
  ASSERT_TRUE(r.succeeded());
  if (kOptIn) {
    // Every IPOPT iteration factorises the KKT matrix at least once and solves with it.
    EXPECT_GE(r.factorizations, r.iterations);
    EXPECT_GE(r.linear_solves, r.factorizations);
    EXPECT_GT(r.factorization_time, 0.0);
    // MUMPS's operation counts: HS071's small KKT matrix needs no delayed pivot, so the
    // factorisations do exactly what the analysis estimated; the collocation problem's equality
    // rows have zero diagonals, MUMPS delays some of them to parent fronts and does more.
    EXPECT_EQ(r.delayed_pivots, 0);
    EXPECT_GT(r.factorization_flops, 0.0);
    EXPECT_EQ(r.factorization_flops, r.estimated_factorization_flops);
    test::OscillatorOcp::Options o;
    o.n_intervals = 10;
    test::OscillatorOcp osc(o);
    const SolveResult q = solve(osc, IpoptSettings{});
    ASSERT_TRUE(q.succeeded());
    EXPECT_GT(q.delayed_pivots, 0);
    EXPECT_GT(q.factorization_flops, q.estimated_factorization_flops);
  } else {
    EXPECT_EQ(r.factorizations, 0);
    EXPECT_EQ(r.linear_solves, 0);
    EXPECT_EQ(r.factorization_flops, 0.0);
    EXPECT_EQ(r.delayed_pivots, 0);
  }
}

TEST(MumpsSerialisation, ConcurrentSolvesOnSeparateProblemsAgree) {
  // Each solve has its own IpoptApplication and MUMPS instance. 2 threads × 20 × 2 solves; the
  // results are bit-identical across repetitions and threads, and equal to a sequential solve.
  test::Hs071 ref_nlp;
  const std::vector<double> ref = solve(ref_nlp, IpoptSettings{}).w;
  std::vector<std::vector<double>> x(2);
  std::vector<int> failures(2, 0);
  auto work = [&](int t) {
    for (int rep = 0; rep < 20; ++rep) {
      test::OscillatorOcp::Options o;
      o.n_intervals = 10;
      test::OscillatorOcp osc(o);
      test::Hs071 nlp;
      const SolveResult r = solve(nlp, IpoptSettings{});
      const SolveResult q = solve(osc, IpoptSettings{});
      if (!r.succeeded() || !q.succeeded()) ++failures[t];
      if (rep == 0)
        x[t] = r.w;
      else if (r.w != x[t])
        ++failures[t];
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(failures[0], 0);
  EXPECT_EQ(failures[1], 0);
  EXPECT_EQ(x[0], x[1]);
  EXPECT_EQ(x[0], ref);
}

}  // namespace
}  // namespace awefarm::solver
