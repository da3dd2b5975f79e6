#include "awefarm/io/aircraft_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/physics/params.hpp"

namespace awefarm::io {
namespace {

using physics::AeroCoefficient;
using physics::AeroInput;
using physics::AircraftParams;

const std::string kAp2Path = std::string(AWEFARM_DATA_DIR) + "/aircraft/ap2.toml";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The text of data/aircraft/ap2.toml with the first occurrence of `from` replaced by `to`.
std::string ap2_with(const std::string& from, const std::string& to) {
  std::string text = read_file(kAp2Path);
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_aircraft_toml(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

// physics::ap2() is written in code (src/physics/ap2.cpp); the data file is the schema's example
// and the numbers' documented source. Both must hold the same aircraft, to the last bit.
TEST(AircraftFile, DataFileGivesTheBuiltInAp2) {
  EXPECT_EQ(load_aircraft_toml(kAp2Path), physics::ap2());
}

TEST(AircraftFile, Ap2Numbers) {  // the numbers of the data file, read back
  const AircraftParams ac = load_aircraft_toml(kAp2Path);
  EXPECT_EQ(ac.name, "Ampyx AP2");
  EXPECT_EQ(ac.b_ref, 5.5);
  EXPECT_EQ(ac.s_ref, 3.0);
  EXPECT_DOUBLE_EQ(ac.c_ref, 3.0 / 5.5);
  EXPECT_EQ(ac.m_k, 36.8);
  EXPECT_EQ(ac.m_ref_upscaling, 36.5);
  EXPECT_EQ(ac.j(0, 0), 25.0);
  EXPECT_EQ(ac.j(1, 1), 32.0);
  EXPECT_EQ(ac.j(2, 2), 56.0);
  EXPECT_EQ(ac.j(0, 2), 0.47);
  EXPECT_NEAR(ac.alpha_max, 0.15707963267948966, 1e-16);
  EXPECT_NEAR(ac.alpha_min, -0.10471975511965978, 1e-16);
  EXPECT_NEAR(ac.beta_max, 0.3490658503988659, 1e-16);
  EXPECT_NEAR(ac.beta_min, -0.3490658503988659, 1e-16);
  EXPECT_EQ(ac.moment_factor, 1.0);
  EXPECT_EQ(ac.stab(AeroCoefficient::cx, AeroInput::alpha), (std::vector<double>{0.4784, 2.5549}));
  EXPECT_EQ(ac.stab(AeroCoefficient::cy, AeroInput::delta_r),
            (std::vector<double>{0.10325, 0.0268, -0.1036}));
  EXPECT_EQ(ac.stab(AeroCoefficient::cm, AeroInput::q),
            (std::vector<double>{-11.3022, -0.0026, 5.2885}));
  EXPECT_EQ(ac.stab(AeroCoefficient::cn, AeroInput::r),
            (std::vector<double>{-0.0553, 0.0290, 0.0257}));
  EXPECT_TRUE(ac.stab(AeroCoefficient::cy, AeroInput::one).empty());
  EXPECT_TRUE(ac.stab(AeroCoefficient::cx, AeroInput::beta).empty());
  int n_lists = 0;
  for (const auto& row : ac.stab.poly)
    for (const auto& list : row) n_lists += list.empty() ? 0 : 1;
  EXPECT_EQ(n_lists, 4 + 5 + 4 + 5 + 4 + 5);
}

TEST(AircraftFile, NegativeSpan) {
  EXPECT_EQ(error_of(ap2_with("b_ref = 5.5", "b_ref = -5.5")),
            "aircraft.geometry.b_ref = -5.5: must be > 0");
}

TEST(AircraftFile, UnknownKey) {
  const std::string msg = error_of(ap2_with("b_ref = 5.5", "b_ref = 5.5\nspan = 5.5"));
  EXPECT_TRUE(
      std::regex_match(msg, std::regex(R"(aircraft\.geometry\.span = 5\.5: unknown key .*)")))
      << msg;
  const std::string table_msg = error_of(ap2_with("[aero]", "[aerodynamics]"));
  EXPECT_TRUE(
      std::regex_match(table_msg, std::regex(R"(aircraft\.aerodynamics = .*: unknown key .*)")))
      << table_msg;
  const std::string input_msg = error_of(ap2_with("deltae = [-0.0106", "delta_e = [-0.0106"));
  EXPECT_TRUE(std::regex_match(
      input_msg,
      std::regex(R"(aircraft\.stability_derivatives\.CX\.delta_e = .*: unknown key .*)")))
      << input_msg;
  const std::string coeff_msg =
      error_of(ap2_with("[stability_derivatives.CX]", "[stability_derivatives.CD]"));
  EXPECT_TRUE(std::regex_match(
      coeff_msg, std::regex(R"(aircraft\.stability_derivatives\.CD = .*: unknown key .*)")))
      << coeff_msg;
}

TEST(AircraftFile, WrongType) {
  EXPECT_EQ(error_of(ap2_with("b_ref = 5.5", "b_ref = \"5.5\"")),
            "aircraft.geometry.b_ref = \"5.5\": must be a number (got a string)");
  EXPECT_EQ(error_of(ap2_with("ddelta_max = [2.0, 2.0, 2.0]", "ddelta_max = [2.0, 2.0]")),
            "aircraft.control_surfaces.ddelta_max = (an array of 2): must have 3 entries");
  EXPECT_EQ(error_of(ap2_with("ddelta_max = [2.0, 2.0, 2.0]", "ddelta_max = [2.0, true, 2.0]")),
            "aircraft.control_surfaces.ddelta_max[1] = true: must be a number (got a boolean)");
  EXPECT_EQ(error_of(ap2_with("delta_limits = \"ap2_settings\"", "delta_limits = \"max\"")),
            "aircraft.control_surfaces.delta_limits = \"max\": must be one of data, ap2_settings");
  EXPECT_EQ(error_of(ap2_with("j = [[25.0, 0.0, 0.47], ", "j = [")),
            "aircraft.mass.j = (an array of 2): must be a 3x3 array of arrays of numbers");
  EXPECT_EQ(error_of(ap2_with("r = [0.1694, 0.1368]", "r = []")),
            "aircraft.stability_derivatives.CY.r = (an array of 0): must have 1 to 16 entries");
}

TEST(AircraftFile, OutOfRangeValues) {
  EXPECT_EQ(error_of(ap2_with("m_k = 36.8", "m_k = 0")), "aircraft.mass.m_k = 0: must be > 0");
  EXPECT_EQ(
      error_of(ap2_with("[0.0, 32.0, 0.0]", "[0.0, -32.0, 0.0]")).rfind("aircraft.mass.j = ", 0),
      0u);
  EXPECT_EQ(error_of(ap2_with("alpha_max_deg = 9.0", "alpha_max_deg = -9.0")),
            "aircraft.aero_validity.alpha_max = -0.15708: must be > 0");
  EXPECT_EQ(error_of(ap2_with("q = [-0.6029, 4.4124]", "q = [-0.6029, inf]")),
            "aircraft.stability_derivatives.CX.q[1] = inf: must be a finite number (got a number)");
}

TEST(AircraftFile, MissingKeyAndSyntaxError) {
  EXPECT_EQ(error_of(ap2_with("s_ref = 3.0", "")),
            "aircraft.geometry.s_ref = <missing>: required key");
  EXPECT_EQ(error_of(ap2_with("[aero_validity]", "[validity]"))
                .rfind("aircraft.aero_validity = <missing>", 0),
            0u);
  const std::string msg = error_of(ap2_with("b_ref = 5.5", "b_ref = = 5.5"));
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
  EXPECT_THROW(load_aircraft_toml("/nonexistent/ap2.toml"), InputError);
}

TEST(AircraftFile, UserFileWithDataLimitsAndIntegerNumbers) {
  AircraftParams ac =
      parse_aircraft_toml(ap2_with("delta_limits = \"ap2_settings\"", "delta_limits = \"data\""));
  EXPECT_EQ(ac.delta_limits, physics::DeflectionLimitSet::data);
  EXPECT_EQ(ac.delta_max(), ac.delta_max_data);
  ac = parse_aircraft_toml(ap2_with("s_ref = 3.0", "s_ref = 3"));  // integers accepted as numbers
  EXPECT_EQ(ac.s_ref, 3.0);
}

}  // namespace
}  // namespace awefarm::io
