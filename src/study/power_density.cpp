#include "awefarm/study/power_density.hpp"

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"

namespace awefarm::study {

double geometric_efficiency(double elevation) {
  return std::cos(elevation) * std::sin(elevation);  // paper Sec. II
}

namespace {
void check_site(double air_density, double cubic_mean_speed, double packing_density) {
  require(std::isfinite(air_density) && air_density > 0, "site.air_density", air_density,
          "must be > 0 [kg/m^3]");
  require(std::isfinite(cubic_mean_speed) && cubic_mean_speed > 0, "site.wind.speed",
          cubic_mean_speed, "must be > 0 [m/s]");
  require(packing_density > 0 && packing_density <= 1, "farm.packing_density", packing_density,
          "must be in (0, 1]");
}
}  // namespace

PowerDensityBound vertical_farm_bound(double air_density, double cubic_mean_speed, double elevation,
                                      double packing_density) {
  check_site(air_density, cubic_mean_speed, packing_density);
  require(elevation > 0 && elevation < std::numbers::pi / 2, "farm.elevation_deg",
          elevation * 180 / std::numbers::pi, "must be in (0, 90)");
  PowerDensityBound b;
  b.betz = kBetzFactor;
  b.geometric = geometric_efficiency(elevation);
  b.packing = packing_density;
  b.total = b.betz * b.geometric * b.packing;  // η_tot = η cos θe sin θe ρ_circle
  b.wind_power_density = 0.5 * air_density * std::pow(cubic_mean_speed, 3);
  b.pd_max = b.total * b.wind_power_density;  // PD_max = ½ η_tot ρ v³
  return b;
}

ConventionalFarmBound conventional_farm_bound(double air_density, double cubic_mean_speed,
                                              double spacing, double packing_density) {
  check_site(air_density, cubic_mean_speed, packing_density);
  require(spacing >= 1, "conventional.spacing_rotor_diameters", spacing, "must be >= 1");
  ConventionalFarmBound c;
  c.spacing = spacing;
  // Rotor disc area per ground circle: (π D²/4)/(π (sD)²/4) = 1/s², times packing and Betz.
  c.total = kBetzFactor * packing_density / (spacing * spacing);
  c.pd_max = c.total * 0.5 * air_density * std::pow(cubic_mean_speed, 3);
  return c;
}

}  // namespace awefarm::study
