// The built-in Ampyx AP2 (docs/physics.md "Aircraft data file"): the numbers of
// data/aircraft/ap2.toml written as a struct, so that physics reads no file format.
// tests/io/aircraft_file_test.cpp checks that io::parse_aircraft_toml reading that file gives
// this struct exactly; change both together.

#include <numbers>

#include "awefarm/physics/params.hpp"

namespace awefarm::physics {

namespace {

// The data file gives angles in degrees; the parser converts them as d · (π/180), and so does
// this table (the same double operations, hence the same bits).
constexpr double kDegToRad = std::numbers::pi / 180.0;

std::array<double, 3> deg_to_rad(const std::array<double, 3>& d) {
  return {d[0] * kDegToRad, d[1] * kDegToRad, d[2] * kDegToRad};
}

AircraftParams make_ap2() {
  AircraftParams ac;
  ac.name = "Ampyx AP2";

  // [geometry]
  ac.b_ref = 5.5;                 // wing span [m]
  ac.s_ref = 3.0;                 // wing reference area [m^2]
  ac.c_ref = 0.5454545454545454;  // reference chord [m] (= s_ref / b_ref)

  // [mass]: m_k from the data (Malz et al. 2019), m_ref_upscaling from the paper text (Sec. III-A)
  ac.m_k = 36.8;
  ac.m_ref_upscaling = 36.5;
  ac.j << 25.0, 0.0, 0.47,  //
      0.0, 32.0, 0.0,       //
      0.47, 0.0, 56.0;      // inertia tensor, body frame [kg m^2]

  // [control_surfaces], order [aileron, elevator, rudder]
  ac.delta_max_data = deg_to_rad({5.0, 10.0, 5.0});
  ac.delta_max_settings = deg_to_rad({20.0, 30.0, 30.0});
  ac.delta_limits = DeflectionLimitSet::ap2_settings;
  ac.ddelta_max = {2.0, 2.0, 2.0};  // [rad/s]

  // [aero_validity]
  ac.alpha_min = -6.0 * kDegToRad;
  ac.alpha_max = 9.0 * kDegToRad;
  ac.beta_min = -20.0 * kDegToRad;
  ac.beta_max = 20.0 * kDegToRad;

  // [aero]
  ac.moment_factor = 1.0;

  // [stability_derivatives]: C += input · Σ_k list[k] α^k (docs/model-formulation.md §3.5)
  using C = AeroCoefficient;
  using I = AeroInput;
  auto& s = ac.stab;
  s(C::cx, I::one) = {-0.0293};
  s(C::cx, I::alpha) = {0.4784, 2.5549};
  s(C::cx, I::q) = {-0.6029, 4.4124};
  s(C::cx, I::delta_e) = {-0.0106, 0.1115};

  s(C::cy, I::beta) = {-0.1855, -0.0299, 0.0936};
  s(C::cy, I::p) = {-0.1022, -0.0140, 0.0496};
  s(C::cy, I::r) = {0.1694, 0.1368};
  s(C::cy, I::delta_a) = {-0.0514, -0.0024, 0.0579};
  s(C::cy, I::delta_r) = {0.10325, 0.0268, -0.1036};

  s(C::cz, I::one) = {-0.5526};
  s(C::cz, I::alpha) = {-5.0676, 5.7736};
  s(C::cz, I::q) = {-7.5560, 0.1251, 6.1486};
  s(C::cz, I::delta_e) = {-0.315, -0.0013, 0.2923};

  s(C::cl, I::beta) = {-0.0630, -0.0003, 0.0312};
  s(C::cl, I::p) = {-0.5632, -0.0247, 0.2813};
  s(C::cl, I::r) = {0.1811, 0.6448};
  s(C::cl, I::delta_a) = {-0.2489, -0.0087, 0.2383};
  s(C::cl, I::delta_r) = {0.00436, -0.0013};

  s(C::cm, I::one) = {-0.0307};
  s(C::cm, I::alpha) = {-0.6027};
  s(C::cm, I::q) = {-11.3022, -0.0026, 5.2885};
  s(C::cm, I::delta_e) = {-1.0427, -0.0061, 0.9974};

  s(C::cn, I::beta) = {0.0577, -0.0849};
  s(C::cn, I::p) = {-0.0565, -0.9137};
  s(C::cn, I::r) = {-0.0553, 0.0290, 0.0257};
  s(C::cn, I::delta_a) = {0.01903, -0.1147};
  s(C::cn, I::delta_r) = {-0.0404, -0.0117, 0.04089};

  ac.validate();
  return ac;
}

}  // namespace

const AircraftParams& ap2() {
  static const AircraftParams kAp2 = make_ap2();
  return kAp2;
}

}  // namespace awefarm::physics
