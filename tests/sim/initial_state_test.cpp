// The compact initial state → a consistent DAE point (docs/model-formulation.md §5.6) with the
// requested geometry.
#include "awefarm/sim/initial_state.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace awefarm::sim {
namespace {

TEST(InitialState, DualPointIsConsistentWithTheRequestedGeometry) {
  model::SystemModel m(model::Architecture::dual(), model::SystemParams{});
  const auto f = model::ModelFunctions::record(m);
  InitialState s;
  s.tether_length = 350;
  s.elevation = 0.6;
  s.azimuth = -0.3;
  s.ground_speed = 4;
  s.heading = 1.0;
  s.reel_speed = 1.5;
  s.secondary_length = 25;
  s.cone_angle = 1.1;
  s.loop_rate = 1.2;
  s.angle_of_attack = 0.08;
  const auto pt = initial_point(m, f, s);
  std::vector<double> c(m.num_invariants()), r(m.num_residuals()), out(m.output_names().size());
  m.invariants(pt.data(), c.data());
  for (double ci : c) EXPECT_NEAR(ci, 0.0, 1e-9);
  auto ws = f.residual.make_workspace();
  f.residual.eval(pt, r, ws);
  for (double ri : r) EXPECT_NEAR(ri, 0.0, 1e-8);  // (ẋ, z) solved
  const auto& L = m.layout();
  const auto& o = m.offsets();
  const double* x = pt.data() + L.off_x();
  const Eigen::Vector3d q1(x[o.q[1]], x[o.q[1] + 1], x[o.q[1] + 2]);
  EXPECT_NEAR(q1.norm(), 350, 1e-9);
  EXPECT_NEAR(std::asin(q1.z() / q1.norm()), 0.6, 1e-12);
  EXPECT_NEAR(std::atan2(q1.y(), q1.x()), -0.3, 1e-12);
  EXPECT_DOUBLE_EQ(x[o.dl_t], 1.5);
  m.outputs(pt.data(), out.data());
  for (int k : {2, 3}) {
    const Eigen::Vector3d d(x[o.q[k]] - q1.x(), x[o.q[k] + 1] - q1.y(), x[o.q[k] + 2] - q1.z());
    EXPECT_NEAR(std::acos(d.dot(q1) / (d.norm() * q1.norm())), 1.1, 1e-9);  // cone half-angle
    // α of the output (docs/model-formulation.md §3.3: tan of the geometric angle) equals the
    // requested one.
    const int ia = 3 + 6 * (k - 2) + 1;
    EXPECT_EQ(m.output_names()[ia], "alpha" + m.architecture().label(k));
    EXPECT_NEAR(out[ia], std::tan(0.08), 1e-9);
  }
  // The kites are 180° apart on the circle.
  const Eigen::Vector3d d2(x[o.q[2]] - q1.x(), x[o.q[2] + 1] - q1.y(), x[o.q[2] + 2] - q1.z());
  const Eigen::Vector3d d3(x[o.q[3]] - q1.x(), x[o.q[3] + 1] - q1.y(), x[o.q[3] + 2] - q1.z());
  const Eigen::Vector3d e = q1.normalized();
  const Eigen::Vector3d p2 = d2 - d2.dot(e) * e, p3 = d3 - d3.dot(e) * e;
  EXPECT_NEAR(p2.normalized().dot(p3.normalized()), -1.0, 1e-12);
}

TEST(InitialState, InvalidValuesNameTheField) {
  model::SystemModel m(model::Architecture::single(), model::SystemParams{});
  const auto f = model::ModelFunctions::record(m);
  InitialState s;
  s.tether_length = -1;
  EXPECT_THROW(initial_point(m, f, s), InputError);
  s = {};
  s.induction = 1.2;
  try {
    initial_point(m, f, s);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "initial.induction");
  }
  s = {};
  std::vector<double> u(3, 0.0);
  EXPECT_THROW(initial_point(m, f, s, u), InputError);
}

}  // namespace
}  // namespace awefarm::sim
