// Robustness of the homotopy against the initial guess (issue 27, docs/solver.md "Guess
// robustness"): a generated family of circular-orbit guesses, each solved cold (the whole
// homotopy on one coarse grid) and checked. Prints per guess the stage that failed or the
// optimum, then the share that reached a verified optimum, the failures per stage and the spread
// of the optima of each problem.
//
//   guess_robustness [--intervals N] [--only FROM:TO] [--json FILE] [--max-iter N] [--list]
//                    [--simulate] [--trace K] [--slacks MODE] [--first-stage]
//   --only: the guesses FROM..TO of the family (0-based; to split a run); --list: the family only.
//   --trace: every K-th IPOPT iteration of every stage (objective, inf_pr, inf_du, μ, step) on
//   stderr (to see where a stage stalls).
//   --slacks MODE: solver.dynamics_slacks = MODE (fallback, the default; always; off;
//   docs/solver.md, "Dynamics slacks").
//   --first-stage: the homotopy's first stage alone (`tracking`, or `slacks` with always):
//   prints its iterations and status per guess (which guesses a tracking budget catches), at a
//   small part of the family's cost; no verification.
//
// The family: 16 problems (S-AWES and M-AWES, b = 5.5 and 26 m, power-density and average-power
// objectives, and two envelopes: |l̈_t| ≤ 100 m/s² with reel-out fraction 0.5, and |l̈_t| ≤
// 2.4 m/s² with reel-out fraction 0.8), each from the paper case of that architecture and span
// (A–D: docs/paper.md's reading; the average-power problems without the flight cylinder, as the
// AP2 scenarios). Four guesses per problem from a Halton sequence over loop radius r0 20–200 m,
// cone 5–40° and groundspeed 10–40 m/s: the loop's arm is r0 / sin(cone) (the main tether of an
// S-AWES, the secondary tethers of an M-AWES); a point whose guess breaks a bound
// (OrbitProblem::validate, or the loop below bounds.z_min) is skipped and counted.
//
// Every optimum's flight-envelope warnings (study::flight_envelope: an aircraft or tether limit
// the problem does not impose, exceeded) are printed and kept in the JSON, not counted.
// Verified optimum: every stage succeeded, P̄ > 0, for the PD the flight cylinder active (the
// degenerate orbit R → ∞ is a KKT point too), the path constraints and bounds re-evaluated
// from the grid within 1e-6, the objective and the induction relation re-evaluated by quadrature
// within 1e-6. --simulate also re-integrates every interval with IDAS (study::verify_orbit) and
// reports it, not counted: on these coarse grids the collocation error of an S-AWES orbit
// exceeds the simulation's 5e-2 state tolerance (measured: 10 intervals, defects 9e-2).
// Run with OPENBLAS_NUM_THREADS=1; iteration counts are deterministic, times depend on the load.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/study/envelope.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "awefarm/study/verification.hpp"

