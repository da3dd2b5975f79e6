#pragma once
/// @file scenario_overrides.hpp
/// `--set KEY=VALUE` (solve, case, table, study factors): a scenario key by its dotted TOML
/// name (`bounds.ddl_t_max`, `model.acceleration_limit`) set to a TOML value in the parsed
/// scenario table before it is read and validated, so an override obeys every rule of the file
/// (unknown key, wrong type, range). Values: true/false, numbers, "quoted" or bare strings,
/// TOML arrays ([1, 2]). docs/study.md "Overrides".

#include <string>
#include <vector>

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

}  // namespace awefarm::io
