#include "convert.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <sstream>

#include "awefarm/core/error.hpp"

namespace awefarm::python {

namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string show(py::handle v) {
  std::string s = py::repr(v).cast<std::string>();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

/// numpy scalars and arrays (anything with .tolist() that is not a plain Python value) → their
/// Python values; everything else unchanged.
py::object plain(py::handle v) {
  if (PyBool_Check(v.ptr()) || PyLong_Check(v.ptr()) || PyFloat_Check(v.ptr()) ||
      PyUnicode_Check(v.ptr()) || PyDict_Check(v.ptr()) || PyList_Check(v.ptr()) ||
      PyTuple_Check(v.ptr()) || v.is_none())
    return py::reinterpret_borrow<py::object>(v);
  if (py::hasattr(v, "tolist")) return v.attr("tolist")();
  return py::reinterpret_borrow<py::object>(v);
}

/// A str as UTF-8 (a lone surrogate cannot be encoded: an InputError, not pybind11's cast error).
std::string text(py::handle v, const std::string& path) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(v.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    throw InputError(path.empty() ? "text" : path, show(v),
                     "must be valid Unicode text (no lone surrogate)");
  }
  return std::string(data, static_cast<std::size_t>(size));
}

std::int64_t to_int64(py::handle v, const std::string& path) {
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
  if (overflow != 0) throw InputError(path, show(v), "must fit in a 64-bit integer");
  if (x == -1 && PyErr_Occurred()) throw py::error_already_set();
  return x;
}

toml::table to_table(py::handle dict, const std::string& path);

toml::array to_array(py::handle seq, const std::string& path) {
  toml::array a;
  std::size_t i = 0;
  for (py::handle e0 : seq) {
    const std::string p = path + "[" + std::to_string(i++) + "]";
    py::object e = plain(e0);
    if (PyBool_Check(e.ptr()))
      a.push_back(e.cast<bool>());
    else if (PyLong_Check(e.ptr()))
      a.push_back(to_int64(e, p));
    else if (PyFloat_Check(e.ptr()))
      a.push_back(e.cast<double>());
    else if (PyUnicode_Check(e.ptr()))
      a.push_back(text(e, p));
    else if (PyDict_Check(e.ptr()))
      a.push_back(to_table(e, p));
    else if (PyList_Check(e.ptr()) || PyTuple_Check(e.ptr()))
      a.push_back(to_array(e, p));
    else
      throw InputError(p, show(e), "must be a number, true/false, a string, a list or a dict");
  }
  return a;
}

toml::table to_table(py::handle dict, const std::string& path) {
  toml::table t;
  for (auto [k, v0] : py::reinterpret_borrow<py::dict>(dict)) {
    if (!PyUnicode_Check(k.ptr()))
      throw InputError(join(path, show(k)), show(v0), "keys must be strings");
    const std::string key = text(k, join(path, show(k)));
    const std::string p = join(path, key);
    py::object v = plain(v0);
    if (PyBool_Check(v.ptr()))
      t.insert_or_assign(key, v.cast<bool>());
    else if (PyLong_Check(v.ptr()))
      t.insert_or_assign(key, to_int64(v, p));
    else if (PyFloat_Check(v.ptr()))
      t.insert_or_assign(key, v.cast<double>());
    else if (PyUnicode_Check(v.ptr()))
      t.insert_or_assign(key, text(v, p));
    else if (PyDict_Check(v.ptr()))
      t.insert_or_assign(key, to_table(v, p));
    else if (PyList_Check(v.ptr()) || PyTuple_Check(v.ptr()))
      t.insert_or_assign(key, to_array(v, p));
    else if (v.is_none())
      throw InputError(p, "None", "must be a value (leave the key out for the default)");
    else
      throw InputError(p, show(v), "must be a number, true/false, a string, a list or a dict");
  }
  return t;
}

}  // namespace

py::object json_to_py(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
      return py::none();
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case T::number_float:
      return py::float_(j.get<double>());
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list l(j.size());
      for (std::size_t i = 0; i < j.size(); ++i) l[i] = json_to_py(j[i]);
      return l;
    }
    case T::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = json_to_py(v);
      return d;
    }
    default:
      return py::none();
  }
}

nlohmann::json py_to_json(py::handle obj0, const std::string& path) {
  py::object v = plain(obj0);
  if (v.is_none()) return nullptr;
  if (PyBool_Check(v.ptr())) return v.cast<bool>();
  if (PyLong_Check(v.ptr())) return to_int64(v, path);
  if (PyFloat_Check(v.ptr())) return v.cast<double>();
  if (PyUnicode_Check(v.ptr())) return text(v, path);
  if (PyDict_Check(v.ptr())) {
    nlohmann::json o = nlohmann::json::object();
    for (auto [k, e] : py::reinterpret_borrow<py::dict>(v)) {
      const std::string key = text(py::str(k), join(path, show(k)));
      o[key] = py_to_json(e, join(path, key));
    }
    return o;
  }
  if (PyList_Check(v.ptr()) || PyTuple_Check(v.ptr())) {
    nlohmann::json a = nlohmann::json::array();
    std::size_t i = 0;
    for (py::handle e : v) a.push_back(py_to_json(e, path + "[" + std::to_string(i++) + "]"));
    return a;
  }
  throw InputError(path, show(v), "must be a number, true/false, a string, None, a list or a dict");
}

std::string dict_to_toml(py::handle dict) {
  if (!PyDict_Check(dict.ptr()))
    throw InputError("scenario", show(dict), "must be a dict of tables (scenario file layout)");
  std::ostringstream os;
  os << to_table(dict, "");
  return os.str();
}

}  // namespace awefarm::python
