// `awefarm solve scenario.toml --out DIR`: one power-optimal periodic orbit (Radau collocation +
// IPOPT through the homotopy of docs/solver.md); writes solution.json, trajectory.csv and the
// figures orbit.* and timeseries.* (docs/solve.md).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

struct SolveOptions {
  std::string scenario;
  std::string out = "awefarm-out/solve";
  std::optional<int> max_iter, intervals, starts;
  std::optional<double> fixed_radius;
  std::string start;
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool dry_run = false;
};

/// Progress on stderr: the first and every 10th IPOPT iteration of each stage, and the last
/// one seen when the stage changes.
class ProgressPrinter {
 public:
  void operator()(const std::string& stage, const solver::IterationInfo& it) {
    if (stage != stage_) {
      flush();
      stage_ = stage;
      fmt::print(stderr, "[solve] stage '{}'\n", stage);
    }
    last_ = it;
    printed_ = false;
    if (it.iter % 10 == 0) print();
  }
  void flush() {
    if (!stage_.empty() && !printed_) print();
  }

 private:
  void print() {
    fmt::print(
        stderr,
        "[solve]   {:<11} iter {:>5}  objective {:>13.6e}  inf_pr {:>9.2e}  inf_du {:>9.2e}{}\n",
        stage_, last_.iter, last_.objective, last_.inf_pr, last_.inf_du,
        last_.restoration ? "  (restoration)" : "");
    printed_ = true;
  }
  std::string stage_;
  solver::IterationInfo last_;
  bool printed_ = true;
};

int run_solve(const SolveOptions& o, const GlobalOptions& g) {
  // Everything is checked before the solve starts: the scenario, the overrides, --out. The
  // problem is checked once, complete (the scenario with its flags applied).
  const auto overrides = io::parse_overrides(o.overrides);
  auto problem = io::read_orbit_scenario_file(o.scenario, overrides);
  if (o.starts) problem.starts = *o.starts;
  if (o.fixed_radius) problem.fixed_radius = *o.fixed_radius;
  if (!o.start.empty()) problem.start = io::load_nlp_point(o.start);
  const study::ValidatedProblem checked =
      io::SolveSettings{o.intervals, o.max_iter}.check(std::move(problem));
  if (o.dry_run) {
    fmt::print("{}", io::resolved_scenario_text(checked.get(), o.scenario, overrides));
    return 0;
  }
  return solve_and_write(checked, o.out, g, "awefarm solve");
}

}  // namespace

