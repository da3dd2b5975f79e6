#include "awefarm/physics/atmosphere.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace awefarm::physics {
namespace {

TEST(IsaAtmosphere,
     DensityCheckValues) {  // docs/model-formulation.md §2.1, ap2_aircraft.json check_values
  const AtmosphereParams atm;
  EXPECT_NEAR(isa_density(atm, 0.0), 1.225, 1e-15);
  EXPECT_NEAR(isa_density(atm, 100.0), 1.2132778528177162, 1e-12);
  EXPECT_NEAR(isa_density(atm, 500.0), 1.1672450703470074, 1e-12);
  EXPECT_NEAR(isa_density(atm, 1000.0), 1.11159700713014, 1e-12);
}

TEST(IsaAtmosphere, ExponentTemperatureAndPressure) {
  const AtmosphereParams atm;
  EXPECT_NEAR(atm.density_exponent(), 4.257672866093611, 1e-12);
  EXPECT_DOUBLE_EQ(isa_temperature(atm, 1000.0), 288.15 - 6.5);
  // p = ρ R T: at sea level 1.225 · 287.053 · 288.15 = 101325.24 Pa (≈ p_ref)
  EXPECT_NEAR(isa_pressure(atm, 0.0), 1.225 * 287.053 * 288.15, 1e-8);
  EXPECT_NEAR(isa_pressure(atm, 0.0), atm.p_ref, 1.0);
  EXPECT_NEAR(isa_pressure(atm, 500.0), 1.1672450703470074 * 287.053 * (288.15 - 3.25), 1e-7);
  EXPECT_NEAR(isa_viscosity(atm, 0.0), 1.789e-5, 1e-18);
}

TEST(IsaAtmosphere, ValidateNamesTheField) {
  AtmosphereParams atm;
  atm.rho_ref = -1.0;
  try {
    atm.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "atmosphere.rho_ref = -1: must be > 0");
  }
  EXPECT_NO_THROW(AtmosphereParams{}.validate());
}

}  // namespace
}  // namespace awefarm::physics
