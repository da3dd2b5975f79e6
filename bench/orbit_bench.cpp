// Orbit benchmark (issue 4): solves scenario files cold and reports construction time, IPOPT
// iterations per stage, time per iteration split into NLP callbacks (derivatives) and IPOPT
// (mostly MUMPS linear algebra), and total wall time.
//   orbit_bench [--cold] [scenario.toml ...]
//   (default: scenarios/ap2_single_power.toml, ap2_dual_power.toml; --cold: without the mesh
//   continuation, the whole homotopy on the scenario's grid)
#include <fmt/format.h>

#include <chrono>
#include <string>
#include <vector>

#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/orbit.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> files;
  bool cold = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--cold")
      cold = true;
    else
      files.emplace_back(argv[i]);
  }
  if (files.empty())
    files = {std::string(AWEFARM_SOURCE_DIR) + "/scenarios/ap2_single_power.toml",
             std::string(AWEFARM_SOURCE_DIR) + "/scenarios/ap2_dual_power.toml"};
  for (const auto& f : files) {
    auto problem = awefarm::io::load_orbit_scenario(f);
    if (cold) problem.coarse_intervals = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const auto sol = awefarm::study::solve_orbit(problem);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{} ({} intervals, d = {}, {}): {}\n", problem.name, problem.ocp.n_intervals,
               problem.ocp.degree,
               problem.coarse_intervals > 0
                   ? fmt::format("mesh continuation from {} intervals", problem.coarse_intervals)
                   : std::string("cold"),
               sol.succeeded ? "converged" : "FAILED");
    fmt::print("  construction (model, tapes, transcription): {:.3f} s\n", sol.build_time);
    int iters = 0;
    double cb = 0, total = 0;
    for (const auto& s : sol.homotopy.stages) {
      fmt::print(
          "  {:<18} {:<28} {:4d} it  {:7.2f} s  ({:.1f} ms/it: {:.1f} callbacks + {:.1f} IPOPT; "
          "{:.2f} factorisations/it, {:.1f} ms each, {:.0f} % of the time; {:.1f} solves/it, "
          "{:.0f} %)\n",
          s.name, s.status_name, s.iterations, s.wall_time,
          s.iterations ? 1e3 * s.wall_time / s.iterations : 0.0,
          s.iterations ? 1e3 * s.callback_time / s.iterations : 0.0,
          s.iterations ? 1e3 * (s.wall_time - s.callback_time) / s.iterations : 0.0,
          s.iterations ? static_cast<double>(s.factorizations) / s.iterations : 0.0,
          s.factorizations ? 1e3 * s.factorization_time / s.factorizations : 0.0,
          s.wall_time > 0 ? 100 * s.factorization_time / s.wall_time : 0.0,
          s.iterations ? static_cast<double>(s.linear_solves) / s.iterations : 0.0,
          s.wall_time > 0 ? 100 * s.linear_solve_time / s.wall_time : 0.0);
      iters += s.iterations;
      cb += s.callback_time;
      total += s.wall_time;
    }
    fmt::print(
        "  total: {} iterations, {:.2f} s in IPOPT calls ({:.0f} % callbacks), {:.2f} s wall\n",
        iters, total, total > 0 ? 100 * cb / total : 0.0, wall);
    fmt::print(
        "  result: P = {:.3f} kW, T = {:.3f} s, l_t {:.1f}..{:.1f} m, max tension {:.0f} N\n",
        sol.average_power / 1e3, sol.period, sol.l_t_min, sol.l_t_max, sol.max_tension);
  }
}
