// `awefarm report DIR`: one HTML page (figures inlined) from a finished table, Pareto sweeps and
// studies.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/core/error.hpp"
#include "awefarm/plot/report.hpp"
#include "commands.hpp"

namespace awefarm::cli {

Command* add_report_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("report",
                                 "one HTML page from the results in DIR (table.json, pareto.json, "
                                 "study.json; paper Figs. 1-4), "
                                 "written "
                                 "to DIR/report.html with its figures in DIR/report_figures/");
  auto dir = std::make_shared<std::string>();
  auto farm = std::make_shared<std::string>();
  sub->add_option("dir", *dir, "folder with a finished table, Pareto sweeps and/or studies")
      ->required();
  sub->add_option("--farm-case", *farm,
                  "the case (A-E) whose unit d = 2R the farm figure uses (default B)");
  set_examples(sub, {{"awefarm report awefarm-out",
                      "one page from every table, sweep, study and power curve under "
                      "awefarm-out/"}});
  return register_command(sub, [dir, farm, &global] {
    if (farm->size() > 1) throw InputError("--farm-case", *farm, "must be one letter A-E");
    if (!global.quiet) fmt::print(stderr, "[report] collecting results in {}\n", *dir);
    const auto r = plot::write_report(*dir, farm->empty() ? 0 : (*farm)[0]);
    fmt::print(
        "awefarm report: {} table(s), {} case(s), {} sweep(s), {} study(ies), {} power curve(s) "
        "-> {} ({} figure files in report_figures/)\n",
        r.tables, r.cases, r.sweeps, r.studies, r.curves, r.html.string(), r.figures.size());
    return 0;
  });
}

}  // namespace awefarm::cli
