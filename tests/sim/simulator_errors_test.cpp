// Bad input to the simulator: the error type and a message that names the field, the value and
// the rule (CONTRIBUTING.md); IDAS failures as SolverError with the flag name and the time.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/physics/params.hpp"
#include "awefarm/sim/initial_state.hpp"
#include "awefarm/sim/simulator.hpp"

namespace awefarm::sim {
namespace {

using model::Architecture;
using model::ModelFunctions;
using model::SystemModel;
using model::SystemParams;

template <class E, class Fn>
std::string message_of(Fn fn) {
  try {
    fn();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "no exception";
}

#define EXPECT_MESSAGE(E, stmt, text)                                     \
  do {                                                                    \
    const std::string msg_ = message_of<E>([&] { stmt; });                \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message: " << msg_; \
  } while (0)

class SimulatorErrors : public ::testing::Test {
 protected:
  SimulatorErrors() : m_(Architecture::dual(), SystemParams{}), f_(ModelFunctions::record(m_)) {
    pt_ = initial_point(m_, f_, InitialState{});
    opt_.t_end = 0.2;
    opt_.output_step = 0.1;
  }
  double& x(int off, int i = 0) { return pt_[m_.layout().off_x() + off + i]; }
  double& th(int off) { return pt_[m_.layout().off_theta() + off]; }
  SystemModel m_;
  ModelFunctions f_;
  std::vector<double> pt_;
  SimulationOptions opt_;
};

TEST_F(SimulatorErrors, TheDefaultPointSimulates) {
  const auto tr = simulate(m_, f_, pt_, {}, opt_);
  EXPECT_EQ(tr.size(), 3);
  EXPECT_TRUE(tr.x.allFinite() && tr.outputs.allFinite());
}

TEST_F(SimulatorErrors, InconsistentInitialStateNamesTheInvariantAndItsSize) {
  const auto& o = m_.offsets();
  auto p = pt_;
  std::swap(p, pt_);
  x(o.q[1], 2) += 2.0;  // main tether 2 m·sin(el) longer than l_t
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "initial_state.c10 = ");
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "must be ≈ 0: |c|/ℓ² = ");
  pt_ = p;
  x(o.q[3], 0) += 0.5;  // secondary tether 31 off its sphere
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "initial_state.c31 = ");
  pt_ = p;
  x(o.dq[2], 0) += 3.0;  // velocity with a component along tether 21 (ċ ≠ 0)
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "initial_state.dc21 = ");
  pt_ = p;
  x(o.dl_t) += 1.0;  // reel speed inconsistent with the radial speed of node 1
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "initial_state.dc10 = ");
  pt_ = p;
  for (int i = 3; i < 6; ++i) x(o.r[3], i) *= 1.01;  // column e2 of R31 1 % too long
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "initial_state.RtR_minus_I31[1,1]");
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_),
                 "must be orthonormal: max |RᵀR − I| = 0.0201");
  // A looser tolerance accepts the same state.
  opt_.invariant_tol = 0.05;
  EXPECT_NO_THROW(simulate(m_, f_, pt_, {}, opt_));
}

TEST_F(SimulatorErrors, NonPhysicalParametersAreInputErrors) {
  const auto& o = m_.offsets();
  const auto p = pt_;
  th(o.diam_t) = 0.0;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_),
                 "theta.diam_t = 0: main-tether diameter must be > 0 [m]");
  pt_ = p;
  th(o.diam_s) = -0.001;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "theta.diam_s = -0.001");
  pt_ = p;
  th(o.l_s) = 0.0;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "theta.l_s = 0");
  pt_ = p;
  th(o.a) = 1.0;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "theta.a = 1: induction factor");
  pt_ = p;
  x(o.omega[2], 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_),
                 "initial_point.x.omega21[1] = nan: must be finite");
  pt_.pop_back();
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, opt_), "expected layout().point_size()");
  // Impossible aircraft or tether data are rejected when the model is built (physics
  // validate()), before any simulation: negative span, zero tether diameter.
  EXPECT_MESSAGE(InputError, physics::upscale(physics::ap2(), -3.0), "= -3");
  SystemParams bad;
  bad.tether.diameter = 0.0;
  EXPECT_MESSAGE(InputError, SystemModel(Architecture::single(), bad), "tether.diameter = 0");
  // The same through the initial-state builder.
  InitialState s;
  s.diam_t = 0.0;
  EXPECT_MESSAGE(InputError, initial_point(m_, f_, s), "tether.diameter = 0: must be > 0 [m]");
}

