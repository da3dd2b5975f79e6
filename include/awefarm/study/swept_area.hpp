#pragma once
/// @file swept_area.hpp
/// A-posteriori check of the averaged induction model's assumption (paper Sec. III-B): the
/// reel-out swept areas of the aircraft do not overlap — for M-AWES between the two aircraft,
/// for S-AWES within the one path. Pure geometry in the plane perpendicular to the wind.

#include <array>
#include <vector>

namespace awefarm::study {

using PlanePoint = std::array<double, 2>;  ///< (y, z) [m]

struct SweptAreaOverlap {
  double swept_area = 0;    ///< area covered at least once [m²]
  double overlap_area = 0;  ///< area covered twice or more [m²]
  double fraction() const { return swept_area > 0 ? overlap_area / swept_area : 0.0; }
};

/// Each path (one per aircraft, in time order) sweeps a band of width `span` (the wing). A cell
/// of a grid of spacing span/`resolution` is swept where its centre lies within span/2 of the
/// path; it is swept twice if two aircraft sweep it, or one aircraft in two separate passes (the
/// path samples within span/2 of the cell form more than one run along the path). Paths are
/// resampled to span/10 between their points.
SweptAreaOverlap swept_area_overlap(const std::vector<std::vector<PlanePoint>>& paths,
                                    double span, int resolution = 20);

}  // namespace awefarm::study
