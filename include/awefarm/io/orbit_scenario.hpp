#pragma once
/// @file orbit_scenario.hpp
/// Scenario files of `awefarm solve`: a TOML description of one periodic-orbit optimisation,
/// read into a study::OrbitProblem. Every key is optional (library defaults); unknown keys,
/// wrong types and invalid values throw InputError "field = value: rule" before anything is
/// solved. Keys, units and defaults: docs/solve.md.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::io {

/// Parses scenario text into a validated problem.
/// @param toml_text scenario contents
/// @param source    name used in messages (file name)
/// @param base_dir  folder against which a relative `aircraft.data` path is resolved
/// @param overrides `--set KEY=VALUE` applied to the parsed table before it is read
/// @throws InputError for syntax errors, unknown keys, wrong types or invalid values.
study::OrbitProblem parse_orbit_scenario(const std::string& toml_text,
                                         const std::string& source = "scenario",
                                         const std::filesystem::path& base_dir = {},
                                         const std::vector<ScenarioOverride>& overrides = {});

/// Reads and parses a scenario file (relative data paths resolve against its folder). Unlike
/// parse_orbit_scenario (where "" gives the library defaults), a file must have a [system]
/// table; it must be a regular file of at most 16 MiB (io/atomic_file.hpp).
/// @throws InputError if it cannot be read or is invalid.
study::OrbitProblem load_orbit_scenario(const std::filesystem::path& path,
                                        const std::vector<ScenarioOverride>& overrides = {});

/// The problem in the scenario's own key layout (angles in degrees, as in the file), for
/// echoing it in solution.json.
nlohmann::json problem_to_json(const study::OrbitProblem& problem);

}  // namespace awefarm::io