TEST_F(SimulatorErrors, BadOptionsAndControls) {
  auto o = opt_;
  o.t_end = -1;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, o), "simulation.t_end = -1: must be >");
  o = opt_;
  o.rtol = 0;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, o), "simulation.rtol = 0");
  o = opt_;
  o.output_step = 0;
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, o), "simulation.output_step = 0");
  const int nu = m_.layout().u.size();
  const std::vector<double> u(nu, 0.0);
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, Controls::constant({1.0, 2.0}), opt_),
                 "controls.values[0] = 2 entries: expected n_u = 19 entries");
  EXPECT_MESSAGE(InputError,
                 simulate(m_, f_, pt_, Controls::piecewise_constant({0.0, 0.0}, {u, u}), opt_),
                 "controls.times[1] = 0: must be > controls.times[0]");
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, Controls::piecewise_constant({0.1}, {u}), opt_),
                 "controls.times[0] = 0.1: must be <= the start time 0");
  EXPECT_MESSAGE(InputError,
                 simulate(m_, f_, pt_, Controls::piecewise_constant({0.0}, {u, u}), opt_),
                 "controls.times = 1 entries");
  EXPECT_MESSAGE(InputError,
                 simulate(m_, f_, pt_, Controls::function([](double t, std::span<double> v) {
                            std::fill(v.begin(), v.end(), t > 0.05 ? NAN : 0.0);
                          }),
                          opt_),
                 "the control callback must return finite values");
}

TEST_F(SimulatorErrors, InconsistentDerivativesInCheckMode) {
  auto o = opt_;
  o.initial_conditions = InitialConditions::check;
  EXPECT_NO_THROW(simulate(m_, f_, pt_, {}, o));  // initial_point() solved (ẋ, z)
  pt_[m_.layout().off_z() + 1] *= 2;              // λ21 wrong
  EXPECT_MESSAGE(InputError, simulate(m_, f_, pt_, {}, o), "initial_point (xdot, z) = residual");
  // ... which `correct` (IDACalcIC) repairs: the result equals the consistent start.
  o.initial_conditions = InitialConditions::correct;
  const auto tr = simulate(m_, f_, pt_, {}, o);
  EXPECT_NEAR(tr.z(0, 1), pt_[m_.layout().off_z() + 1] / 2, 1e-6 * std::abs(tr.z(0, 1)));
}

TEST_F(SimulatorErrors, IdasFailuresAreSolverErrorsWithFlagAndTime) {
  auto o = opt_;
  o.t_end = 5;
  o.max_steps = 20;
  try {
    simulate(m_, f_, pt_, {}, o);
    ADD_FAILURE() << "no exception";
  } catch (const SolverError& e) {
    EXPECT_EQ(e.status(), "IDA_TOO_MUCH_WORK");
    EXPECT_NE(std::string(e.what()).find("failed at t = "), std::string::npos) << e.what();
  }
  // A control that makes the DAE blow up (a huge fictitious force with γ = 1) makes IDAS fail
  // (or the sample non-finite): a SolverError, never NaN output.
  auto p = pt_;
  p[m_.layout().off_p() + m_.offsets().gamma] = 1.0;
  std::vector<double> u(m_.layout().u.size(), 0.0);
  u[m_.offsets().f_fict[2]] = 1e300;
  o = opt_;
  try {
    const auto tr = simulate(m_, f_, p, Controls::constant(u), o);
    ADD_FAILURE() << "no exception, x finite: " << tr.x.allFinite();
  } catch (const SolverError& e) {
    EXPECT_FALSE(e.status().empty());
    EXPECT_NE(std::string(e.what()).find("t = "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace awefarm::sim
