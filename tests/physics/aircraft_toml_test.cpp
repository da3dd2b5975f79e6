#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "awefarm/physics/params.hpp"

namespace awefarm::physics {
namespace {

const std::string kAp2Path = std::string(AWEFARM_DATA_DIR) + "/aircraft/ap2.toml";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The embedded AP2 text with the first occurrence of `from` replaced by `to`.
std::string ap2_with(const std::string& from, const std::string& to) {
  std::string text(embedded_ap2_toml());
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

TEST(AircraftToml, EmbeddedEqualsDataFile) {
  EXPECT_EQ(std::string(embedded_ap2_toml()), read_file(kAp2Path));
  EXPECT_EQ(load_aircraft_toml(kAp2Path), ap2());
}

TEST(AircraftToml, Ap2Numbers) {  // ap2_aircraft.json
  const AircraftParams& ac = ap2();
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

TEST(AircraftToml, NegativeSpan) {
  EXPECT_EQ(error_of(ap2_with("b_ref = 5.5", "b_ref = -5.5")),
            "aircraft.geometry.b_ref = -5.5: must be > 0");
}

TEST(AircraftToml, UnknownKey) {
  const std::string msg = error_of(ap2_with("b_ref = 5.5", "b_ref = 5.5\nspan = 5.5"));
  EXPECT_TRUE(
      std::regex_match(msg, std::regex(R"(aircraft\.geometry\.span = 5\.5: unknown key .*)")))
      << msg;
  EXPECT_TRUE(std::regex_match(error_of(ap2_with("[aero]", "[aerodynamics]")),
                               std::regex(R"(aircraft\.aerodynamics = <table>: unknown key .*)")));
  EXPECT_TRUE(std::regex_match(
      error_of(ap2_with("deltae = [-0.0106", "delta_e = [-0.0106")),
      std::regex(R"(aircraft\.stability_derivatives\.CX\.delta_e = .*: unknown key .*)")));
}

TEST(AircraftToml, WrongType) {
  EXPECT_EQ(error_of(ap2_with("b_ref = 5.5", "b_ref = \"5.5\"")),
            "aircraft.geometry.b_ref = \"5.5\": must be a number");
  EXPECT_EQ(error_of(ap2_with("ddelta_max = [2.0, 2.0, 2.0]", "ddelta_max = [2.0, 2.0]")),
            "aircraft.control_surfaces.ddelta_max = <array of 2>: must have 3 entries");
  EXPECT_EQ(error_of(ap2_with("ddelta_max = [2.0, 2.0, 2.0]", "ddelta_max = [2.0, true, 2.0]")),
            "aircraft.control_surfaces.ddelta_max[1] = true: must be a number");
  EXPECT_EQ(error_of(ap2_with("delta_limits = \"ap2_settings\"", "delta_limits = \"max\"")),
            "aircraft.control_surfaces.delta_limits = \"max\": must be one of data, ap2_settings");
}

TEST(AircraftToml, OutOfRangeValues) {
  EXPECT_EQ(error_of(ap2_with("m_k = 36.8", "m_k = 0")), "aircraft.mass.m_k = 0: must be > 0");
  EXPECT_EQ(
      error_of(ap2_with("[0.0, 32.0, 0.0]", "[0.0, -32.0, 0.0]")).rfind("aircraft.mass.j = ", 0),
      0u);
  EXPECT_EQ(error_of(ap2_with("alpha_max_deg = 9.0", "alpha_max_deg = -9.0")),
            "aircraft.aero_validity.alpha_max = -0.15708: must be > 0");
}

TEST(AircraftToml, MissingKeyAndSyntaxError) {
  EXPECT_EQ(error_of(ap2_with("s_ref = 3.0", "")),
            "aircraft.geometry.s_ref = <missing>: required key");
  const std::string msg = error_of(ap2_with("b_ref = 5.5", "b_ref = = 5.5"));
  EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
  EXPECT_THROW(load_aircraft_toml("/nonexistent/ap2.toml"), InputError);
}

TEST(AircraftToml, UserFileWithDataLimitsAndIntegerNumbers) {
  AircraftParams ac = parse_aircraft_toml(
      ap2_with("delta_limits = \"ap2_settings\"", "delta_limits = \"data\"").replace(0, 0, ""));
  EXPECT_EQ(ac.delta_limits, DeflectionLimitSet::data);
  ac = parse_aircraft_toml(ap2_with("s_ref = 3.0", "s_ref = 3"));  // integers accepted as numbers
  EXPECT_EQ(ac.s_ref, 3.0);
}

}  // namespace
}  // namespace awefarm::physics
