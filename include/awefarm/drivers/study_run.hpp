#pragma once
/// @file study_run.hpp
/// `awefarm study STUDY.toml` (docs/study.md): a design study over scenario keys, each point
/// a run (or, for a paper-case base, one run per case) of the run engine (runs/engine.hpp). Writes
/// study.json, study.csv (one row per run), study_points.csv (paper cases: one row per point
/// with every case's quantities and the distance to Table I) and figures/ (main effects, the
/// distance per point).

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/io/study_file.hpp"
#include "awefarm/runs/engine.hpp"

namespace awefarm::drivers {

struct StudyRequest {
  std::filesystem::path study_file;
  std::filesystem::path out;  ///< default: awefarm-out/study/<study.name>
  int jobs = 0;
  bool resume = false;
  bool force = false;    ///< allow a design larger than kMaxStudyRuns
  bool dry_run = false;  ///< validate and list the runs; solve and write nothing
  bool quiet = false;
  /// Where the runs execute (default: local child processes; runs::RunLauncher).
  std::shared_ptr<runs::RunLauncher> launcher;
};

/// Runs the study; returns 0 if every run converged, 3 otherwise, 128 + signal when
/// interrupted (--resume continues).
int run_study(const StudyRequest& request);

}  // namespace awefarm::drivers
