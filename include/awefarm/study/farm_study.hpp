#pragma once
/// @file farm_study.hpp
/// The farm-level analysis of paper Sec. II in one call: wind resource → power-density bound of
/// the vertical farm (at θe = 45° and at the layout's θe), the conventional-farm comparison and
/// the farm layout for one wind direction.

#include "awefarm/study/farm_layout.hpp"
#include "awefarm/study/power_density.hpp"
#include "awefarm/study/wind_resource.hpp"

namespace awefarm::study {

struct FarmStudyInput {
  double air_density = 1.2;         ///< ρ_air [kg/m³] (paper Sec. II)
  WindResource wind;                ///< default: cubic-mean 7 m/s (paper Sec. II)
  FarmLayoutParams layout;          ///< default: paper Fig. 1
  double conventional_spacing = 6;  ///< rotor diameters between turbines (paper Sec. II)
  void validate() const;
};

struct FarmStudyResult {
  FarmStudyInput input;
  double cubic_mean_speed = 0;      ///< [m/s]
  PowerDensityBound bound_optimal;  ///< at θe = 45°, where cos θe sin θe is maximal
  PowerDensityBound bound_layout;   ///< at the layout's θe
  ConventionalFarmBound conventional;
  double ratio_to_conventional = 0;  ///< bound_optimal.pd_max / conventional.pd_max
  FarmLayout layout;
  double park_area = 0;         ///< π D²/4 [m²]
  double park_power_bound = 0;  ///< bound_layout.pd_max · park_area [W]
};

FarmStudyResult run_farm_study(const FarmStudyInput& input);

}  // namespace awefarm::study
