// `awefarm case L` (one case of the paper's Table I), `awefarm table` (all of them, side by
// side with the published values) and `awefarm run` (the README's main job): argument parsing
// only; the work is io::paper_case_problem, drivers::solve_to_folder and drivers::run_table.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/drivers/solve_folder.hpp"
#include "awefarm/drivers/table_run.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

/// The paper cases' settings; `sweep` adds the batch options of table and run.
void add_case_settings(CLI::App* sub, io::CaseSettings& s, SweepOptions sweep = {}) {
  sweep.intervals = &s.intervals;
  sweep.max_iter = &s.max_iter;
  sweep.overrides = &s.overrides;
  sweep.runs = "cases";
  sweep.intervals_default = "the paper's 40 for an S-AWES, 100 for an M-AWES";
  add_sweep_options(sub, sweep);
  sub->add_option("--wind-speed", s.u_ref,
                  "reference wind speed u_ref at 100 m [m/s] (default 7, docs/paper.md)");
  sub->add_option("--omega-max", s.omega_max_deg,
                  "body angular-rate bound per axis [deg/s] (default 360; awebox's default 50)");
  sub->add_flag("--no-acceleration-limit", s.no_acceleration_limit,
                "no 12 g node-acceleration limit (already the default reading, docs/paper.md; "
                "--set model.acceleration_limit=true turns it on)");
}

struct CaseOptions {
  std::string label;
  std::string out = "awefarm-out/case";
  io::CaseSettings settings;
  bool dry_run = false;
};

void add_table_options(CLI::App* sub, drivers::TableRequest& o, bool& mpi) {
  sub->add_option("--cases", o.cases, "comma-separated labels, each once")->capture_default_str();
  sub->add_option("-o,--out", o.out, "output folder (table.json, table.csv, case_*/)")
      ->capture_default_str();
  sub->add_flag("--dry-run", o.dry_run, "print the resolved problems; solve and write nothing");
  SweepOptions sweep;
  sweep.jobs = &o.jobs;
  sweep.resume = &o.resume;
  sweep.mpi = &mpi;
  add_case_settings(sub, o.settings, sweep);
}

}  // namespace

Command* add_case_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("case", "one case (A-E) of the paper's Table I");
  auto opts = std::make_shared<CaseOptions>();
  sub->add_option("label", opts->label, "A, B, C, D or E")->required();
  sub->add_option("-o,--out", opts->out, "output folder")->capture_default_str();
  sub->add_flag("--dry-run", opts->dry_run, "print the resolved problem; solve and write nothing");
  add_case_settings(sub, opts->settings);
  set_examples(sub, {{"awefarm case B --intervals 20 --out awefarm-out/case_B",
                      "case B (M-AWES, b = 5.5 m) on a coarse grid of 20 intervals"},
                     {"awefarm case E --wind-speed 8 --dry-run",
                      "print case E's resolved problem at u_ref = 8 m/s; solve nothing"}});
  return register_command(sub, [opts, &global] {
    const char l = io::parse_case_label(opts->label, "case");
    const auto problem = io::paper_case_problem(l, opts->settings);  // checked once
    if (opts->dry_run) {
      fmt::print("{}", io::resolved_scenario_text(problem.get(), fmt::format("case {}", l),
                                                  io::parse_overrides(opts->settings.overrides)));
      return 0;
    }
    drivers::SolveFolderOptions so;
    so.title = fmt::format("awefarm case {}", l);
    so.quiet = global.quiet;
    return drivers::solve_to_folder(problem, opts->out, so).exit_code;
  });
}

Command* add_table_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub =
      app.add_subcommand("table", "the paper's Table I: cases A-E beside the published values");
  auto opts = std::make_shared<drivers::TableRequest>();
  auto mpi = std::make_shared<bool>(false);
  add_table_options(sub, *opts, *mpi);
  set_examples(
      sub, {{"awefarm table --intervals 10 -j 2", "all five cases on a coarse grid, two at a time"},
            {"awefarm table --cases B,E --resume",
             "cases B and E on the paper's grid, reusing finished cases in --out"}});
  return register_command(sub, [opts, mpi, &global] {
    opts->quiet = global.quiet;
    opts->launcher = batch_launcher(*mpi, opts->jobs, global);
    return drivers::run_table(*opts);
  });
}

Command* add_run_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "run",
      "the main job: the paper's case B (PD-optimal M-AWES, b = 5.5 m) on the paper's grid, "
      "beside the published values (same as `table --cases B`)");
  auto opts = std::make_shared<drivers::TableRequest>();
  opts->cases = "B";
  opts->out = "awefarm-out/run";
  auto mpi = std::make_shared<bool>(false);
  add_table_options(sub, *opts, *mpi);
  set_examples(sub, {{"awefarm run", "case B on the paper's grid beside Table I (about 15 s)"}});
  return register_command(sub, [opts, mpi, &global] {
    opts->quiet = global.quiet;
    opts->launcher = batch_launcher(*mpi, opts->jobs, global);
    return drivers::run_table(*opts);
  });
}

}  // namespace awefarm::cli
