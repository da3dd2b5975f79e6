#include "awefarm/model/options.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::model {
namespace {

constexpr EnumNames<Profile, 2> kProfile{
    {{Profile::paper, "paper"}, {Profile::awebox2022, "awebox2022"}}};
constexpr EnumNames<TetherEnergy, 2> kTetherEnergy{
    {{TetherEnergy::head, "head"}, {TetherEnergy::p22, "p22"}}};
constexpr EnumNames<EllipseMargin, 2> kEllipseMargin{
    {{EllipseMargin::paper, "paper"}, {EllipseMargin::awebox, "awebox"}}};
constexpr EnumNames<InductionForce, 2> kInductionForce{
    {{InductionForce::main_tether, "main_tether"}, {InductionForce::kite_tethers, "kite_tethers"}}};
constexpr EnumNames<NoOverlapReelIn, 2> kNoOverlap{
    {{NoOverlapReelIn::reversed, "reversed"}, {NoOverlapReelIn::dropped, "dropped"}}};

}  // namespace

std::string_view to_string(Profile p) { return enum_name(kProfile, p); }
Profile profile_from_string(std::string_view s, std::string_view f) {
  return enum_from_name(kProfile, s, f);
}
std::string_view to_string(TetherEnergy e) { return enum_name(kTetherEnergy, e); }
TetherEnergy tether_energy_from_string(std::string_view s, std::string_view f) {
  return enum_from_name(kTetherEnergy, s, f);
}
std::string_view to_string(EllipseMargin m) { return enum_name(kEllipseMargin, m); }
EllipseMargin ellipse_margin_from_string(std::string_view s, std::string_view f) {
  return enum_from_name(kEllipseMargin, s, f);
}
std::string_view to_string(InductionForce x) { return enum_name(kInductionForce, x); }
InductionForce induction_force_from_string(std::string_view s, std::string_view f) {
  return enum_from_name(kInductionForce, s, f);
}
std::string_view to_string(NoOverlapReelIn n) { return enum_name(kNoOverlap, n); }
NoOverlapReelIn no_overlap_reel_in_from_string(std::string_view s, std::string_view f) {
  return enum_from_name(kNoOverlap, s, f);
}

void EnvelopeBounds::validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  require(finite(z_min), "bounds.z_min", z_min, "must be finite [m]");
  require(l_t_min > 0, "bounds.l_t_min", l_t_min, "must be > 0 [m]");
  require(l_t_max > l_t_min, "bounds.l_t_max", l_t_max,
          fmt::format("must be > bounds.l_t_min ({:g} m)", l_t_min));
  require(dl_t_max > dl_t_min, "bounds.dl_t_max", dl_t_max,
          fmt::format("must be > bounds.dl_t_min ({:g} m/s)", dl_t_min));
  require(ddl_t_max > 0, "bounds.ddl_t_max", ddl_t_max, "must be > 0 [m/s^2]");
  require(omega_max > 0, "bounds.omega_max", omega_max, "must be > 0 [rad/s]");
  require(rotation_max_angle > 0 && rotation_max_angle <= std::numbers::pi,
          "bounds.rotation_max_angle", rotation_max_angle, "must be in (0, pi] [rad]");
  require(l_s_min > 0 && l_s_max > l_s_min, "bounds.l_s_max", l_s_max,
          "must be > bounds.l_s_min > 0");
  require(a_min >= 0 && a_max > a_min && a_max < 1, "bounds.a_max", a_max,
          "must satisfy 0 <= a_min < a_max < 1");
  require(radius_min > 0, "bounds.radius_min", radius_min, "must be > 0 [m]");
  require(
      elevation_min > 0 && elevation_max < std::numbers::pi / 2 && elevation_max > elevation_min,
      "bounds.elevation_max", elevation_max,
      "must satisfy 0 < elevation_min < elevation_max < pi/2");
  require(acceleration_max > 0, "bounds.acceleration_max", acceleration_max, "must be > 0 [m/s^2]");
  require(airspeed_min >= 0 && airspeed_max > airspeed_min, "bounds.airspeed_max", airspeed_max,
          "must be > bounds.airspeed_min >= 0 [m/s]");
  require(anticollision_factor > 0, "bounds.anticollision_factor", anticollision_factor,
          "must be > 0");
  require(tether_force_min >= 0 && tether_force_max > tether_force_min, "bounds.tether_force_max",
          tether_force_max, "must be > bounds.tether_force_min >= 0 [N]");
  require(std::isfinite(rated_power) && rated_power >= 0, "bounds.rated_power", rated_power,
          "must be >= 0 [W] (0: no limit)");
}

void ModelOptions::validate() const {
  require(winch_mass >= 0, "model.winch_mass", winch_mass, "must be >= 0 [kg]");
  require(kappa > 0, "model.kappa", kappa, "must be > 0 [1/s]");
  require(kappa_r >= 0, "model.kappa_r", kappa_r, "must be >= 0 [1/s]");
  bounds.validate();
}

ModelOptions ModelOptions::from_profile(Profile profile) {
  ModelOptions o;
  o.profile = profile;
  switch (profile) {
    case Profile::paper:
      break;
    case Profile::awebox2022:
      o.induction_force = InductionForce::kite_tethers;
      o.ellipse_margin = EllipseMargin::awebox;
      o.no_overlap_reel_in = NoOverlapReelIn::dropped;
      o.bounds.omega_max = 50 * std::numbers::pi / 180;  // awebox ±50°/s
      o.bounds.ddl_t_max = 15.0;                         // awebox 2022 ddl_t_max
      break;
  }
  return o;
}

}  // namespace awefarm::model
