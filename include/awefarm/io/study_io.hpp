#pragma once
// A study's study.json read back: its points ranked, as rows and as the printed summary
// (docs/study.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace awefarm::io {

/// One point of a study.json, as the summary and the report show it.
struct StudySummaryRow {
  int point = 0;
  std::string settings;      ///< "key=value key=value" (empty: the base)
  bool paper_cases = false;  ///< a paper-case study (distance to Table I) or a scenario study
  double distance = 0;       ///< to Table I (NaN: not every case converged, or no paper cases)
  int converged = 0, runs = 0;
  // A scenario study's one run (NaN where the run has no value):
  std::string outcome;
  double pd = 0, p_kw = 0, r = 0, a = 0, theta_e_deg = 0;
};
/// The points of a study.json, best first for a paper-case study.
/// @throws nlohmann::json::exception for a document study did not write.
std::vector<StudySummaryRow> study_summary_rows(const nlohmann::json& study_json);

/// Mean of the quantity `column` over the runs of a study.json's `runs` (of case `series`; ""
/// for every run) whose setting `key` is `level` and that have a value: a main effect's point
/// (NaN if no run has one).
double study_level_mean(const nlohmann::json& runs, const std::string& series,
                        const std::string& key, const std::string& level, const char* column);

/// The main effects of a study.json: per factor its levels and, per quantity its runs record
/// ("quantities": PD, P̄, R, a, θe, T), the mean over the runs at each level (one line per paper
/// case, or one line), for the quantities that some run has.
/// @throws nlohmann::json::exception for a document study did not write.
nlohmann::json study_main_effects(const nlohmann::json& study_json);

/// The study's summary as text (one line per point, best first for a paper-case study), for
/// the terminal.
std::string study_summary(const nlohmann::json& study_json);

}  // namespace awefarm::io
