#include "awefarm/study/farm_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"

namespace awefarm::study {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

FarmLayoutParams figure_one() {
  FarmLayoutParams p;  // paper Fig. 1: N = 30, θe = 40°, d/D = 0.16, l_min/D = 0.42
  p.park_diameter = 1000;
  p.unit_count = 30;
  p.unit_diameter = 160;
  p.elevation = 40 * kDeg;
  p.l_min = 420;
  return p;
}

TEST(FarmLayout, AllAircraftInOneInclinedPlane) {
  for (double wind_deg : {0.0, 37.0, 180.0, 271.5}) {
    auto p = figure_one();
    p.wind_direction = wind_deg * kDeg;
    const auto f = design_farm_layout(p);
    ASSERT_EQ(f.units.size(), 30u);
    const double c = p.l_min + std::cos(p.elevation) * p.park_diameter / 2;
    for (const auto& u : f.units) {
      // t·p_i is the same constant for every unit (plane perpendicular to the tethers).
      EXPECT_NEAR(f.tether_dir.dot(u.aircraft), c, 1e-9 * c);
      // The tether from the ground station to the aircraft has elevation θe.
      const Eigen::Vector3d tether = u.aircraft - Eigen::Vector3d(u.ground.x(), u.ground.y(), 0);
      EXPECT_NEAR(std::asin(tether.z() / tether.norm()), p.elevation, 1e-12);
      EXPECT_NEAR(tether.norm(), u.tether_length, 1e-9);
      EXPECT_GE(u.tether_length, p.l_min);
    }
  }
}

TEST(FarmLayout, TwoUnitsByHand) {
  // Two units on the wind axis at x = ±250 m, D = 1000 m, wind +x, θe = 30°, l_min = 400 m.
  FarmLayoutParams p;
  p.park_diameter = 1000;
  p.unit_count = 2;
  p.unit_diameter = 400;
  p.elevation = 30 * kDeg;
  p.l_min = 400;
  const auto f = design_farm_layout(p);
  ASSERT_EQ(f.units.size(), 2u);
  for (const auto& u : f.units) {
    // Hand calculation: l = 400 + cos30° (500 − x_g); downwind unit (x_g > 0) shorter.
    const double l = 400 + std::cos(30 * kDeg) * (500 - u.ground.x());
    EXPECT_NEAR(u.tether_length, l, 1e-9);
    EXPECT_NEAR(u.aircraft.z(), l * 0.5, 1e-9);  // sin 30° = 0.5
    EXPECT_NEAR(u.aircraft.x(), u.ground.x() + l * std::cos(30 * kDeg), 1e-9);
  }
  // The two ground circles of diameter 400 in a park of 1000 touch nothing: their centres are
  // ≥ 400 apart and ≤ 300 from the centre.
  EXPECT_GE((f.units[0].ground - f.units[1].ground).norm(), 400.0);
  // Tether-length difference of two units a distance Δ apart along the wind: cos θe Δ.
  const double dx = f.units[0].ground.x() - f.units[1].ground.x();
  EXPECT_NEAR(f.units[1].tether_length - f.units[0].tether_length, std::cos(30 * kDeg) * dx, 1e-9);
}

TEST(FarmLayout, SkyEllipseAndFootprint) {
  const auto f = design_farm_layout(figure_one());
  const double te = 40 * kDeg;
  EXPECT_DOUBLE_EQ(f.ellipse_major, 1000.0);
  EXPECT_NEAR(f.ellipse_minor, 1000 * std::sin(te), 1e-9);
  EXPECT_NEAR(f.ellipse_height, 1000 * std::cos(te) * std::sin(te), 1e-9);
  EXPECT_NEAR(f.ellipse_lowest, 420 * std::sin(te), 1e-9);
  EXPECT_NEAR(f.footprint_diameter, 1000 + 2 * 420 * std::cos(te), 1e-9);
  // The units' flight centres lie within the sky ellipse's altitude band.
  EXPECT_GE(f.height_min, f.ellipse_lowest);
  EXPECT_LE(f.height_max, f.ellipse_highest);
  EXPECT_NEAR(f.packing.density, 0.768, 1e-12);
  EXPECT_NEAR(f.sizing_rule_count, 0.7 / 0.0256, 1e-9);
}

TEST(FarmLayout, SizingRuleFillsTheMissingValue) {
  FarmLayoutParams p = figure_one();
  p.unit_count = 0;  // N from d: floor(0.7 / 0.16²) = 27
  EXPECT_EQ(p.resolved().unit_count, 27);
  p = figure_one();
  p.unit_diameter = 0;  // d from N: D √(0.7/30)
  EXPECT_NEAR(p.resolved().unit_diameter, 1000 * std::sqrt(0.7 / 30), 1e-9);
  p.unit_count = 0;
  EXPECT_THROW(p.resolved(), InputError);
}

// Issue 11 items 1, 10, 11: the sizing rule's N = ρ D²/d² is bounded before it becomes an int
// (d = 1e-6 m used to print an overflowed count), and D, l_min have physical upper bounds.
TEST(FarmLayoutBounds, SizingRuleCountAndParkSizeAreBoundedUpFront) {
  FarmLayoutParams p;
  p.unit_count = 0;
  p.unit_diameter = 1e-6;
  try {
    (void)p.resolved();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "farm.layout.unit_diameter");
    EXPECT_NE(std::string(e.what()).find("7e+17 units"), std::string::npos) << e.what();
  }
  p = FarmLayoutParams{};
  p.park_diameter = 1e308;
  EXPECT_THROW(p.resolved(), InputError);
  p = FarmLayoutParams{};
  p.l_min = 1e300;
  EXPECT_THROW(p.resolved(), InputError);
  p = FarmLayoutParams{};
  p.unit_count = kMaxPackedCircles + 1;
  EXPECT_THROW(p.resolved(), InputError);
}

}  // namespace
}  // namespace awefarm::study
