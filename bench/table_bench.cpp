// Solver-speed benchmark (issue 12): solves the paper's Table I cases on the paper grids (as
// `awefarm table` poses them), the AP2 orbit and the awebox-HEAD scenario, and reports per
// homotopy stage the IPOPT iterations, MUMPS factorisations and solves per iteration (IPOPT's
// inertia corrections and iterative refinement), iterations with a Hessian regularisation,
// MUMPS's floating-point operations per factorisation and their ratio to its analysis's
// estimate (> 1: delayed pivots; docs/solver.md, "The KKT matrices and their factorisation"),
// ms per iteration and wall time (--json: also every iteration's record); per problem the wall time
// (median of --reps) and the optimum.
//
//   table_bench [--reps N] [--cold] [--intervals N] [--coarse N] [--json FILE]
//               [--set 'SEL:KEY=VALUE' ...] TARGET ...
//   --intervals / --coarse: the fine and coarse grids instead of the target's (quick checks).
//   --levels N,M,...: the mesh continuation's intermediate grids (solver.intermediate_intervals;
//           "none": without them); SEL 'intermediate' selects their stages ('grid N objective').
//   --slacks MODE: solver.dynamics_slacks = MODE (fallback, the default; always; off;
//   docs/solver.md, "Dynamics slacks").
//   TARGET: A B C D E (paper cases), ap2 (scenarios/ap2_single_power.toml), head
//           (scenarios/awebox_head_dual.toml), dual (scenarios/ap2_dual_power.toml), or a file.
//   SEL:    '*' every stage, 'coarse' / 'fine' every stage of that grid (fine: the problem's
//           grid), or a stage's report name ('coarse tracking', 'objective', 'final',
//           'retry objective', ...).
//   KEY:    tol, mu_init, mu_target, mu_strategy, warm_start (0/1), acceptable_iter,
//           acceptable_tol, max_iter, print_level, allow_acceptable (0/1), start_duals
//           (0/1: the multipliers of the start, e.g. the resampled coarse optimum's), drop
//           (1: remove the stage), fast_pivtol (this mumps_pivtol, the settings so far as the
//           fallback on failure), or any IPOPT option (VALUE with a letter: string option; with
//           '.', 'e': number; else int).
//   --linear-solver NAME [--hsl-library PATH]: solver.linear_solver / solver.hsl_library of every
//           target (docs/solver.md, "HSL linear solvers"; e.g. ma27 with build/libawefarm_ma27.so).
//   --dump-kkt DIR [--dump-every K] [--dump-max M]: every K-th MUMPS factorisation's KKT matrix
//           (at most M, default 1 and 200) written to DIR/kkt_NNNNN.bin with MUMPS's negative
//           pivots and factorisation time, the stage in the name (bench/kkt_bench reads them).
// Default: B ap2. Run with OPENBLAS_NUM_THREADS=1 and state the machine load.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "awefarm/drivers/table_run.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/orbit.hpp"

/// The serialised dmumps_c's observer of factorisations (src/mumps_serialised/dmumps_c.cpp).
extern "C" void awefarm_observe_factorisations(void (*)(int, long, const int*, const int*,
                                                        const double*, int, double));

