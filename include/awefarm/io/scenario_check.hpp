#pragma once
/// @file scenario_check.hpp
/// Validation-only entry point: parse a scenario text and check every field as the commands do,
/// without building a model, a transcription or an NLP (cheap enough to run on every input of a
/// fuzzer, and usable to check a file before a long run).

#include <string>
#include <string_view>

namespace awefarm::io {

enum class ScenarioKind { kOrbit, kFarm, kSimulate };

/// Parses `toml_text` as a scenario of `kind` and validates it (orbit: parse_orbit_scenario with
/// OrbitProblem::validate; farm: parse_farm_scenario; simulate: parse_simulate_scenario). Data
/// files named in the text (aircraft.data) are read only if `allow_files`.
/// @throws InputError for invalid input (the only exception it may throw for any text).
void check_scenario(std::string_view toml_text, ScenarioKind kind, bool allow_files = false);

}  // namespace awefarm::io
