// The awebox-HEAD dual-aircraft problem on its paper grid (issue 10): solves
// scenarios/awebox_head_dual.toml (40 intervals, mesh continuation from 10) and compares the
// optimum with awebox's own optimum of the same problem (docs/ocp-formulation.md §11: 2.8 kW,
// R 19.4 m, a 0.218, T 0.93 s). Prints iterations and times per stage; exit code 1 if any of the
// four differs by more than 10 %.
//   awebox_head_bench [scenario.toml]
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <string>

#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/orbit.hpp"

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(AWEFARM_SOURCE_DIR) + "/scenarios/awebox_head_dual.toml";
  const auto problem = awefarm::io::load_orbit_scenario(file);
  const auto t0 = std::chrono::steady_clock::now();
  const auto sol = awefarm::study::solve_orbit(problem);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("{} ({} intervals, mesh continuation from {}): {}, wall {:.1f} s\n", problem.name,
             problem.ocp.n_intervals, problem.coarse_intervals,
             sol.succeeded ? "converged" : "FAILED", wall);
  for (const auto& st : sol.homotopy.stages)
    fmt::print("  stage {:<18} {:<28} {:>5} iterations {:>8.2f} s ({:.1f} ms/iteration)\n", st.name,
               st.status_name, st.iterations, st.wall_time,
               st.iterations > 0 ? 1e3 * st.wall_time / st.iterations : 0.0);
  struct Row {
    const char* name;
    double ours, awebox;
  };
  const Row rows[] = {{"average power [kW]", sol.average_power / 1e3, 2.8},
                      {"R [m]", sol.radius, 19.4},
                      {"a [-]", sol.induction, 0.218},
                      {"period [s]", sol.period, 0.93}};
  bool ok = sol.succeeded;
  for (const auto& r : rows) {
    const double rel = r.ours / r.awebox - 1.0;
    const bool in = std::abs(rel) <= 0.10;
    ok = ok && in;
    fmt::print("  {:<20} awefarm {:>8.4g}  awebox {:>8.4g}  {:+6.1f} %  {}\n", r.name, r.ours,
               r.awebox, 100 * rel, in ? "within 10 %" : "OUTSIDE 10 %");
  }
  return ok ? 0 : 1;
}
