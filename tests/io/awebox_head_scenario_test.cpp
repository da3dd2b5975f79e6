// scenarios/awebox_head_dual.toml: the dual-aircraft PD problem with public awebox's own option
// set (docs/paper.md, "Same problem, same answer"). awebox's optimum of this problem, from its own
// run on 40 intervals (docs/ocp-formulation.md §11): average power 2.8 kW, R 19.4 m, a 0.218,
// period 0.93 s. On a 10-interval grid awefarm must land within 10 % of each (measured at commit
// time: 2.871 kW, 19.1 m, 0.223, 0.92 s); the paper grid is checked by bench/awebox_head_bench.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/study/orbit.hpp"

namespace {

TEST(AweboxHeadDual, CoarseGridLandsOnAweboxOptimum) {
  auto problem = awefarm::io::load_orbit_scenario(std::string(AWEFARM_SOURCE_DIR) +
                                                  "/scenarios/awebox_head_dual.toml");
  problem.ocp.n_intervals = 10;
  problem.coarse_intervals = 0;  // the whole homotopy on the 10-interval grid
  const auto sol = awefarm::study::solve_orbit(problem);
  ASSERT_TRUE(sol.succeeded);
  auto within = [](double value, double awebox, double rel) {
    return std::abs(value / awebox - 1.0) <= rel;
  };
  EXPECT_PRED3(within, sol.average_power, 2.8e3, 0.10);
  EXPECT_PRED3(within, sol.radius, 19.4, 0.10);
  EXPECT_PRED3(within, sol.induction, 0.218, 0.10);
  EXPECT_PRED3(within, sol.period, 0.93, 0.10);
  // The orbit is on the tether-length bound at the end of reel-out (as the paper reports for its
  // M-AWES) and the induction relation holds on the grid.
  EXPECT_NEAR(sol.l_t_max, problem.system.options.bounds.l_t_max, 0.5);
  EXPECT_LT(sol.induction_residual, 1e-8);
}

}  // namespace
