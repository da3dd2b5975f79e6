// The power curve's predicted step (docs/powercurve.md "Predicted step"): its start point, the
// secant through two solutions in SI units, by hand; and the rule that keeps or rejects the
// step's point, each rejection on its own.
#include <gtest/gtest.h>

#include "awefarm/core/error.hpp"
#include "awefarm/drivers/powercurve_run.hpp"

namespace awefarm::drivers {
namespace {

study::NlpPoint point(std::vector<double> w, double scale) {
  study::NlpPoint p;
  p.scales.assign(w.size(), scale);
  p.lambda.assign(2, 1.0);
  p.z_l.assign(w.size(), 0.5);
  p.z_u.assign(w.size(), 0.5);
  p.w_si = std::move(w);
  p.architecture = "dual";
  p.n_intervals = 40;
  p.degree = 4;
  return p;
}

// 12 m/s from the optima at 11 (near) and 10 m/s (far): T, R, θe [rad] of case B's curve.
TEST(PowercurvePredictor, StartIsTheSecantOfThePrimalPointsInSiUnits) {
  const auto near = point({0.97, 18.63, 0.8168}, 2.0);
  const auto far = point({1.00, 18.09, 0.8133}, 3.0);
  const auto p = predicted_start(near, 11, far, 10, 12);
  ASSERT_EQ(p.w_si.size(), 3u);
  EXPECT_NEAR(p.w_si[0], 0.94, 1e-12);    // 0.97 + (0.97 − 1.00)
  EXPECT_NEAR(p.w_si[1], 19.17, 1e-12);   // 18.63 + 0.54
  EXPECT_NEAR(p.w_si[2], 0.8203, 1e-12);  // 0.8168 + 0.0035
  EXPECT_EQ(p.scales, near.scales);       // the neighbour's scales
  EXPECT_TRUE(p.lambda.empty());          // a primal start: no multipliers
  EXPECT_EQ(p.z_l, std::vector<double>(3, 0.0));
  EXPECT_EQ(p.architecture, "dual");
  EXPECT_EQ(p.n_intervals, 40);
  // Downward, 5 m/s from 6 (near) and 7: the same arithmetic with s = (5 − 6)/(6 − 7) = 1.
  const auto q = predicted_start(far, 6, near, 7, 5);
  EXPECT_NEAR(q.w_si[1], 18.09 + (18.09 - 18.63), 1e-12);
  auto other = far;
  other.n_intervals = 10;
  EXPECT_THROW(predicted_start(near, 11, other, 10, 12), InputError);
}

study::PowerCurvePoint operating(double pd, double radius) {
  study::PowerCurvePoint p;
  p.converged = true;
  p.status = "converged";
  p.average_power = 7e4;
  p.power_density = pd;
  p.radius = radius;
  p.verified = true;
  return p;
}

TEST(PowercurvePredictor, KeepsAConvergedVerifiedPointNearThePrediction) {
  // 16 m/s of case B: PD 72.52 against the secant's 73.47 (0.987 of it), R 20.72 m from 20.58.
  EXPECT_TRUE(check_predicted(operating(72.52, 20.72), 73.47, 20.58).accepted);
  // Above the prediction: a convex PD(u) (the lower side of the curve).
  EXPECT_TRUE(check_predicted(operating(1.56, 19.9), 0.5, 18.1).accepted);
  // A prediction ≤ 0 (extrapolated below zero) leaves the PD rule out.
  EXPECT_TRUE(check_predicted(operating(0.8, 19.0), -0.3, 18.1).accepted);
  auto unverified = operating(72.52, 20.72);
  unverified.verified.reset();  // not run: no reason to reject
  EXPECT_TRUE(check_predicted(unverified, 73.47, 20.58).accepted);
}

TEST(PowercurvePredictor, RejectsEachWayOfLosingTheOrbit) {
  auto failed = operating(72.5, 20.7);
  failed.converged = false;
  failed.status = "User_Requested_Stop in stage 'objective'";  // stopped by the watch
  const auto f = check_predicted(failed, 73.47, 20.58);
  EXPECT_FALSE(f.accepted);
  EXPECT_EQ(f.reason, failed.status);
  auto no_power = operating(72.5, 20.7);
  no_power.average_power = 0;
  EXPECT_FALSE(check_predicted(no_power, 73.47, 20.58).accepted);
  auto unverified = operating(72.5, 20.7);
  unverified.verified = false;
  EXPECT_FALSE(check_predicted(unverified, 73.47, 20.58).accepted);
  // The degenerate orbit: PD → 0, R → ∞.
  const double share = kPredictedMinPdShare, ratio = kPredictedMaxRadiusRatio;
  EXPECT_FALSE(check_predicted(operating(share * 73.47 * 0.999, 20.7), 73.47, 20.58).accepted);
  EXPECT_TRUE(check_predicted(operating(share * 73.47 * 1.001, 20.7), 73.47, 20.58).accepted);
  EXPECT_FALSE(check_predicted(operating(73.0, ratio * 20.58 * 1.001), 73.47, 20.58).accepted);
  EXPECT_FALSE(check_predicted(operating(1e-3, 1236), 29.2, 18.6).accepted);
}

}  // namespace
}  // namespace awefarm::drivers
