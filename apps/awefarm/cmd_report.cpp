// `awefarm report DIR`: one self-contained HTML page (interactive figures, print figures
// inlined) from the results in DIR (docs/figures.md, "The results page").
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/core/error.hpp"
#include "awefarm/plot/report.hpp"
#include "commands.hpp"

namespace awefarm::cli {

Command* add_report_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub =
      app.add_subcommand("report",
                         "one self-contained HTML page from the results in DIR (solution.json, "
                         "table.json, pareto.json, powercurve.json, study.json, farm.json): "
                         "3-D orbits, time series, limits, convergence, Table I verdicts, "
                         "written to DIR/report.html with its print figures in "
                         "DIR/report_figures/");
  auto dir = std::make_shared<std::string>();
  auto farm = std::make_shared<std::string>();
  sub->add_option(
         "dir", *dir,
         "folder of results (a solve, case, table, pareto, powercurve, study or farm, or several)")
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
        "awefarm report: {} solution(s), {} table(s), {} case(s), {} sweep(s), {} study(ies), {} "
        "power curve(s), {} farm(s) -> {} ({} figure files in report_figures/)\n",
        r.solutions, r.tables, r.cases, r.sweeps, r.studies, r.curves, r.farms, r.html.string(),
        r.figures.size());
    return 0;
  });
}

}  // namespace awefarm::cli
