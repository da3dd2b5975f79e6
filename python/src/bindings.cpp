// awefarm._core: the C++ library as a Python extension module (pybind11). Thin: scenarios go
// through the library's scenario readers (io/orbit_scenario, io/farm_io, io/simulate_scenario),
// solves through study::solve_orbit with the GIL released, results through the io writers.
// The pythonic layer (Scenario, Solution, table, pareto, ...) is awefarm/__init__.py;
// docs/python.md describes the package.
#include <Python.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/drivers/powercurve_run.hpp"
#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/io/simulate_scenario.hpp"
#include "awefarm/ocp/intervals.hpp"
#include "awefarm/plot/farm_figure.hpp"
#include "awefarm/plot/orbit_figures.hpp"
#include "awefarm/sim/simulator.hpp"
#include "awefarm/solver/ipopt_solver.hpp"
#include "awefarm/study/farm_study.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "awefarm/study/pareto.hpp"
#include "awefarm/study/power_curve.hpp"
#include "convert.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;

namespace awefarm::python {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

/// A solved orbit with the problem it solves (what the io writers need).
struct Result {
  study::OrbitSolution solution;
  study::ValidatedProblem checked;  ///< the problem it solves (checked once, before the solve)
  const study::OrbitProblem& problem() const { return checked.get(); }
};

/// The status of a solve: Solve_Succeeded, or the IPOPT status of the stage that failed.
std::string status_of(const study::OrbitSolution& s) {
  for (const auto& st : s.homotopy.stages)
    if (!st.succeeded) return st.status_name;
  if (s.homotopy.stages.empty()) return "Not_Solved";
  return s.succeeded ? "Solve_Succeeded" : s.homotopy.stages.back().status_name;
}
std::string failed_stage(const study::OrbitSolution& s) {
  for (const auto& st : s.homotopy.stages)
    if (!st.succeeded) return st.name;
  return "";
}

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

/// Numpy matrix [point][component] of a grid block.
py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, std::size_t cols) {
  py::array_t<double> a({rows.size(), cols});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < cols; ++k) m(i, k) = rows[i][k];
  return a;
}

py::dict block(const std::vector<std::string>& names, const std::vector<std::string>& units,
               const std::vector<std::vector<double>>& rows) {
  py::dict d;
  d["names"] = names;
  d["units"] = units;
  d["values"] = matrix(rows, names.size());
  return d;
}

/// The grid of a solution as numpy arrays (None without a grid): time, phase and the blocks
/// x, z, u, outputs as {names, units, values (points × components)}.
py::object grid_arrays(const Result& r) {
  const auto& s = r.solution;
  if (s.time.empty()) return py::none();
  py::dict g;
  g["time"] = py::array_t<double>(s.time.size(), s.time.data());
  g["phase"] = py::array_t<int>(s.phase.size(), s.phase.data());
  g["x"] = block(s.x_names, s.x_units, s.x);
  g["z"] = block(s.z_names, s.z_units, s.z);
  g["u"] = block(s.u_names, s.u_units, s.u);
  g["outputs"] = block(s.output_names, s.output_units, s.outputs);
  return g;
}

/// solution.json of the result without the grid's value columns (those come as arrays).
json document_without_columns(const Result& r) {
  json doc = io::to_json(r.solution, r.problem());
  if (doc["grid"].is_object())
    for (const char* k : {"time", "phase", "x", "z", "u", "outputs"}) doc["grid"].erase(k);
  return doc;
}

/// The files of `awefarm solve --out dir`: solution.json always; trajectory.csv, nlp_point.json
/// and the figures orbit.* and timeseries.* for a converged solve. All or nothing (OutputDir).
std::vector<std::string> save_result(const Result& r, const std::string& dir, bool figures) {
  io::OutputDir out(dir);
  const auto& sol = r.solution;
  io::write_text(out.stage("solution.json"), io::to_json(sol, r.problem()).dump(1) + "\n");
  if (sol.succeeded) {
    io::write_text(out.stage("trajectory.csv"), io::trajectory_csv(sol));
    io::write_text(out.stage("nlp_point.json"),
                   io::nlp_point_to_json(sol.final_point, r.problem()).dump() + "\n");
    if (figures) {
      for (const auto& f : plot::orbit_figure(sol, r.problem()).save(out.staging() / "orbit"))
        out.add(f);
      for (const auto& f : plot::timeseries_figure(sol).save(out.staging() / "timeseries"))
        out.add(f);
    }
  }
  std::vector<std::string> files;
  for (const auto& f : out.commit()) files.push_back(f.string());
  return files;
}

