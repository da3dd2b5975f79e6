#include "awefarm/study/power_density.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/study/wind_resource.hpp"

namespace awefarm::study {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(PowerDensity, PaperSectionTwoNumbers) {
  // Paper Sec. II: η_tot = 21 %, PD_max = 43 MW/km² at v = 7 m/s, ρ = 1.2 kg/m³, θe = 45°.
  const auto b = vertical_farm_bound(1.2, 7.0, 45 * kDeg, 0.7);
  EXPECT_NEAR(b.geometric, 0.5, 1e-15);
  EXPECT_NEAR(b.betz * b.geometric, 0.3, 0.005);  // "= 0.3 ρ_circle"
  EXPECT_EQ(std::round(b.total * 100), 21);
  EXPECT_EQ(std::round(b.pd_max), 43);  // W/m² = MW/km²
  EXPECT_NEAR(b.pd_max, 16.0 / 27 * 0.5 * 0.7 * 0.5 * 1.2 * 343, 1e-12);
  // Conventional farm: Betz and 6-rotor-diameter circle spacing: η_tot = 1.2 %, 2.4 MW/km².
  const auto c = conventional_farm_bound(1.2, 7.0, 6.0, 0.7);
  EXPECT_NEAR(c.total * 100, 1.2, 0.05);
  EXPECT_NEAR(c.pd_max, 2.4, 0.05);
  // "a factor 17 lower": 43/2.4 = 17.9 and 0.21/0.012 = 17.5 with the paper's rounded values;
  // unrounded the ratio is 0.2074/0.01152 = 18.0.
  EXPECT_GT(b.pd_max / c.pd_max, 17.0);
  EXPECT_LT(b.pd_max / c.pd_max, 18.5);
}

TEST(PowerDensity, MaximalAtFortyFiveDegrees) {
  double best = 0, best_deg = 0;
  for (double deg = 1; deg < 90; deg += 0.5) {
    const double pd = vertical_farm_bound(1.2, 7.0, deg * kDeg, 0.7).pd_max;
    if (pd > best) {
      best = pd;
      best_deg = deg;
    }
  }
  EXPECT_DOUBLE_EQ(best_deg, 45.0);
  EXPECT_GT(vertical_farm_bound(1.2, 7, 45 * kDeg, 0.7).pd_max,
            vertical_farm_bound(1.2, 7, 44.9 * kDeg, 0.7).pd_max);
  EXPECT_GT(vertical_farm_bound(1.2, 7, 45 * kDeg, 0.7).pd_max,
            vertical_farm_bound(1.2, 7, 45.1 * kDeg, 0.7).pd_max);
}

TEST(PowerDensity, RejectsBadInput) {
  EXPECT_THROW(vertical_farm_bound(-1.2, 7, 0.5, 0.7), InputError);
  EXPECT_THROW(vertical_farm_bound(1.2, 0, 0.5, 0.7), InputError);
  EXPECT_THROW(vertical_farm_bound(1.2, 7, 0.0, 0.7), InputError);
  EXPECT_THROW(vertical_farm_bound(1.2, 7, 0.5, 1.5), InputError);
  EXPECT_THROW(conventional_farm_bound(1.2, 7, 0.5, 0.7), InputError);
}

TEST(WindResource, WeibullCubicMeanClosedForm) {
  WindResource w;
  w.kind = WindResourceKind::kWeibull;
  for (double k : {1.5, 2.0, 3.0}) {
    for (double a : {6.0, 8.0, 11.0}) {
      w.weibull_k = k;
      w.weibull_a = a;
      w.validate();
      EXPECT_NEAR(w.mean_cube(), a * a * a * std::tgamma(1 + 3 / k), 1e-9);
      // Independent check: numerical integral of v³ f(v) with the Weibull density.
      double integral = 0;
      const double dv = 1e-3;
      for (double v = dv / 2; v < 12 * a; v += dv)
        integral +=
            v * v * v * (k / a) * std::pow(v / a, k - 1) * std::exp(-std::pow(v / a, k)) * dv;
      EXPECT_NEAR(w.mean_cube() / integral, 1.0, 1e-6);
    }
  }
  // Rayleigh (k = 2): <v³> = A³ · 3√π/4.
  w.weibull_k = 2;
  w.weibull_a = 8;
  EXPECT_NEAR(w.mean_cube(), 512 * 3 * std::sqrt(std::numbers::pi) / 4, 1e-9);
}

TEST(WindResource, TableAndSingleSpeed) {
  WindResource w;
  w.speed = 7;
  EXPECT_DOUBLE_EQ(w.cubic_mean_speed(), 7.0);
  w.kind = WindResourceKind::kTable;
  w.speeds = {4, 8, 12};
  w.frequencies = {2, 1, 1};  // any normalisation
  w.validate();
  EXPECT_NEAR(w.mean_cube(), (2 * 64 + 512 + 1728) / 4.0, 1e-12);
  w.frequencies = {1, 2};
  EXPECT_THROW(w.validate(), InputError);
  w.frequencies = {1, -1, 0};
  EXPECT_THROW(w.validate(), InputError);
  EXPECT_THROW(wind_resource_kind_from_string("gauss", "site.wind.kind"), InputError);
}

}  // namespace
}  // namespace awefarm::study
