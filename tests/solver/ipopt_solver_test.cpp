// The IPOPT adapter on small problems with known answers: HS071, status mapping of failures,
// warm starts, the progress callback, settings validation, exceptions and concurrent solves.

#include "awefarm/solver/ipopt_solver.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/core/error.hpp"
#include "ocp/test_problems.hpp"

namespace awefarm::solver {
namespace {

// HS071 optimum (Hock & Schittkowski 1981; IPOPT's documentation).
constexpr double kHs071Objective = 17.0140173;
constexpr double kHs071X[4] = {1.0, 4.7429994, 3.8211503, 1.3794082};

TEST(IpoptSolver, Hs071ReachesTheKnownOptimum) {
  test::Hs071 nlp;
  const SolveResult r = solve(nlp, IpoptSettings{});
  ASSERT_TRUE(r.succeeded()) << r.brief_report();
  EXPECT_EQ(r.status, SolveStatus::kSolveSucceeded);
  EXPECT_EQ(r.status_name, "Solve_Succeeded");
  EXPECT_NEAR(r.objective, kHs071Objective, 1e-6);
  ASSERT_EQ(r.w.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.w[i], kHs071X[i], 1e-6) << i;
  EXPECT_GT(r.iterations, 3);
  EXPECT_LT(r.iterations, 30);
  // Both constraints active: g = (25, 40); bound x0 ≥ 1 active with z_L > 0.
  ASSERT_EQ(r.g.size(), 2u);
  // IPOPT relaxes bounds by bound_relax_factor·max(1, |bound|) = 1e-8·25 (docs/solver.md).
  EXPECT_NEAR(r.g[0], 25.0, 1e-6);
  EXPECT_NEAR(r.g[1], 40.0, 1e-6);
  EXPECT_GT(r.z_l[0], 0.1);
  EXPECT_LT(r.z_l[1], 1e-6);
  EXPECT_LT(r.primal_infeasibility, 1e-8);
  EXPECT_LT(r.dual_infeasibility, 1e-8);
  EXPECT_LT(r.complementarity, 1e-8);
  EXPECT_LT(r.worst_constraint_violation, 1e-6);
  // KKT stationarity with IPOPT's sign convention: ∇f + Jᵀλ − z_L + z_U = 0.
  std::vector<double> grad(4), jac(8);
  nlp.gradient(r.w, true, grad);
  nlp.jacobian(r.w, true, jac);
  for (int j = 0; j < 4; ++j) {
    const double s =
        grad[j] + r.lambda[0] * jac[j] + r.lambda[1] * jac[4 + j] - r.z_l[j] + r.z_u[j];
    EXPECT_NEAR(s, 0.0, 1e-7) << j;
  }
  // Time accounting: every callback was counted, and the split is consistent.
  const CallbackTimes& t = r.callback_times;
  EXPECT_GT(t.n_objective, 0);
  EXPECT_GT(t.n_hessian, 0);
  EXPECT_GE(t.total(), 0.0);
  EXPECT_LE(t.total(), r.wall_time);
  EXPECT_NEAR(r.solver_time(), r.wall_time - t.total(), 1e-15);
  // One history entry per iteration plus iteration 0.
  ASSERT_EQ(static_cast<int>(r.history.size()), r.iterations + 1);
  EXPECT_EQ(r.history.front().iter, 0);
  // f(1, 5, 5, 1) = 16 at the point IPOPT pushed 1e-2 into the box (bound_push).
  EXPECT_NEAR(r.history.front().objective, 16.0, 0.2);
  EXPECT_NE(r.brief_report().find("Solve_Succeeded"), std::string::npos);
}

TEST(IpoptSolver, InfeasibleProblemIsReportedAsSuch) {
  test::InfeasibleNlp nlp;
  const SolveResult r = solve(nlp, IpoptSettings{});
  EXPECT_EQ(r.status, SolveStatus::kInfeasibleProblemDetected) << r.brief_report();
  EXPECT_EQ(r.status_name, "Infeasible_Problem_Detected");
  EXPECT_FALSE(r.succeeded());
  EXPECT_FALSE(r.succeeded(/*allow_acceptable=*/true));
  // The minimiser of the infeasibility lies on the diagonal: one of the two rows is violated.
  ASSERT_GE(r.worst_constraint, 0);
  EXPECT_GT(r.worst_constraint_violation, 0.1);
  EXPECT_TRUE(r.worst_constraint_name == "inside_unit_disc" ||
              r.worst_constraint_name == "x0+x1>=3");
  EXPECT_NE(r.brief_report().find(r.worst_constraint_name), std::string::npos);
}

TEST(IpoptSolver, MaxIterReportsMaximumIterationsExceededAndNotSuccess) {
  test::Hs071 nlp;
  IpoptSettings s;
  s.max_iter = 3;
  const SolveResult r = solve(nlp, s);
  EXPECT_EQ(r.status, SolveStatus::kMaximumIterationsExceeded);
  EXPECT_EQ(r.status_name, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.iterations, 3);
  EXPECT_FALSE(r.succeeded());
  EXPECT_FALSE(r.succeeded(/*allow_acceptable=*/true));
  EXPECT_EQ(r.w.size(), 4u);  // the last iterate is still returned
}

TEST(IpoptSolver, AcceptableLevelIsSuccessOnlyWhenAllowed) {
  SolveResult r;
  r.status = SolveStatus::kSolvedToAcceptableLevel;
  EXPECT_FALSE(r.succeeded());
  EXPECT_TRUE(r.succeeded(true));
  r.status = SolveStatus::kSolveSucceeded;
  EXPECT_TRUE(r.succeeded());
  EXPECT_EQ(to_string(SolveStatus::kSolvedToAcceptableLevel), "Solved_To_Acceptable_Level");
  EXPECT_EQ(to_string(SolveStatus::kInternalError), "Internal_Error");
}

TEST(IpoptSolver, WarmStartFromTheOptimumConvergesInVeryFewIterations) {
  test::Hs071 nlp;
  const SolveResult cold = solve(nlp, IpoptSettings{});
  ASSERT_TRUE(cold.succeeded());
  IpoptSettings s;
  s.mu_init = 1e-9;  // a warm start must not re-open the barrier
  const WarmStart warm = warm_start_from(cold);
  const SolveResult r = solve(nlp, s, &warm);
  ASSERT_TRUE(r.succeeded()) << r.brief_report();
  EXPECT_LE(r.iterations, 2) << "cold start took " << cold.iterations;
  EXPECT_NEAR(r.objective, kHs071Objective, 1e-6);
  // Primal-only warm start (multipliers dropped): correct but slower than with duals.
  WarmStart primal{cold.w, {}, {}, {}};
  const SolveResult p = solve(nlp, IpoptSettings{}, &primal);
  ASSERT_TRUE(p.succeeded());
  EXPECT_GT(p.iterations, r.iterations);
}

TEST(IpoptSolver, WarmStartOfWrongSizeThrows) {
  test::Hs071 nlp;
  WarmStart w{{1, 2, 3}, {}, {}, {}};
  EXPECT_THROW(solve(nlp, IpoptSettings{}, &w), InputError);
  WarmStart w2{{1, 5, 5, 1}, {1.0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
  EXPECT_THROW(solve(nlp, IpoptSettings{}, &w2), InputError);
}

TEST(IpoptSolver, ProgressCallbackSeesEveryIterationAndCanStop) {
  test::Hs071 nlp;
  std::vector<IterationInfo> seen;
  const SolveResult full = solve(nlp, IpoptSettings{}, nullptr, [&](const IterationInfo& it) {
    seen.push_back(it);
    return true;
  });
  ASSERT_TRUE(full.succeeded());
  ASSERT_EQ(seen.size(), full.history.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i].iter, static_cast<int>(i));
  EXPECT_NEAR(seen.back().objective, kHs071Objective, 1e-6);
  EXPECT_GT(seen[1].alpha_pr, 0.0);
  EXPECT_LT(seen.back().mu, 1e-6);

  const SolveResult stopped =
      solve(nlp, IpoptSettings{}, nullptr, [](const IterationInfo& it) { return it.iter < 2; });
  EXPECT_EQ(stopped.status, SolveStatus::kUserRequestedStop);
  EXPECT_FALSE(stopped.succeeded());
  EXPECT_EQ(stopped.iterations, 2);
}

/// HS071 whose constraint evaluation throws after a few calls.
class ThrowingHs071 : public test::Hs071 {
 public:
  void constraints(std::span<const double> x, bool nw, std::span<double> g) override {
    if (++calls_ > 3) throw std::runtime_error("model blew up");
    Hs071::constraints(x, nw, g);
  }

 private:
  int calls_ = 0;
};

TEST(IpoptSolver, ExceptionsFromTheNlpAreRethrown) {
  ThrowingHs071 nlp;
  EXPECT_THROW(
      {
        try {
          solve(nlp, IpoptSettings{});
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "model blew up");
          throw;
        }
      },
      std::runtime_error);
  test::Hs071 ok;
  EXPECT_THROW(solve(ok, IpoptSettings{}, nullptr,
                     [](const IterationInfo&) -> bool { throw std::logic_error("progress"); }),
               std::logic_error);
}

TEST(IpoptSolver, SettingsValidationNamesFieldValueAndRule) {
  IpoptSettings s;
  EXPECT_NO_THROW(s.validate());
  s.tol = -1.0;
  try {
    s.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.tol");
    EXPECT_EQ(e.value(), "-1");
    EXPECT_EQ(e.rule(), "must be > 0");
  }
  s = {};
  s.print_level = 13;
  EXPECT_THROW(s.validate(), InputError);
  s = {};
  s.max_iter = -1;
  test::Hs071 nlp;
  EXPECT_THROW(solve(nlp, s), InputError);
}

// The choice options are typed; a name is read where it enters (a caller's key) and a wrong one
// is rejected there, naming that key and IPOPT's accepted names.
TEST(IpoptSolver, ChoiceOptionsReadIpoptsNamesAndRejectOthersUnderTheCallersKey) {
  EXPECT_EQ(to_string(MuStrategy::adaptive), "adaptive");
  EXPECT_EQ(to_string(NlpScalingMethod::gradient_based), "gradient-based");
  EXPECT_EQ(to_string(LinearSolver::mumps), "mumps");
  EXPECT_EQ(mu_strategy_from_string("monotone", "k"), MuStrategy::monotone);
  EXPECT_EQ(nlp_scaling_method_from_string("equilibration-based", "k"),
            NlpScalingMethod::equilibration_based);
  EXPECT_EQ(linear_solver_from_string("ma57", "k"), LinearSolver::ma57);
  try {
    mu_strategy_from_string("fast", "objective:mu_strategy");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "objective:mu_strategy");
    EXPECT_EQ(e.value(), "\"fast\"");
    EXPECT_EQ(e.rule(), "must be one of \"monotone\", \"adaptive\"");
  }
  EXPECT_THROW(linear_solver_from_string("superlu", "ipopt.linear_solver"), InputError);
  EXPECT_THROW(nlp_scaling_method_from_string("gradient_based", "k"), InputError);
  // IPOPT accepts the names the enums send it (an unknown name would fail the solve).
  test::Hs071 nlp;
  IpoptSettings s;
  s.nlp_scaling_method = NlpScalingMethod::none;
  s.mu_strategy = MuStrategy::adaptive;
  EXPECT_TRUE(solve(nlp, s).succeeded());
}

TEST(IpoptSolver, ExtraOptionsArePassedAndUnknownOnesRejected) {
  test::Hs071 nlp;
  IpoptSettings s;
  s.string_options["linear_system_scaling"] =
      "none";  // awebox's MUMPS setting (docs/ocp-formulation.md §5.4)
  s.int_options["mumps_mem_percent"] = 2000;
  s.double_options["mu_min"] = 1e-12;
  const SolveResult r = solve(nlp, s);
  EXPECT_TRUE(r.succeeded()) << r.brief_report();
  // An extra option overrides the field it shadows.
  IpoptSettings t;
  t.int_options["max_iter"] = 2;
  EXPECT_EQ(solve(nlp, t).status, SolveStatus::kMaximumIterationsExceeded);

  IpoptSettings bad;
  bad.string_options["no_such_option"] = "yes";
  try {
    solve(nlp, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.no_such_option");
  }
  IpoptSettings bad_value;
  bad_value.string_options["mu_oracle"] = "telepathy";
  EXPECT_THROW(solve(nlp, bad_value), InputError);
}

// HSL solvers come from the user's library (docs/solver.md, "HSL linear solvers"); when it is
// missing or lacks the solver's routines, the solve is refused before IPOPT starts, naming the
// library (IPOPT's own loader would print a message and exit the process at the first call).
TEST(IpoptSolver, AnHslSolverWithoutItsLibraryIsAnInputErrorNamingTheLibrary) {
  // Not offered: IPOPT's other loaders and solvers.
  for (const auto s : {LinearSolver::ma77, LinearSolver::pardiso, LinearSolver::wsmp}) {
    IpoptSettings bad;
    bad.linear_solver = s;
    EXPECT_THROW(bad.validate(), InputError) << to_string(s);
  }
  EXPECT_EQ(hsl_library_for(LinearSolver::mumps, ""), "");
  EXPECT_TRUE(is_hsl_solver(LinearSolver::ma57));
  EXPECT_FALSE(is_hsl_solver(LinearSolver::mumps));

  // A path that does not exist: the library key, with the path and the loader's reason.
  const std::string missing = "/nonexistent/awefarm-test/libhsl.so";
  try {
    hsl_library_for(LinearSolver::ma57, missing, "solver.linear_solver", "solver.hsl_library");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "solver.hsl_library");
    EXPECT_EQ(e.value(), "\"" + missing + "\"");
    EXPECT_NE(e.rule().find("cannot be loaded"), std::string::npos) << e.rule();
    EXPECT_NE(e.rule().find("No such file"), std::string::npos) << e.rule();
  }
  // A library that loads but is not HSL (the C maths library): the solver key, naming the
  // library and the first routine IPOPT would call, for each solver.
  const std::pair<LinearSolver, const char*> first_routine[] = {
      {LinearSolver::ma27, "ma27id"},
      {LinearSolver::ma57, "ma57id"},
      {LinearSolver::ma86, "ma86_default_control_d"},
      {LinearSolver::ma97, "ma97_default_control_d"}};
  for (const auto& [s, routine] : first_routine) {
    try {
      hsl_library_for(s, "libm.so.6", "solver.linear_solver", "solver.hsl_library");
      FAIL() << to_string(s);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "solver.linear_solver");
      EXPECT_EQ(e.value(), "\"" + std::string(to_string(s)) + "\"");
      EXPECT_NE(e.rule().find("libm.so.6 does not define its routine " + std::string(routine)),
                std::string::npos)
          << e.rule();
    }
  }
  // solve() checks before IPOPT runs: no iteration, an InputError under IPOPT's keys.
  test::Hs071 nlp;
  IpoptSettings s;
  s.linear_solver = LinearSolver::ma27;
  s.hsl_library = missing;
  try {
    solve(nlp, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.hsl_library");
  }
}

// The standard search (no library given): libhsl.so, then libcoinhsl.so. Where neither is
// installed (this project's build machine), the error names both and the key to set.
TEST(IpoptSolver, TheStandardHslSearchNamesBothLibrariesWhenNeitherIsInstalled) {
  for (const char* n : {"libhsl.so", "libcoinhsl.so"})
    if (void* h = dlopen(n, RTLD_LAZY | RTLD_LOCAL)) {
      dlclose(h);
      GTEST_SKIP() << n << " is installed here";
    }
  try {
    hsl_library_for(LinearSolver::ma97, "");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.linear_solver");
    EXPECT_EQ(e.value(), "\"ma97\"");
    EXPECT_NE(e.rule().find("needs HSL's MA97 from libhsl.so or libcoinhsl.so"), std::string::npos)
        << e.rule();
    EXPECT_NE(e.rule().find("set ipopt.hsl_library = PATH"), std::string::npos) << e.rule();
  }
}

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AWEFARM_TEST_ASAN 1
#endif
#endif
#ifndef AWEFARM_TEST_ASAN
#define AWEFARM_TEST_ASAN 0
#endif

// The heap setting of solve() (docs/solver.md, "BLAS / MUMPS setup"): after a solve a block of
// 16 MiB comes from the heap, not from a mapping of its own (glibc's starting threshold is
// 128 KiB, and nothing in HS071 frees a mapped block that would raise it), and one of 48 MiB,
// above the 32 MiB threshold, is still mapped.
TEST(IpoptSolver, AfterASolveWorkArraysOfAFewMibComeFromTheHeap) {
#if defined(__SANITIZE_ADDRESS__) || AWEFARM_TEST_ASAN
  GTEST_SKIP() << "AddressSanitizer's allocator does not take mallopt";
#elif !defined(__GLIBC__)
  GTEST_SKIP() << "glibc only";
#else
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables != nullptr && std::string(tunables).find("glibc.malloc") != std::string::npos)
    GTEST_SKIP() << "the user's malloc tunables are left alone";
  test::Hs071 nlp;
  ASSERT_TRUE(solve(nlp, IpoptSettings{}).succeeded());
  auto mapped_blocks_for = [](std::size_t bytes) {
    const auto before = mallinfo2().hblks;
    void* volatile p = std::malloc(bytes);  // volatile: the pair is not optimised away
    const auto after = mallinfo2().hblks;
    std::free(p);
    return after - before;
  };
  EXPECT_EQ(mapped_blocks_for(16u << 20), 0u);
  EXPECT_EQ(mapped_blocks_for(48u << 20), 1u);
#endif
}

}  // namespace
}  // namespace awefarm::solver