/// The Python exception of the progress callback (or the KeyboardInterrupt of Ctrl-C), held
/// while the solve winds down and raised once it has returned. Touched only with the GIL.
struct PendingError {
  py::object type, value, trace;
  explicit operator bool() const { return static_cast<bool>(type); }
  void capture() {
    PyObject *t = nullptr, *v = nullptr, *tb = nullptr;
    PyErr_Fetch(&t, &v, &tb);
    type = py::reinterpret_steal<py::object>(t);
    value = py::reinterpret_steal<py::object>(v);
    trace = py::reinterpret_steal<py::object>(tb);
  }
  [[noreturn]] void raise() {
    PyErr_Restore(type.release().ptr(), value.release().ptr(), trace.release().ptr());
    throw py::error_already_set();
  }
};

Result solve(const study::ValidatedProblem& problem, std::optional<int> intervals,
             const study::NlpPoint* start, const py::object& progress) {
  // A Problem is checked when it is made (parse_scenario, load_scenario, paper_case): only a
  // problem changed here (intervals, start point) is a new one to check.
  std::optional<study::ValidatedProblem> changed;
  if (intervals || start) {
    study::OrbitProblem p = problem.get();
    if (start) p.start = *start;
    changed = io::SolveSettings{intervals, std::nullopt}.check(std::move(p));
  }
  const study::ValidatedProblem& checked = changed ? *changed : problem;
  PendingError pending;
  // Every IPOPT iteration: with the GIL re-acquired, Ctrl-C (PyErr_CheckSignals, main thread
  // only) and then the user's callback; either stops the solve (IPOPT User_Requested_Stop).
  const study::OrbitProgress callback = [&](const std::string& stage,
                                            const solver::IterationInfo& it) -> bool {
    py::gil_scoped_acquire gil;
    if (pending) return false;
    if (PyErr_CheckSignals() != 0) {
      pending.capture();
      return false;
    }
    if (progress.is_none()) return true;
    try {
      const py::object r = progress(stage, it.iter, it.objective, it.inf_pr, it.inf_du);
      if (r.is_none()) return true;
      const int truth = PyObject_IsTrue(r.ptr());
      if (truth < 0) throw py::error_already_set();
      return truth == 1;
    } catch (py::error_already_set& e) {
      e.restore();
      pending.capture();
      return false;
    }
  };
  study::OrbitSolution solution;
  {
    py::gil_scoped_release release;
    solution = study::solve_orbit(checked, callback);
  }
  if (pending) pending.raise();
  return Result{std::move(solution), checked.without_start()};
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
    ps.omega_max = *omega_max_deg * kDeg;
  }
  auto p = study::paper_case(label[0], ps);
  const io::SolveSettings settings{intervals != 0 ? std::optional<int>(intervals) : std::nullopt,
                                   std::nullopt};
  return settings.check(std::move(p));  // the one check of the case's problem
}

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
  if (o.contains("units") && !o["units"].is_none()) in.layout.unit_count = o["units"].cast<int>();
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

/// Raises the Python exception classes of awefarm/_errors.py for the library's errors.
void translate(std::exception_ptr p) {
  auto raise = [](const char* cls_name, py::tuple args, PyObject* fallback, const char* what) {
    try {
      py::object cls = py::module_::import("awefarm._errors").attr(cls_name);
      py::object inst = cls(*args);
      PyErr_SetObject(cls.ptr(), inst.ptr());
    } catch (py::error_already_set&) {
      PyErr_SetString(fallback, what);
    }
  };
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    raise("InputError", py::make_tuple(e.what(), e.field(), e.value(), e.rule()), PyExc_ValueError,
          e.what());
  } catch (const SolverError& e) {
    raise("SolverError", py::make_tuple(e.what(), e.status()), PyExc_RuntimeError, e.what());
  } catch (const InternalError& e) {
    PyErr_SetString(PyExc_RuntimeError,
                    (std::string("awefarm internal error: ") + e.what()).c_str());
  }
}

}  // namespace
}  // namespace awefarm::python

