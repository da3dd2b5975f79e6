// drivers::front_end_radius and summarise_pareto on hand-made points (no solve): where the
// front ends (cylinder inactive, or P̄ growing by less than 0.5 %), the skipped radii, the power
// gain and the PD loss.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "awefarm/drivers/pareto_run.hpp"

namespace awefarm::drivers {
namespace {

study::ParetoPoint point(double r, double p_w, double pd, double ellipse_ratio = 1.0,
                         bool converged = true) {
  study::ParetoPoint p;
  p.radius = r;
  p.converged = converged;
  p.status = converged ? "converged" : "failed";
  p.average_power = p_w;
  p.power_density = pd;
  p.power_per_wing_area = p_w / 10;
  p.max_ellipse_ratio = ellipse_ratio;
  return p;
}

const study::ParetoPoint kSeed = [] {
  auto p = point(40, 100e3, 10);
  p.seed = true;
  return p;
}();

TEST(ParetoSummary, FrontEndsWhereThePowerStopsGrowing) {
  // 100 → 110 kW (+10 %), → 110.3 kW (+0.27 % < 0.5 %): the front ends at 48 m.
  const std::map<double, study::ParetoPoint> pts = {
      {44, point(44, 110e3, 9)}, {48, point(48, 110.3e3, 8.5)}, {53, point(53, 120e3, 8)}};
  EXPECT_EQ(front_end_radius(kSeed, pts), 48);
}

TEST(ParetoSummary, FrontEndsWhereTheCylinderIsInactive) {
  const std::map<double, study::ParetoPoint> pts = {{44, point(44, 110e3, 9, 0.99)},
                                                    {48, point(48, 130e3, 8.5)}};
  EXPECT_EQ(front_end_radius(kSeed, pts), 44);
}

TEST(ParetoSummary, AFailedPointNeitherEndsTheFrontNorSetsTheBase) {
  // The failed 44 m point (P̄ 0) is skipped: 48 m is compared with the seed's 100 kW (+20 %).
  const std::map<double, study::ParetoPoint> pts = {{44, point(44, 0, 0, 1.0, false)},
                                                    {48, point(48, 120e3, 8.5)}};
  EXPECT_TRUE(std::isinf(front_end_radius(kSeed, pts)));
}

TEST(ParetoSummary, GainLossSkippedAndConvergence) {
  const std::map<double, study::ParetoPoint> pts = {{44, point(44, 110e3, 9)},
                                                    {48, point(48, 125e3, 8)}};
  const auto s = summarise_pareto(kSeed, pts, {44, 48, 53, 58});
  ASSERT_EQ(s.points.size(), 3u);
  EXPECT_TRUE(s.points[0].seed);
  EXPECT_EQ(s.points[2].radius, 48);
  EXPECT_TRUE(s.all_converged);
  EXPECT_EQ(s.trends, "");  // PD falls, P̄ grows
  EXPECT_DOUBLE_EQ(s.power_gain, 1.25);
  EXPECT_DOUBLE_EQ(s.power_density_loss, 10.0 / 8);
  EXPECT_EQ(s.skipped, (std::vector<double>{53, 58}));
  EXPECT_TRUE(std::isinf(s.front_ends_at));
}

TEST(ParetoSummary, ATrendViolationAndAFailureAreReported) {
  // PD rises from 9 to 9.5 between 44 m and 48 m: against the physics (PD non-increasing).
  const std::map<double, study::ParetoPoint> pts = {
      {44, point(44, 110e3, 9)}, {48, point(48, 125e3, 9.5)}, {53, point(53, 0, 0, 1.0, false)}};
  const auto s = summarise_pareto(kSeed, pts, {44, 48, 53});
  EXPECT_FALSE(s.all_converged);
  EXPECT_NE(s.trends, "");
  EXPECT_DOUBLE_EQ(s.power_density_loss, 10.0 / 9);  // converged points only
  EXPECT_TRUE(s.skipped.empty());
}

}  // namespace
}  // namespace awefarm::drivers
