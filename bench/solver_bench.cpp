// solver_bench: IPOPT + MUMPS through awefarm::solver::solve on HS071 and on the Radau-
// transcribed periodic oscillator OCP of tests/ocp/test_problems.hpp at growing grid sizes.
// Prints, per problem, the median over repetitions of the wall time and its split into time in
// the NLP callbacks and time in IPOPT itself (mostly MUMPS). Numbers: docs/solver.md.
//   usage: solver_bench [repetitions = 5]

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "awefarm/solver/ipopt_solver.hpp"
#include "ocp/test_problems.hpp"

namespace {

using awefarm::solver::IpoptSettings;
using awefarm::solver::SolveResult;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run(const std::string& name, awefarm::ocp::Nlp& nlp, int reps) {
  std::vector<double> wall, cb, ipopt, jac, hess;
  SolveResult last;
  for (int i = 0; i < reps; ++i) {
    last = awefarm::solver::solve(nlp, IpoptSettings{});
    wall.push_back(last.wall_time);
    cb.push_back(last.callback_times.total());
    ipopt.push_back(last.solver_time());
    jac.push_back(last.callback_times.jacobian);
    hess.push_back(last.callback_times.hessian);
  }
  std::printf(
      "%-28s n %6d m %6d  %-16s it %3d  wall %8.2f ms  callbacks %7.2f ms (J %6.2f, H %6.2f)"
      "  ipopt %8.2f ms (%4.1f %%)\n",
      name.c_str(), nlp.num_variables(), nlp.num_constraints(), last.status_name.c_str(),
      last.iterations, 1e3 * median(wall), 1e3 * median(cb), 1e3 * median(jac), 1e3 * median(hess),
      1e3 * median(ipopt), 100.0 * median(ipopt) / median(wall));
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::printf(
      "solver_bench: median of %d solves, MUMPS, print_level 0, OPENBLAS_NUM_THREADS=%s\n", reps,
      std::getenv("OPENBLAS_NUM_THREADS") ? std::getenv("OPENBLAS_NUM_THREADS") : "(unset)");
  awefarm::test::Hs071 hs071;
  run("hs071", hs071, reps);
  for (bool free_period : {false, true})
    for (int N : {40, 100, 400, 1600}) {
      awefarm::test::OscillatorOcp::Options o;
      o.n_intervals = N;
      o.degree = 4;
      o.free_period = free_period;
      if (free_period) o.period = 5.0;
      awefarm::test::OscillatorOcp p(o);
      run(std::string("oscillator ") + (free_period ? "free T " : "fixed T") +
              " N=" + std::to_string(N),
          p, reps);
    }
  return 0;
}
