#include "awefarm/study/circle_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "awefarm/core/error.hpp"

namespace awefarm::study {
namespace {

void expect_valid(const CirclePacking& p, int n) {
  ASSERT_EQ(static_cast<int>(p.centers.size()), n);
  const double r = p.circle_diameter / 2, big = p.park_diameter / 2;
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(p.centers[i].norm() + r, big) << "circle " << i << " leaves the park";
    for (int j = i + 1; j < n; ++j)
      EXPECT_GE((p.centers[i] - p.centers[j]).norm(), 2 * r) << "circles " << i << ", " << j;
  }
  EXPECT_GE(p.min_gap, 0.0);
  EXPECT_GE(p.min_boundary_gap, 0.0);
  EXPECT_NEAR(p.density, n * std::pow(p.circle_diameter / p.park_diameter, 2), 1e-12);
}

TEST(CirclePacking, PaperFigureOneThirtyUnitsAtSixteenPercent) {
  // Fig. 1: N = 30, d/D = 0.16, density 0.768 (best known: d/D = 0.1613 for 30 circles).
  const auto p = pack_circles(30, 160.0, 1000.0);
  expect_valid(p, 30);
  EXPECT_NEAR(p.density, 0.768, 1e-12);
}

TEST(CirclePacking, SizingRuleLayoutsAreValid) {
  // The farm sizing rule N = ρ_circle D²/d² with ρ_circle = 0.7: the packer finds a layout of
  // N non-overlapping circles inside the park (checked geometrically by expect_valid) for small
  // and large N.
  for (int n : {7, 19, 50, 200, 1000})
    expect_valid(pack_circles(n, 1000.0 * std::sqrt(0.7 / n), 1000.0), n);
}

TEST(CirclePacking, KnownOptimalPackingsBoundWhatFits) {
  // Proven optimal packings of n equal circles in a circle (D/d): n = 2: 2; n = 3:
  // 1 + 2/√3 = 2.1547; n = 7: 3 (hexagon around a centre). Slightly smaller circles fit, slightly
  // larger ones cannot (an InputError, not a silently overlapping layout).
  struct Known {
    int n;
    double ratio;
  };
  for (const Known k : {Known{2, 2.0}, Known{3, 1.0 + 2.0 / std::sqrt(3.0)}, Known{7, 3.0}}) {
    const double d_opt = 1000.0 / k.ratio;
    expect_valid(pack_circles(k.n, 0.98 * d_opt, 1000.0), k.n);
    EXPECT_THROW(pack_circles(k.n, 1.02 * d_opt, 1000.0, {.restarts = 20}), InputError) << k.n;
  }
}

TEST(CirclePacking, ReproducibleWithSeed) {
  const auto a = pack_circles(19, 200.0, 1000.0);
  const auto b = pack_circles(19, 200.0, 1000.0);
  for (int i = 0; i < 19; ++i) EXPECT_EQ(a.centers[i], b.centers[i]);
}

TEST(CirclePacking, ImpossibleDensityIsAnInputError) {
  // Two circles of diameter 0.6 D cannot fit in the park; the sizing rule with ρ_circle = 0.7
  // asks for exactly that (d = D √(0.7/2) = 0.59 D): it is an approximation for large N only.
  EXPECT_THROW(pack_circles(2, 600.0, 1000.0, {.restarts = 5}), InputError);
  EXPECT_THROW(pack_circles(2, 1000.0 * std::sqrt(0.35), 1000.0, {.restarts = 20}), InputError);
  // A single unit fills the park exactly.
  expect_valid(pack_circles(1, 1000.0, 1000.0), 1);
  // Above the hexagonal density.
  EXPECT_THROW(pack_circles(100, 100.0, 1000.0), InputError);
  EXPECT_THROW(pack_circles(0, 100.0, 1000.0), InputError);
  EXPECT_THROW(pack_circles(3, -1.0, 1000.0), InputError);
}

// Issue 11 item 1: the lattice start used to hold (2·ceil(1.5/a) + 5)² points (an int overflow
// and a segfault for d/D = 1e-12, 88 million points for d/D = 1.6e-4); it is O(N) now.
TEST(CirclePackingBounds, TinyCirclesInAHugeParkPackAtOnce) {
  const auto p = pack_circles(30, 1e-3, 1000.0);  // d/D = 1e-6, the smallest accepted
  expect_valid(p, 30);
  EXPECT_EQ(p.restarts_used, 1);  // the hexagonal start is already overlap-free
}

TEST(CirclePackingBounds, RatiosBelowTheLimitAndTooManyCirclesAreRefused) {
  try {
    (void)pack_circles(30, 1e-9, 1000.0);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "farm.layout.unit_diameter");
  }
  try {
    (void)pack_circles(kMaxPackedCircles + 1, 1.0, 1e5);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "farm.layout.unit_count");
  }
}

}  // namespace
}  // namespace awefarm::study
