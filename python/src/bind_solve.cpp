// awefarm.solve and awefarm.solution: study::solve_orbit with the GIL released, the result's
// grid as numpy arrays, its document and folder by the functions `awefarm solve` calls.
#include <Python.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/drivers/solve_folder.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/solver/ipopt_solver.hpp"
#include "awefarm/study/verification.hpp"
#include "bindings.hpp"

namespace awefarm::python {

using nlohmann::json;

const json& Result::full_document() const {
  std::call_once(document->once, [this] {
    document->verification = study::verify_orbit(problem(), solution);
    document->doc = io::to_json(solution, problem(), &document->verification);
  });
  return document->doc;
}

namespace {

/// The status of a solve: Solve_Succeeded, or the IPOPT status of the stage that failed.
/// A succeeded solve may hold stages that did not succeed and were not its end: a tracking stage
/// abandoned for the fallback, a fine-grid attempt stopped at the degenerate orbit before its
/// retry (docs/solver.md).
std::string status_of(const study::OrbitSolution& s) {
  if (s.homotopy.stages.empty()) return "Not_Solved";
  if (s.succeeded) return "Solve_Succeeded";
  const auto* f = s.homotopy.failed_stage();
  return f ? f->status_name : s.homotopy.stages.back().status_name;
}
std::string failed_stage(const study::OrbitSolution& s) {
  const auto* f = s.succeeded ? nullptr : s.homotopy.failed_stage();
  return f ? f->name : "";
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

/// The quick document (io::to_json without the verification) without the grid's value columns
/// (those come as arrays): what the Solution's attributes read.
json light_document(const Result& r) {
  json doc = io::to_json(r.solution, r.problem());
  if (doc["grid"].is_object())
    for (const char* k : {"time", "phase", "x", "z", "u", "outputs"}) doc["grid"].erase(k);
  return doc;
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

}  // namespace

void bind_solve(py::module_& m) {
  py::class_<study::NlpPoint>(m, "NlpPoint", "A solved NLP point to start other solves from.")
      .def_property_readonly("size", [](const study::NlpPoint& p) { return p.w_si.size(); });

  py::class_<Result>(m, "Result", "One solved orbit (study::OrbitSolution) with its problem.")
      .def_property_readonly("succeeded", [](const Result& r) { return r.solution.succeeded; })
      .def_property_readonly("status", [](const Result& r) { return status_of(r.solution); })
      .def_property_readonly("failed_stage",
                             [](const Result& r) { return failed_stage(r.solution); })
      .def(
          "document", [](const Result& r) { return json_to_py(light_document(r)); },
          "solution.json without the verification and the grid's columns (see grid()).")
      .def("grid", &grid_arrays, "time, phase and the x, z, u, outputs blocks as numpy arrays.")
      .def(
          "json_text",
          [](const Result& r) {
            std::string text;
            {
              py::gil_scoped_release release;
              text = r.full_document().dump(1) + "\n";
            }
            return text;
          },
          "solution.json as `awefarm solve` writes it (io::to_json with the IDAS "
          "verification, run once, on first use).")
      .def(
          "save",
          [](const Result& r, const std::string& dir, bool figures) {
            std::vector<std::string> paths;
            py::gil_scoped_release release;
            r.full_document();  // the verification, once
            io::OutputDir out(dir);
            for (const auto& f : drivers::write_solution_folder(
                     r.solution, r.problem(), r.document->verification, out, figures))
              paths.push_back(f.string());
            return paths;
          },
          py::arg("dir"), py::arg("figures") = true,
          "Writes the files of `awefarm solve --out dir` (drivers::write_solution_folder); returns "
          "their paths.")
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

  m.def("solve", &solve, py::arg("problem"), py::arg("intervals") = py::none(),
        py::arg("start") = nullptr, py::arg("progress") = py::none(),
        "study::solve_orbit with the GIL released; progress(stage, iteration, objective, "
        "inf_pr, inf_du) is called for every IPOPT iteration, a false result stops the solve.");
  m.def(
      "load_nlp_point", [](const std::string& path) { return io::load_nlp_point(path); },
      py::arg("path"));
  m.def(
      "pareto_point",
      [](const py::object& doc, bool seed) {
        return json_to_py(
            io::pareto_to_json({io::pareto_point_from_solution(py_to_json(doc), seed)})[0]);
      },
      py::arg("document"), py::arg("seed"), "The Pareto point of a solution.json document.");
  m.def("mumps_calls_serialised", &solver::mumps_calls_serialised,
        "True if concurrent solves wait only for each other's MUMPS calls (docs/solver.md).");
}

}  // namespace awefarm::python