int solve_and_write(const study::ValidatedProblem& checked, const std::string& out_dir,
                    const GlobalOptions& g, const std::string& title) {
  const study::OrbitProblem& problem = checked.get();  // checked before anything is written
  io::OutputDir out(out_dir);

  if (!g.quiet)
    fmt::print(stderr,
               "[solve] '{}': {} with {} intervals (Radau degree {}), objective {}; building the "
               "model and the transcription\n",
               problem.name, problem.tree().name(), problem.ocp.n_intervals, problem.ocp.degree,
               ocp::to_string(problem.ocp.objective));
  ProgressPrinter printer;
  study::OrbitProgress progress;
  if (!g.quiet)
    progress = [&printer](const std::string& st, const solver::IterationInfo& it) {
      printer(st, it);
      return true;
    };
  const auto sol = study::solve_orbit(checked, progress);
  if (!g.quiet) {
    printer.flush();
    for (const auto& st : sol.homotopy.stages)
      fmt::print(stderr, "[solve] stage '{}': {} after {} iterations, {:.2f} s{}\n", st.name,
                 st.status_name, st.iterations, st.wall_time,
                 st.succeeded ? ""
                              : fmt::format(" (worst constraint {}, violation {:.3g})",
                                            st.worst_constraint, st.worst_violation));
  }

  // A-posteriori check of the optimum by simulation (study/verification.hpp; not run for a
  // failed solve).
  if (!g.quiet && sol.succeeded)
    fmt::print(stderr, "[solve] verifying the optimum: every interval re-integrated with IDAS\n");
  const auto verification = study::verify_orbit(problem, sol);
  auto doc = io::to_json(sol, problem, &verification);
  if (!sol.starts.empty()) {  // multi-start (docs/solve.md): every start, the best marked
    auto& js = doc["starts"] = nlohmann::json::array();
    for (const auto& s : sol.starts) {
      js.push_back({{"index", s.index},
                    {"best", s.best},
                    {"succeeded", s.succeeded},
                    {"ipopt_status", s.status},
                    {"iterations", s.iterations},
                    {"solve_time_s", s.solve_time},
                    {"average_power_W", s.average_power},
                    {"power_density_W_per_m2", s.power_density},
                    {"merit", s.merit},
                    {"guess",
                     {{"cone_deg", s.guess.cone * 180 / std::numbers::pi},
                      {"groundspeed_m_per_s", s.guess.groundspeed},
                      {"windings", s.guess.windings}}}});
      if (!g.quiet)
        fmt::print(stderr,
                   "[solve] start {}: cone {:.1f} deg, groundspeed {:.1f} m/s, {} winding(s): {} "
                   "after {} iterations, P {:.4g} W, PD {:.4g} W/m^2{}\n",
                   s.index + 1, s.guess.cone * 180 / std::numbers::pi, s.guess.groundspeed,
                   s.guess.windings, s.status, s.iterations, s.average_power, s.power_density,
                   s.best ? " (best)" : "");
    }
  }
  // The summary reaches stdout first: if writing the files fails afterwards (exit 1 with the OS
  // error), the result of the solve is not lost.
  fmt::print("{}\n{}", title, io::orbit_summary(sol, problem, &verification));
  std::fflush(stdout);
  io::write_text(out.stage("solution.json"), doc.dump(1) + "\n");
  if (sol.succeeded) {
    io::write_text(out.stage("trajectory.csv"), io::trajectory_csv(sol));
    io::write_text(out.stage("nlp_point.json"),
                   io::nlp_point_to_json(sol.final_point, problem).dump() + "\n");
    if (!g.quiet) fmt::print(stderr, "[solve] drawing the figures\n");
    for (const auto& f : io::orbit_figure(sol, problem).save(out.staging() / "orbit")) out.add(f);
    for (const auto& f :
         io::timeseries_figure(sol, problem.ocp.degree).save(out.staging() / "timeseries"))
      out.add(f);
  }
  const auto files = out.commit();
  fmt::print("  files                   ");
  for (const auto& f : files) fmt::print(" {}", f.string());
  fmt::print("\n");
  if (sol.succeeded) return 0;

  const solver::StageReport* failed = nullptr;
  for (const auto& st : sol.homotopy.stages)
    if (!st.succeeded) {
      failed = &st;
      break;
    }
  if (failed)
    fmt::print(stderr,
               "awefarm: solve failed in stage '{}': IPOPT status {}; worst constraint {} "
               "(violation {:.3g}); solution.json is a failure report (\"succeeded\": false)\n",
               failed->name, failed->status_name,
               failed->worst_constraint.empty() ? "(none)" : failed->worst_constraint,
               failed->worst_violation);
  else
    fmt::print(stderr, "awefarm: solve failed (no stage report)\n");
  return 3;
}

Command* add_solve_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "solve", "power-optimal periodic orbit of one system (Radau collocation + IPOPT)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario (TOML, docs/solve.md)")->required();
  sub->add_option("-o,--out", opts->out,
                  "output folder (solution.json, trajectory.csv, orbit.*, timeseries.*)");
  sub->add_option("--max-iter", opts->max_iter, "IPOPT iterations per homotopy stage");
  sub->add_option("--intervals", opts->intervals, "collocation intervals N");
  sub->add_option("--starts", opts->starts,
                  "multi-start: solve N initial guesses (cone, groundspeed, windings varied; "
                  "docs/solve.md) and keep the best (overrides solver.starts)");
  sub->add_option("--fixed-radius", opts->fixed_radius,
                  "fix the flight-cylinder radius R [m] (overrides ocp.fixed_radius)");
  sub->add_option("--start", opts->start,
                  "start from a previous solution's nlp_point.json (same structure) instead of "
                  "the circular guess; runs only the objective and final stages")
      ->check(CLI::ExistingFile);
  add_set_option(sub, opts->overrides);
  sub->add_flag("--dry-run", opts->dry_run, "print the resolved problem; solve and write nothing");
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

Command* add_check_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "check",
      "validate a scenario (with --set overrides) and print the resolved problem; "
      "solves and writes nothing (same as solve --dry-run)");
  auto opts = std::make_shared<SolveOptions>();
  sub->add_option("scenario", opts->scenario, "orbit scenario (TOML, docs/solve.md)")
      ->required()
      ->check(CLI::ExistingFile);
  add_set_option(sub, opts->overrides);
  opts->dry_run = true;
  return register_command(sub, [opts, &global] { return run_solve(*opts, global); });
}

}  // namespace awefarm::cli
