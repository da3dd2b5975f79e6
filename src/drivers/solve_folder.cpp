#include "awefarm/drivers/solve_folder.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <future>
#include <numbers>
#include <system_error>

#include "awefarm/core/error.hpp"
#include "awefarm/core/exit_codes.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/plot/orbit_figures.hpp"

namespace awefarm::drivers {
namespace {

/// Progress on `err`: the first and every 10th IPOPT iteration of each stage, and the last
/// one seen when the stage changes.
class ProgressPrinter {
 public:
  explicit ProgressPrinter(std::FILE* err) : err_(err) {}
  void operator()(const std::string& stage, const solver::IterationInfo& it) {
    if (stage != stage_) {
      flush();
      if (stage.starts_with("fallback ") && !stage_.starts_with("fallback "))
        fmt::print(err_,
                   "[solve] stage '{}' abandoned after {} iterations: the homotopy starts again "
                   "from the same guess with the dynamics slacks (solver.dynamics_slacks = "
                   "\"fallback\")\n",
                   stage_, last_.iter);
      stage_ = stage;
      fmt::print(err_, "[solve] stage '{}'\n", stage);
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
        err_,
        "[solve]   {:<11} iter {:>5}  objective {:>13.6e}  inf_pr {:>9.2e}  inf_du {:>9.2e}{}\n",
        stage_, last_.iter, last_.objective, last_.inf_pr, last_.inf_du,
        last_.restoration ? "  (restoration)" : "");
    printed_ = true;
  }
  std::FILE* err_;
  std::string stage_;
  solver::IterationInfo last_;
  bool printed_ = true;
};

}  // namespace

study::ValidatedProblem solve_request_problem(const SolveRequest& o) {
  const auto overrides = io::parse_overrides(o.overrides);
  auto problem = io::read_orbit_scenario_file(o.scenario, overrides);
  if (o.starts) problem.starts = *o.starts;
  if (o.fixed_radius) problem.fixed_radius = *o.fixed_radius;
  if (!o.start.empty()) problem.start = io::load_nlp_point(o.start);
  return io::SolveSettings{o.intervals, o.max_iter}.check(std::move(problem));
}

namespace {

/// The figures of a solved orbit, drawn into `staging`: orbit.* and timeseries.*, in this order.
std::vector<std::filesystem::path> draw_figures(const study::OrbitSolution& sol,
                                                const study::OrbitProblem& problem,
                                                const std::filesystem::path& staging) {
  auto files = plot::orbit_figure(sol, problem).save(staging / "orbit");
  for (auto& f : plot::timeseries_figure(sol, problem.ocp.degree).save(staging / "timeseries"))
    files.push_back(std::move(f));
  return files;
}

/// write_solution_folder with the figures' files from `figures` (empty: none).
std::vector<std::filesystem::path> write_folder(
    const study::OrbitSolution& sol, const study::OrbitProblem& problem,
    const study::OrbitVerification& verification, io::OutputDir& out,
    const std::function<std::vector<std::filesystem::path>()>& figures) {
  io::write_text(out.stage("solution.json"),
                 io::to_json(sol, problem, &verification).dump(1) + "\n");
  if (sol.succeeded) {
    io::write_text(out.stage("trajectory.csv"), io::trajectory_csv(sol));
    io::write_text(out.stage("nlp_point.json"),
                   io::nlp_point_to_json(sol.final_point, problem).dump() + "\n");
    if (figures)
      for (const auto& f : figures()) out.add(f);
  }
  return out.commit();
}

}  // namespace

std::vector<std::filesystem::path> write_solution_folder(
    const study::OrbitSolution& sol, const study::OrbitProblem& problem,
    const study::OrbitVerification& verification, io::OutputDir& out, bool figures,
    std::FILE* progress) {
  std::function<std::vector<std::filesystem::path>()> draw;
  if (figures)
    draw = [&] {
      if (progress) fmt::print(progress, "[solve] drawing the figures\n");
      return draw_figures(sol, problem, out.staging());
    };
  return write_folder(sol, problem, verification, out, draw);
}

SolveFolderResult solve_to_folder(const study::ValidatedProblem& checked,
                                  const std::filesystem::path& out_dir,
                                  const SolveFolderOptions& options) {
  std::FILE* err = options.quiet ? nullptr : options.err;  // progress (none when quiet)
  const study::OrbitProblem& problem = checked.get();      // checked before anything is written
  io::OutputDir out(out_dir);

  if (err)
    fmt::print(err,
               "[solve] '{}': {} with {} intervals (Radau degree {}), objective {}; building the "
               "model and the transcription\n",
               problem.name, problem.tree().name(), problem.ocp.n_intervals, problem.ocp.degree,
               ocp::to_string(problem.ocp.objective));
  ProgressPrinter printer(err ? err : options.err);
  study::OrbitProgress progress;
  if (err || options.keep_going)
    progress = [&](const std::string& st, const solver::IterationInfo& it) {
      if (err) printer(st, it);
      return !options.keep_going || options.keep_going();
    };
  SolveFolderResult result;
  result.solution = study::solve_orbit(checked, progress);
  const study::OrbitSolution& sol = result.solution;
  if (err) {
    printer.flush();
    for (const auto& st : sol.homotopy.stages)
      fmt::print(err, "[solve] stage '{}': {} after {} iterations, {:.2f} s{}\n", st.name,
                 st.status_name, st.iterations, st.wall_time,
                 st.succeeded ? ""
                              : fmt::format(" (worst constraint {}, violation {:.3g})",
                                            st.worst_constraint, st.worst_violation));
  }

  // The figures need the solution alone: drawn on another thread while the optimum is verified
  // (AP2's orbit: 0.45 s of figures beside 0.32 s of verification, measured under load); their
  // files are staged, committed with the others below. Declared after `out`: a throw below
  // waits for the drawing before the staging folder goes.
  std::future<std::vector<std::filesystem::path>> drawn;
  if (sol.succeeded && options.figures) {
    if (err) fmt::print(err, "[solve] drawing the figures\n");
    drawn =
        std::async(std::launch::async, [&] { return draw_figures(sol, problem, out.staging()); });
  }
  // A-posteriori check of the optimum by simulation (study/verification.hpp; not run for a
  // failed solve).
  if (err && sol.succeeded && options.verify)
    fmt::print(err, "[solve] verifying the optimum: every interval re-integrated with IDAS\n");
  if (options.verify) {
    result.verification = study::verify_orbit(problem, sol);
  } else {
    result.verification.note = "not run (solve --no-verify)";
  }
  if (err)
    for (const auto& s : sol.starts)  // multi-start (docs/solve.md): every start, the best marked
      fmt::print(err,
                 "[solve] start {}: cone {:.1f} deg, groundspeed {:.1f} m/s, {} winding(s): {} "
                 "after {} iterations, P {:.4g} W, PD {:.4g} MW/km^2{}\n",
                 s.index + 1, s.guess.cone * 180 / std::numbers::pi, s.guess.groundspeed,
                 s.guess.windings, s.status, s.iterations, s.average_power, s.power_density,
                 s.best ? " (best)" : "");
  // The summary reaches `out` first: if writing the files fails afterwards (exit 4 with the OS
  // error), the result of the solve is not lost.
  fmt::print(options.out, "{}\n{}", options.title,
             io::orbit_summary(sol, problem, &result.verification));
  std::fflush(options.out);
  // One line per warning (docs/envelope.md): results, not progress, so also with --quiet.
  // (io::print_warnings' lines, on `err`: a thread run's warnings belong in its log)
  for (const auto& w : io::envelope_to_json(sol, problem).second)
    if (w.is_object() && w.contains("message") && w["message"].is_string())
      fmt::print(options.err, "warning: {}\n", w["message"].get<std::string>());
  std::function<std::vector<std::filesystem::path>()> figures;
  if (drawn.valid()) figures = [&] { return drawn.get(); };
  result.files = write_folder(sol, problem, result.verification, out, figures);
  fmt::print(options.out, "  files                   ");
  for (const auto& f : result.files) fmt::print(options.out, " {}", f.string());
  fmt::print(options.out, "\n");
  if (sol.succeeded) return result;

  const solver::StageReport* failed = sol.homotopy.failed_stage();
  if (failed)
    fmt::print(options.err,
               "awefarm: solve failed in stage '{}': IPOPT status {}; worst constraint {} "
               "(violation {:.3g}); solution.json is a failure report (\"succeeded\": false)\n",
               failed->name, failed->status_name,
               failed->worst_constraint.empty() ? "(none)" : failed->worst_constraint,
               failed->worst_violation);
  else
    fmt::print(options.err, "awefarm: solve failed (no stage report)\n");
  result.exit_code = 3;
  return result;
}

namespace {

template <class T>
T parse_arg(const std::string& flag, const std::string& text) {
  T v{};
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || p != text.data() + text.size())
    throw InputError(flag, text, "must be a number of the right kind");
  return v;
}

/// The engine's `awefarm solve` command line (runs/engine.cpp builds it) as a request.
SolveRequest parse_solve_command(const std::vector<std::string>& argv) {
  if (argv.size() < 3 || argv[1] != "solve")
    throw InternalError("thread backend: not an `awefarm solve` command line");
  SolveRequest r;
  r.scenario = argv[2];
  for (std::size_t i = 3; i < argv.size(); i += 2) {
    const std::string& flag = argv[i];
    if (flag == "--no-verify" || flag == "--no-figures") {  // the flags without a value
      (flag == "--no-verify" ? r.verify : r.figures) = false;
      --i;
      continue;
    }
    if (i + 1 >= argv.size()) throw InternalError("thread backend: " + flag + " without a value");
    const std::string& v = argv[i + 1];
    if (flag == "--out")
      r.out = v;
    else if (flag == "--set")
      r.overrides.push_back(v);
    else if (flag == "--intervals")
      r.intervals = parse_arg<int>(flag, v);
    else if (flag == "--max-iter")
      r.max_iter = parse_arg<int>(flag, v);
    else if (flag == "--starts")
      r.starts = parse_arg<int>(flag, v);
    else if (flag == "--fixed-radius")
      r.fixed_radius = parse_arg<double>(flag, v);
    else if (flag == "--start")
      r.start = v;
    else
      throw InternalError("thread backend: unknown `awefarm solve` option " + flag);
  }
  return r;
}

}  // namespace

int solve_command(const std::vector<std::string>& argv, std::FILE* out, std::FILE* err,
                  const std::atomic<int>& stop) {
  const SolveRequest request = parse_solve_command(argv);
  try {
    const auto problem = solve_request_problem(request);
    SolveFolderOptions options{"awefarm solve", false, out, err,
                               [&stop] { return stop.load() == 0; }};
    options.verify = request.verify;
    options.figures = request.figures;
    return solve_to_folder(problem, request.out, options).exit_code;
  } catch (const InputError& e) {  // as the CLI's main() reports them
    fmt::print(err, "awefarm: error: {}\n", e.what());
    return 2;
  } catch (const SolverError& e) {
    fmt::print(err, "awefarm: solver failure ({}): {}\n", e.status(), e.what());
    return 3;
  } catch (const io::WriteError& e) {  // an output that could not be written
    fmt::print(err, "awefarm: error: could not write the output: {}\n", printable(e.what(), 600));
    return kExitWriteError;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder that could not be made
    fmt::print(err, "awefarm: error: could not write the output: {}\n", printable(e.what(), 600));
    return kExitWriteError;
  }
}

}  // namespace awefarm::drivers
