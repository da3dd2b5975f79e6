// awefarm.sweeps: the drivers of `awefarm table`, `pareto`, `powercurve` and `study` (the
// functions the CLI calls), with the run engine's thread backend: every run an in-process
// `awefarm solve` (drivers::solve_command) on a thread of this process. The GIL is released for the
// whole batch; the engine handles Ctrl-C (SIGINT stops every run; the driver returns 128 + 2).
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "awefarm/drivers/pareto_run.hpp"
#include "awefarm/drivers/powercurve_run.hpp"
#include "awefarm/drivers/solve_folder.hpp"
#include "awefarm/drivers/study_run.hpp"
#include "awefarm/drivers/table_run.hpp"
#include "awefarm/runs/thread_launcher.hpp"
#include "bindings.hpp"

namespace awefarm::python {
namespace {

/// `jobs` runs at once on threads (0: one per core, the engine's rule).
std::shared_ptr<runs::RunLauncher> threads(int jobs) {
  require(jobs >= 0, "jobs", jobs, "must be >= 0 (0: number of cores)");
  const int n =
      jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return runs::thread_launcher(n, &drivers::solve_command);
}

/// The options every batch request has, and the thread backend.
template <class Request>
void common(Request& r, const std::string& out, int jobs, bool resume, bool quiet) {
  r.out = out;
  r.jobs = jobs;
  r.resume = resume;
  r.quiet = quiet;
  r.launcher = threads(jobs);
}

}  // namespace

void bind_sweeps(py::module_& m) {
  m.def(
      "run_table",
      [](const std::string& cases, const std::string& out, int jobs, bool resume, bool quiet,
         std::optional<int> intervals, std::optional<int> max_iter, std::optional<double> u_ref,
         std::optional<double> omega_max_deg, const std::vector<std::string>& overrides) {
        drivers::TableRequest r;
        common(r, out, jobs, resume, quiet);
        r.cases = cases;
        r.settings.intervals = intervals;
        r.settings.max_iter = max_iter;
        r.settings.u_ref = u_ref;
        r.settings.omega_max_deg = omega_max_deg;
        r.settings.overrides = overrides;
        py::gil_scoped_release release;
        return drivers::run_table(r);
      },
      py::kw_only(), py::arg("cases"), py::arg("out"), py::arg("jobs"), py::arg("resume"),
      py::arg("quiet"), py::arg("intervals"), py::arg("max_iter"), py::arg("u_ref"),
      py::arg("omega_max_deg"), py::arg("overrides"),
      "drivers::run_table (`awefarm table`) on threads; returns its exit code.");
  m.def(
      "run_pareto",
      [](const std::string& scenario, const std::string& out, const std::string& radii, int jobs,
         bool resume, bool quiet, std::optional<int> intervals, std::optional<int> max_iter,
         const std::vector<std::string>& overrides) {
        drivers::ParetoRequest r;
        common(r, out, jobs, resume, quiet);
        r.scenario = scenario;
        r.radii = radii;
        r.intervals = intervals;
        r.max_iter = max_iter;
        r.overrides = overrides;
        py::gil_scoped_release release;
        return drivers::run_pareto(r);
      },
      py::kw_only(), py::arg("scenario"), py::arg("out"), py::arg("radii"), py::arg("jobs"),
      py::arg("resume"), py::arg("quiet"), py::arg("intervals"), py::arg("max_iter"),
      py::arg("overrides"),
      "drivers::run_pareto (`awefarm pareto`) on threads; returns its exit code.");
  m.def(
      "run_powercurve",
      [](const std::string& scenario, const std::string& out, const std::string& wind_speeds,
         const std::string& radius, std::optional<double> fixed_radius,
         std::optional<double> elevation_deg, const std::string& design, const std::string& site,
         int jobs, bool resume, bool quiet, std::optional<int> intervals,
         std::optional<int> max_iter, const std::vector<std::string>& overrides,
         const std::string& predictor, int predicted_max_iter) {
        drivers::PowercurveRequest r;
        common(r, out, jobs, resume, quiet);
        r.scenario = scenario;
        r.wind_speeds = wind_speeds;
        r.radius = radius;
        r.fixed_radius = fixed_radius;
        r.elevation_deg = elevation_deg;
        r.design = design;
        r.site = site;
        r.predictor = predictor;
        r.predicted_max_iter = predicted_max_iter;
        r.intervals = intervals;
        r.max_iter = max_iter;
        r.overrides = overrides;
        py::gil_scoped_release release;
        return drivers::run_powercurve(r);
      },
      py::kw_only(), py::arg("scenario"), py::arg("out"), py::arg("wind_speeds"), py::arg("radius"),
      py::arg("fixed_radius"), py::arg("elevation_deg"), py::arg("design"), py::arg("site"),
      py::arg("jobs"), py::arg("resume"), py::arg("quiet"), py::arg("intervals"),
      py::arg("max_iter"), py::arg("overrides"), py::arg("predictor") = "off",
      py::arg("predicted_max_iter") = drivers::kPredictedMaxIter,
      "drivers::run_powercurve (`awefarm powercurve`) on threads; returns its exit code.");
  m.def(
      "run_study",
      [](const std::string& study_file, const std::string& out, int jobs, bool resume, bool force,
         bool quiet) {
        drivers::StudyRequest r;
        common(r, out, jobs, resume, quiet);
        r.study_file = study_file;
        r.force = force;
        py::gil_scoped_release release;
        return drivers::run_study(r);
      },
      py::kw_only(), py::arg("study_file"), py::arg("out"), py::arg("jobs"), py::arg("resume"),
      py::arg("force"), py::arg("quiet"),
      "drivers::run_study (`awefarm study`) on threads; returns its exit code.");
}

}  // namespace awefarm::python
