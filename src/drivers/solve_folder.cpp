#include "awefarm/drivers/solve_folder.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <numbers>

#include "awefarm/io/orbit_io.hpp"
#include "awefarm/plot/orbit_figures.hpp"

namespace awefarm::drivers {
namespace {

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

}  // namespace

std::vector<std::filesystem::path> write_solution_folder(
    const study::OrbitSolution& sol, const study::OrbitProblem& problem,
    const study::OrbitVerification& verification, io::OutputDir& out, bool quiet) {
  io::write_text(out.stage("solution.json"),
                 io::to_json(sol, problem, &verification).dump(1) + "\n");
  if (sol.succeeded) {
    io::write_text(out.stage("trajectory.csv"), io::trajectory_csv(sol));
    io::write_text(out.stage("nlp_point.json"),
                   io::nlp_point_to_json(sol.final_point, problem).dump() + "\n");
    if (!quiet) fmt::print(stderr, "[solve] drawing the figures\n");
    for (const auto& f : plot::orbit_figure(sol, problem).save(out.staging() / "orbit")) out.add(f);
    for (const auto& f :
         plot::timeseries_figure(sol, problem.ocp.degree).save(out.staging() / "timeseries"))
      out.add(f);
  }
  return out.commit();
}

SolveFolderResult solve_to_folder(const study::ValidatedProblem& checked,
                                  const std::filesystem::path& out_dir,
                                  const SolveFolderOptions& options) {
  const bool quiet = options.quiet;
  const study::OrbitProblem& problem = checked.get();  // checked before anything is written
  io::OutputDir out(out_dir);

  if (!quiet)
    fmt::print(stderr,
               "[solve] '{}': {} with {} intervals (Radau degree {}), objective {}; building the "
               "model and the transcription\n",
               problem.name, problem.tree().name(),
               problem.ocp.n_intervals, problem.ocp.degree, ocp::to_string(problem.ocp.objective));
  ProgressPrinter printer;
  study::OrbitProgress progress;
  if (!quiet)
    progress = [&printer](const std::string& st, const solver::IterationInfo& it) {
      printer(st, it);
      return true;
    };
  SolveFolderResult result;
  result.solution = study::solve_orbit(checked, progress);
  const study::OrbitSolution& sol = result.solution;
  if (!quiet) {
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
  if (!quiet && sol.succeeded)
    fmt::print(stderr, "[solve] verifying the optimum: every interval re-integrated with IDAS\n");
  result.verification = study::verify_orbit(problem, sol);
  if (!quiet)
    for (const auto& s : sol.starts)  // multi-start (docs/solve.md): every start, the best marked
      fmt::print(stderr,
                 "[solve] start {}: cone {:.1f} deg, groundspeed {:.1f} m/s, {} winding(s): {} "
                 "after {} iterations, P {:.4g} W, PD {:.4g} MW/km^2{}\n",
                 s.index + 1, s.guess.cone * 180 / std::numbers::pi, s.guess.groundspeed,
                 s.guess.windings, s.status, s.iterations, s.average_power, s.power_density,
                 s.best ? " (best)" : "");
  // The summary reaches stdout first: if writing the files fails afterwards (exit 4 with the OS
  // error), the result of the solve is not lost.
  fmt::print("{}\n{}", options.title, io::orbit_summary(sol, problem, &result.verification));
  std::fflush(stdout);
  // One line per warning (docs/envelope.md): results, not progress, so also with --quiet.
  io::print_warnings(io::envelope_to_json(sol, problem).second);
  result.files = write_solution_folder(sol, problem, result.verification, out, quiet);
  fmt::print("  files                   ");
  for (const auto& f : result.files) fmt::print(" {}", f.string());
  fmt::print("\n");
  if (sol.succeeded) return result;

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
  result.exit_code = 3;
  return result;
}

}  // namespace awefarm::drivers
