// Aircraft data files (schema of data/aircraft/ap2.toml; docs/physics.md "Aircraft data file"),
// read with the io layer's one TOML reader (toml_reader.hpp).

#include "awefarm/io/aircraft_file.hpp"

#include <numbers>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "toml_reader.hpp"

namespace awefarm::io {

namespace {

using physics::AeroCoefficient;
using physics::AeroInput;
using physics::AircraftParams;

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::array<double, 3> vec3(detail::TomlReader& t, const std::string& key) {
  const auto v = t.require_double_array(key, 3, 3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> deg_to_rad(const std::array<double, 3>& d) {
  return {d[0] * kDegToRad, d[1] * kDegToRad, d[2] * kDegToRad};
}

AircraftParams read_aircraft(detail::TomlReader& root) {
  AircraftParams ac;
  ac.name = root.require_string("name");

  auto geo = root.require_table("geometry");
  ac.b_ref = geo.require_double("b_ref");
  ac.s_ref = geo.require_double("s_ref");
  ac.c_ref = geo.require_double("c_ref");
  geo.finish();

  auto mass = root.require_table("mass");
  ac.m_k = mass.require_double("m_k");
  ac.m_ref_upscaling = mass.get_double("m_ref_upscaling", ac.m_k);
  const auto j = mass.require_double_matrix("j", 3, 3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      ac.j(r, c) = j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
  mass.finish();

  auto cs = root.require_table("control_surfaces");
  ac.delta_max_data = deg_to_rad(vec3(cs, "delta_max_deg_data"));
  ac.delta_max_settings = cs.has("delta_max_deg_ap2_settings")
                              ? deg_to_rad(vec3(cs, "delta_max_deg_ap2_settings"))
                              : ac.delta_max_data;
  ac.delta_limits = physics::deflection_limit_set_from_string(
      cs.get_string("delta_limits", std::string(to_string(ac.delta_limits))),
      cs.path_of("delta_limits"));
  ac.ddelta_max = vec3(cs, "ddelta_max");
  cs.finish();

  auto av = root.require_table("aero_validity");
  ac.alpha_min = av.require_double("alpha_min_deg") * kDegToRad;
  ac.alpha_max = av.require_double("alpha_max_deg") * kDegToRad;
  ac.beta_min = av.require_double("beta_min_deg") * kDegToRad;
  ac.beta_max = av.require_double("beta_max_deg") * kDegToRad;
  av.finish();

  auto aero = root.table("aero");
  ac.moment_factor = aero.get_double("moment_factor", ac.moment_factor);
  aero.finish();

  auto sd = root.require_table("stability_derivatives");
  for (int c = 0; c < physics::kNumAeroCoefficients; ++c) {
    const auto coeff = static_cast<AeroCoefficient>(c);
    auto ct = sd.table(std::string(to_string(coeff)));  // absent: the coefficient is zero
    for (int i = 0; i < physics::kNumAeroInputs; ++i) {
      const auto input = static_cast<AeroInput>(i);
      ac.stab(coeff, input) = ct.get_double_array(std::string(to_string(input)), 1, 16);
    }
    ct.finish();
  }
  sd.finish();

  root.finish();
  ac.validate();
  return ac;
}

}  // namespace

AircraftParams parse_aircraft_toml(std::string_view toml_text, std::string_view source_name) {
  const auto doc = detail::parse_toml(std::string(toml_text), std::string(source_name));
  detail::TomlReader root(doc, "aircraft");
  return read_aircraft(root);
}

AircraftParams load_aircraft_toml(const std::filesystem::path& path) {
  return parse_aircraft_toml(read_input_file(path, "aircraft file"), path.string());
}

}  // namespace awefarm::io
