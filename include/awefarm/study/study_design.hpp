#pragma once
/// @file study_design.hpp
/// What a design study (`awefarm study`, docs/study.md) is made of, independently of how it is
/// run: factors (a scenario key and its levels), the design that turns them into points, and
/// the distance of a set of paper-case results to the paper's Table I.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace awefarm::study {

/// One factor: a dotted scenario key and its levels, each as the TOML text of its value
/// (passed to `--set KEY=VALUE`).
struct Factor {
  std::string key;
  std::vector<std::string> levels;
};

enum class DesignKind { kFull, kOneAtATime, kPoints };
/// "full" | "one_at_a_time" | "points". @throws InputError(field, text, rule).
DesignKind design_kind_from_string(const std::string& text, const std::string& field);
const char* to_string(DesignKind kind);

/// One point of a design: the factor settings it makes (key → TOML text), in factor order.
/// The base point of a one-at-a-time design sets nothing.
struct DesignPoint {
  std::vector<std::pair<std::string, std::string>> settings;
};

/// The points of a design:
///  * full: every combination of the levels (the last factor varies fastest);
///  * one_at_a_time: the base (no setting), then each factor at each of its levels with the
///    others at the base's values (Σ levels + 1 points);
///  * points: `given` as is.
/// Points that make the same settings are kept once (the first).
std::vector<DesignPoint> expand_design(DesignKind kind, const std::vector<Factor>& factors,
                                       const std::vector<DesignPoint>& given = {});
/// The number of points expand_design() gives before de-duplication (to refuse a design that
/// is too large without building it).
double design_size(DesignKind kind, const std::vector<Factor>& factors, std::size_t given = 0);

/// One case's result for the Table I distance.
struct CaseResult {
  char label = 'B';
  bool converged = false;
  double induction = 0, radius = 0, power_density = 0, power_kw = 0, elevation_deg = 0;
};
/// The case's term of the distance to Table I (paper Sec. V-A; docs/study.md):
/// log²(PD/PD_paper) + log²(P̄/P̄_paper) + log²(R/R_paper) (not for E, whose R is fixed)
/// + ((a − a_paper)/0.05)² + ((θe − 40°)/5°)² (A–D). Infinite for a case that did not converge.
double table_distance_term(const CaseResult& result);
/// Σ over the cases of table_distance_term (infinite if any did not converge).
double table_distance(const std::vector<CaseResult>& results);

}  // namespace awefarm::study
