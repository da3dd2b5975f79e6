#pragma once
// A study file (STUDY.toml, docs/study.md) read and validated: its base, factors and design
// points, every run's problem resolved once.
#include <filesystem>
#include <string>
#include <vector>

#include "awefarm/study/study_design.hpp"

namespace awefarm::io {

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

}  // namespace awefarm::io
