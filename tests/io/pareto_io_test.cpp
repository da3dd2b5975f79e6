// pareto.json rows read back by pareto_point_from_json are the points written (the report's input).
#include "awefarm/io/pareto_io.hpp"

#include <gtest/gtest.h>

namespace {
TEST(ParetoIo, RowsRoundTrip) {
  awefarm::study::ParetoPoint a;
  a.radius = 21.4;
  a.seed = false;
  a.converged = true;
  a.status = "converged";
  a.power_density = 8.3;
  a.power_per_wing_area = 2841.3;
  a.average_power = 17047.8;
  a.elevation_deg = 48.9;
  a.induction = 0.018;
  a.max_ellipse_ratio = 1.0;
  a.iterations = 57;
  a.solve_time = 41.1;
  auto b = a;
  b.radius = 18.6;
  b.seed = true;
  const auto rows = awefarm::io::pareto_to_json({a, b});
  ASSERT_EQ(rows.size(), 2u);
  const auto r0 = awefarm::io::pareto_point_from_json(rows[0]);  // sorted: the seed (18.6) first
  const auto r1 = awefarm::io::pareto_point_from_json(rows[1]);
  EXPECT_TRUE(r0.seed);
  EXPECT_DOUBLE_EQ(r0.radius, 18.6);
  EXPECT_DOUBLE_EQ(r1.radius, a.radius);
  EXPECT_NEAR(r1.power_per_wing_area, a.power_per_wing_area, 1e-9);
  EXPECT_NEAR(r1.average_power, a.average_power, 1e-9);
  EXPECT_DOUBLE_EQ(r1.power_density, a.power_density);
  EXPECT_DOUBLE_EQ(r1.elevation_deg, a.elevation_deg);
  EXPECT_DOUBLE_EQ(r1.induction, a.induction);
  EXPECT_EQ(r1.iterations, a.iterations);
  EXPECT_EQ(r1.status, a.status);
  EXPECT_TRUE(r1.converged);
}
}  // namespace
