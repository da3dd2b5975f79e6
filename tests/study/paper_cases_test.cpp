// Issue 5: case B (M-AWES, b = 5.5 m) of the paper's Table I on a coarse grid (10 intervals
// instead of 40, for CI time) converges and its numbers stay where they were measured; the
// distance to the published values is printed. The full grid runs with `awefarm table`.
#include "awefarm/study/paper_cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "awefarm/model/flight_cylinder.hpp"

namespace awefarm::study {
namespace {

TEST(PaperCases, TableValuesAndIdentity) {
  // model::power_density (the one implementation of PD = ρ_circle P̄/(π R²)) reproduces the
  // published PD of every row from its published P̄ and R, to the printed precision.
  for (const auto& r : paper_table()) {
    const double pd = model::power_density(r.power_kw * 1e3, r.radius, model::kPaperPackingDensity);
    EXPECT_NEAR(pd, r.power_density, 0.06 + 0.01 * r.power_density) << r.label;
  }
  EXPECT_THROW(paper_row('F'), InputError);
  EXPECT_EQ(paper_case('E').fixed_radius.value_or(0), 30.4);
  EXPECT_EQ(paper_case('B').ocp.n_intervals, 40);
  EXPECT_EQ(paper_case('A').ocp.n_intervals, 100);
  EXPECT_EQ(paper_case('D').span, 26.0);
  // Every value the paper's Sec. IV-A states is the default of every case (docs/paper.md): tether
  // stress safety factor 3, 100 m above the ground, l_t <= 700 m, 0 <= a <= 0.5, and the angle
  // between tether and the aircraft's up axis below 90° (its "roll and pitch < 90°").
  for (const auto& r : paper_table()) {
    const auto p = paper_case(r.label);
    const auto& b = p.system.options.bounds;
    EXPECT_EQ(p.system.tether.stress_safety_factor, 3.0) << r.label;
    EXPECT_TRUE(p.system.options.tether_stress) << r.label;
    EXPECT_EQ(b.z_min, 100.0) << r.label;
    EXPECT_EQ(b.l_t_max, 700.0) << r.label;
    EXPECT_EQ(b.a_min, 0.0) << r.label;
    EXPECT_EQ(b.a_max, 0.5) << r.label;
    EXPECT_DOUBLE_EQ(b.rotation_max_angle, std::numbers::pi / 2) << r.label;
  }
}

TEST(PaperCases, CaseBCoarseConvergesToItsRegressionValues) {
  const auto sol = solve_orbit(paper_case('B', 10));
  ASSERT_TRUE(sol.succeeded) << sol.homotopy.stages.back().name << ": "
                             << sol.homotopy.stages.back().status_name;
  const auto& p = paper_row('B');
  std::printf(
      "case B (10 intervals): PD %.2f MW/km2 (paper %.1f, %+.0f %%), P %.2f kW (paper %.1f, "
      "%+.0f %%), R %.1f m (paper %.1f, %+.0f %%), a %.3f (paper %.2f), theta_e %.1f deg; "
      "%d iterations, %.0f s\n",
      sol.power_density, p.power_density, 100 * (sol.power_density / p.power_density - 1),
      sol.average_power / 1e3, p.power_kw, 100 * (sol.average_power / 1e3 / p.power_kw - 1),
      sol.radius, p.radius, 100 * (sol.radius / p.radius - 1), sol.induction, p.induction,
      sol.elevation * 180 / std::numbers::pi, sol.homotopy.total_iterations(), sol.solve_time);
  // Independent checks on the solution (re-evaluated, not from the solver).
  EXPECT_LT(sol.max_path_violation, 1e-6) << sol.worst_path_constraint;
  EXPECT_LT(sol.max_bound_violation, 1e-6);
  // The objective and the induction relation re-evaluated by quadrature from the grid (not from
  // the solver's integral variables).
  EXPECT_NEAR(sol.check_average_power, sol.average_power, 1e-6 * sol.average_power);
  EXPECT_NEAR(sol.check_power_density, sol.power_density, 1e-6 * sol.power_density);
  EXPECT_LT(sol.induction_residual, 1e-6);
  // The reel-out bands of the two wings (width b) overlap only near the no-overlap plane
  // (measured 12.7 % on 10 intervals with the anticollision distance of 3.3 b, 0.9 % with 5 b;
  // the no-overlap rows keep the aircraft centres apart, not their wing tips).
  std::printf("swept area %.0f m2, %.1f %% swept twice\n", sol.swept_area,
              100 * sol.swept_overlap_fraction);
  EXPECT_GT(sol.swept_area, 100.0);
  EXPECT_LT(sol.swept_overlap_fraction, 0.25);
  // A geometric consequence of three rows, not a row itself: the no-overlap half planes swap
  // between reel-out and reel-in, so the kite-to-kite line turns through half a turn per cycle
  // and is parallel to the ellipse's minor axis at some instant; both kites are inside the
  // ellipse then, so the anticollision distance f b fits only if 2 R̂_z ≥ f b
  // (docs/notes/reading-study.md, "Stage 3").
  const auto problem = paper_case('B', 10);
  const double f = problem.system.options.bounds.anticollision_factor;
  const auto axes =
      model::ellipse_axes(sol.radius, sol.elevation, problem.span, model::EllipseMargin::paper);
  std::printf("2 R_z = %.2f m, anticollision distance %.2f m\n", 2 * axes.z, f * problem.span);
  EXPECT_GE(2 * axes.z, f * problem.span * (1 - 1e-6));
  // Regression values measured at commit time with the reading of docs/paper.md (u_ref 7 m/s, no
  // 12 g limit, anticollision 3.3 b, kite-tether induction force, the paper's tether safety
  // factor 3; tolerances: local-optimum paths on other machines): PD 10.70 MW/km², P̄ 15.04 kW,
  // R 17.7 m, a 0.175, θe 45.7° (361 iterations; the same point in docs/notes/reading-study.md,
  // Stages 3 and 7).
  EXPECT_NEAR(sol.power_density, 10.70, 0.05 * 10.70);
  EXPECT_NEAR(sol.average_power / 1e3, 15.04, 0.05 * 15.04);
  EXPECT_NEAR(sol.radius, 17.7, 0.03 * 17.7);
  EXPECT_NEAR(sol.induction, 0.175, 0.01);
  EXPECT_NEAR(sol.elevation * 180 / std::numbers::pi, 45.7, 2.0);
}

}  // namespace
}  // namespace awefarm::study
