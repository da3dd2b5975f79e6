#include "awefarm/study/farm_study.hpp"

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"

namespace awefarm::study {

void FarmStudyInput::validate() const {
  require(std::isfinite(air_density) && air_density > 0 && air_density <= 10, "site.air_density",
          air_density, "must be in (0, 10] [kg/m^3]");
  wind.validate();
  require(std::isfinite(conventional_spacing) && conventional_spacing >= 1 &&
              conventional_spacing <= 1000,
          "conventional.spacing_rotor_diameters", conventional_spacing, "must be in [1, 1000]");
  (void)layout.resolved();
}

FarmStudyResult run_farm_study(const FarmStudyInput& input) {
  input.validate();
  FarmStudyResult r;
  r.input = input;
  r.cubic_mean_speed = input.wind.cubic_mean_speed();
  const double rho_c = input.layout.packing_density;
  r.bound_optimal =
      vertical_farm_bound(input.air_density, r.cubic_mean_speed, std::numbers::pi / 4, rho_c);
  r.bound_layout =
      vertical_farm_bound(input.air_density, r.cubic_mean_speed, input.layout.elevation, rho_c);
  r.conventional = conventional_farm_bound(input.air_density, r.cubic_mean_speed,
                                           input.conventional_spacing, rho_c);
  r.ratio_to_conventional = r.bound_optimal.pd_max / r.conventional.pd_max;
  r.layout = design_farm_layout(input.layout);
  const double d = r.layout.params.park_diameter;
  r.park_area = std::numbers::pi * d * d / 4;
  r.park_power_bound = r.bound_layout.pd_max * r.park_area;
  return r;
}

}  // namespace awefarm::study
