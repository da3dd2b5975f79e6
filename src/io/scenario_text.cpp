#include "awefarm/io/scenario_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "toml_overrides.hpp"

namespace awefarm::io {

std::string scenario_toml(const study::OrbitProblem& p) {
  using nlohmann::json;
  const json doc = problem_to_json(p);
  if (p.system.aircraft.name != study::OrbitProblem{}.system.aircraft.name)
    throw InternalError("scenario_toml: only problems with the built-in aircraft (got '" +
                        p.system.aircraft.name + "')");
  if (!p.ipopt.empty() || p.start)
    throw InternalError("scenario_toml: IPOPT options and start points have no scenario keys");
  std::string out;
  for (const char* table :
       {"system", "aircraft", "wind", "tether", "model", "bounds", "ocp", "guess", "solver"}) {
    out += fmt::format("[{}]\n", table);
    for (const auto& [key, v] : doc.at(table).items()) {
      if (std::string(table) == "aircraft" && (key == "name" || key == "reference_span_m"))
        continue;
      if (v.is_null()) continue;
      std::string text;
      if (v.is_boolean()) {
        text = v.get<bool>() ? "true" : "false";
      } else if (v.is_number_integer() || v.is_number_unsigned()) {
        text = v.dump();
      } else if (v.is_number_float()) {
        const double x = v.get<double>();
        if (!std::isfinite(x))
          throw InputError(std::string(table) + "." + key, fmt::format("{}", x),
                           "must be a finite number");
        text = fmt::format("{}", x);
        if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
      } else if (v.is_string()) {
        text = v.dump();
      } else if (v.is_array() && std::all_of(v.begin(), v.end(), [](const json& e) {
                   return e.is_number_integer() || e.is_number_unsigned();
                 })) {
        text = v.dump();  // a list of whole numbers (solver.intermediate_intervals): TOML too
      } else {
        throw InternalError("scenario_toml: unexpected value of " + std::string(table) + "." + key);
      }
      out += fmt::format("{} = {}\n", key, text);
    }
    out += "\n";
  }
  return out;
}

std::string resolved_scenario_text(const study::OrbitProblem& problem, const std::string& source,
                                   const std::vector<ScenarioOverride>& overrides) {
  std::string head = fmt::format("# awefarm check: the resolved problem of {}\n", source);
  for (const auto& o : overrides) head += fmt::format("#   --set {}\n", detail::shown(o.text()));
  head +=
      "# (every key explicit; the scenario's own values, defaults and overrides applied; "
      "validated, not solved)\n\n";
  // A problem with an aircraft file: its keys in JSON layout (scenario_toml needs the built-in
  // aircraft); otherwise the TOML that solves the same problem.
  if (problem.system.aircraft.name != study::OrbitProblem{}.system.aircraft.name || problem.start ||
      !problem.ipopt.empty())
    return head + problem_to_json(problem).dump(2) + "\n";
  return head + scenario_toml(problem);
}

}  // namespace awefarm::io
