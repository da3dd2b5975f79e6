#pragma once
/// @file circle_packing.hpp
/// Packing of N equal circles (the units' ground circles) into a circular park without overlap
/// (paper Sec. II: "The optimal circle packing density of N circles in a large circle of
/// diameter D depends on N").

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace awefarm::study {

/// Largest number of circles pack_circles accepts (the work is O(N) per energy evaluation).
inline constexpr int kMaxPackedCircles = 20000;
/// Smallest circle diameter relative to the park diameter pack_circles accepts.
inline constexpr double kMinCircleRatio = 1e-6;

struct CirclePackingOptions {
  int restarts = 400;          ///< multi-start budget before giving up
  int max_iterations = 4000;   ///< L-BFGS iterations per relaxation
  double margin = 1e-4;        ///< relative radius inflation used while relaxing [-]
  std::uint64_t seed = 12345;  ///< seed of the random starts (results are reproducible)
};

struct CirclePacking {
  std::vector<Eigen::Vector2d> centers;  ///< circle centres [m], park centre at the origin
  double park_diameter = 0;              ///< D [m]
  double circle_diameter = 0;            ///< d [m]
  double density = 0;                    ///< achieved N d² / D² [-]
  double min_gap = 0;                    ///< min over pairs of (distance − d) [m], ≥ 0
  double min_boundary_gap = 0;           ///< min over circles of (D/2 − |c| − d/2) [m], ≥ 0
  int restarts_used = 0;                 ///< starts tried until success
};

/// Places `count` circles of diameter `circle_diameter` in a circle of diameter `park_diameter`
/// without overlap, by relaxing a penalty energy (overlap depth squared) with L-BFGS from
/// lattice and random starts while the radius is inflated gradually.
/// The work is bounded by the inputs: count <= kMaxPackedCircles, d/D >= kMinCircleRatio, and
/// the lattice start holds O(count) points whatever d/D is.
/// @throws InputError if the arguments are invalid or no overlap-free packing was found within
///         the budget (the message states the density asked for).
CirclePacking pack_circles(int count, double circle_diameter, double park_diameter,
                           const CirclePackingOptions& options = {});

}  // namespace awefarm::study
