#pragma once
/// @file pareto.hpp
/// The Pareto sweep of paper Sec. V-B: from the PD-optimal solution (radius R*), orbits at
/// fixed, increasing R trade power density for power per wing area P̄_S = P̄/(|K| S) until the
/// flight cylinder is inactive (the P̄_S-optimal orbit). This header holds what the sweep is
/// made of independently of how it is run: the radii, one point's record, the trend check.

#include <string>
#include <vector>

#include "awefarm/study/envelope.hpp"

namespace awefarm::study {

/// `--radii` of `awefarm pareto`: "FROM:TO:STEP" (a list), "N" (a count) or "auto".
struct RadiiSpec {
  enum class Kind { kList, kCount, kAuto, kValues } kind = Kind::kAuto;
  double from = 0, to = 0, step = 0;  ///< kList [m]
  int count = 0;                      ///< kCount
  std::vector<double> values;         ///< kValues: R1,R2,... [m], increasing
};
/// "auto", a count N, FROM:TO:STEP or a comma list R1,R2,... [m] (increasing, > 0).
/// @throws InputError("--radii", text, rule) for anything else (non-positive step, TO < FROM…).
RadiiSpec parse_radii(const std::string& text);

/// The radii to solve after the PD optimum at `r_star`, ascending:
///  * list: FROM, FROM + STEP, … ≤ TO, keeping those > R* (a smaller R is not on the front);
///  * values: R1, R2, … keeping those > R*;
///  * count N: R* · 3^(i/N), i = 1..N (the paper's fronts span R* … ≈ 2.75 R*);
///  * auto: R* · 1.15^i, i = 1..30; the sweep stops once the cylinder is inactive.
std::vector<double> sweep_radii(const RadiiSpec& spec, double r_star);

/// One point of the front (SI units except where named).
struct ParetoPoint {
  double radius = 0;  ///< R [m]
  bool seed = false;  ///< the PD-optimal solution (R free)
  bool converged = false;
  std::string status;              ///< "converged" or the failure (IPOPT status and stage)
  double power_density = 0;        ///< PD [W/m² = MW/km²]
  double power_per_wing_area = 0;  ///< P̄_S [W/m²]
  double average_power = 0;        ///< P̄ [W]
  double elevation_deg = 0;        ///< θe [deg]
  double induction = 0;            ///< a
  double max_ellipse_ratio = 0;    ///< < 1: the cylinder is inactive
  double solve_time = 0;           ///< [s]
  int iterations = 0;
  /// The run's envelope warnings (solution.json "warnings", docs/envelope.md).
  std::vector<EnvelopeWarning> warnings;
  bool cylinder_inactive(double tol = 1e-3) const { return max_ellipse_ratio < 1.0 - tol; }
};

/// The trends the physics demands beyond R*: along converged points sorted by R, PD does not
/// increase and P̄ does not decrease (each within `rel_tol` of the previous value). Returns ""
/// if they hold, else a description of the first violation.
std::string check_front_trends(std::vector<ParetoPoint> points, double rel_tol = 1e-3);

}  // namespace awefarm::study
