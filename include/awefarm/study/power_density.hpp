#pragma once
/// @file power_density.hpp
/// Farm-level power-density bound of a vertical AWE farm (paper Sec. II) and the conventional
/// wind-farm comparison.

namespace awefarm::study {

/// Betz' limit of the power coefficient, 16/27 (paper Sec. II, "the Betz factor").
constexpr double kBetzFactor = 16.0 / 27.0;

/// Geometric area-reduction efficiency cos θe · sin θe of the inclined actuation ellipse
/// (paper Sec. II); maximal (0.5) at θe = 45°.
/// @param elevation θe [rad], in (0, π/2)
double geometric_efficiency(double elevation);

/// The loss factors of the vertical farm and the resulting bound PD_max = ½ η_tot ρ v³
/// (paper Sec. II, eqs. for η_tot and PD_max).
struct PowerDensityBound {
  double betz = 0;                ///< η = 16/27 [-]
  double geometric = 0;           ///< cos θe sin θe [-]
  double packing = 0;             ///< ρ_circle [-]
  double total = 0;               ///< η_tot = η cos θe sin θe ρ_circle [-]
  double wind_power_density = 0;  ///< ½ ρ_air v³ of the free stream [W/m²]
  double pd_max = 0;  ///< ½ η_tot ρ_air v³ [W/m²] (= MW/km²·1e0: 1 W/m² = 1 MW/km²)
};

/// @param air_density ρ_air [kg/m³] (> 0)
/// @param cubic_mean_speed v = <v³>^(1/3) [m/s] (> 0)
/// @param elevation θe [rad] in (0, π/2)
/// @param packing_density ρ_circle in (0, 1]
/// @throws InputError for values outside these ranges
PowerDensityBound vertical_farm_bound(double air_density, double cubic_mean_speed, double elevation,
                                      double packing_density);

/// Conventional wind farm in the same wind field (paper Sec. II): rotors at Betz' limit, each
/// occupying a ground circle of `spacing` rotor diameters, circles packed with ρ_circle, no
/// geometric loss and no wakes: η_tot = η ρ_circle / spacing².
struct ConventionalFarmBound {
  double spacing = 0;  ///< ground-circle diameter / rotor diameter [-]
  double total = 0;    ///< η_tot [-]
  double pd_max = 0;   ///< [W/m²]
};
ConventionalFarmBound conventional_farm_bound(double air_density, double cubic_mean_speed,
                                              double spacing, double packing_density);

}  // namespace awefarm::study
