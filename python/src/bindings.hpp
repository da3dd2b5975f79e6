#pragma once
// The extension module awefarm._core in parts (one bind_*.cpp per package module; the
// pure-Python package is python/awefarm/, docs/python.md). Thin: arguments are converted, and
// every result comes from, and every file is written by, the library function the CLI calls.

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>

#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"
#include "convert.hpp"

namespace awefarm::python {

/// A solved orbit with the problem it solves (what the io writers need) and, built once on
/// first use, solution.json's document as `awefarm solve` writes it (with the IDAS
/// verification, io::to_json).
struct Result {
  study::OrbitSolution solution;
  study::ValidatedProblem checked;  ///< the problem it solves (checked once, before the solve)
  struct Document {
    std::once_flag once;
    study::OrbitVerification verification;
    nlohmann::json doc;
  };
  std::shared_ptr<Document> document = std::make_shared<Document>();
  const study::OrbitProblem& problem() const { return checked.get(); }
  /// solution.json's document (verifies the optimum the first time; call without the GIL).
  const nlohmann::json& full_document() const;
};

void bind_files(py::module_& m);     // bind_module.cpp: write_file, write_folder
void bind_scenario(py::module_& m);  // awefarm.scenario
void bind_solve(py::module_& m);     // awefarm.solve, awefarm.solution
void bind_sweeps(py::module_& m);    // awefarm.sweeps
void bind_farm(py::module_& m);      // awefarm.farm, awefarm.simulate
void bind_report(py::module_& m);    // awefarm.report

}  // namespace awefarm::python
