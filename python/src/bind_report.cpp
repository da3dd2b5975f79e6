// awefarm.report: the HTML report of a results folder (plot::write_report, `awefarm report`).
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/plot/report.hpp"
#include "bindings.hpp"

namespace awefarm::python {

void bind_report(py::module_& m) {
  m.def(
      "report",
      [](const std::string& dir, const std::string& farm_case) {
        if (farm_case.size() > 1)
          throw InputError("farm_case", farm_case, "must be one letter A-E");
        plot::ReportResult r;
        {
          py::gil_scoped_release release;
          r = plot::write_report(dir, farm_case.empty() ? 0 : farm_case[0]);
        }
        std::vector<std::string> figures;
        for (const auto& f : r.figures) figures.push_back(f.string());
        py::dict d;
        d["html"] = r.html.string();
        d["figures"] = figures;
        d["tables"] = r.tables;
        d["sweeps"] = r.sweeps;
        d["studies"] = r.studies;
        d["cases"] = r.cases;
        d["curves"] = r.curves;
        d["solutions"] = r.solutions;
        d["farms"] = r.farms;
        return d;
      },
      py::arg("dir"), py::arg("farm_case") = "",
      "plot::write_report (`awefarm report DIR`): DIR/report.html and DIR/report_figures/.");
}

}  // namespace awefarm::python
