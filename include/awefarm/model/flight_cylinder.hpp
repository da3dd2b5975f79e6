#pragma once
/// @file flight_cylinder.hpp
/// The paper's flight-cylinder formulas, one implementation each, for the model's constraint
/// rows (T = ad::Var) and for everything that re-evaluates them after a solve (T = double):
/// reports, figures, tables (paper Sec. IV-B, docs/model-formulation.md §9; docs/equations.md).

#include <cmath>
#include <numbers>

#include "awefarm/model/options.hpp"

namespace awefarm::model {

/// ρ_circle, the circle-packing density the paper assumes for a farm (paper eq. (1)) [-].
inline constexpr double kPaperPackingDensity = 0.7;

/// Coordinates across the cylinder axis (paper eqs. (11)–(12)): ŷ = q_y, ẑ = q_z cos θe − q_x sin
/// θe.
template <class T>
struct CylinderPoint {
  T y, z;
};

template <class T, class Q>
CylinderPoint<T> cylinder_point(const Q& q_x, const Q& q_y, const Q& q_z, const T& elevation) {
  using std::cos;
  using std::sin;
  return {T(q_y), q_z * cos(elevation) - q_x * sin(elevation)};
}

/// Semi-axes R̂_y, R̂_z of the constraining ellipse for ground radius R, elevation θe and wing span
/// b: the paper's R − b/2, R sin θe − b/2 (eqs. (13)–(14)) or awebox's (R − b), (R − b) sin θe
/// (docs/model-formulation.md §9.1).
template <class T>
struct EllipseAxes {
  T y, z;
};

template <class T>
EllipseAxes<T> ellipse_axes(const T& radius, const T& elevation, double span,
                            EllipseMargin margin) {
  using std::sin;
  if (margin == EllipseMargin::paper)
    return {radius - 0.5 * span, radius * sin(elevation) - 0.5 * span};
  return {radius - span, (radius - span) * sin(elevation)};
}

/// Flight-cylinder row ẑ²/R̂_z² + ŷ²/R̂_y² − 1 (≤ 0 inside; paper eq. (15)).
template <class T>
T ellipse_row(const CylinderPoint<T>& p, const EllipseAxes<T>& a) {
  return p.z * p.z / (a.z * a.z) + p.y * p.y / (a.y * a.y) - 1.0;
}

/// No-overlap value h_no,k = ẑ cos φ0 − ŷ sin φ0 of one kite (paper eq. (16)).
template <class T>
T no_overlap_value(const CylinderPoint<T>& p, const T& phi0) {
  using std::cos;
  using std::sin;
  return p.z * cos(phi0) - p.y * sin(phi0);
}

/// The two half-plane rows whose intersection is sector i of n ≥ 3 around the ellipse centre,
/// the angles [φ0 + 2πi/n, φ0 + 2π(i+1)/n] measured from +ŷ towards +ẑ
/// (docs/model-formulation.md §9.2): `lower` = h(p, φ_i) ≥ 0 (p at or beyond the sector's first
/// edge) and `upper` = −h(p, φ_{i+1}) ≥ 0 (p at or before its second edge), h = no_overlap_value.
/// For n = 2 the two rows would coincide (the paper's one half plane).
template <class T>
struct SectorRows {
  T lower, upper;
};

template <class T>
SectorRows<T> sector_rows(const CylinderPoint<T>& p, const T& phi0, int i, int n) {
  const double width = 2 * std::numbers::pi / n;
  return {no_overlap_value(p, phi0 + width * i), -no_overlap_value(p, phi0 + width * (i + 1))};
}

/// Smoothing of the reel-in row outside_sector_row, in the units of the rows [-].
inline constexpr double kSectorSmoothing = 1e-3;

/// The reel-in row of sector rows s (docs/model-formulation.md §9.2): the smoothed
/// min(lower, upper) = ½ (lower + upper − sqrt((lower − upper)² + ε²)), ≤ 0 outside the sector.
/// g ≤ 0 ⇔ lower + upper ≤ 0 or 4 lower·upper ≤ ε²: the complement of the sector and a band of
/// width ≤ ε²/(4 × the other row) along its two edges.
template <class T>
T outside_sector_row(const SectorRows<T>& s, double eps = kSectorSmoothing) {
  using std::sqrt;
  const T d = s.lower - s.upper;
  return 0.5 * (s.lower + s.upper - sqrt(d * d + eps * eps));
}

/// Power per ground area of one unit on a ground circle of radius R, counted with the packing
/// density ρ_circle of the farm: PD = ρ_circle P̄/(π R²) (the objective of the paper's OCP,
/// Sec. IV-C, and Table I) [W/m² = MW/km²].
template <class T>
T power_density(const T& average_power, const T& radius, double packing_density) {
  return packing_density * average_power / (std::numbers::pi * radius * radius);
}

}  // namespace awefarm::model
