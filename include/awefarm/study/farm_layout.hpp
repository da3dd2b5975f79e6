#pragma once
/// @file farm_layout.hpp
/// Geometry of a vertical AWE farm (paper Sec. II, Fig. 1): N ground units in a circular park,
/// each tether at the same elevation θe, tether lengths chosen per wind direction so that all
/// aircraft fly in one inclined elliptical area perpendicular to the tethers.

#include <Eigen/Core>
#include <vector>

#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/study/circle_packing.hpp"

namespace awefarm::study {

/// Largest park diameter accepted [m] (100 km: beyond any AWE farm).
inline constexpr double kMaxParkDiameter = 1e5;
/// Largest tether length l_min accepted [m].
inline constexpr double kMaxTetherLength = 1e5;

struct FarmLayoutParams {
  double park_diameter = 1000.0;  ///< D [m]
  int unit_count = 30;            ///< N [-]; 0: from the sizing rule N = ρ_circle D²/d²
  double unit_diameter = 160.0;   ///< d [m]; 0: from the sizing rule d = D √(ρ_circle/N)
  double packing_density = model::kPaperPackingDensity;  ///< ρ_circle of the sizing rule [-]
  double elevation = 0.6981317007977318;                 ///< θe [rad] (40°)
  double l_min = 420.0;         ///< tether length to the lowest point of the sky ellipse [m]
  double wind_direction = 0.0;  ///< direction the wind blows towards, from +x, CCW [rad]
  CirclePackingOptions packing;

  /// Fills in N or d from the sizing rule (paper eq. (1)) when one of them is 0.
  /// @throws InputError naming the field, the value and the rule.
  FarmLayoutParams resolved() const;
};

struct FarmUnit {
  Eigen::Vector2d ground;    ///< ground station position [m] (park centre at the origin)
  double tether_length = 0;  ///< l_i [m]
  Eigen::Vector3d aircraft;  ///< centre of the unit's flight ellipse [m] (x, y, z up)
};

struct FarmLayout {
  FarmLayoutParams params;  ///< resolved parameters
  CirclePacking packing;    ///< the ground circles
  std::vector<FarmUnit> units;
  Eigen::Vector3d tether_dir;    ///< common unit tether direction t = (cos θe w, sin θe)
  double sizing_rule_count = 0;  ///< ρ_circle D²/d² (paper eq. (1)), for comparison with N
  double tether_min = 0, tether_max = 0;  ///< over the units [m]
  double height_min = 0, height_max = 0;  ///< flight-ellipse centre altitudes over the units [m]
  // The sky ellipse (the park circle mapped along t onto the common plane):
  double ellipse_major = 0;       ///< D [m] (crosswind)
  double ellipse_minor = 0;       ///< D sin θe [m]
  double ellipse_height = 0;      ///< vertical extent D cos θe sin θe [m]
  double ellipse_lowest = 0;      ///< altitude of its lowest point l_min sin θe [m]
  double ellipse_highest = 0;     ///< lowest + height [m]
  double footprint_diameter = 0;  ///< D + 2 l_min cos θe [m]
};

/// Packs the units and computes each unit's tether: l_i = l_min + cos θe (D/2 − w·g_i), so that
/// every aircraft p_i = g_i + l_i t lies in the plane t·p = l_min + cos θe D/2 (paper Sec. II).
FarmLayout design_farm_layout(const FarmLayoutParams& params);

}  // namespace awefarm::study
