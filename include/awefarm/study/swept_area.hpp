#pragma once
/// @file swept_area.hpp
/// A-posteriori check of the averaged induction model's assumption (paper Sec. III-B): the
/// reel-out swept areas of the aircraft do not overlap — for M-AWES between the two aircraft,
/// for S-AWES within the one path. Pure geometry in the plane perpendicular to the wind.

#include <array>
#include <limits>
#include <vector>

namespace awefarm::study {

using PlanePoint = std::array<double, 2>;  ///< (y, z) [m]

/// Largest grid the check allocates (three ints per cell: 48 MB) [cells].
inline constexpr double kSweptAreaMaxCells = 4e6;
/// Largest number of path samples at span/10 spacing (a path 20000 spans long) [-].
inline constexpr double kSweptAreaMaxSamples = 2e5;

struct SweptAreaOverlap {
  /// false if the paths are not finite or too long/large for the bounded grid (e.g. a failed
  /// solve far from any physical orbit); the areas are then NaN.
  bool computed = true;
  double swept_area = 0;    ///< area covered at least once [m²]
  double overlap_area = 0;  ///< area covered twice or more [m²]
  double fraction() const {
    if (!computed) return std::numeric_limits<double>::quiet_NaN();
    return swept_area > 0 ? overlap_area / swept_area : 0.0;
  }
};

/// Each path (one per aircraft, in time order) sweeps a band of width `span` (the wing). A cell
/// of a grid of spacing span/`resolution` is swept where its centre lies within span/2 of the
/// path; it is swept twice if two aircraft sweep it, or one aircraft in two separate passes (the
/// path samples within span/2 of the cell form more than one run along the path). Paths are
/// resampled to span/10 between their points. The work and memory are bounded
/// (kSweptAreaMaxCells, kSweptAreaMaxSamples): a grid too fine for the extent is coarsened to
/// at most span/2 per cell, beyond that the result is "not computed"; it never throws.
SweptAreaOverlap swept_area_overlap(const std::vector<std::vector<PlanePoint>>& paths, double span,
                                    int resolution = 20);

/// How much of the flight ellipse the wings sweep (docs/model-formulation.md §9.4): the shares
/// of the ellipse's area π R̂y R̂z swept at least once and at least twice by the bands of width
/// `span` around `paths` (in the ellipse frame ŷ, ẑ, centred on the cylinder axis), on the grid
/// of swept_area_overlap, counting the cells whose centre lies inside the ellipse.
struct EllipseUse {
  bool computed = false;  ///< false: invalid axes, or paths too long/large (shares NaN)
  double ellipse_area = std::numeric_limits<double>::quiet_NaN();   ///< π R̂y R̂z [m²]
  double swept_share = std::numeric_limits<double>::quiet_NaN();    ///< swept ≥ once [-]
  double overlap_share = std::numeric_limits<double>::quiet_NaN();  ///< swept ≥ twice [-]
};
EllipseUse ellipse_use(const std::vector<std::vector<PlanePoint>>& paths, double span, double ry,
                       double rz, int resolution = 20);

}  // namespace awefarm::study
