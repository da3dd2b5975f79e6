#pragma once
// A problem written back as scenario text (every key explicit): a paper case as a run folder's
// scenario file, and the resolved problem that `awefarm check` and --dry-run print.
#include <string>
#include <vector>

#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::io {

/// Scenario text that parse_orbit_scenario() reads back into the same problem (every key
/// written explicitly): how a problem built in code (the paper cases) becomes a scenario file
/// for a run folder and takes --set overrides. Needs the built-in aircraft (no aircraft.data).
std::string scenario_toml(const study::OrbitProblem& problem);

/// The resolved problem as scenario TOML with a comment header: `awefarm check` / --dry-run.
std::string resolved_scenario_text(const study::OrbitProblem& problem, const std::string& source,
                                   const std::vector<ScenarioOverride>& overrides);

}  // namespace awefarm::io
