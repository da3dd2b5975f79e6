#include "awefarm/physics/tether.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace awefarm::physics {
namespace {

TEST(TetherDrag, MultiUnitVector) {  // docs/model-formulation.md §4.2 unit-test vector
  TetherParams tether;
  tether.cd = 1.2;
  tether.n_elements = 5;
  WindParams wind;
  wind.model = WindModel::power;
  wind.u_ref = 10.0;
  wind.z_ref = 100.0;
  wind.exp_ref = 0.15;
  wind.eps_z = WindParams::kEpsZHead;
  const auto d = tether_drag_multi<double>(
      tether, AtmosphereParams{}, wind, Eigen::Vector3d(300.0, 0.0, 400.0), Eigen::Vector3d::Zero(),
      Eigen::Vector3d(0.0, 10.0, 0.0), Eigen::Vector3d::Zero(), 0.004);
  EXPECT_NEAR(d.upper(0), 94.18939224348313, 1e-9 * 94.2);
  EXPECT_NEAR(d.upper(1), -56.63052096182825, 1e-9 * 56.6);
  EXPECT_NEAR(d.upper(2), 0.0, 1e-12);
  EXPECT_NEAR(d.lower(0), 67.02484858648376, 1e-9 * 67.0);
  EXPECT_NEAR(d.lower(1), -24.936885096769185, 1e-9 * 24.9);
  EXPECT_NEAR(d.lower(2), 0.0, 1e-12);
}

TEST(TetherDrag, SingleElementByHand) {
  // vertical tether 100 m, uniform wind 10 m/s, at rest: one element, midpoint z = 50 m,
  // w ⟂ tether, ℓ_perp = 100 m: D = ½ ρ(50) C_D d |w| ℓ w, split ½ / ½
  TetherParams tether;
  tether.cd = 1.2;
  tether.n_elements = 1;
  WindParams wind;
  wind.model = WindModel::uniform;
  wind.u_ref = 10.0;
  const AtmosphereParams atm;
  const double rho50 = 1.225 * std::pow((288.15 - 0.0065 * 50.0) / 288.15, 4.257672866093611);
  const double drag = 0.5 * rho50 * 1.2 * 0.003 * 10.0 * 100.0 * 10.0;
  const auto d = tether_drag_multi<double>(tether, atm, wind, Eigen::Vector3d(0.0, 0.0, 100.0),
                                           Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                           Eigen::Vector3d::Zero(), 0.003);
  EXPECT_NEAR(d.upper(0), 0.5 * drag, 1e-9);
  EXPECT_NEAR(d.lower(0), 0.5 * drag, 1e-9);
  EXPECT_NEAR(d.upper(1), 0.0, 1e-15);
}

TEST(TetherDrag, SharesSumToTotalAndParallelWindGivesNoDrag) {
  TetherParams tether;
  WindParams wind;
  wind.model = WindModel::uniform;
  // tether along the wind: ℓ_perp = O(1e-5 m) (smoothing + rounding) → drag ≈ 0
  const auto d = tether_drag_multi<double>(
      tether, AtmosphereParams{}, wind, Eigen::Vector3d(400.0, 0.0, 0.0), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.004);
  EXPECT_LT(d.upper.norm() + d.lower.norm(), 1e-4);  // vs ≈ 260 N across the wind
  // more elements: the total (upper + lower) is still the sum of the element drags; for a
  // uniform wind and uniform density it does not depend on N_e
  AtmosphereParams flat;
  flat.lapse_rate = 1e-30;  // constant density within rounding
  TetherParams t1 = tether, t7 = tether;
  t1.n_elements = 1;
  t7.n_elements = 7;
  const Eigen::Vector3d qu(300.0, 50.0, 400.0);
  const auto d1 =
      tether_drag_multi<double>(t1, flat, wind, qu, Eigen::Vector3d::Zero(),
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.004);
  const auto d7 =
      tether_drag_multi<double>(t7, flat, wind, qu, Eigen::Vector3d::Zero(),
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.004);
  EXPECT_NEAR(((d1.upper + d1.lower) - (d7.upper + d7.lower)).norm(), 0.0, 1e-10);
  EXPECT_NEAR((d7.upper - d7.lower).norm(), 0.0, 1e-10);  // symmetric load: equal shares
}

TEST(TetherSegment, MassTensionStress) {  // docs/model-formulation.md §4.1, §4.4
  const TetherParams tether;              // ρ_t = 4.6 g/m at 2 mm
  EXPECT_NEAR(tether_cross_section(0.002), std::numbers::pi * 1e-6, 1e-20);
  EXPECT_NEAR(tether_segment_mass(tether, 0.002, 1000.0), 4.6, 1e-12);
  EXPECT_NEAR(tether_segment_mass(tether, 0.004, 500.0), 9.2, 1e-12);
  EXPECT_DOUBLE_EQ(tether_tension(3.0, 400.0), 1200.0);
  EXPECT_NEAR(tether_stress(1200.0, 0.002), 1200.0 / (std::numbers::pi * 1e-6), 1e-3);
  // allowed stress 3.6e9/3 = 1.2e9 Pa; at 2 mm the tension limit is 1.2e9 π 1e-6 = 3769.9 N
  const double t_max = 1.2e9 * std::numbers::pi * 1e-6;
  EXPECT_NEAR(tether_stress_constraint(tether, t_max, 0.002, 1000.0), 0.0, 1e-12);
  EXPECT_NEAR(tether_stress_constraint(tether, t_max + 100.0, 0.002, 1000.0), 0.1, 1e-12);
  const double a_max = std::numbers::pi * 0.01 / 4.0;
  EXPECT_NEAR(tether_stress_constraint_p22(tether, t_max, 0.002), 0.0, 1e-15);
  EXPECT_NEAR(tether_stress_constraint_p22(tether, 2.0 * t_max, 0.002),
              std::numbers::pi * 1e-6 / a_max, 1e-15);
  EXPECT_THROW(tether_stress_constraint(tether, 1.0, 0.002, 0.0), InputError);
}

TEST(TetherParams, ValidationMessages) {
  TetherParams t;
  EXPECT_NO_THROW(t.validate());
  EXPECT_NO_THROW(TetherParams::awebox_defaults().validate());
  EXPECT_EQ(TetherParams::awebox_defaults().rho, 970.0);
  t.diameter = 0.0;
  try {
    t.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "tether.diameter = 0: must be > 0");
    EXPECT_EQ(e.field(), "tether.diameter");
  }
  TetherParams t2;
  t2.n_elements = 0;
  try {
    t2.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "tether.n_elements = 0: must be >= 1");
  }
}

}  // namespace
}  // namespace awefarm::physics
