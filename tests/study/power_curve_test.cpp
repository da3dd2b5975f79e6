#include "awefarm/study/power_curve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "awefarm/core/error.hpp"

namespace awefarm::study {
namespace {

std::string field_of(const std::string& text) {
  try {
    (void)parse_wind_speeds(text);
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(PowerCurve, WindSpeedsParsed) {
  const auto v = parse_wind_speeds("4:16:2");
  ASSERT_EQ(v.size(), 7u);
  EXPECT_DOUBLE_EQ(v.front(), 4);
  EXPECT_DOUBLE_EQ(v.back(), 16);
  EXPECT_EQ(parse_wind_speeds("7:7:1").size(), 1u);
  EXPECT_EQ(parse_wind_speeds("4:5:0.1").size(), 11u);  // 5 is kept despite 4 + 10 * 0.1 noise
  EXPECT_EQ(parse_wind_speeds("6,7,8.5"), (std::vector<double>{6, 7, 8.5}));
  for (const char* bad :
       {"8:4:1", "-2:4:1", "0:4:1", "4:8:0", "4:8:-1", "4:8", "a:b:c", "4:8:1:2", "4:200:1",
        "1:1000:0.001", "7,", ",7", "7,,8", "8,7", "7,7", "0,7", "7,x", "7,500"})
    EXPECT_EQ(field_of(bad), "wind_speeds") << bad;  // the option key; the CLI shows --wind-speeds
}

TEST(PowerCurve, DesignIndexIsTheNearestSpeed) {
  const std::vector<double> v{4, 6, 8, 10};
  EXPECT_EQ(design_index(v, 7.0), 1u);  // a tie: the lower speed
  EXPECT_EQ(design_index(v, 9.1), 3u);
  EXPECT_EQ(design_index(v, 2.0), 0u);
  EXPECT_EQ(design_index(v, 30.0), 3u);
}

TEST(PowerCurve, LinearBetweenKnotsAndZeroOutside) {
  const PowerCurve c({4, 8}, {100, 300});
  EXPECT_DOUBLE_EQ(c(6), 200);
  EXPECT_DOUBLE_EQ(c(4), 100);
  EXPECT_DOUBLE_EQ(c(8), 300);
  EXPECT_DOUBLE_EQ(c(3.99), 0);  // never extrapolated
  EXPECT_DOUBLE_EQ(c(8.01), 0);
  EXPECT_DOUBLE_EQ(c.rated(), 300);
}

TEST(PowerCurve, StepCurveInAWeibullResourceHasTheClosedForm) {
  // P = P_r on [v1, v2], 0 elsewhere: mean power P_r (F(v2) − F(v1)) with the Weibull
  // distribution function F(v) = 1 − exp(−(v/A)^k).
  WindResource w;
  w.kind = WindResourceKind::kWeibull;
  w.weibull_k = 2.0;
  w.weibull_a = 8.0;
  const double v1 = 4.3, v2 = 12.6, pr = 1000;
  const auto e = annual_energy(PowerCurve({v1, v2}, {pr, pr}), w);
  const double expected =
      pr * (std::exp(-std::pow(v1 / 8.0, 2)) - std::exp(-std::pow(v2 / 8.0, 2)));
  EXPECT_NEAR(e.mean_power, expected, 1e-6 * expected);
  EXPECT_NEAR(e.energy, expected * 8766, 1e-6 * expected * 8766);
  EXPECT_NEAR(e.capacity_factor, expected / pr, 1e-9);
  double hours = 0, energy = 0;
  for (const auto& b : e.bins) {
    hours += b.hours;
    energy += b.energy;
  }
  EXPECT_NEAR(hours, 8766, 8766 * 1e-5);  // the bins cover the distribution
  EXPECT_NEAR(energy, e.energy, 1e-9 * e.energy);
}

TEST(PowerCurve, RampInAnExponentialResourceHasTheClosedForm) {
  // k = 1 (exponential, mean A), P = c v on [0, V]: ∫ c v e^(−v/A)/A dv = c A (1 − e^(−x)(1 + x)),
  // x = V/A (integration by parts).
  WindResource w;
  w.kind = WindResourceKind::kWeibull;
  w.weibull_k = 1.0;
  w.weibull_a = 6.0;
  const double c = 50, vmax = 15;
  const auto e = annual_energy(PowerCurve({0, 5, vmax}, {0, 5 * c, vmax * c}), w);
  const double x = vmax / 6.0;
  EXPECT_NEAR(e.mean_power, c * 6.0 * (1 - std::exp(-x) * (1 + x)), 1e-6 * c * 6.0);
}

TEST(PowerCurve, TableResourceWeighsTheCurveAtItsSpeeds) {
  WindResource w;
  w.kind = WindResourceKind::kTable;
  w.speeds = {5, 10, 15};
  w.frequencies = {2, 1, 1};
  // P(5) = 0 (below the first knot), P(10) = 300, P(15) = 0 (above the last): 300/4.
  const auto e = annual_energy(PowerCurve({6, 14}, {100, 500}), w);
  EXPECT_NEAR(e.mean_power, 75, 1e-12);
  EXPECT_NEAR(e.capacity_factor, 0.15, 1e-12);
  ASSERT_EQ(e.bins.size(), 3u);
  EXPECT_NEAR(e.bins[0].hours, 8766 / 2.0, 1e-9);
  EXPECT_NEAR(e.bins[1].energy, 8766 / 4.0 * 300, 1e-6);
  w.kind = WindResourceKind::kCubicMean;
  EXPECT_THROW((void)annual_energy(PowerCurve({6, 14}, {100, 500}), w), InputError);
}

TEST(PowerCurve, CoverageOfAWeibullResourceByItsDistributionFunction) {
  // A curve over 7–8 m/s in Weibull(k = 2, A = 8): F(v) = 1 − exp(−(v/8)²), so the hours below
  // are 1 − e^(−49/64) and above e^(−1); nothing beyond the curve was found to give no orbit, so
  // the annual energy is a lower bound.
  WindResource w;
  w.kind = WindResourceKind::kWeibull;
  w.weibull_k = 2.0;
  w.weibull_a = 8.0;
  const PowerCurve curve({7, 8}, {1000, 1200});
  const auto c = curve_coverage(curve, w, false, false);
  EXPECT_EQ(c.u_min, 7);
  EXPECT_EQ(c.u_max, 8);
  EXPECT_NEAR(c.share_hours_below, 1 - std::exp(-49.0 / 64), 1e-12);
  EXPECT_NEAR(c.share_hours_above, std::exp(-1.0), 1e-12);
  EXPECT_NEAR(c.share_hours_covered, std::exp(-49.0 / 64) - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(c.quantile_min, c.share_hours_below, 1e-15);
  EXPECT_NEAR(c.quantile_max, 1 - std::exp(-1.0), 1e-12);
  EXPECT_TRUE(c.annual_energy_is_lower_bound);
  // The annual energy counts exactly the covered hours: a flat curve's mean power is P times the
  // covered share (independent of the coverage code: annual_energy's own quadrature).
  const auto flat = annual_energy(PowerCurve({7, 8}, {1000, 1000}), w);
  EXPECT_NEAR(flat.mean_power, 1000 * c.share_hours_covered, 1e-6 * 1000);
  // Solved speeds on both sides without an orbit: the zeros outside are the physics.
  EXPECT_FALSE(curve_coverage(curve, w, true, true).annual_energy_is_lower_bound);
  EXPECT_TRUE(curve_coverage(curve, w, true, false).annual_energy_is_lower_bound);
}

TEST(PowerCurve, CoverageOfATableResourceCountsItsBins) {
  WindResource w;
  w.kind = WindResourceKind::kTable;
  w.speeds = {3, 7, 9, 12};
  w.frequencies = {1, 2, 2, 5};
  const auto c = curve_coverage(PowerCurve({5, 10}, {100, 500}), w, true, false);
  EXPECT_NEAR(c.share_hours_below, 0.1, 1e-15);
  EXPECT_NEAR(c.share_hours_above, 0.5, 1e-15);
  EXPECT_NEAR(c.share_hours_covered, 0.4, 1e-15);
  EXPECT_TRUE(c.annual_energy_is_lower_bound);  // the 12 m/s bin above: no orbit was ruled out
  // A curve covering every bin is no lower bound, whatever was solved.
  const auto all = curve_coverage(PowerCurve({3, 12}, {100, 500}), w, false, false);
  EXPECT_NEAR(all.share_hours_covered, 1, 1e-15);
  EXPECT_FALSE(all.annual_energy_is_lower_bound);
  w.kind = WindResourceKind::kCubicMean;
  EXPECT_THROW((void)curve_coverage(PowerCurve({6, 14}, {1, 1}), w, false, false), InputError);
}

PowerCurvePoint pt(double u, bool converged, double p, double peak = 0) {
  PowerCurvePoint x;
  x.wind_speed = u;
  x.converged = converged;
  x.average_power = p;
  x.power_density = p / 1000;
  x.max_reel_out_power = peak;
  return x;
}

TEST(PowerCurve, RegionsAndTheCurveAroundTheDesignPoint) {
  std::vector<PowerCurvePoint> p{pt(4, false, 0),          pt(6, true, -50), pt(8, true, 800, 2000),
                                 pt(10, true, 1500, 4990), pt(12, false, 0), pt(14, false, 0)};
  classify_points(p, {true, true, true, true, true, false}, 8.0, 5000);
  EXPECT_EQ(p[0].region, CurveRegion::kBelowCutIn);
  EXPECT_EQ(p[1].region, CurveRegion::kBelowCutIn);  // converged, but no positive power
  EXPECT_EQ(p[2].region, CurveRegion::kOperating);
  EXPECT_EQ(p[3].region, CurveRegion::kRated);  // peak reel-out power at the rating
  EXPECT_EQ(p[4].region, CurveRegion::kBeyondLimit);
  EXPECT_EQ(p[5].region, CurveRegion::kNotSolved);
  const auto c = curve_of(p, 8.0);
  ASSERT_EQ(c.speeds().size(), 2u);
  EXPECT_DOUBLE_EQ(c(9), 1150);
  EXPECT_DOUBLE_EQ(c(11), 0);
  EXPECT_DOUBLE_EQ(curve_of(p, 8.0, true)(10), 1.5);
  // An operating point beyond a failed one is not joined across the gap.
  std::vector<PowerCurvePoint> q{pt(4, true, 100), pt(6, false, 0), pt(8, true, 800),
                                 pt(10, true, 1500)};
  classify_points(q, {true, true, true, true}, 8.0, 0);
  EXPECT_EQ(q[0].region, CurveRegion::kOperating);
  EXPECT_DOUBLE_EQ(curve_of(q, 8.0)(4), 0);
  EXPECT_DOUBLE_EQ(curve_of(q, 8.0)(8), 800);
}

TEST(PowerCurve, ShearCarriesTheResourceToTheReferenceHeight) {
  physics::WindParams w;  // the paper's power law, exponent 0.15, z_ref 100 m
  EXPECT_NEAR(shear_factor(w, 50, 100), 1.1095694720678451, 1e-9);  // 2^0.15 by hand
  EXPECT_NEAR(shear_factor(w, 100, 100), 1.0, 1e-15);
  EXPECT_NEAR(shear_factor(w, 50, 100) * shear_factor(w, 100, 50), 1.0, 1e-12);
  EXPECT_THROW((void)shear_factor(w, 0, 100), InputError);
  WindResource r;
  r.kind = WindResourceKind::kWeibull;
  r.weibull_k = 2.3;
  r.weibull_a = 7.1;
  const auto s = scaled_resource(r, 1.2);  // every speed × 1.2: <v³> × 1.728
  EXPECT_NEAR(s.mean_cube(), 1.728 * r.mean_cube(), 1e-9 * r.mean_cube());
}

TEST(PowerCurve, UnitsPerSquareKilometreBySizingRule) {
  // N = floor(ρ D²/d²) with π D²/4 = 1 km²: R = 30.4 m, ρ = 0.7: 0.7 · 1.2732e6 / 3696.6 = 241.1.
  EXPECT_EQ(units_per_km2(30.4, 0.7), 241);
  EXPECT_EQ(units_per_km2(100.0, 0.7), 22);  // 0.7 · 1.2732e6 / 4e4 = 22.3
}

TEST(PowerCurve, GenericTurbine) {
  const GenericTurbine t;
  EXPECT_DOUBLE_EQ(t.normalised_power(2.9), 0);
  EXPECT_NEAR(t.normalised_power(7.5), (421.875 - 27) / (1728.0 - 27), 1e-12);
  EXPECT_DOUBLE_EQ(t.normalised_power(20), 1);
  EXPECT_DOUBLE_EQ(t.normalised_power(25.5), 0);
  WindResource w;
  w.kind = WindResourceKind::kTable;
  w.speeds = {7.5, 20, 30};
  w.frequencies = {1, 1, 1};
  const auto e = annual_energy(t.curve(2.0), w);
  EXPECT_NEAR(e.capacity_factor, ((421.875 - 27) / 1701.0 + 1) / 3, 1e-4);
}

}  // namespace
}  // namespace awefarm::study

// The sweep order of docs/powercurve.md, followed step by step on 7 speeds with the design at
// index 3: the design first and alone; then one point per side, each from its side's last
// operating point; a failure keeps the warm start; two failures in a row end a side.
TEST(PowerCurve, ScheduleGoesOutwardFromTheDesignPoint) {
  using Task = awefarm::study::CurveSchedule::Task;
  awefarm::study::CurveSchedule s(7, 3);
  auto take = [&s] {
    std::vector<std::pair<std::size_t, long>> out;
    for (const Task& t : s.take_ready())
      out.emplace_back(t.index, t.warm_start ? static_cast<long>(*t.warm_start) : -1L);
    std::sort(out.begin(), out.end());
    return out;
  };
  using V = std::vector<std::pair<std::size_t, long>>;
  EXPECT_EQ(take(), (V{{3, -1}}));
  EXPECT_EQ(take(), V{});  // nothing else before the design point has finished
  s.finished(3, true);
  EXPECT_TRUE(s.design_operating());
  EXPECT_EQ(take(), (V{{2, 3}, {4, 3}}));
  EXPECT_EQ(take(), V{});  // one point at a time per side
  s.finished(4, false);    // the upper side fails once: its next point still starts from 3
  EXPECT_EQ(take(), (V{{5, 3}}));
  s.finished(2, true);
  EXPECT_EQ(take(), (V{{1, 2}}));
  s.finished(5, false);  // two failures in a row: the upper side ends, 6 is never tried
  EXPECT_EQ(take(), V{});
  EXPECT_FALSE(s.done());
  s.finished(1, true);
  EXPECT_EQ(take(), (V{{0, 1}}));
  s.finished(0, false);
  EXPECT_EQ(take(), V{});
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.attempted(), (std::vector<bool>{true, true, true, true, true, true, false}));
}

TEST(PowerCurve, ScheduleStopsAtAFailedDesignPoint) {
  awefarm::study::CurveSchedule s(3, 1);
  ASSERT_EQ(s.take_ready().size(), 1u);
  s.finished(1, false);
  EXPECT_TRUE(s.take_ready().empty());
  EXPECT_TRUE(s.done());
  EXPECT_FALSE(s.design_operating());
}

// The secant of the predicted step (docs/powercurve.md "Predicted step"): each side's last two
// operating points. The design point is one of them on both sides; a failed point is not.
TEST(PowerCurve, ScheduleGivesEachTaskTheSidesTwoLastOperatingPoints) {
  awefarm::study::CurveSchedule s(7, 3);
  auto take = [&s] {
    std::vector<std::pair<std::size_t, long>> out;  // (index, secant_from or -1)
    for (const auto& t : s.take_ready())
      out.emplace_back(t.index, t.secant_from ? static_cast<long>(*t.secant_from) : -1L);
    std::sort(out.begin(), out.end());
    return out;
  };
  using V = std::vector<std::pair<std::size_t, long>>;
  EXPECT_EQ(take(), (V{{3, -1}}));
  s.finished(3, true);
  EXPECT_EQ(take(), (V{{2, -1}, {4, -1}}));  // one neighbour only: the design point
  s.finished(4, true);
  s.finished(2, true);
  EXPECT_EQ(take(), (V{{1, 3}, {5, 3}}));  // the secant through 2, 3 and through 4, 3
  s.finished(5, false);                    // a failure is no point of the secant
  EXPECT_EQ(take(), (V{{6, 3}}));
  s.finished(1, true);
  EXPECT_EQ(take(), (V{{0, 2}}));
}

// The secant by hand: w(p) = near + (p − p_near)/(p_near − p_far) (near − far), per component;
// forward (s = 1 for equal steps), backward, uneven steps, and between the two points.
TEST(PowerCurve, SecantExtrapolatesEveryComponentLinearly) {
  using awefarm::study::secant_extrapolate;
  const std::vector<double> at8{22.6, 17.57, 1.12}, at7{15.1, 17.62, 1.27};
  auto v = secant_extrapolate(at8, 8, at7, 7, 9);  // s = 1: 2·near − far
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v[0], 30.1, 1e-12);
  EXPECT_NEAR(v[1], 17.52, 1e-12);
  EXPECT_NEAR(v[2], 0.97, 1e-12);
  v = secant_extrapolate(at7, 7, at8, 8, 5);  // downward two steps: s = 2
  EXPECT_NEAR(v[0], 15.1 - 2 * 7.5, 1e-12);
  v = secant_extrapolate(at8, 8, at7, 7, 7.5);  // between them: the mean
  EXPECT_NEAR(v[1], 0.5 * (17.57 + 17.62), 1e-12);
  v = secant_extrapolate(at8, 8, at7, 6, 9);  // uneven: s = 1/2
  EXPECT_NEAR(v[0], 22.6 + 0.5 * 7.5, 1e-12);
  EXPECT_THROW(secant_extrapolate(at8, 8, {1.0}, 7, 9), awefarm::InputError);
  EXPECT_THROW(secant_extrapolate(at8, 8, at7, 8, 9), awefarm::InputError);
}
