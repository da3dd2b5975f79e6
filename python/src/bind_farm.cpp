// awefarm.farm and awefarm.simulate: the farm analysis of paper Sec. II and the IDAS simulation
// through the library's scenario readers and writers (the functions `farm` and `simulate` call).
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <numbers>
#include <optional>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/simulate_scenario.hpp"
#include "awefarm/plot/farm_figure.hpp"
#include "awefarm/sim/simulator.hpp"
#include "awefarm/study/circle_packing.hpp"
#include "awefarm/study/farm_study.hpp"
#include "bindings.hpp"

namespace awefarm::python {
namespace {

using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180;

py::object farm(const std::string& toml_text, const std::string& source, const py::dict& o,
                const std::string& out_dir, bool figures) {
  study::FarmStudyInput in =
      source.empty() ? study::FarmStudyInput{} : io::parse_farm_scenario(toml_text, source);
  auto num = [&](const char* k) -> std::optional<double> {
    if (!o.contains(k) || o[k].is_none()) return std::nullopt;
    return o[k].cast<double>();
  };
  if (auto v = num("wind_speed")) {
    in.wind = study::WindResource{};
    in.wind.speed = *v;
  }
  if (auto v = num("elevation_deg")) in.layout.elevation = *v * kDeg;
  if (auto v = num("wind_direction_deg")) in.layout.wind_direction = *v * kDeg;
  if (auto v = num("park_diameter")) in.layout.park_diameter = *v;
  if (o.contains("units") && !o["units"].is_none()) {
    const long long n = o["units"].cast<long long>();  // the package checks the range first
    require(n >= 0 && n <= study::kMaxPackedCircles, "units", n,
            fmt::format("must be an integer in [0, {}]", study::kMaxPackedCircles));
    in.layout.unit_count = static_cast<int>(n);
  }
  if (auto v = num("unit_diameter")) in.layout.unit_diameter = *v;
  if (auto v = num("l_min")) in.layout.l_min = *v;
  if (auto v = num("packing_density")) in.layout.packing_density = *v;
  in.validate();
  const auto result = study::run_farm_study(in);
  const std::string text = io::farm_json(result);
  const json doc = json::parse(text);
  if (!out_dir.empty()) {
    io::OutputDir out(out_dir);
    io::write_text(out.stage("farm.json"), text + "\n");
    if (figures)
      for (const auto& f : plot::farm_figure(result).save(out.staging() / "farm")) out.add(f);
    out.commit();
  }
  return json_to_py(doc);
}

py::object simulate(const std::string& toml_text, const std::string& source,
                    const std::string& out_dir) {
  const auto checked = io::parse_simulate_scenario(toml_text, source);
  const io::SimulateScenario& scenario = checked.get();
  json doc;
  std::string csv;
  {
    py::gil_scoped_release release;
    const auto setup = io::build_simulation(checked);
    const auto traj = sim::simulate(setup.model, setup.fns, setup.initial_point, setup.controls,
                                    scenario.options);
    doc = io::trajectory_json(scenario, setup.model, traj);
    if (!out_dir.empty()) csv = io::trajectory_csv(setup.model, traj);
  }
  if (!out_dir.empty()) {
    io::OutputDir out(out_dir);
    io::write_text(out.stage("trajectory.csv"), csv);
    io::write_text(out.stage("trajectory.json"), doc.dump(1) + "\n");
    out.commit();
  }
  // The sample rows as one numpy matrix (samples × columns), the rest as Python objects.
  const auto& rows = doc["rows"];
  const std::size_t n = rows.size(), m = n ? rows[0].size() : 0;
  py::array_t<double> a({n, m});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < m; ++k) v(i, k) = rows[i][k].get<double>();
  doc.erase("rows");
  py::dict d = json_to_py(doc);
  d["rows"] = a;
  return d;
}

}  // namespace

void bind_farm(py::module_& m) {
  m.attr("MAX_UNITS") = study::kMaxPackedCircles;  // the farm layout's unit-count rule
  m.def("farm", &farm, py::arg("toml_text"), py::arg("source"), py::arg("overrides"),
        py::arg("out") = "", py::arg("figures") = true);
  m.def("simulate", &simulate, py::arg("toml_text"), py::arg("source"), py::arg("out") = "");
}

}  // namespace awefarm::python
