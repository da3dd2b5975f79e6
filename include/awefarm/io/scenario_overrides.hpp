#pragma once
/// @file scenario_overrides.hpp
/// `--set KEY=VALUE` (solve, case, table, study factors): a scenario key by its dotted TOML
/// name (`bounds.ddl_t_max`, `model.acceleration_limit`) set to a TOML value in the parsed
/// scenario table before it is read and validated, so an override obeys every rule of the file
/// (unknown key, wrong type, range). Values: true/false, numbers, "quoted" or bare strings,
/// TOML arrays ([1, 2]). docs/study.md "Overrides".

#include <string>
#include <vector>

#include "awefarm/study/orbit.hpp"

namespace awefarm::io {

struct ScenarioOverride {
  std::string key;    ///< dotted key, e.g. "bounds.ddl_t_max"
  std::string value;  ///< the value's text as given (parsed as TOML, else a bare string)
  std::string text() const { return key + "=" + value; }
};

/// "KEY=VALUE" → override. @throws InputError("--set", text, rule) for a malformed one.
ScenarioOverride parse_override(const std::string& text);
/// Every text parsed; a key given twice is refused (InputError naming it).
std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts);

/// Scenario text that parse_orbit_scenario() reads back into the same problem (every key
/// written explicitly): how a problem built in code (the paper cases) becomes a scenario file
/// for a run folder and takes --set overrides. Needs the built-in aircraft (no aircraft.data).
std::string scenario_toml(const study::OrbitProblem& problem);

/// The resolved problem as scenario TOML with a comment header: `awefarm check` / --dry-run.
std::string resolved_scenario_text(const study::OrbitProblem& problem, const std::string& source,
                                   const std::vector<ScenarioOverride>& overrides);

}  // namespace awefarm::io
