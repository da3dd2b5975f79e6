#include "awefarm/plot/farm_figure.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "plot_util.hpp"

namespace awefarm::plot {
namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

Figure farm_figure(const study::FarmStudyResult& r) {
  const auto& L = r.layout;
  const auto& p = L.params;
  const double ce = std::cos(p.elevation);
  const Eigen::Vector2d w(std::cos(p.wind_direction), std::sin(p.wind_direction));
  const double half = p.park_diameter / 2, rd = p.unit_diameter / 2;
  // Maps a ground point g (a point of a ground circle) to its point on the sky plane.
  auto sky = [&](const Eigen::Vector2d& g) -> Eigen::Vector3d {
    const double l = p.l_min + ce * (half - w.dot(g));
    return Eigen::Vector3d(g.x(), g.y(), 0) + l * L.tether_dir;
  };
  const double ext = p.park_diameter / 2 + p.l_min * ce;
  // Side-view extents: the park's upwind edge to the farthest flight, the ground to the highest.
  const double smin = -half * 1.05, smax = ext * 1.05;
  const double zmax = std::max(L.ellipse_highest, L.height_max) * 1.08;
  const double lim = 1.06 * ext;
  // Both views at equal scales and equally high boxes: the columns as wide as their data.
  Figure fig(kTextWidthIn, 3.4, 1, 2);
  fig.set_column_weights({1.0, (smax - smin) / zmax});

  // Top view.
  auto& top = fig.panel(0, 0);
  top.set_limits(-lim, lim, -lim, lim, true);
  top.fill_box();
  top.set_labels("x [m]", "y [m]", fmt::format("top view (units d = {:.0f} m)", p.unit_diameter));
  // The footprint: where a unit's flight can be for any wind direction (park radius + the
  // lowest tether's ground distance).
  top.ellipse(0, 0, ext, ext, 0, colors::kGrey, false, 1.0);
  top.ellipse(0, 0, half, half, 0, colors::kBlack, false, 1.5);
  std::vector<double> ex, ey;
  for (int k = 0; k <= 240; ++k) {
    const double phi = 2 * std::numbers::pi * k / 240;
    const auto s = sky(half * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
    ex.push_back(s.x());
    ey.push_back(s.y());
  }
  top.polygon(ex, ey, Color{160, 200, 235, 0.35});
  top.line(ex, ey, colors::kSky, 1.5);
  for (const auto& u : L.units) {
    top.ellipse(u.ground.x(), u.ground.y(), rd, rd, 0, colors::kBlue, false, 1.0);
    top.line({u.ground.x(), u.aircraft.x()}, {u.ground.y(), u.aircraft.y()}, colors::kGrey, 0.6);
    std::vector<double> ux, uy;  // the unit's flight ellipse, projected to the ground
    for (int k = 0; k <= 60; ++k) {
      const double phi = 2 * std::numbers::pi * k / 60;
      const auto s = sky(u.ground + rd * Eigen::Vector2d(std::cos(phi), std::sin(phi)));
      ux.push_back(s.x());
      uy.push_back(s.y());
    }
    top.line(ux, uy, colors::kOrange, 0.8);
  }
  std::vector<double> gx, gy;
  for (const auto& u : L.units) {
    gx.push_back(u.ground.x());
    gy.push_back(u.ground.y());
  }
  top.markers(gx, gy, colors::kBlue);
  const Eigen::Vector2d a0(-0.95 * lim, 0.9 * lim), a1 = a0 + 0.3 * lim * w;  // top-left
  top.arrow(a0.x(), a0.y(), a1.x(), a1.y(), colors::kRed, 2.0);
  // Labels beside the arrow head (text is centred vertically on its point): never across it.
  top.text(a1.x() + 0.06 * lim, a1.y(), "wind", colors::kRed, 0.0);

  // Side view along the wind: s = w·x, altitude z.
  auto& side = fig.panel(0, 1);
  side.set_limits(smin, smax, 0, zmax, true);
  side.fill_box();
  side.set_labels("downwind distance [m]", "altitude [m]",
                  fmt::format("side view (θ#de#u = {:.0f}°)", p.elevation / kDeg));
  side.line({smin, smax}, {0, 0}, colors::kBlack, 1.5);
  // One legend for both views (above the wider side view).
  detail::legend_entry(side, colors::kGrey, LineStyle::kSolid, 1.0, "footprint");
  detail::legend_entry(side, colors::kBlue, LineStyle::kSolid, 1.0, "ground circles");
  detail::legend_entry(side, colors::kOrange, LineStyle::kSolid, 0.8, "flight ellipses");
  detail::legend_entry(side, colors::kGrey, LineStyle::kSolid, 0.6, "tethers");
  side.line({-half, half}, {0, 0}, colors::kBlack, 2.5, LineStyle::kSolid, "park");
  for (const auto& u : L.units) {
    const double s0 = w.dot(u.ground);
    const double s1 = w.dot(Eigen::Vector2d(u.aircraft.x(), u.aircraft.y()));
    side.line({s0, s1}, {0, u.aircraft.z()}, colors::kGrey, 0.6);
  }
  // The sky ellipse is seen edge-on: the segment from its lowest to its highest point.
  const auto lo = sky(half * w), hi = sky(-half * w);
  side.line({w.dot(Eigen::Vector2d(lo.x(), lo.y())), w.dot(Eigen::Vector2d(hi.x(), hi.y()))},
            {lo.z(), hi.z()}, colors::kSky, 4.0, LineStyle::kSolid, "sky ellipse");
  std::vector<double> sx, sz;
  for (const auto& u : L.units) {
    sx.push_back(w.dot(Eigen::Vector2d(u.aircraft.x(), u.aircraft.y())));
    sz.push_back(u.aircraft.z());
  }
  side.markers(sx, sz, colors::kOrange, "flight centres");
  std::vector<double> gs, gz;
  for (const auto& u : L.units) {
    gs.push_back(w.dot(u.ground));
    gz.push_back(0);
  }
  side.markers(gs, gz, colors::kBlue, "ground stations");
  side.arrow(smin + 0.05 * (smax - smin), 0.9 * zmax, smin + 0.25 * (smax - smin), 0.9 * zmax,
             colors::kRed, 2.0);
  side.text(smin + 0.29 * (smax - smin), 0.9 * zmax, "wind", colors::kRed, 0.0);
  return fig;
}

}  // namespace awefarm::plot