namespace {

using awefarm::study::OrbitProblem;
constexpr double kDeg = std::numbers::pi / 180;

/// Radical inverse of i in base b (Halton sequence), in [0, 1).
double halton(int i, int b) {
  double f = 1, r = 0;
  for (int n = i; n > 0; n /= b) {
    f /= b;
    r += f * (n % b);
  }
  return r;
}

struct ProblemSpec {
  bool dual;
  double span;
  bool pd;     ///< power density (else average power)
  bool tight;  ///< |l̈_t| ≤ 2.4 m/s², reel-out fraction 0.8 (else 100 m/s², 0.5)
  std::string name() const {
    return fmt::format("{} b={:g} {} {}", dual ? "dual" : "single", span, pd ? "PD" : "power",
                       tight ? "ddl2.4/f0.8" : "ddl100/f0.5");
  }
};

OrbitProblem base_problem(const ProblemSpec& s, int intervals, int max_iter) {
  const char label = s.dual ? (s.span > 10 ? 'D' : 'B') : (s.span > 10 ? 'C' : 'A');
  auto p = awefarm::study::paper_case(label, intervals);
  p.coarse_intervals = 0;  // the whole homotopy on this grid
  p.max_iter = max_iter;
  p.fixed_radius.reset();
  auto& o = p.system.options;
  if (!s.pd) {
    p.ocp.objective = awefarm::ocp::ObjectiveKind::average_power;
    o.flight_cylinder = false;
    o.no_overlap = false;
  }
  o.bounds.ddl_t_max = s.tight ? 2.4 : 100.0;
  p.ocp.reel_out_fraction = s.tight ? 0.8 : 0.5;
  return p;
}

/// Sets the guess's loop (radius r0, cone, groundspeed); false if it breaks a bound.
bool set_guess(OrbitProblem& p, double r0, double cone, double v) {
  auto& g = p.guess;
  g.cone = cone;
  g.groundspeed = v;
  g.radius = 0;  // the cylinder fitted to the loop
  const double arm = r0 / std::sin(cone);
  if (p.architecture == awefarm::model::ArchitectureKind::dual)
    g.l_s = arm;
  else
    g.l_t = arm;
  // The loop's lowest point above the altitude bound (the axis at elevation β, the loop tilted
  // with it): z = L_axis sin β − r0 cos β.
  const double axis = p.architecture == awefarm::model::ArchitectureKind::dual
                          ? g.l_t + arm * std::cos(cone)
                          : arm * std::cos(cone);
  if (axis * std::sin(g.elevation) - r0 * std::cos(g.elevation) < p.system.options.bounds.z_min)
    return false;
  if (v > 0.8 * p.system.options.bounds.omega_max * r0) return false;  // the loop rate bound
  try {
    p.validate();
  } catch (const awefarm::InputError&) {
    return false;
  }
  return true;
}

struct Outcome {
  int problem = 0;
  double r0 = 0, cone = 0, v = 0;
  bool succeeded = false, verified = false, simulated = false;
  bool fallback = false;  ///< the tracking stage was abandoned (DynamicsSlacks::fallback)
  std::string failed_stage, status, note;
  std::vector<std::string> warnings;  ///< flight_envelope's warnings of the optimum
  int iterations = 0;
  double merit = 0, power = 0, radius = 0;
  double wall = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int intervals = 10, max_iter = 1000, from = 0, to = 1 << 30, trace = 0;
  std::string json_file;
  bool list = false, simulate = false, first_stage = false;
  auto slacks = awefarm::study::DynamicsSlacks::fallback;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--intervals" && i + 1 < argc)
      intervals = std::atoi(argv[++i]);
    else if (a == "--max-iter" && i + 1 < argc)
      max_iter = std::atoi(argv[++i]);
    else if (a == "--list")
      list = true;
    else if (a == "--simulate")
      simulate = true;
    else if (a == "--slacks" && i + 1 < argc)
      slacks = awefarm::study::dynamics_slacks_from_string(argv[++i], "--slacks");
    else if (a == "--first-stage")
      first_stage = true;
    else if (a == "--trace" && i + 1 < argc)
      trace = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc)
      json_file = argv[++i];
    else if (a == "--only" && i + 1 < argc) {
      const std::string r = argv[++i];
      const auto c = r.find(':');
      from = std::atoi(r.substr(0, c).c_str());
      to = c == std::string::npos ? from : std::atoi(r.substr(c + 1).c_str());
    } else {
      fmt::print(stderr,
                 "usage: guess_robustness [--intervals N] [--only FROM:TO] [--json FILE] "
                 "[--max-iter N] [--list] [--simulate] [--trace K] [--slacks MODE] "
                 "[--first-stage]\n");
      return 2;
    }
  }
  std::vector<ProblemSpec> specs;
  for (bool dual : {false, true})
    for (double b : {5.5, 26.0})
      for (bool pd : {true, false})
        for (bool tight : {false, true}) specs.push_back({dual, b, pd, tight});
  constexpr int kPerProblem = 4;
  // The guesses: one Halton stream (bases 2, 3, 5) shared by all problems in turn; a point whose
  // guess breaks a bound of its problem is skipped.
  std::vector<Outcome> family;
  int halton_index = 1, skipped = 0;
  for (std::size_t ip = 0; ip < specs.size(); ++ip) {
    const auto base = base_problem(specs[ip], intervals, max_iter);
    for (int n = 0; n < kPerProblem;) {
      const int h = halton_index++;
      const double r0 = 20 + 180 * halton(h, 2);
      const double cone = (5 + 35 * halton(h, 3)) * kDeg;
      const double v = 10 + 30 * halton(h, 5);
      auto p = base;
      if (!set_guess(p, r0, cone, v)) {
        ++skipped;
        continue;
      }
      Outcome o;
      o.problem = static_cast<int>(ip);
      o.r0 = r0;
      o.cone = cone;
      o.v = v;
      family.push_back(o);
      ++n;
    }
  }
  fmt::print(
      "guess family: {} guesses on {} problems ({} Halton points skipped: a bound broken), "
      "{} intervals, max_iter {} per stage\n",
      family.size(), specs.size(), skipped, intervals, max_iter);
  if (list) {
    for (std::size_t i = 0; i < family.size(); ++i)
      fmt::print("{:3d} {:<30} r0 {:5.1f} m cone {:4.1f} deg v {:4.1f} m/s\n", i,
                 specs[family[i].problem].name(), family[i].r0, family[i].cone / kDeg, family[i].v);
    return 0;
  }
  nlohmann::json doc = nlohmann::json::array();
  for (std::size_t i = 0; i < family.size(); ++i) {
    if (static_cast<int>(i) < from || static_cast<int>(i) > to) continue;
    auto& o = family[i];
    const auto& spec = specs[o.problem];
    auto p = base_problem(spec, intervals, max_iter);
    set_guess(p, o.r0, o.cone, o.v);
    p.dynamics_slacks = slacks;
    if (first_stage)
      p.schedule_hook = [](std::vector<awefarm::study::HomotopyStage>& s) { s.resize(1); };
    awefarm::study::OrbitProgress progress;
    if (trace > 0)
      progress = [trace](const std::string& stage, const awefarm::solver::IterationInfo& it) {
        if (it.iter % trace == 0)
          fmt::print(stderr,
                     "  {:<18} {:5d} f {:12.5e} inf_pr {:9.2e} inf_du {:9.2e} mu {:8.1e} "
                     "alpha_pr {:8.2e}{}\n",
                     stage, it.iter, it.objective, it.inf_pr, it.inf_du, it.mu, it.alpha_pr,
                     it.restoration ? " r" : "");
        return true;
      };
    const auto sol = awefarm::study::solve_orbit(p, progress);
    if (first_stage) {
      const auto& st = sol.homotopy.stages.front();
      fmt::print(
          "{:3d} {:<30} r0 {:5.1f} m cone {:4.1f} deg v {:4.1f} m/s: {} {:5d} it {:6.1f} s {}\n", i,
          spec.name(), o.r0, o.cone / kDeg, o.v, st.name, st.iterations, st.wall_time,
          st.status_name);
      std::fflush(stdout);
      doc.push_back({{"index", i},
                     {"problem", spec.name()},
                     {"stage", st.name},
                     {"status", st.status_name},
                     {"succeeded", st.succeeded},
                     {"iterations", st.iterations}});
      continue;
    }
    o.succeeded = sol.succeeded;
    o.iterations = sol.homotopy.total_iterations();
    o.wall = sol.solve_time;
    // The failing stage of the attempt that ran last: the fallback's after an abandoned
    // tracking stage (its names prefixed "fallback "), not a retry's.
    for (const auto& st : sol.homotopy.stages)
      o.fallback = o.fallback || st.name.starts_with("fallback ");
    for (const auto& st : sol.homotopy.stages) {
      std::string_view name = st.name;
      if (o.fallback && !name.starts_with("fallback ")) continue;
      if (name.starts_with("fallback ")) name.remove_prefix(9);
      if (!st.succeeded && !name.starts_with("retry")) {
        o.failed_stage = st.name;
        o.status = st.status_name;
        break;
      }
    }
    if (o.succeeded) {
      o.failed_stage.clear();
      o.merit = awefarm::study::start_merit(p, sol);
      o.power = sol.average_power;
      o.radius = sol.radius;
      const double P = std::abs(sol.average_power);
      bool ok = sol.average_power > 0 && sol.max_path_violation <= 1e-6 &&
                sol.max_bound_violation <= 1e-6 &&
                std::abs(sol.check_average_power - sol.average_power) <= 1e-6 * P;
      if (!ok) o.note = "checks";
      if (ok && spec.pd &&
          std::abs(sol.check_power_density - sol.power_density) > 1e-6 * sol.power_density) {
        ok = false;
        o.note = "PD quadrature";
      }
      // A PD optimum fills its cylinder (a smaller R would raise the PD): the ellipse row is
      // active. The degenerate KKT point R → ∞, P̄ → 0 (docs/solver.md, "Lost orbit and retry")
      // passes every other check.
      if (ok && spec.pd && sol.max_ellipse_ratio < 1 - 1e-3) {
        ok = false;
        o.note = fmt::format("cylinder inactive (ellipse ratio {:.3g}, R {:.4g} m): degenerate",
                             sol.max_ellipse_ratio, sol.radius);
      }
      if (ok && p.system.options.averaged_induction && sol.induction_residual > 1e-6) {
        ok = false;
        o.note = "induction residual";
      }
      o.verified = ok;
      if (ok && simulate) {
        const auto ver = awefarm::study::verify_orbit(p, sol);
        o.simulated = ver.passed;
        if (!ver.passed) o.note = "simulation: " + ver.note;
      }
      if (!ok) o.failed_stage = "verification";
      // The flight envelope (docs/envelope.md): limits of the aircraft and tether data that the
      // problem does not impose, exceeded. Reported, not counted in "verified".
      for (const auto& w : awefarm::study::flight_envelope(p, sol).warnings)
        o.warnings.push_back(w.message);
    }
    fmt::print(
        "{:3d} {:<30} r0 {:5.1f} m cone {:4.1f} deg v {:4.1f} m/s: {:<13} {:5d} it {:6.1f} s", i,
        spec.name(), o.r0, o.cone / kDeg, o.v,
        o.verified ? "verified" : (o.succeeded ? "unverified" : "FAILED"), o.iterations, o.wall);
    if (o.fallback) fmt::print("  (fallback)");
    if (o.succeeded)
      fmt::print("  {} {:.6g}, P {:.4g} kW{}", spec.pd ? "PD" : "P", spec.pd ? o.merit : o.power,
                 o.power / 1e3, spec.pd ? fmt::format(", R {:.4g} m", o.radius) : "");
    if (!o.warnings.empty()) fmt::print("  {} envelope warning(s)", o.warnings.size());
    if (!o.verified || !o.note.empty())
      fmt::print("  [{}{}{}]", o.failed_stage, o.status.empty() ? "" : ": " + o.status,
                 o.note.empty() ? "" : ", " + o.note);
    fmt::print("\n");
    std::fflush(stdout);
    nlohmann::json stages = nlohmann::json::array();
    for (const auto& st : sol.homotopy.stages)
      stages.push_back({{"name", st.name},
                        {"status", st.status_name},
                        {"iterations", st.iterations},
                        {"succeeded", st.succeeded}});
    doc.push_back({{"index", i},
                   {"problem", spec.name()},
                   {"r0_m", o.r0},
                   {"cone_deg", o.cone / kDeg},
                   {"groundspeed_m_per_s", o.v},
                   {"succeeded", o.succeeded},
                   {"verified", o.verified},
                   {"fallback", o.fallback},
                   {"envelope_warnings", o.warnings},
                   {"simulation_passed", o.simulated},
                   {"failed_stage", o.failed_stage},
                   {"status", o.status},
                   {"note", o.note},
                   {"iterations", o.iterations},
                   {"solve_s", o.wall},
                   {"merit", o.merit},
                   {"average_power_W", o.power},
                   {"radius_m", o.radius},
                   {"stages", stages}});
  }
  if (first_stage) {  // no optimum to summarise
    if (!json_file.empty()) std::ofstream(json_file) << doc.dump(2) << "\n";
    return 0;
  }
  // Summary over the guesses run.
  int run = 0, verified = 0, iters = 0, fell_back = 0;
  std::map<std::string, int> failures;
  std::map<int, std::vector<double>> optima;
  for (std::size_t i = 0; i < family.size(); ++i) {
    if (static_cast<int>(i) < from || static_cast<int>(i) > to) continue;
    const auto& o = family[i];
    ++run;
    iters += o.iterations;
    fell_back += o.fallback ? 1 : 0;
    if (o.verified) {
      ++verified;
      optima[o.problem].push_back(o.merit);
    } else {
      ++failures[o.failed_stage];
    }
  }
  fmt::print("\nverified optima: {} of {} ({:.1f} %); {} iterations in all\n", verified, run,
             run ? 100.0 * verified / run : 0.0, iters);
  fmt::print("tracking abandoned, the fallback with the dynamics slacks run: {} of {}\n", fell_back,
             run);
  fmt::print("failures per stage:");
  if (failures.empty()) fmt::print(" none");
  for (const auto& [stage, n] : failures) fmt::print(" {} {};", stage, n);
  fmt::print("\nspread of the optima per problem ((max - min) / max over its verified guesses):\n");
  double worst = 0;
  for (const auto& [ip, v] : optima) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    const double spread = *hi > 0 ? (*hi - *lo) / *hi : 0.0;
    worst = std::max(worst, spread);
    fmt::print("  {:<30} {} verified, best {:.6g}, spread {:.2e}\n", specs[ip].name(), v.size(),
               *hi, spread);
  }
  fmt::print("largest spread {:.2e}\n", worst);
  if (!json_file.empty()) std::ofstream(json_file) << doc.dump(2) << "\n";
  return 0;
}
