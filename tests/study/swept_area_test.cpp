// The a-posteriori swept-area overlap check (paper Sec. III-B) on paths with a known answer.
#include "awefarm/study/swept_area.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace {
using namespace awefarm::study;

std::vector<PlanePoint> line(double y0, double z0, double y1, double z1, int n = 50) {
  std::vector<PlanePoint> p;
  for (int i = 0; i <= n; ++i) p.push_back({y0 + (y1 - y0) * i / n, z0 + (z1 - z0) * i / n});
  return p;
}

TEST(SweptArea, BandAreaOfAStraightPath) {
  // A 100 m path with a 5 m wing sweeps 100 × 5 plus the two half-disc ends.
  const auto r = swept_area_overlap({line(0, 0, 100, 0)}, 5.0, 40);
  EXPECT_NEAR(r.swept_area, 500 + std::numbers::pi * 6.25, 0.02 * 520);
  EXPECT_EQ(r.overlap_area, 0.0);
}

TEST(SweptArea, TwoAircraftOverlapOnlyWhenCloserThanTheSpan) {
  // Parallel paths 3 m apart with a 5 m wing: a 2 m wide strip is swept twice.
  auto r = swept_area_overlap({line(0, 0, 100, 0), line(0, 3, 100, 3)}, 5.0, 40);
  EXPECT_NEAR(r.overlap_area, 100 * 2.0, 0.05 * 200);
  r = swept_area_overlap({line(0, 0, 100, 0), line(0, 6, 100, 6)}, 5.0, 40);
  EXPECT_EQ(r.overlap_area, 0.0);
}

TEST(SweptArea, OnePathSweepingTwiceIsASelfOverlap) {
  // Half a loop does not overlap itself; one and a half loops sweep half a loop twice.
  auto loop = [](double turns) {
    std::vector<PlanePoint> p;
    const int n = 400;
    for (int i = 0; i <= n; ++i) {
      const double t = 2 * std::numbers::pi * turns * i / n;
      p.push_back({20 * std::cos(t), 20 * std::sin(t)});
    }
    return p;
  };
  EXPECT_EQ(swept_area_overlap({loop(0.5)}, 5.0).overlap_area, 0.0);
  const auto r = swept_area_overlap({loop(1.5)}, 5.0);
  // The annulus 17.5..22.5 m: half of it swept twice, plus the wing-tip half discs (2.5 m)
  // where the second pass runs over the start and the first pass under the end.
  const double twice =
      0.5 * std::numbers::pi * (22.5 * 22.5 - 17.5 * 17.5) + std::numbers::pi * 6.25;
  EXPECT_NEAR(r.overlap_area, twice, 0.01 * twice);
}

}  // namespace

