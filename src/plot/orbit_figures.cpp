#include "awefarm/plot/orbit_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "plot_util.hpp"

namespace awefarm::plot {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
using detail::phase_paths;

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

int find_index(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// Column of x component `name` over the grid.
std::vector<double> x_column(const study::OrbitSolution& s, const std::string& name) {
  const int i = find_index(s.x_names, name);
  AWEFARM_DEMAND(i >= 0);
  std::vector<double> v;
  for (const auto& row : s.x) v.push_back(row[i]);
  return v;
}
std::vector<double> output_column(const study::OrbitSolution& s, const std::string& name) {
  const int i = find_index(s.output_names, name);
  AWEFARM_DEMAND(i >= 0);
  std::vector<double> v;
  for (const auto& row : s.outputs) v.push_back(row[i]);
  return v;
}

double range_pad(double lo, double hi, double frac) {
  const double d = hi - lo;
  return d > 0 ? frac * d : std::max(1.0, std::abs(hi) * frac);
}

/// Min and max of several series.
std::pair<double, double> extent(std::initializer_list<const std::vector<double>*> series) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto* s : series)
    for (double v : *s) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return {lo, hi};
}

/// The value at `t` of the polynomial through (ts[i], ys[i]) (Lagrange form).
double lagrange_at(const double* ts, const double* ys, int n, double t) {
  double v = 0;
  for (int i = 0; i < n; ++i) {
    double l = 1;
    for (int j = 0; j < n; ++j)
      if (j != i) l *= (t - ts[j]) / (ts[i] - ts[j]);
    v += l * ys[i];
  }
  return v;
}

/// An algebraic series on the collocation grid (n intervals of d Radau points each, the last
/// point of interval k at its end t_{k+1}, the first after its start: no point at t_k) as
/// polylines through the points: one across every interval boundary where the series is
/// continuous, broken where it jumps, i.e. where the polynomial through interval k's d points,
/// extrapolated to t_k, differs from the value at t_k (the end point of interval k − 1; at
/// t_0 = 0 the periodic end point at T) by more than `tol`. With the piecewise-constant controls
/// the algebraics jump where a control does.
std::vector<std::array<std::vector<double>, 2>> collocation_pieces(const std::vector<double>& t,
                                                                   const std::vector<double>& y,
                                                                   int d, double tol) {
  const int n = static_cast<int>(t.size()) / d;
  auto jumps = [&](int k) {  // at the start of interval k
    const double tk = k == 0 ? 0.0 : t[k * d - 1], left = k == 0 ? y.back() : y[k * d - 1];
    if (d == 1) return std::abs(y[k * d] - left) > tol;
    return std::abs(lagrange_at(&t[k * d], &y[k * d], d, tk) - left) > tol;
  };
  std::vector<std::array<std::vector<double>, 2>> pieces(1);
  if (!jumps(0)) pieces[0] = {std::vector<double>{0.0}, std::vector<double>{y.back()}};
  for (int k = 0; k < n; ++k) {
    if (k > 0 && jumps(k)) pieces.emplace_back();
    for (int j = 0; j < d; ++j) {
      pieces.back()[0].push_back(t[k * d + j]);
      pieces.back()[1].push_back(y[k * d + j]);
    }
  }
  return pieces;
}

/// The share of a panel's y range beyond which a jump of an algebraic series is drawn as one
/// (about 3 px of a 1 in data box at 300 dpi): a smaller one would not be seen as a step.
constexpr double kJumpShare = 0.01;

}  // namespace

