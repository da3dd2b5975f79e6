#include "awefarm/io/farm_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "toml_reader.hpp"

namespace awefarm::io {
namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

study::FarmStudyInput parse_farm_scenario(const std::string& toml_text, const std::string& source) {
  const auto doc = detail::parse_toml(toml_text, source);
  detail::TomlReader root(doc, "");
  study::FarmStudyInput in;

  auto site = root.table("site");
  in.air_density = site.get_double("air_density", in.air_density);
  auto wind = site.table("wind");
  in.wind.kind = study::wind_resource_kind_from_string(
      wind.get_string("kind", study::to_string(in.wind.kind)), wind.path_of("kind"));
  // Only the keys of the chosen kind are accepted: a Weibull k next to kind = "cubic_mean" is an
  // error, not silently ignored.
  switch (in.wind.kind) {
    case study::WindResourceKind::kCubicMean:
      in.wind.speed = wind.get_double("speed", in.wind.speed);
      break;
    case study::WindResourceKind::kWeibull:
      in.wind.weibull_k = wind.get_double("k", in.wind.weibull_k);
      in.wind.weibull_a = wind.get_double("A", in.wind.weibull_a);
      break;
    case study::WindResourceKind::kTable:
      in.wind.speeds = wind.get_double_array("speeds");
      in.wind.frequencies = wind.get_double_array("frequencies");
      break;
  }
  in.wind.height = wind.get_double("height", in.wind.height);
  wind.finish();
  site.finish();

  auto farm = root.table("farm");
  auto& L = in.layout;
  L.packing_density = farm.get_double("packing_density", L.packing_density);
  L.elevation = farm.get_double("elevation_deg", L.elevation / kDeg) * kDeg;
  L.wind_direction = farm.get_double("wind_direction_deg", L.wind_direction / kDeg) * kDeg;
  auto layout = farm.table("layout");
  L.park_diameter = layout.get_double("park_diameter", L.park_diameter);
  L.unit_count = layout.get_int("unit_count", L.unit_count);
  L.unit_diameter = layout.get_double("unit_diameter", L.unit_diameter);
  L.l_min = layout.get_double("l_min", L.l_min);
  layout.finish();
  farm.finish();

  auto conv = root.table("conventional");
  in.conventional_spacing = conv.get_double("spacing_rotor_diameters", in.conventional_spacing);
  conv.finish();
  root.finish();
  in.validate();
  return in;
}

study::FarmStudyInput load_farm_scenario(const std::filesystem::path& path) {
  return parse_farm_scenario(read_input_file(path, "scenario"), path.string());
}

std::string farm_json(const study::FarmStudyResult& r) {
  using nlohmann::json;
  const auto& L = r.layout;
  auto bound = [](const study::PowerDensityBound& b, double elevation) {
    return json{{"elevation_deg", elevation / kDeg},
                {"eta_betz", b.betz},
                {"eta_geometric", b.geometric},
                {"rho_circle", b.packing},
                {"eta_total", b.total},
                {"wind_power_density_W_per_m2", b.wind_power_density},
                {"pd_max_MW_per_km2", b.pd_max}};
  };
  json units = json::array();
  for (const auto& u : L.units)
    units.push_back({{"ground_m", {u.ground.x(), u.ground.y()}},
                     {"tether_length_m", u.tether_length},
                     {"aircraft_m", {u.aircraft.x(), u.aircraft.y(), u.aircraft.z()}}});
  json wind{{"kind", study::to_string(r.input.wind.kind)},
            {"description", r.input.wind.describe()},
            {"cubic_mean_speed_m_per_s", r.cubic_mean_speed},
            {"mean_cube_m3_per_s3", r.input.wind.mean_cube()}};
  return json{{"schema", "awefarm.farm/1"},
              {"source", "paper Sec. II (De Schutter, Harzer, Diehl): farm bound and layout"},
              {"site", {{"air_density_kg_per_m3", r.input.air_density}, {"wind", wind}}},
              {"bound_theta_45", bound(r.bound_optimal, std::numbers::pi / 4)},
              {"bound_layout", bound(r.bound_layout, L.params.elevation)},
              {"conventional",
               {{"spacing_rotor_diameters", r.conventional.spacing},
                {"eta_total", r.conventional.total},
                {"pd_max_MW_per_km2", r.conventional.pd_max}}},
              {"ratio_vertical_to_conventional", r.ratio_to_conventional},
              {"layout",
               {{"park_diameter_m", L.params.park_diameter},
                {"unit_count", L.params.unit_count},
                {"unit_diameter_m", L.params.unit_diameter},
                {"sizing_rule_count", L.sizing_rule_count},
                {"achieved_density", L.packing.density},
                {"min_gap_m", L.packing.min_gap},
                {"min_boundary_gap_m", L.packing.min_boundary_gap},
                {"elevation_deg", L.params.elevation / kDeg},
                {"wind_direction_deg", L.params.wind_direction / kDeg},
                {"l_min_m", L.params.l_min},
                {"tether_length_min_m", L.tether_min},
                {"tether_length_max_m", L.tether_max},
                {"aircraft_height_min_m", L.height_min},
                {"aircraft_height_max_m", L.height_max},
                {"sky_ellipse",
                 {{"major_axis_m", L.ellipse_major},
                  {"minor_axis_m", L.ellipse_minor},
                  {"height_m", L.ellipse_height},
                  {"lowest_point_m", L.ellipse_lowest},
                  {"highest_point_m", L.ellipse_highest}}},
                {"footprint_diameter_m", L.footprint_diameter},
                {"units", units}}},
              {"park_area_km2", r.park_area * 1e-6},
              {"park_power_bound_MW", r.park_power_bound * 1e-6}}
      .dump(2);
}

std::string farm_summary(const study::FarmStudyResult& r) {
  const auto& L = r.layout;
  const auto& bo = r.bound_optimal;
  std::string s;
  s += fmt::format("Vertical AWE farm, paper Sec. II\n");
  s += fmt::format("  wind resource            {} -> cubic mean {:.2f} m/s, rho_air {:g} kg/m^3\n",
                   r.input.wind.describe(), r.cubic_mean_speed, r.input.air_density);
  s += fmt::format(
      "  efficiency factors       Betz {:.3f} x geometric {:.3f} x packing {:.2f}"
      " = eta_tot {:.1f} %\n",
      bo.betz, bo.geometric, bo.packing, 100 * bo.total);
  s += fmt::format(
      "  PD_max (theta_e = 45)    {:.1f} MW/km^2   (paper: 21 %, 43 MW/km^2 at 7 m/s)\n",
      bo.pd_max);
  s += fmt::format("  PD_max (theta_e = {:.0f})    {:.1f} MW/km^2\n", L.params.elevation / kDeg,
                   r.bound_layout.pd_max);
  s += fmt::format(
      "  conventional farm        eta_tot {:.2f} %, {:.2f} MW/km^2 ({:g} rotor "
      "diameters); ratio {:.1f}  (paper: 1.2 %, 2.4, 17)\n",
      100 * r.conventional.total, r.conventional.pd_max, r.conventional.spacing,
      r.ratio_to_conventional);
  s += fmt::format(
      "  layout                   N = {} units, d = {:.1f} m in D = {:.0f} m "
      "(sizing rule N = {:.1f}); achieved density {:.3f}, min gap {:.2f} m\n",
      L.params.unit_count, L.params.unit_diameter, L.params.park_diameter, L.sizing_rule_count,
      L.packing.density, L.packing.min_gap);
  s += fmt::format(
      "  tethers                  {:.1f} .. {:.1f} m at theta_e = {:.1f} deg, wind "
      "towards {:.0f} deg\n",
      L.tether_min, L.tether_max, L.params.elevation / kDeg, L.params.wind_direction / kDeg);
  s += fmt::format(
      "  flight heights           {:.1f} .. {:.1f} m; sky ellipse {:.0f} x {:.0f} m, "
      "{:.1f} .. {:.1f} m altitude\n",
      L.height_min, L.height_max, L.ellipse_major, L.ellipse_minor, L.ellipse_lowest,
      L.ellipse_highest);
  s += fmt::format(
      "  footprint                {:.0f} m diameter; park {:.3f} km^2, bound {:.1f} MW\n",
      L.footprint_diameter, r.park_area * 1e-6, r.park_power_bound * 1e-6);
  return s;
}

}  // namespace awefarm::io