// ---- bounded work (issue 11 item 4): the check of an absurd orbit never allocates without
// bound and never throws ----
namespace {
TEST(SweptAreaBounds, AbsurdOrbitIsNotComputedInsteadOfExhaustingMemory) {
  // A failed solve with random values: a path spanning 1e9 m at a 5 m span would need 1e17
  // cells (std::bad_alloc before).
  const auto r = swept_area_overlap({line(-1e9, -1e9, 1e9, 1e9, 3)}, 5.0);
  EXPECT_FALSE(r.computed);
  EXPECT_TRUE(std::isnan(r.swept_area));
  EXPECT_TRUE(std::isnan(r.fraction()));
}

TEST(SweptAreaBounds, NonFinitePointsAreNotComputed) {
  auto p = line(0, 0, 10, 0);
  p[3][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(swept_area_overlap({p}, 5.0).computed);
  p[3][1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(swept_area_overlap({p}, 5.0).computed);
}

TEST(SweptAreaBounds, LargeButSaneOrbitIsComputedOnACoarserGrid) {
  // A 3000 m square frame flown with a 5 m span needs 12000² cells at resolution 20 (> the
  // 4e6 budget): the grid is coarsened to h ≈ 1.6 m ≈ span/3.5, which still resolves the band
  // area to within 10 % (the fine grid: 2 %).
  const double span = 5.0, side = 3000.0;
  std::vector<PlanePoint> frame = line(0, 0, side, 0, 600);
  for (const auto& q : line(side, 0, side, side, 600)) frame.push_back(q);
  for (const auto& q : line(side, side, 0, side, 600)) frame.push_back(q);
  for (const auto& q : line(0, side, 0, 0, 600)) frame.push_back(q);
  const auto r = swept_area_overlap({frame}, span);
  ASSERT_TRUE(r.computed);
  // Four bands of 3000 m × 5 m (corners counted once): 4 · 3000 · 5 within the grid error.
  EXPECT_NEAR(r.swept_area, 4 * side * span, 0.10 * 4 * side * span);
  EXPECT_TRUE(std::isfinite(r.overlap_area));  // computed, not NaN
}

TEST(EllipseUse, ABandThroughTheCentreAndAnAnnulus) {
  // Ellipse semi-axes 20 m × 10 m (area 200π m²). A path along ŷ through the centre, longer than
  // the ellipse, with span 1 m sweeps the strip |ẑ| ≤ 0.5 inside it:
  // ∫ 2·20·sqrt(1 − z²/100) dz over [−0.5, 0.5] = 39.9833 m² (series by hand), share 0.0636.
  const double ry = 20, rz = 10, area = std::numbers::pi * ry * rz;
  const auto one = ellipse_use({line(-30, 0, 30, 0, 60)}, 1.0, ry, rz);
  ASSERT_TRUE(one.computed);
  EXPECT_NEAR(one.ellipse_area, area, 1e-9);
  EXPECT_NEAR(one.swept_share, 39.9833 / area, 0.02 * 39.9833 / area);
  EXPECT_EQ(one.overlap_share, 0.0);
  // The same path flown by two kites: everything it sweeps is swept twice.
  const auto two = ellipse_use({line(-30, 0, 30, 0, 60), line(30, 0, -30, 0, 60)}, 1.0, ry, rz);
  EXPECT_NEAR(two.overlap_share, two.swept_share, 1e-12);
  // A circle of radius 5 m flown once with span 2 m: the annulus 4 ≤ r ≤ 6, π(36 − 16) = 62.83 m²;
  // split into three arcs (three kites, one sector each) it is the same area.
  std::vector<PlanePoint> circle;
  for (int i = 0; i <= 360; ++i)
    circle.push_back(
        {5 * std::cos(i * std::numbers::pi / 180), 5 * std::sin(i * std::numbers::pi / 180)});
  const auto ring = ellipse_use({circle}, 2.0, ry, rz);
  EXPECT_NEAR(ring.swept_share * area, 20 * std::numbers::pi, 0.02 * 20 * std::numbers::pi);
  std::vector<std::vector<PlanePoint>> arcs(3);
  for (int i = 0; i <= 360; ++i) {
    const int k = std::min(i / 120, 2);
    arcs[k].push_back(circle[i]);
    if (i == 120 || i == 240) arcs[k - 1].push_back(circle[i]);  // the arcs meet there
  }
  const auto sectors = ellipse_use(arcs, 2.0, ry, rz);
  EXPECT_NEAR(sectors.swept_share, ring.swept_share, 1e-12);
  // Swept twice: the disc of radius b/2 around each of the three meeting points (both arcs
  // pass through it), 3π m², to the grid's resolution.
  EXPECT_NEAR(sectors.overlap_share * area, 3 * std::numbers::pi, 0.05 * 3 * std::numbers::pi);
  // Outside the ellipse nothing counts; invalid axes give "not computed".
  EXPECT_EQ(ellipse_use({line(30, 0, 40, 0)}, 1.0, ry, rz).swept_share, 0.0);
  EXPECT_FALSE(ellipse_use({circle}, 2.0, 0.0, rz).computed);
  EXPECT_TRUE(std::isnan(ellipse_use({circle}, 2.0, ry, -1).swept_share));
}
}  // namespace
