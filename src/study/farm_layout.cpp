#include "awefarm/study/farm_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"

namespace awefarm::study {

FarmLayoutParams FarmLayoutParams::resolved() const {
  require(std::isfinite(park_diameter) && park_diameter > 0 && park_diameter <= kMaxParkDiameter,
          "farm.layout.park_diameter", park_diameter,
          fmt::format("must be in (0, {:g}] [m]", kMaxParkDiameter));
  require(packing_density > 0 && packing_density <= 1, "farm.packing_density", packing_density,
          "must be in (0, 1]");
  require(elevation > 0 && elevation < std::numbers::pi / 2, "farm.elevation_deg",
          elevation * 180 / std::numbers::pi, "must be in (0, 90)");
  require(std::isfinite(l_min) && l_min >= 0 && l_min <= kMaxTetherLength, "farm.layout.l_min",
          l_min, fmt::format("must be in [0, {:g}] [m]", kMaxTetherLength));
  require(std::isfinite(wind_direction), "farm.wind_direction_deg", wind_direction,
          "must be finite");
  require(unit_count >= 0 && unit_count <= kMaxPackedCircles, "farm.layout.unit_count", unit_count,
          fmt::format("must be in [0, {}] (0: sizing rule)", kMaxPackedCircles));
  require(std::isfinite(unit_diameter) && unit_diameter >= 0, "farm.layout.unit_diameter",
          unit_diameter, "must be >= 0 [m] (0: sizing rule)");
  FarmLayoutParams p = *this;
  if (p.unit_count == 0 && p.unit_diameter == 0)
    throw InputError("farm.layout.unit_count", "0",
                     "give farm.layout.unit_count or farm.layout.unit_diameter (or both)");
  if (p.unit_count == 0) {  // N = ρ_circle D²/d², rounded down so the density stays ≤ ρ_circle
    const double n =
        std::floor(packing_density * std::pow(park_diameter / unit_diameter, 2) + 1e-9);
    // Checked before the conversion to int (and before any packing work is done).
    if (!(n <= kMaxPackedCircles))
      throw InputError(
          "farm.layout.unit_diameter", fmt::format("{:g}", unit_diameter),
          fmt::format("gives {:.3g} units by the sizing rule (ρ_circle D²/d²); at most "
                      "{} can be packed",
                      n, kMaxPackedCircles));
    p.unit_count = static_cast<int>(n);
    require(p.unit_count >= 1, "farm.layout.unit_diameter", unit_diameter,
            fmt::format("leaves no unit in the park by the sizing rule (ρ_circle D²/d² < 1)"));
  } else if (p.unit_diameter == 0) {  // d = D √(ρ_circle/N)
    p.unit_diameter = park_diameter * std::sqrt(packing_density / p.unit_count);
  }
  require(p.unit_diameter <= park_diameter, "farm.layout.unit_diameter", p.unit_diameter,
          fmt::format("must be <= farm.layout.park_diameter ({:g} m)", park_diameter));
  // The packing's resolution limit (circle_packing.hpp), checked before any work is done.
  require(p.unit_diameter >= kMinCircleRatio * park_diameter, "farm.layout.unit_diameter",
          p.unit_diameter,
          fmt::format("must be >= {:g} x farm.layout.park_diameter ({:g} m)", kMinCircleRatio,
                      park_diameter));
  return p;
}

FarmLayout design_farm_layout(const FarmLayoutParams& params_in) {
  FarmLayout f;
  f.params = params_in.resolved();
  const auto& p = f.params;
  f.packing = pack_circles(p.unit_count, p.unit_diameter, p.park_diameter, p.packing);
  f.sizing_rule_count = p.packing_density * std::pow(p.park_diameter / p.unit_diameter, 2);

  const double ce = std::cos(p.elevation), se = std::sin(p.elevation);
  const Eigen::Vector2d w(std::cos(p.wind_direction), std::sin(p.wind_direction));
  f.tether_dir = Eigen::Vector3d(ce * w.x(), ce * w.y(), se);
  const double half = p.park_diameter / 2;
  f.tether_min = std::numeric_limits<double>::infinity();
  f.tether_max = -f.tether_min;
  f.height_min = f.tether_min;
  f.height_max = -f.tether_min;
  for (const auto& g : f.packing.centers) {
    FarmUnit u;
    u.ground = g;
    // l_i = l_min + cos θe (D/2 − w·g_i): the downwind park edge has tether l_min.
    u.tether_length = p.l_min + ce * (half - w.dot(g));
    u.aircraft = Eigen::Vector3d(g.x(), g.y(), 0.0) + u.tether_length * f.tether_dir;
    f.tether_min = std::min(f.tether_min, u.tether_length);
    f.tether_max = std::max(f.tether_max, u.tether_length);
    f.height_min = std::min(f.height_min, u.aircraft.z());
    f.height_max = std::max(f.height_max, u.aircraft.z());
    f.units.push_back(u);
  }
  f.ellipse_major = p.park_diameter;
  f.ellipse_minor = p.park_diameter * se;
  f.ellipse_height = p.park_diameter * ce * se;
  f.ellipse_lowest = p.l_min * se;
  f.ellipse_highest = f.ellipse_lowest + f.ellipse_height;
  f.footprint_diameter = p.park_diameter + 2 * p.l_min * ce;
  return f;
}

}  // namespace awefarm::study
