// `awefarm study STUDY.toml`: a design study over scenario keys (docs/study.md). Argument
// parsing only; the study is drivers::run_study (src/drivers/study_run.cpp) on the run engine.
#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/drivers/study_run.hpp"
#include "commands.hpp"

namespace awefarm::cli {

Command* add_study_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "study",
      "a design study: factors (scenario keys with levels) over a scenario or the "
      "paper cases, full factorial, one at a time or given points (docs/study.md)");
  auto opts = std::make_shared<drivers::StudyRequest>();
  sub->add_option("study", opts->study_file,
                  "study file (TOML: [study], [base], [factors], [[points]])")
      ->required();
  sub->add_option("-o,--out", opts->out,
                  "study folder (study.json, study.csv, figures/, runs/); default "
                  "awefarm-out/study/<study.name>");
  sub->add_flag("--force", opts->force, "run a design larger than 200 runs");
  sub->add_flag("--dry-run", opts->dry_run,
                "validate every run and list them; solve and write nothing");
  auto mpi = std::make_shared<bool>(false);
  SweepOptions sweep;
  sweep.jobs = &opts->jobs;
  sweep.resume = &opts->resume;
  sweep.mpi = mpi.get();
  add_sweep_options(sub, sweep);
  set_examples(sub, {{"awefarm study scenarios/studies/size_factors.toml --dry-run",
                      "validate every run of a study and list them; solve nothing"}});
  return register_command(sub, [opts, mpi, &global] {
    opts->quiet = global.quiet;
    opts->launcher = batch_launcher(*mpi, opts->jobs, global);
    return drivers::run_study(*opts);
  });
}

}  // namespace awefarm::cli
