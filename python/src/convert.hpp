#pragma once
// Conversions between Python objects and the library's document types (nlohmann::json, TOML
// text) for the bindings (bindings.cpp). All of them need the GIL.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

namespace awefarm::python {

namespace py = pybind11;

/// JSON → Python: objects → dict, arrays → list, numbers → int/float, null → None.
py::object json_to_py(const nlohmann::json& j);

/// Python → JSON (dict, list/tuple, str, bool, int, float, None, numpy scalars and arrays).
/// @throws InputError(path, repr, rule) for anything else.
nlohmann::json py_to_json(py::handle obj, const std::string& path = "");

/// A (nested) dict in the layout of a scenario file → TOML text, so that it goes through the
/// same reader and validation as the file. Values: bool, int, float, str, lists of them, dicts
/// (tables); numpy scalars and arrays count as their Python values.
/// @throws InputError naming the dotted key of a value TOML cannot hold.
std::string dict_to_toml(py::handle dict);

}  // namespace awefarm::python