Figure orbit_figure(const study::OrbitSolution& s, const study::OrbitProblem& p) {
  AWEFARM_DEMAND(!s.time.empty());
  const bool cylinder = p.system.options.flight_cylinder;
  const auto labels = p.tree().node_labels();
  AWEFARM_DEMAND(!labels.empty());
  std::map<std::string, std::array<std::vector<double>, 3>> q;
  for (const auto& l : labels)
    for (int i = 0; i < 3; ++i) q[l][i] = x_column(s, fmt::format("q{}[{}]", l, i));
  const std::size_t last = s.time.size() - 1;  // x(T) = x(0)
  const double zmin = p.system.options.bounds.z_min;

  Figure fig(kTextWidthIn, cylinder ? 3.4 : 3.6, 1, cylinder ? 3 : 2);
  // Side-view extents over every node and the ground station.
  std::vector<double> ax{0}, az{0};
  for (const auto& [l, c] : q) {
    ax.insert(ax.end(), c[0].begin(), c[0].end());
    az.insert(az.end(), c[2].begin(), c[2].end());
  }
  const auto [x0, x1] = extent({&ax});
  const auto [z0, z1] = extent({&az});

  auto tether = [&](Panel& pan, int a, int b, bool legend) {
    bool first = legend;
    for (const auto& l : labels) {
      const std::string parent = l.substr(1);
      const double pa = parent == "0" ? 0.0 : q[parent + "0"][a][last];
      const double pb = parent == "0" ? 0.0 : q[parent + "0"][b][last];
      // For M-AWES the parent of kites 2 and 3 is node 1 (label "10").
      pan.line({pa, q[l][a][last]}, {pb, q[l][b][last]}, colors::kBlack, 1.2, LineStyle::kSolid,
               first ? "tether at t = 0" : "");
      first = false;
    }
    std::vector<double> ma, mb;
    for (const auto& l : labels) {
      ma.push_back(q[l][a][last]);
      mb.push_back(q[l][b][last]);
    }
    pan.markers(ma, mb, colors::kBlack);
  };

  // Side view x–z: ground station, tether and orbit (no legend: the front view has it).
  {
    auto& side = fig.panel(0, 0);
    const double pad = range_pad(x0, x1, 0.08), top = z1 + range_pad(0, z1, 0.12);
    const double left = std::min(0.0, x0) - pad;
    side.set_limits(left, x1 + pad, 0, top, true);
    side.set_labels("x (downwind) [m]", "z (altitude) [m]", "side view");
    side.line({left, x1 + pad}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed);
    side.text(left + 0.03 * (x1 + pad - left), zmin + 0.08 * top, "z_min", colors::kGrey, 0.0);
    for (const auto& l : labels) phase_paths(side, s.phase, q[l][0], q[l][2], false);
    tether(side, 0, 2, false);
  }
  // Front view y–z (looking upwind), zoomed to the orbit (the legend is drawn above the axes).
  {
    auto& front = fig.panel(0, 1);
    std::vector<double> ny, nz;  // the flying nodes only (not the ground station)
    for (const auto& [l, c] : q) {
      ny.insert(ny.end(), c[1].begin(), c[1].end());
      nz.insert(nz.end(), c[2].begin(), c[2].end());
    }
    const auto [fy0, fy1] = extent({&ny});
    const auto [fz0, fz1] = extent({&nz});
    const double span = std::max(fy1 - fy0, fz1 - fz0), pad = 0.08 * span + 1.0;
    const double y0 = fy0, y1 = fy1, z0 = fz0, z1 = fz1;
    // Not narrower than 0.8 × its height (legible ticks).
    const double zlo = z0 - pad, zhi = z1 + pad, yc = 0.5 * (y0 + y1);
    const double yhalf = std::max(0.5 * (y1 - y0) + pad, 0.5 * (zhi - zlo));
    front.set_limits(yc - yhalf, yc + yhalf, zlo, zhi, true);
    front.set_labels("y [m]", "z (altitude) [m]", "front view (orbit)");
    if (zmin > z0 - pad)
      front.line({y0 - pad, y1 + pad}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed,
                 fmt::format("z_min = {:g} m", zmin));
    bool legend = true;
    for (const auto& l : labels) {
      phase_paths(front, s.phase, q[l][1], q[l][2], legend);
      legend = false;
    }
    tether(front, 1, 2, true);
  }
  // Ellipse frame ŷ = q_y, ẑ = q_z cos θe − q_x sin θe (paper eqs. (8)–(12)).
  if (cylinder) {
    auto& ell = fig.panel(0, 2);
    const double te = s.elevation, R = s.radius, b = study::problem_aircraft(p).b_ref;
    const auto [ry, rz] = model::ellipse_axes(R, te, b, p.system.options.ellipse_margin);
    const double lim = 1.25 * std::max({R, std::abs(ry), std::abs(rz)});
    ell.set_limits(-lim, lim, -lim, lim, true);
    ell.set_labels("y^ [m]", "z^ [m]",
                   fmt::format("ellipse frame, theta_e = {:.1f} deg", te / kDeg));
    ell.ellipse(0, 0, R, R * std::sin(te), 0, colors::kGrey, false, 1.0);
    // Zero-length lines carry the legend entries of the two ellipses.
    ell.line({0, 0}, {0, 0}, colors::kGrey, 1.0, LineStyle::kSolid,
             fmt::format("cylinder R = {:.1f} m", R));
    if (ry > 0 && rz > 0) {
      ell.ellipse(0, 0, ry, rz, 0, colors::kRed, false, 1.8);
      ell.line({0, 0}, {0, 0}, colors::kRed, 1.8, LineStyle::kSolid,
               fmt::format("boundary ({} margin)", to_string(p.system.options.ellipse_margin)));
    }
    bool legend = false;
    for (const auto& l : labels) {
      std::vector<double> yh(s.time.size()), zh(s.time.size());
      for (std::size_t k = 0; k < zh.size(); ++k) {
        const auto c = model::cylinder_point(q[l][0][k], q[l][1][k], q[l][2][k], te);
        yh[k] = c.y;
        zh[k] = c.z;
      }
      phase_paths(ell, s.phase, yh, zh, legend);
    }
  }
  return fig;
}

