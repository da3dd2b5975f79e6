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
  const char* system;    ///< "S-AWES" / "M-AWES"
  double span;           ///< b [m]
  double induction;      ///< a [-]
  double radius;         ///< R [m]
  double power_density;  ///< PD [MW/km²]
  double power_kw;       ///< P̄ [kW]
};

/// Table I of the paper (its Sec. V-A): A–D PD-optimal, E the recommended point at fixed R.
const std::vector<PaperRow>& paper_table();
/// @throws InputError for a label other than A–E.
const PaperRow& paper_row(char label);

/// The orbit problem of case `label` (A–E) with the paper's formulation: averaged induction,
/// flight cylinder with R and θe free, no-overlap (M-AWES), PD objective, envelope of Sec. IV-A,
/// 40 (M-AWES) or 100 (S-AWES) intervals of Radau degree 4. `intervals` > 0 overrides the grid.
OrbitProblem paper_case(char label, int intervals = 0);

/// The configuration shared by all cases: the settings the paper does not state, as chosen by
/// the reading study (docs/paper.md: the default reading; docs/notes/reading-study.md: the study).
struct PaperSettings {
  double u_ref = 7.0;  ///< reference wind speed at 100 m [m/s] (the paper's Sec. II speed)
  bool acceleration_limit = false;  ///< 12 g node-acceleration limit (not in the paper's list)
  /// Kite distance ≥ anticollision_factor · b between the two aircraft of an M-AWES (no rows for
  /// an S-AWES).
  bool anticollision = true;
  /// 3.3: the largest distance the paper's own case B orbit admits (R = 18.4 m, θe ≈ 40°: the
  /// kites are at most 2 (R sin θe − b/2) = 3.3 b apart when their line crosses the ellipse's
  /// minor axis); the paper-era awebox default of 5 b cannot have been used
  /// (docs/notes/reading-study.md, "Stage 3").
  double anticollision_factor = 3.3;
  /// The induction balance's force: the sum of the kite-tether tensions (the paper-era awebox
  /// code) instead of the main-tether tension of the paper's text.
  bool kite_tether_force = true;
  /// Tether stress safety factor SF (stress ≤ σ_max / SF on every segment): 3, the value the
  /// paper states (Sec. IV-A). The paper-era awebox default of 10 is the named alternative
  /// reading (`--set tether.safety_factor=10`; docs/paper.md, "The alternative reading: the
  /// tether safety factor 10").
  double tether_safety_factor = 3.0;
  /// Body angular-rate bound per axis [rad/s]; default: the paper profile's ±360 °/s (awebox's
  /// ±50 °/s cannot fly case B's R ≈ 18 m loops; docs/paper.md).
  std::optional<double> omega_max;
};
OrbitProblem paper_case(char label, const PaperSettings& settings, int intervals = 0);

}  // namespace awefarm::study
