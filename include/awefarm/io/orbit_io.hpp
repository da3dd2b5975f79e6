#pragma once
/// @file orbit_io.hpp
/// Results of `awefarm solve`: solution.json (schema "awefarm.solution/1"), trajectory.csv,
/// the console summary and the figures orbit.* and timeseries.* (docs/solve.md).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "awefarm/study/envelope.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/verification.hpp"

namespace awefarm::io {

/// The solution document: problem inputs (scenario key layout), summary with units, one report
/// per homotopy stage, build/solve times, the independent constraint checks and the full grid
/// (time, phase, every x/z/u component and output by name with its unit, θ by name). For a
/// failed solve `succeeded` is false and `note` says that the values are the last iterate of
/// the failed stage, not an optimum. `verification` (study/verification.hpp) goes into
/// checks.verification, with checks.verified (true, false, or null if it did not run) beside it.
/// A multi-start solve adds `starts`: every start, the best marked (docs/solve.md).
nlohmann::json to_json(const study::OrbitSolution& solution, const study::OrbitProblem& problem,
                       const study::OrbitVerification* verification = nullptr);
/// solution.json's "envelope" and "warnings" (study/envelope.hpp, docs/envelope.md): one object
/// per envelope entry (null for a missing extreme or limit) and one {quantity, where, message}
/// per warning. Part of to_json.
std::pair<nlohmann::json, nlohmann::json> envelope_to_json(const study::OrbitSolution& solution,
                                                           const study::OrbitProblem& problem);
/// The "warnings" of a solution.json (each an object with a string "message"); an empty array
/// for a document without them (written before the envelope existed) or a failure report.
nlohmann::json solution_warnings(const nlohmann::json& solution);
/// The {quantity, where, message} objects of a "warnings" array (others skipped) and back:
/// how pareto, powercurve and study points carry their run's warnings.
std::vector<study::EnvelopeWarning> warnings_from_json(const nlohmann::json& warnings);
nlohmann::json warnings_to_json(const std::vector<study::EnvelopeWarning>& warnings);
/// One stderr line `warning: <prefix><message>` per warning (docs/envelope.md). Warnings are
/// results, not progress: --quiet does not silence them.
void print_warnings(const nlohmann::json& warnings, const std::string& prefix = "");
/// checks.verification of solution.json: every number of the IDAS re-simulation, the tolerances
/// and the verdict.
nlohmann::json verification_to_json(const study::OrbitVerification& v);
/// The failure of a solution.json in one phrase, "<IPOPT status> in stage '<stage>'", or
/// `otherwise` when it holds no failure object (the wording of every batch summary).
std::string solution_failure_text(const nlohmann::json& solution, const std::string& otherwise);

/// The final NLP point of a solution (schema "awefarm.nlp_point/1"): variables in SI units, their
/// scales and the multipliers, to start another solve from (`awefarm solve --start`, Pareto).
nlohmann::json nlp_point_to_json(const study::NlpPoint& point, const study::OrbitProblem& problem);
/// Reads a file written by nlp_point_to_json.
/// @throws InputError ("start") for an unreadable file, another schema or inconsistent sizes.
study::NlpPoint load_nlp_point(const std::filesystem::path& path);

/// One row per grid point; header "name [unit]": time, phase, x, z, u, outputs.
std::string trajectory_csv(const study::OrbitSolution& solution);

/// Console summary: status, average power, period, tether-length range, max tether force,
/// iterations and wall time per stage, build time; with `verification`, one line with its verdict
/// ("IDAS verification PASSED/FAILED ...").
std::string orbit_summary(const study::OrbitSolution& solution, const study::OrbitProblem& problem,
                          const study::OrbitVerification* verification = nullptr);

}  // namespace awefarm::io