namespace {

/// --dump-kkt: the current stage (set by the progress callback, same thread as MUMPS's calls).
struct KktDump {
  std::string dir, stage;
  int every = 1, max = 200, seen = 0, written = 0;
};
KktDump kkt_dump;

/// Writes one factorised KKT matrix: "AWKKT001", n (int32), nz (int64), negative pivots (int32),
/// seconds (double), irn[nz], jcn[nz] (int32, 1-based), a[nz] (double).
void dump_kkt(int n, long nz, const int* irn, const int* jcn, const double* a, int negative,
              double seconds) {
  auto& d = kkt_dump;
  if (d.written >= d.max || d.seen++ % d.every != 0) return;
  std::string stage = d.stage;
  std::replace(stage.begin(), stage.end(), ' ', '_');
  const std::string file = fmt::format("{}/kkt_{:05d}_{}.bin", d.dir, d.seen - 1, stage);
  std::ofstream out(file, std::ios::binary);
  const std::int64_t nz64 = nz;
  out.write("AWKKT001", 8);
  out.write(reinterpret_cast<const char*>(&n), sizeof n);
  out.write(reinterpret_cast<const char*>(&nz64), sizeof nz64);
  out.write(reinterpret_cast<const char*>(&negative), sizeof negative);
  out.write(reinterpret_cast<const char*>(&seconds), sizeof seconds);
  out.write(reinterpret_cast<const char*>(irn), static_cast<std::streamsize>(nz * sizeof(int)));
  out.write(reinterpret_cast<const char*>(jcn), static_cast<std::streamsize>(nz * sizeof(int)));
  out.write(reinterpret_cast<const char*>(a), static_cast<std::streamsize>(nz * sizeof(double)));
  out.close();
  if (!out) throw std::runtime_error("--dump-kkt: cannot write " + file);
  ++d.written;
}

using awefarm::study::HomotopyStage;
using awefarm::study::StageGrid;

struct Setting {
  std::string selector, key, value;
};

Setting parse_setting(const std::string& s) {
  const auto colon = s.rfind(':', s.find('='));
  const auto eq = s.find('=');
  if (colon == std::string::npos || eq == std::string::npos || eq < colon)
    throw std::runtime_error("--set wants SEL:KEY=VALUE, got '" + s + "'");
  return {s.substr(0, colon), s.substr(colon + 1, eq - colon - 1), s.substr(eq + 1)};
}

bool selects(const std::string& sel, const HomotopyStage& st) {
  if (sel == "*") return true;
  if (sel == "coarse") return st.grid == StageGrid::coarse;
  if (sel == "fine") return st.grid == StageGrid::problem;
  if (sel == "intermediate") return st.grid == StageGrid::intermediate;
  return sel == (st.retry ? "retry " : "") + st.name();  // the report's name
}

void apply_settings(const std::vector<Setting>& settings, std::vector<HomotopyStage>& stages) {
  std::vector<bool> drop(stages.size(), false);
  for (std::size_t i = 0; i < stages.size(); ++i) {
    auto& st = stages[i];
    auto& ip = st.ipopt;
    for (const auto& s : settings) {
      if (!selects(s.selector, st)) continue;
      const auto& v = s.value;
      if (s.key == "tol")
        ip.tol = std::stod(v);
      else if (s.key == "mu_init")
        ip.mu_init = std::stod(v);
      else if (s.key == "mu_target")
        ip.mu_target = std::stod(v);
      else if (s.key == "mu_strategy")
        ip.mu_strategy = awefarm::solver::mu_strategy_from_string(v, "mu_strategy");
      else if (s.key == "warm_start")
        ip.warm_start = v == "1";
      else if (s.key == "acceptable_iter")
        ip.acceptable_iter = std::stoi(v);
      else if (s.key == "acceptable_tol")
        ip.acceptable_tol = std::stod(v);
      else if (s.key == "print_level")
        ip.print_level = std::stoi(v);
      else if (s.key == "max_iter")
        ip.max_iter = std::stoi(v);
      else if (s.key == "start_duals")
        st.start_duals = v == "1";
      else if (s.key == "allow_acceptable")
        st.allow_acceptable = v == "1";
      else if (s.key == "fast_pivtol") {  // this pivot tolerance, the settings so far on failure
        if (!st.fallback) st.fallback = ip;
        ip.double_options["mumps_pivtol"] = std::stod(v);
      } else if (s.key == "drop")
        drop[i] = v == "1";
      else if (std::any_of(v.begin(), v.end(), [](char c) { return std::isalpha(c) && c != 'e'; }))
        ip.string_options[s.key] = v;
      else if (v.find_first_of(".e") != std::string::npos)
        ip.double_options[s.key] = std::stod(v);
      else
        ip.int_options[s.key] = std::stoi(v);
    }
  }
  std::vector<HomotopyStage> kept;
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (!drop[i]) kept.push_back(stages[i]);
  stages = std::move(kept);
}

awefarm::study::OrbitProblem target_problem(const std::string& t) {
  const std::string dir = std::string(AWEFARM_SOURCE_DIR) + "/scenarios/";
  if (t.size() == 1 && t[0] >= 'A' && t[0] <= 'E')
    return awefarm::io::paper_case_problem(t[0], awefarm::io::CaseSettings{}).get();
  if (t == "ap2") return awefarm::io::load_orbit_scenario(dir + "ap2_single_power.toml");
  if (t == "head") return awefarm::io::load_orbit_scenario(dir + "awebox_head_dual.toml");
  if (t == "dual") return awefarm::io::load_orbit_scenario(dir + "ap2_dual_power.toml");
  return awefarm::io::load_orbit_scenario(t);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> targets;
  std::vector<Setting> settings;
  int reps = 1;
  bool cold = false;
  std::optional<awefarm::study::DynamicsSlacks> slacks;
  int intervals = 0, coarse_n = -1;        // --intervals N, --coarse N (0: off): another grid
  std::optional<std::vector<int>> levels;  // --levels N,M,... (or "none"): intermediate grids
  std::string json_file, linear_solver, hsl_library;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc)
      reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--cold")
      cold = true;
    else if (a == "--slacks" && i + 1 < argc)
      slacks = awefarm::study::dynamics_slacks_from_string(argv[++i], "--slacks");
    else if (a == "--intervals" && i + 1 < argc)
      intervals = std::atoi(argv[++i]);
    else if (a == "--coarse" && i + 1 < argc)
      coarse_n = std::atoi(argv[++i]);
    else if (a == "--levels" && i + 1 < argc) {
      levels.emplace();
      std::string v = argv[++i];
      for (std::size_t p = 0; v != "none" && p < v.size();) {
        const auto q = std::min(v.find(',', p), v.size());
        levels->push_back(std::stoi(v.substr(p, q - p)));
        p = q + 1;
      }
    } else if (a == "--json" && i + 1 < argc)
      json_file = argv[++i];
    else if (a == "--linear-solver" && i + 1 < argc)
      linear_solver = argv[++i];
    else if (a == "--hsl-library" && i + 1 < argc)
      hsl_library = argv[++i];
    else if (a == "--dump-kkt" && i + 1 < argc)
      kkt_dump.dir = argv[++i];
    else if (a == "--dump-every" && i + 1 < argc)
      kkt_dump.every = std::max(1, std::atoi(argv[++i]));
    else if (a == "--dump-max" && i + 1 < argc)
      kkt_dump.max = std::atoi(argv[++i]);
    else if (a == "--set" && i + 1 < argc)
      settings.push_back(parse_setting(argv[++i]));
    else
      targets.push_back(a);
  }
  if (targets.empty()) targets = {"B", "ap2"};
  if (!kkt_dump.dir.empty()) {
    std::filesystem::create_directories(kkt_dump.dir);
    awefarm_observe_factorisations(&dump_kkt);
  }
  nlohmann::json doc = nlohmann::json::array();
  bool all_ok = true;
  for (const auto& t : targets) {
    auto problem = target_problem(t);
    if (intervals > 0) problem.ocp.n_intervals = intervals;
    if (coarse_n >= 0) problem.coarse_intervals = coarse_n;
    if (levels) problem.intermediate_intervals = *levels;
    if (cold) {
      problem.coarse_intervals = 0;
      problem.intermediate_intervals.clear();
    }
    if (slacks) problem.dynamics_slacks = *slacks;
    if (!linear_solver.empty())
      problem.ipopt.linear_solver =
          awefarm::solver::linear_solver_from_string(linear_solver, "--linear-solver");
    if (!hsl_library.empty()) problem.ipopt.hsl_library = hsl_library;
    if (!settings.empty())
      problem.schedule_hook = [&](std::vector<HomotopyStage>& s) { apply_settings(settings, s); };
    std::vector<double> walls;
    awefarm::study::OrbitSolution sol;
    for (int r = 0; r < reps; ++r) {
      awefarm::study::OrbitProgress progress = [&](const std::string& st,
                                                   const awefarm::solver::IterationInfo&) {
        kkt_dump.stage = st;
        return true;
      };
      const auto t0 = std::chrono::steady_clock::now();
      sol = awefarm::study::solve_orbit(problem, progress);
      walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    all_ok = all_ok && sol.succeeded;
    fmt::print("{} [{}] ({} intervals{}, d = {}): {}\n", t, problem.name, problem.ocp.n_intervals,
               problem.coarse_intervals > 0
                   ? fmt::format(", mesh continuation from {}{}", problem.coarse_intervals,
                                 problem.intermediate_intervals.empty()
                                     ? std::string()
                                     : fmt::format(" via {}",
                                                   fmt::join(problem.intermediate_intervals, ", ")))
                   : std::string(", cold"),
               problem.ocp.degree, sol.succeeded ? "converged" : "FAILED");
    fmt::print("  {:<18} {:<26} {:>5} {:>8} {:>7} {:>6} {:>7} {:>6} {:>8} {:>5} {:>8} {:>6}\n",
               "stage", "status", "iter", "wall[s]", "ms/it", "fac/it", "ms/fac", "sol/it",
               "cb ms/it", "reg", "Mflop/f", "x est");
    nlohmann::json stages = nlohmann::json::array();
    int iters = 0;
    for (std::size_t k = 0; k < sol.homotopy.stages.size(); ++k) {
      const auto& s = sol.homotopy.stages[k];
      const double n = std::max(1, s.iterations);
      // Per stage every iteration of its attempts, from the stage's own report (the progress
      // names of the retry's stages are the first attempt's: grouping by them merged the two).
      int reg = 0;
      nlohmann::json history = nlohmann::json::array();
      for (const auto& it : s.history) {
        if (it.regularization > 0) ++reg;
        history.push_back({it.iter, it.objective, it.inf_pr, it.inf_du, it.mu, it.regularization,
                           it.alpha_pr, it.alpha_du, it.ls_trials, it.restoration});
      }
      fmt::print(
          "  {:<18} {:<26} {:>5} {:>8.2f} {:>7.1f} {:>6.2f} {:>7.1f} {:>6.1f} {:>8.1f} {:>5} "
          "{:>8.1f} {:>6.2f}\n",
          s.name, s.status_name, s.iterations, s.wall_time, 1e3 * s.wall_time / n,
          s.factorizations / n,
          s.factorizations ? 1e3 * s.factorization_time / s.factorizations : 0.0,
          s.linear_solves / n, 1e3 * s.callback_time / n, reg,
          s.factorizations ? 1e-6 * s.factorization_flops / s.factorizations : 0.0,
          s.estimated_factorization_flops > 0
              ? s.factorization_flops / s.estimated_factorization_flops
              : 0.0);
      iters += s.iterations;
      stages.push_back({{"name", s.name},
                        {"status", s.status_name},
                        {"iterations", s.iterations},
                        {"wall_s", s.wall_time},
                        {"callback_s", s.callback_time},
                        {"factorizations", s.factorizations},
                        {"factorization_s", s.factorization_time},
                        {"linear_solves", s.linear_solves},
                        {"linear_solve_s", s.linear_solve_time},
                        {"factorization_flops", s.factorization_flops},
                        {"estimated_factorization_flops", s.estimated_factorization_flops},
                        {"delayed_pivots", s.delayed_pivots},
                        {"regularised_iterations", reg},
                        {"attempts", s.attempts},
                        {"history", history}});
    }
    const double wmed = median(walls);
    fmt::print(
        "  total {} iterations; wall {:.2f} s (median of {}; min {:.2f}, max {:.2f}); build "
        "{:.2f} s\n",
        iters, wmed, reps, *std::min_element(walls.begin(), walls.end()),
        *std::max_element(walls.begin(), walls.end()), sol.build_time);
    fmt::print(
        "  optimum: PD {:.6g} W/m2, P {:.6g} kW, R {:.5g} m, a {:.5g}, theta_e {:.4g} deg, T "
        "{:.5g} s\n",
        sol.power_density, sol.average_power / 1e3, sol.radius, sol.induction,
        sol.elevation * 180 / M_PI, sol.period);
    fmt::print(
        "  model: nx {}, nz {}, nu {}, ntheta {} (per collocation point {} + {} controls per "
        "interval)\n",
        sol.x_names.size(), sol.z_names.size(), sol.u_names.size(), sol.theta_names.size(),
        sol.x_names.size() + sol.z_names.size(), sol.u_names.size());
    doc.push_back({{"target", t},
                   {"name", problem.name},
                   {"succeeded", sol.succeeded},
                   {"iterations", iters},
                   {"wall_s", walls},
                   {"wall_median_s", wmed},
                   {"power_density_W_per_m2", sol.power_density},
                   {"average_power_W", sol.average_power},
                   {"radius_m", sol.radius},
                   {"induction", sol.induction},
                   {"period_s", sol.period},
                   {"stages", stages}});
    std::fflush(stdout);
  }
  if (!json_file.empty()) std::ofstream(json_file) << doc.dump(2) << "\n";
  return all_ok ? 0 : 1;
}
