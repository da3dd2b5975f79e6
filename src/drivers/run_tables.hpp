#pragma once
// Private to the drivers layer: helpers shared by the table, pareto and study drivers.
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/runs/engine.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::drivers::detail {

/// The run-engine options every batch command takes from its request (jobs, resume, quiet,
/// launcher), with its progress label.
template <class Request>
runs::EngineOptions engine_options(const Request& o, std::string label) {
  runs::EngineOptions eo;
  eo.jobs = o.jobs;
  eo.resume = o.resume;
  eo.quiet = o.quiet;
  eo.launcher = o.launcher;
  eo.label = std::move(label);
  return eo;
}

/// Leaves of a JSON object as (dotted key, value), in document order (arrays kept whole).
inline void flatten(const nlohmann::json& j, const std::string& prefix,
                    std::vector<std::pair<std::string, nlohmann::json>>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out.emplace_back(prefix, j);
  }
}

/// One CSV field: numbers with round-trip precision, strings quoted when needed, null empty.
inline std::string csv_field(const nlohmann::json& v) {
  if (v.is_null() || v.is_discarded()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    return std::isfinite(x) ? fmt::format("{}", x) : "";
  }
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

/// Adds `key` to `keys` unless present (column order: first seen).
inline void add_key(std::vector<std::string>& keys, const std::string& key) {
  for (const auto& k : keys)
    if (k == key) return;
  keys.push_back(key);
}

}  // namespace awefarm::drivers::detail
