// awefarm._core: the module, the translation of the library's errors, and file writing (the
// package writes every file through io/atomic_file.hpp and io::OutputDir).
#include <Python.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/ocp/intervals.hpp"
#include "bindings.hpp"

namespace awefarm::python {
namespace {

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
  } catch (const std::system_error& e) {  // io::WriteError: a file that could not be written
    PyErr_SetObject(PyExc_OSError,
                    py::make_tuple(e.code().value(), printable(e.what(), 600)).ptr());
  }
}

}  // namespace

void bind_files(py::module_& m) {
  m.def(
      "write_file",
      [](const std::string& path, const std::string& text) { io::write_file_atomic(path, text); },
      py::arg("path"), py::arg("text"), py::call_guard<py::gil_scoped_release>(),
      "Writes a file atomically (io::write_file_atomic).");
  m.def(
      "write_folder",
      [](const std::string& dir, const std::map<std::string, py::bytes>& files) {
        io::OutputDir out(dir);
        for (const auto& [name, data] : files) io::write_text(out.stage(name), std::string(data));
        std::vector<std::string> paths;
        for (const auto& f : out.commit()) paths.push_back(f.string());
        return paths;
      },
      py::arg("dir"), py::arg("files"),
      "Writes files into a folder, all or nothing (io::OutputDir); returns the paths.");
}

}  // namespace awefarm::python

PYBIND11_MODULE(_core, m) {
  using namespace awefarm::python;
  m.doc() = "awefarm's C++ library (extension module; use the package `awefarm`).";
  m.attr("__version__") = AWEFARM_VERSION;
  // The interval-count rule of the transcription (ocp::require_interval_count), for the
  // package's argument checks.
  m.attr("MIN_INTERVALS") = awefarm::ocp::kMinIntervals;
  m.attr("MAX_INTERVALS") = awefarm::ocp::kMaxIntervals;
  py::register_local_exception_translator(&translate);
  bind_files(m);
  bind_scenario(m);
  bind_solve(m);
  bind_sweeps(m);
  bind_farm(m);
  bind_report(m);
}
