#pragma once
/// @file study_run.hpp
/// `awefarm study STUDY.toml` (docs/study.md): a design study over scenario keys, each point
/// a run (or, for a paper-case base, one run per case) of the run engine (runs.hpp). Writes
/// study.json, study.csv (one row per run), study_points.csv (paper cases: one row per point
/// with every case's quantities and the distance to Table I) and figures/ (main effects, the
/// distance per point).

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/io/runs.hpp"
#include "awefarm/study/study_design.hpp"

namespace awefarm::io {

struct StudyRequest {
  std::filesystem::path study_file;
  std::filesystem::path out;  ///< default: awefarm-out/study/<study.name>
  int jobs = 0;
  bool resume = false;
  bool force = false;    ///< allow a design larger than kMaxStudyRuns
  bool dry_run = false;  ///< validate and list the runs; solve and write nothing
  bool quiet = false;
  /// Where the runs execute (default: local child processes; io::RunLauncher).
  std::shared_ptr<RunLauncher> launcher;
};

/// Largest number of runs a study may have without --force.
inline constexpr int kMaxStudyRuns = 200;

/// A parsed and validated study (every run's problem resolved once).
struct StudyPlan {
  std::string name;
  study::DesignKind design = study::DesignKind::kFull;
  std::filesystem::path scenario;      ///< base scenario file (absolute), or empty
  std::vector<char> cases;             ///< paper-case base, or empty
  std::vector<std::string> base_set;   ///< KEY=VALUE applied to every run
  std::vector<study::Factor> factors;  ///< (points design: the keys its points set)
  std::vector<study::DesignPoint> points;
  std::string text;  ///< the study file's text
};

/// Parses and validates a study file (every run resolved and validated).
/// @throws InputError naming the key ("factors.bounds.ddl_t_max = []: ...").
StudyPlan load_study(const std::filesystem::path& file, bool force);

/// Runs the study; returns 0 if every run converged, 3 otherwise, 128 + signal when
/// interrupted (--resume continues).
int run_study(const StudyRequest& request);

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

/// The main effects of a study.json: per factor its levels and, per quantity of Table I that a
/// run has, the mean over the converged runs at each level (one line per paper case, or one).
/// @throws nlohmann::json::exception for a document study did not write.
nlohmann::json study_main_effects(const nlohmann::json& study_json);

/// The study's summary as text (one line per point, best first for a paper-case study), for
/// the terminal.
std::string study_summary(const nlohmann::json& study_json);

}  // namespace awefarm::io
