// awefarm.scenario: scenarios through the library's scenario file reader and problem check.
#include <pybind11/stl.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "bindings.hpp"

namespace awefarm::python {
namespace {

using nlohmann::json;

/// The problem as a scenario dict: problem_to_json without what the file cannot set (the
/// aircraft's name and reference span are read from its data) and without unset optionals.
json scenario_json(const study::OrbitProblem& p) {
  json j = io::problem_to_json(p);
  j["aircraft"].erase("name");
  j["aircraft"].erase("reference_span_m");
  for (auto& [table, keys] : j.items())
    for (auto it = keys.begin(); it != keys.end();)
      it = it->is_null() ? keys.erase(it) : std::next(it);
  return j;
}

study::ValidatedProblem paper_case(const std::string& label, int intervals,
                                   std::optional<double> u_ref, std::optional<double> omega_max_deg,
                                   bool acceleration_limit) {
  if (label.size() != 1)
    throw InputError("case", label, "must be one of A, B, C, D, E (paper Table I)");
  study::PaperSettings ps;
  if (u_ref) {
    require(std::isfinite(*u_ref) && *u_ref > 0, "u_ref", *u_ref, "must be > 0 [m/s]");
    ps.u_ref = *u_ref;
  }
  ps.acceleration_limit = acceleration_limit;
  if (omega_max_deg) {
    require(*omega_max_deg > 0 && *omega_max_deg <= 36000, "omega_max_deg", *omega_max_deg,
            "must be in (0, 36000] [deg/s]");
    ps.omega_max = *omega_max_deg * std::numbers::pi / 180;
  }
  auto p = study::paper_case(label[0], ps);
  const io::SolveSettings settings{intervals != 0 ? std::optional<int>(intervals) : std::nullopt,
                                   std::nullopt};
  return settings.check(std::move(p));  // the one check of the case's problem
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<study::ValidatedProblem>(m, "Problem",
                                      "A checked orbit problem (study::ValidatedProblem).")
      .def_property_readonly("name", [](const study::ValidatedProblem& p) { return p->name; })
      .def(
          "to_dict",
          [](const study::ValidatedProblem& p) { return json_to_py(scenario_json(p.get())); },
          "The problem in the scenario file's layout (every key, angles in degrees).")
      .def(
          "echo",
          [](const study::ValidatedProblem& p) { return json_to_py(io::problem_to_json(p.get())); },
          "The problem as solution.json echoes it (io::problem_to_json).");

  m.def(
      "parse_scenario",
      [](const py::object& d, const std::string& source, const std::string& base_dir) {
        return study::ValidatedProblem(io::read_orbit_scenario(dict_to_toml(d), source, base_dir));
      },
      py::arg("data"), py::arg("source") = "scenario", py::arg("base_dir") = "",
      "A scenario dict (file layout) through the scenario file reader and its validation.");
  m.def(
      "load_scenario",
      [](const std::string& path) {
        return study::ValidatedProblem(io::read_orbit_scenario_file(path));
      },
      py::arg("path"));
  m.def(
      "to_toml", [](const py::object& d) { return dict_to_toml(d); }, py::arg("data"),
      "A dict in scenario layout as TOML text.");
  m.def("paper_case", &paper_case, py::arg("label"), py::arg("intervals") = 0,
        py::arg("u_ref") = py::none(), py::arg("omega_max_deg") = py::none(),
        py::arg("acceleration_limit") = false);
  m.def("paper_table", [] {
    py::list rows;
    for (const auto& r : study::paper_table()) {
      py::dict d;
      d["case"] = std::string(1, r.label);
      d["system"] = r.system;
      d["span_m"] = r.span;
      d["a"] = r.induction;
      d["R_m"] = r.radius;
      d["PD_MW_per_km2"] = r.power_density;
      d["P_kW"] = r.power_kw;
      rows.append(d);
    }
    return rows;
  });
}

}  // namespace awefarm::python
