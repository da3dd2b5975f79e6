#pragma once
/// @file paper_cases.hpp
/// The cases of the paper's Table I (De Schutter, Harzer, Diehl, Sec. V-A) as orbit problems,
/// and the published values to compare with. One configuration for all cases (docs/paper.md
/// settles the unstated values); cases differ only in what the paper says differs.

#include <optional>
#include <string>
#include <vector>

#include "awefarm/study/orbit.hpp"

namespace awefarm::study {

/// A row of the paper's Table I (published values, rounded as printed).
struct PaperRow {
  char label;
  const char* system;   ///< "S-AWES" / "M-AWES"
  double span;          ///< b [m]
  double induction;     ///< a [-]
  double radius;        ///< R [m]
  double power_density; ///< PD [MW/km²]
  double power_kw;      ///< P̄ [kW]
};

/// Table I of the paper (its Sec. V-A): A–D PD-optimal, E the recommended point at fixed R.
const std::vector<PaperRow>& paper_table();
/// @throws InputError for a label other than A–E.
const PaperRow& paper_row(char label);

/// The orbit problem of case `label` (A–E) with the paper's formulation: averaged induction,
/// flight cylinder with R and θe free, no-overlap (M-AWES), PD objective, envelope of Sec. IV-A,
/// 40 (M-AWES) or 100 (S-AWES) intervals of Radau degree 4. `intervals` > 0 overrides the grid.
OrbitProblem paper_case(char label, int intervals = 0);

/// The configuration shared by all cases (u_ref and the unstated bounds); docs/paper.md.
struct PaperSettings {
  double u_ref = 10.0;              ///< reference wind speed at 100 m [m/s]
  bool acceleration_limit = true;   ///< 12 g on every node (awebox default of the paper era)
  /// Body angular-rate bound per axis [rad/s]; default: the paper profile's ±360 °/s (awebox's
  /// ±50 °/s cannot fly case B's R ≈ 18 m loops; docs/paper.md).
  std::optional<double> omega_max;
};
OrbitProblem paper_case(char label, const PaperSettings& settings, int intervals = 0);

}  // namespace awefarm::study