PYBIND11_MODULE(_core, m) {
  using namespace awefarm;
  using namespace awefarm::python;
  m.doc() = "awefarm's C++ library (extension module; use the package `awefarm`).";
  m.attr("__version__") = AWEFARM_VERSION;
  // The interval-count rule of the transcription (ocp::require_interval_count), for the
  // package's argument checks.
  m.attr("MIN_INTERVALS") = ocp::kMinIntervals;
  m.attr("MAX_INTERVALS") = ocp::kMaxIntervals;
  py::register_local_exception_translator(&translate);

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

  py::class_<study::NlpPoint>(m, "NlpPoint", "A solved NLP point to start other solves from.")
      .def_property_readonly("size", [](const study::NlpPoint& p) { return p.w_si.size(); });

  py::class_<Result>(m, "Result", "One solved orbit (study::OrbitSolution) with its problem.")
      .def_property_readonly("succeeded", [](const Result& r) { return r.solution.succeeded; })
      .def_property_readonly("status", [](const Result& r) { return status_of(r.solution); })
      .def_property_readonly("failed_stage",
                             [](const Result& r) { return failed_stage(r.solution); })
      .def(
          "document", [](const Result& r) { return json_to_py(document_without_columns(r)); },
          "solution.json without the grid's columns (see grid()).")
      .def("grid", &grid_arrays, "time, phase and the x, z, u, outputs blocks as numpy arrays.")
      .def("json_text",
           [](const Result& r) { return io::to_json(r.solution, r.problem()).dump(1) + "\n"; })
      .def("save", &save_result, py::arg("dir"), py::arg("figures") = true,
           py::call_guard<py::gil_scoped_release>(),
           "Writes the files of `awefarm solve --out dir`; returns their paths.")
      .def("final_point",
           [](const Result& r) -> std::optional<study::NlpPoint> {
             if (r.solution.final_point.empty()) return std::nullopt;
             return r.solution.final_point;
           })
      .def(
          "pareto_point",
          [](const Result& r, bool seed) {
            const auto pt =
                io::pareto_point_from_solution(io::to_json(r.solution, r.problem()), seed);
            return json_to_py(io::pareto_to_json({pt})[0]);
          },
          py::arg("seed"), "The point of a Pareto front (one row of pareto.json's points).")
      .def_property_readonly("problem", [](const Result& r) { return r.checked; });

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
  m.def("solve", &solve, py::arg("problem"), py::arg("intervals") = py::none(),
        py::arg("start") = nullptr, py::arg("progress") = py::none(),
        "study::solve_orbit with the GIL released; progress(stage, iteration, objective, "
        "inf_pr, inf_du) is called for every IPOPT iteration, a false result stops the solve.");
  m.def(
      "load_nlp_point", [](const std::string& path) { return io::load_nlp_point(path); },
      py::arg("path"));
  m.def(
      "sweep_radii",
      [](const std::string& spec, double r_star) {
        try {
          return study::sweep_radii(study::parse_radii(spec), r_star);
        } catch (const InputError& e) {
          throw InputError("radii", e.value(), e.rule());
        }
      },
      py::arg("spec"), py::arg("r_star"));
  m.def(
      "pareto_front",
      [](const py::list& rows) {
        std::vector<study::ParetoPoint> pts;
        for (py::handle r : rows) pts.push_back(io::pareto_point_from_json(py_to_json(r)));
        return py::make_tuple(json_to_py(io::pareto_to_json(pts)), study::check_front_trends(pts));
      },
      py::arg("rows"), "The points sorted as pareto.json lists them, and the trend check.");
  m.def(
      "pareto_point",
      [](const py::object& doc, bool seed) {
        return json_to_py(
            io::pareto_to_json({io::pareto_point_from_solution(py_to_json(doc), seed)})[0]);
      },
      py::arg("document"), py::arg("seed"), "The Pareto point of a solution.json document.");
  py::class_<drivers::PowercurvePlan>(
      m, "PowercurvePlan", "A power curve's checked settings (drivers::plan_powercurve).")
      .def_readonly("speeds", &drivers::PowercurvePlan::speeds)
      .def_readonly("design", &drivers::PowercurvePlan::design)
      .def_readonly("fixed_mode", &drivers::PowercurvePlan::fixed_mode)
      .def_readonly("radius", &drivers::PowercurvePlan::radius)
      .def_readwrite("elevation_deg", &drivers::PowercurvePlan::elevation_deg)
      .def("point_keys", &drivers::PowercurvePlan::point_keys, py::arg("index"),
           "The scenario keys of one point: wind.u_ref (and the fixed cylinder).")
      .def("two_step", &drivers::PowercurvePlan::two_step, py::arg("neighbour"),
           "Whether a point warm-started from `neighbour` is first solved on its cylinder.")
      .def("start_keys", &drivers::PowercurvePlan::start_keys, py::arg("index"), py::arg("radius"),
           py::arg("elevation_deg"), "The keys of a two-step point's first step.");
  py::class_<study::CurveSchedule>(m, "CurveSchedule",
                                   "The order a power curve is solved in (study::CurveSchedule).")
      .def(py::init<std::size_t, std::size_t>(), py::arg("n_speeds"), py::arg("design"))
      .def(
          "take_ready",
          [](study::CurveSchedule& s) {
            py::list out;
            for (const auto& t : s.take_ready())
              out.append(py::make_tuple(
                  t.index, t.warm_start ? py::cast(*t.warm_start) : py::object(py::none())));
            return out;
          },
          "(index, warm-start index or None) of every point that can start now.")
      .def("finished", &study::CurveSchedule::finished, py::arg("index"), py::arg("operating"))
      .def_property_readonly("design_operating", &study::CurveSchedule::design_operating);
  m.def(
      "powercurve_plan",
      [](const study::ValidatedProblem& problem, const std::string& wind_speeds,
         const std::string& radius, std::optional<double> fixed_radius,
         std::optional<double> elevation_deg, const py::object& design,
         const std::string& design_name, const std::string& site_text,
         const std::string& site_source) {
        study::OrbitProblem p = problem.get();  // the plan fixes the cylinder and checks it
        drivers::PowercurveCylinder c{radius, fixed_radius, elevation_deg, std::nullopt,
                                      design_name};
        if (!design.is_none()) c.design = py_to_json(design);
        return drivers::plan_powercurve(p, wind_speeds, c, site_text, site_source);
      },
      py::arg("problem"), py::arg("wind_speeds"), py::arg("radius"), py::arg("fixed_radius"),
      py::arg("elevation_deg"), py::arg("design"), py::arg("design_name"), py::arg("site_text"),
      py::arg("site_source"));
  m.def(
      "powercurve_document",
      [](const drivers::PowercurvePlan& plan, const py::list& solutions,
         const std::string& scenario, const std::vector<std::string>& overrides) {
        if (solutions.size() != plan.speeds.size())
          throw InputError("solutions", std::to_string(solutions.size()),
                           "must hold one entry per wind speed");
        std::vector<std::optional<study::PowerCurvePoint>> points(plan.speeds.size());
        for (std::size_t i = 0; i < points.size(); ++i)
          if (!solutions[i].is_none())
            points[i] =
                drivers::powercurve_point_from_solution(py_to_json(solutions[i]), plan.speeds[i]);
        return json_to_py(drivers::powercurve_document(plan, points, scenario, overrides));
      },
      py::arg("plan"), py::arg("solutions"), py::arg("scenario"), py::arg("overrides"),
      "powercurve.json's document from one solution.json document (or None) per speed.");
  m.def(
      "write_powercurve_files",
      [](const py::object& doc, const std::string& out, bool figures) {
        std::vector<std::string> paths;
        for (const auto& f : drivers::write_powercurve_files(py_to_json(doc), out, figures))
          paths.push_back(f.string());
        return paths;
      },
      py::arg("document"), py::arg("out"), py::arg("figures") = true);
  m.def("farm", &farm, py::arg("toml_text"), py::arg("source"), py::arg("overrides"),
        py::arg("out") = "", py::arg("figures") = true);
  m.def("simulate", &simulate, py::arg("toml_text"), py::arg("source"), py::arg("out") = "");
  m.def("mumps_calls_serialised", &solver::mumps_calls_serialised,
        "True if concurrent solves wait only for each other's MUMPS calls (docs/solver.md).");
}
