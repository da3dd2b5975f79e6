// The paper's flight-cylinder, no-overlap, power-density and induction formulas against hand
// calculations (paper eqs. (11)–(17), Sec. III-B; docs/model-formulation.md §8, §9).
#include "awefarm/model/flight_cylinder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "awefarm/ad/function.hpp"
#include "awefarm/model/induction.hpp"

namespace awefarm::model {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FlightCylinder, PointOnTheAxisAndAcrossIt) {
  // θe = 30°: a point on the cylinder axis (q = s (cos θe, 0, sin θe)) has ŷ = ẑ = 0; the point
  // 10 m "above" the axis, perpendicular to it in the x–z plane, has ẑ = 10.
  const double te = kPi / 6;
  const auto on = cylinder_point(400 * std::cos(te), 0.0, 400 * std::sin(te), te);
  EXPECT_NEAR(on.y, 0.0, 1e-12);
  EXPECT_NEAR(on.z, 0.0, 1e-12);
  const auto up = cylinder_point(400 * std::cos(te) - 10 * std::sin(te), -3.0,
                                 400 * std::sin(te) + 10 * std::cos(te), te);
  EXPECT_DOUBLE_EQ(up.y, -3.0);
  EXPECT_NEAR(up.z, 10.0, 1e-12);
}

TEST(FlightCylinder, EllipseAxesOfBothMargins) {
  // R = 20 m, θe = 30° (sin = 1/2), b = 5.5 m.
  const auto paper = ellipse_axes(20.0, kPi / 6, 5.5, EllipseMargin::paper);
  EXPECT_NEAR(paper.y, 17.25, 1e-12);  // 20 − 2.75
  EXPECT_NEAR(paper.z, 7.25, 1e-12);   // 10 − 2.75
  const auto aw = ellipse_axes(20.0, kPi / 6, 5.5, EllipseMargin::awebox);
  EXPECT_NEAR(aw.y, 14.5, 1e-12);  // 20 − 5.5
  EXPECT_NEAR(aw.z, 7.25, 1e-12);  // 14.5 / 2
}

TEST(FlightCylinder, EllipseRowIsZeroOnTheBoundaryAndNegativeInside) {
  const EllipseAxes<double> a{17.25, 7.25};
  EXPECT_NEAR(ellipse_row(CylinderPoint<double>{17.25, 0.0}, a), 0.0, 1e-12);
  EXPECT_NEAR(ellipse_row(CylinderPoint<double>{0.0, -7.25}, a), 0.0, 1e-12);
  // (ŷ, ẑ) = (R̂_y, R̂_z)/√2 lies on the boundary too.
  EXPECT_NEAR(ellipse_row(CylinderPoint<double>{17.25 / std::sqrt(2.0), 7.25 / std::sqrt(2.0)}, a),
              0.0, 1e-12);
  EXPECT_NEAR(ellipse_row(CylinderPoint<double>{0.0, 0.0}, a), -1.0, 1e-15);
  EXPECT_GT(ellipse_row(CylinderPoint<double>{0.0, 7.3}, a), 0.0);
}

TEST(FlightCylinder, NoOverlapHalfPlane) {
  // φ0 = 0: the half plane is ẑ ≥ 0; φ0 = π/2: ŷ ≤ 0 (h = −ŷ).
  EXPECT_DOUBLE_EQ(no_overlap_value(CylinderPoint<double>{4.0, 3.0}, 0.0), 3.0);
  EXPECT_NEAR(no_overlap_value(CylinderPoint<double>{4.0, 3.0}, kPi / 2), -4.0, 1e-12);
  // The two kites of a pair at opposite points of the section have opposite values.
  const double phi0 = 0.3;
  EXPECT_NEAR(no_overlap_value(CylinderPoint<double>{4.0, 3.0}, phi0),
              -no_overlap_value(CylinderPoint<double>{-4.0, -3.0}, phi0), 1e-15);
}

TEST(FlightCylinder, PowerDensityOfTableIRowD) {
  // Paper Table I, case D: P̄ = 347.6 kW, R = 96.0 m → PD = 8.4 W/m² (printed precision).
  EXPECT_NEAR(power_density(347.6e3, 96.0, kPaperPackingDensity), 8.4, 0.005);
  // Doubling the radius quarters the density; the packing density scales it linearly.
  EXPECT_NEAR(power_density(1000.0, 20.0, 1.0) / power_density(1000.0, 40.0, 1.0), 4.0, 1e-12);
}

TEST(Induction, BalanceVanishesAtTheBetzFactorOfTheForce) {
  // I_F = 1200 N s over T = 4 s gives F̄ = 300 N; with I_A = 1000 N the balance holds where
  // 4a(1 − a) = 0.3, i.e. a = (1 − √0.7)/2.
  const double a = (1 - std::sqrt(0.7)) / 2;
  EXPECT_NEAR(induction_balance(1200.0, 4.0, a, 1000.0), 0.0, 1e-10);
  EXPECT_NEAR(induction_balance(1200.0, 4.0, 0.0, 1000.0), 300.0, 1e-12);
  EXPECT_NEAR(induction_balance(1200.0, 4.0, 0.5, 1000.0), -700.0, 1e-12);
}

TEST(FlightCylinder, TemplatesRecordOnTheTape) {
  // The same functions build the model's constraint rows on ad::Var.
  ad::Recorder rec;
  const std::vector<double> x0 = {20.0, kPi / 6};
  auto v = rec.independent(x0);
  const auto ax = ellipse_axes(v[0], v[1], 5.5, EllipseMargin::paper);
  auto f = rec.finish({ax.y, ax.z});
  std::vector<double> out(2);
  const std::vector<double> x = {30.0, kPi / 2};
  auto ws = f.make_workspace();
  f.eval(x, out, ws);
  EXPECT_NEAR(out[0], 27.25, 1e-12);
  EXPECT_NEAR(out[1], 27.25, 1e-12);
}

}  // namespace
}  // namespace awefarm::model
