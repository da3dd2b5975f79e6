#pragma once
/// @file paper_case_scenario.hpp
/// A paper case (Table I, A–E) as a problem and as scenario text, with the settings of
/// `awefarm case`, `table`, `run` and a paper-case study applied (docs/paper.md).
/// study::paper_case (study/paper_cases.hpp) builds a case's problem in code; this is how the
/// CLI's knobs for the cases (--intervals, --max-iter, --wind-speed, --omega-max,
/// --no-acceleration-limit, then --set) reach it, and how a run folder of the table or of a
/// paper-case study gets the scenario.toml that its child `awefarm solve` reads back.
#include <optional>
#include <string>
#include <vector>

#include "awefarm/study/orbit.hpp"

namespace awefarm::io {

/// The settings shared by `case`, `table` and `run` (the paper cases' few CLI knobs, then the
/// generic --set overrides on top).
struct CaseSettings {
  std::optional<int> intervals, max_iter;
  std::optional<double> u_ref, omega_max_deg;  ///< --wind-speed [m/s], --omega-max [deg/s]
  bool no_acceleration_limit = false;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set)
};

/// A Table I label (A–E). @throws InputError(field, text, rule).
char parse_case_label(const std::string& text, const std::string& field);
/// "A,B,C" → labels in the given order. @throws InputError("--cases", ...) for an unknown label,
/// an empty list or entry (A,,B, "B,"), a space (" B") or a label listed twice.
std::vector<char> parse_case_labels(const std::string& text);

/// The scenario text of case `label` with the settings applied (every key explicit, --set not
/// yet applied). @throws InputError for an invalid setting.
std::string paper_case_scenario(char label, const CaseSettings& settings);
/// The problem of case `label` with the settings and overrides applied, checked once
/// (study::ValidatedProblem; an error on the grid or the iteration limit that `intervals` or
/// `max_iter` set names that setting).
study::ValidatedProblem paper_case_problem(char label, const CaseSettings& settings);

}  // namespace awefarm::io
