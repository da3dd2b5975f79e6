#include "awefarm/physics/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace awefarm::physics {
namespace {

WindParams power_wind(double eps_z) {
  WindParams w;
  w.model = WindModel::power;
  w.u_ref = 1.0;
  w.z_ref = 100.0;
  w.exp_ref = 0.15;
  w.eps_z = eps_z;
  return w;
}

TEST(Wind, PowerLawRatios) {  // docs/model-formulation.md §2.2 check values (HEAD smoothing)
  const WindParams w = power_wind(WindParams::kEpsZHead);
  EXPECT_NEAR(wind_speed(w, 50.0), 0.901250, 5e-7);
  EXPECT_NEAR(wind_speed(w, 100.0), 1.0, 1e-12);
  EXPECT_NEAR(wind_speed(w, 200.0), 1.109569, 5e-7);
  EXPECT_NEAR(wind_speed(w, 400.0), 1.231144, 5e-7);
  EXPECT_NEAR(wind_speed(w, 600.0), 1.308346, 5e-7);
  EXPECT_NEAR(wind_speed(w, 400.0), std::pow(4.0, 0.15), 1e-12);
}

TEST(Wind, SmoothedAltitude) {  // docs/model-formulation.md §11.1: z̃ = sqrt(z² + ε_z)
  const WindParams p22 = power_wind(WindParams::kEpsZP22);
  EXPECT_DOUBLE_EQ(smoothed_altitude(p22, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(smoothed_altitude(p22, -3.0), std::sqrt(10.0));
  EXPECT_NEAR(wind_speed(p22, 0.0), std::pow(0.01, 0.15), 1e-14);
  // P22 ε_z = 1 is negligible at the paper's altitudes: relative change 0.15·ε/(2z²)
  EXPECT_NEAR(wind_speed(p22, 600.0) / wind_speed(power_wind(1e-8), 600.0) - 1.0,
              0.15 * 0.5 / (600.0 * 600.0), 1e-10);
  EXPECT_EQ(WindParams{}.eps_z, 1.0);  // default: P22 (docs/physics.md)
}

TEST(Wind, LogLawByHand) {
  WindParams w;
  w.model = WindModel::log;
  w.u_ref = 5.0;
  w.z_ref = 10.0;
  w.z0 = 0.1;
  w.eps_z = 1e-8;
  // 5 · log10(200/0.1)/log10(10/0.1) = 5 · 3.3010299957/2
  EXPECT_NEAR(wind_speed(w, 200.0), 8.2525749892, 1e-9);
  EXPECT_NEAR(wind_speed(w, 10.0), 5.0, 1e-9);
  // at 1 m the smoothing z̃ = sqrt(1 + 1e-8) is visible: 2.5 log10(10 z̃) = 2.5 + 5.4e-9
  EXPECT_NEAR(wind_speed(w, 1.0), 2.5 * std::log10(10.0 * std::sqrt(1.0 + 1e-8)), 1e-14);
  EXPECT_GT(wind_speed(w, 1.0) - 2.5, 5e-9);
}

TEST(Wind, UniformAndVector) {
  WindParams w;
  w.model = WindModel::uniform;
  w.u_ref = 7.0;
  EXPECT_DOUBLE_EQ(wind_speed(w, 321.0), 7.0);
  const Eigen::Vector3d u = wind_velocity(w, 50.0);
  EXPECT_EQ(u, Eigen::Vector3d(7.0, 0.0, 0.0));
}

TEST(Wind, EnumStrings) {
  EXPECT_EQ(wind_model_from_string("log_wind"), WindModel::log);
  EXPECT_EQ(to_string(WindModel::uniform), "uniform");
  try {
    wind_model_from_string("cubic");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "wind.model = \"cubic\": must be one of power, log, log_wind, uniform");
  }
}

TEST(Wind, ValidateNamesTheField) {
  WindParams w;
  w.z_ref = 0.0;
  EXPECT_THROW(w.validate(), InputError);
  try {
    w.validate();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "wind.z_ref = 0: must be > 0");
  }
  EXPECT_NO_THROW(WindParams{}.validate());
}

}  // namespace
}  // namespace awefarm::physics