Figure timeseries_figure(const study::OrbitSolution& s, int degree) {
  AWEFARM_DEMAND(!s.time.empty());
  // One column wide, four stacked panels with 1 in high data boxes (docs/figures.md).
  Figure fig(kColumnWidthIn, 5.6, 4, 1);
  // The grid starts at the first collocation point: prepend t = 0 from the periodic node.
  std::vector<double> t{0.0};
  t.insert(t.end(), s.time.begin(), s.time.end());
  auto periodic = [](std::vector<double> v) {
    v.insert(v.begin(), v.back());
    return v;
  };
  const double T = s.period > 0 ? s.period : s.time.back();
  const double t_ro = s.t_ro;
  const int d = degree > 0 && s.time.size() % degree == 0 ? degree : 0;

  // `algebraic`: the series is algebraic (λ-based: power, tensions): with the controls held per
  // interval it can jump at an interval start, so it is drawn through the collocation points,
  // broken only where it jumps (collocation_pieces). Otherwise (states, continuous) one line
  // through the periodic node and every point.
  auto panel = [&](int row, const std::vector<std::vector<double>>& ys,
                   const std::vector<std::string>& names, const std::string& ylabel,
                   const std::string& title, bool algebraic) {
    auto& p = fig.panel(row, 0);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& y : ys)
      for (double v : y) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    const double pad = range_pad(lo, hi, 0.08);
    lo -= pad;
    hi += pad;
    p.set_limits(0, T, lo, hi);
    p.set_labels(row == 3 ? "time t [s] (reel-out shaded)" : "", ylabel, title);
    if (row != 3) p.hide_x_tick_labels();  // one time axis, numbered on the bottom panel
    p.polygon({0, t_ro, t_ro, 0}, {lo, lo, hi, hi}, Color{160, 200, 235, 0.35});
    const Color palette[] = {colors::kBlue, colors::kOrange, colors::kGreen, colors::kPurple};
    for (std::size_t i = 0; i < ys.size(); ++i) {
      const Color c = palette[i % 4];
      // A legend only to tell several series apart (one series: the y label names it).
      const std::string name = ys.size() > 1 ? names[i] : "";
      if (algebraic && d > 0) {
        // ys[i] is on the grid (no periodic node prepended).
        bool first = true;
        for (auto& [pt, py] : collocation_pieces(s.time, ys[i], d, kJumpShare * (hi - lo))) {
          p.line(std::move(pt), std::move(py), c, 1.6, LineStyle::kSolid, first ? name : "");
          first = false;
        }
      } else {
        p.line(algebraic ? s.time : t, ys[i], c, 1.6, LineStyle::kSolid, name);
      }
    }
    if (lo < 0 && hi > 0) p.line({0, T}, {0, 0}, colors::kGrey, 0.8, LineStyle::kDotted);
  };

  std::vector<double> power;
  for (double v : output_column(s, "power")) power.push_back(v / 1e3);
  // Titles fit the column at kFontPt (docs/figures.md); the legend says how a series is drawn.
  panel(0, {power}, {"P"}, "P [kW]",
        fmt::format("power P (mean P\u0304 = {:.2f} kW)", s.average_power / 1e3), true);
  std::vector<std::vector<double>> tensions;
  std::vector<std::string> tnames;
  for (const auto& n : s.output_names)
    if (starts_with(n, "tension")) {
      std::vector<double> v;
      for (double x : output_column(s, n)) v.push_back(x / 1e3);
      tensions.push_back(v);
      tnames.push_back("segment " + n.substr(7));
    }
  panel(1, tensions, tnames, "F#dt#u [kN]", "tether forces F#dt#u", true);
  // One state per panel: its y label names it, no legend.
  panel(2, {periodic(x_column(s, "l_t"))}, {""}, "l#dt#u [m]", "main-tether length l#dt#u", false);
  panel(3, {periodic(x_column(s, "dl_t"))}, {""}, "l\u0307#dt#u [m/s]", "reel speed l\u0307#dt#u",
        false);
  return fig;
}

}  // namespace awefarm::plot
