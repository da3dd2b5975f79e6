// Issue 6: the radii of a Pareto sweep and the trend check of its front (study/pareto.hpp).
#include "awefarm/study/pareto.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "awefarm/core/error.hpp"

namespace {
using namespace awefarm::study;

TEST(Pareto, RadiiSpecForms) {
  auto s = parse_radii("20:30:5");
  EXPECT_EQ(s.kind, RadiiSpec::Kind::kList);
  // R* = 22: 20 is below the PD optimum and not on the front.
  EXPECT_EQ(sweep_radii(s, 22.0), (std::vector<double>{25.0, 30.0}));
  s = parse_radii("4");
  ASSERT_EQ(s.kind, RadiiSpec::Kind::kCount);
  const auto c = sweep_radii(s, 10.0);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0], 10.0 * std::pow(3.0, 0.25), 1e-12);
  EXPECT_NEAR(c.back(), 30.0, 1e-12);
  s = parse_radii("auto");
  const auto a = sweep_radii(s, 10.0);
  ASSERT_EQ(a.size(), 30u);
  EXPECT_NEAR(a[0], 11.5, 1e-12);
  for (std::size_t i = 1; i < a.size(); ++i) EXPECT_GT(a[i], a[i - 1]);
}

TEST(Pareto, RadiiAsACommaList) {
  const auto s = parse_radii("20,25.5,40");
  ASSERT_EQ(s.kind, RadiiSpec::Kind::kValues);
  // R* = 22: 20 is below the PD optimum and not on the front; the others are kept as given.
  EXPECT_EQ(sweep_radii(s, 22.0), (std::vector<double>{25.5, 40.0}));
}

TEST(Pareto, BadRadiiNameTheOption) {
  for (const char* t :
       {"", "0", "101", "x", "1:2", "1:2:3:4", "0:5:1", "5:4:1", "1:5:0", "1:5:-1", "1:1e9:1e-3",
        "a:b:c", "20,", ",20", "20,,30", "30,20", "20,20", "0,5", "20,x"}) {
    try {
      (void)parse_radii(t);
      ADD_FAILURE() << "accepted " << t;
    } catch (const awefarm::InputError& e) {
      EXPECT_EQ(e.field(), "radii") << e.what();  // the option's key; the CLI shows --radii
    }
  }
}

TEST(Pareto, TrendCheckFindsAViolation) {
  auto pt = [](double r, double pd, double p, bool ok = true) {
    ParetoPoint x;
    x.radius = r;
    x.power_density = pd;
    x.average_power = p;
    x.converged = ok;
    return x;
  };
  EXPECT_EQ(check_front_trends({pt(30, 5, 20), pt(20, 7, 11), pt(40, 3, 25)}), "");
  EXPECT_NE(check_front_trends({pt(20, 7, 11), pt(30, 7.5, 20)}).find("PD rises"),
            std::string::npos);
  EXPECT_NE(check_front_trends({pt(20, 7, 11), pt(30, 5, 10)}).find("P falls"), std::string::npos);
  // A failed point does not count.
  EXPECT_EQ(check_front_trends({pt(20, 7, 11), pt(25, 9, 1, false), pt(30, 5, 20)}), "");
}

}  // namespace
