// The a-posteriori swept-area overlap check (paper Sec. III-B) on paths with a known answer.
#include "awefarm/study/swept_area.hpp"

#include <gtest/gtest.h>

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
  const double twice = 0.5 * std::numbers::pi * (22.5 * 22.5 - 17.5 * 17.5) + std::numbers::pi * 6.25;
  EXPECT_NEAR(r.overlap_area, twice, 0.01 * twice);
}

}  // namespace
