#include "awefarm/plot/orbit_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <type_traits>

#include "awefarm/core/error.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "plot_util.hpp"

namespace awefarm::plot {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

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
  const auto tree = p.tree();
  const auto labels = tree.node_labels();
  AWEFARM_DEMAND(!labels.empty());
  std::map<std::string, std::array<std::vector<double>, 3>> q;
  for (const auto& l : labels)
    for (int i = 0; i < 3; ++i) q[l][i] = x_column(s, fmt::format("q{}[{}]", l, i));
  const std::size_t last = s.time.size() - 1;  // x(T) = x(0)
  const double zmin = p.system.options.bounds.z_min;
  const double te = s.elevation;

  // Kites by colour, phases by line style; a juncture node thin grey.
  std::vector<Color> color(labels.size(), colors::kGrey);
  std::vector<std::string> kite_names;
  for (std::size_t i = 0, k = 0; i < labels.size(); ++i)
    if (tree.is_kite(static_cast<int>(i) + 1)) {
      color[i] = detail::kite_color(k++);
      kite_names.push_back(labels[i]);
    }
  auto paths = [&](Panel& pan, auto&& coords) {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const auto [a, b] = coords(q[labels[i]]);
      detail::phase_paths(pan, s.phase, a, b, color[i],
                          tree.is_kite(static_cast<int>(i) + 1) ? 1.6 : 0.8);
    }
  };
  // The tether at t = 0 in the coordinates `coords` of a point {x, y, z}.
  auto tether = [&](Panel& pan, auto&& coords, bool legend) {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const int parent = tree.parent(static_cast<int>(i) + 1);
      const auto& c = q[labels[i]];
      const std::array<double, 3> end{c[0][last], c[1][last], c[2][last]};
      std::array<double, 3> start{0, 0, 0};
      if (parent > 0)
        for (int j = 0; j < 3; ++j) start[j] = q[labels[parent - 1]][j][last];
      const auto [a0, b0] = coords(start);
      const auto [a1, b1] = coords(end);
      pan.line({a0, a1}, {b0, b1}, colors::kBlack, 1.0, LineStyle::kSolid,
               legend && i == 0 ? "tether at t = 0" : "");
    }
  };
  // Extents of the flying nodes in coordinates `coords`.
  auto extents = [&](auto&& coords) {
    double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
    for (const auto& l : labels)
      for (std::size_t k = 0; k < s.time.size(); ++k) {
        const auto [a, b] = coords(std::array<double, 3>{q[l][0][k], q[l][1][k], q[l][2][k]});
        a0 = std::min(a0, a), a1 = std::max(a1, a), b0 = std::min(b0, b), b1 = std::max(b1, b);
      }
    const double pad = 0.08 * std::max(a1 - a0, b1 - b0) + 1.0;
    return std::array<double, 4>{a0 - pad, a1 + pad, b0 - pad, b1 + pad};
  };
  auto of_columns = [](int i, int j) {
    return [i, j](const auto& c) {
      if constexpr (std::is_same_v<std::decay_t<decltype(c)>, std::array<double, 3>>)
        return std::pair<double, double>{c[i], c[j]};
      else
        return std::pair<std::vector<double>, std::vector<double>>{c[i], c[j]};
    };
  };

  // Text width; with the cylinder 2 × 2 (3-D and side view above, front and ellipse frame
  // below), else one row of three. Every box is as high as the others of its row (fill_box).
  Figure fig(kTextWidthIn, cylinder ? 6.6 : 3.2, cylinder ? 2 : 1, cylinder ? 2 : 3);
  Panel& view3 = fig.panel(0, 0);
  Panel& side = fig.panel(0, 1);
  Panel& front = cylinder ? fig.panel(1, 0) : fig.panel(0, 2);

  // Oblique 3-D projection (orthographic, camera at azimuth −50° and elevation 20°): the orbit
  // with its tethers; the axes as a triad with a scale bar.
  {
    const double az = -50 * kDeg, el = 20 * kDeg;
    const std::array<double, 3> er{-std::sin(az), std::cos(az), 0},
        eu{-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
    auto proj = [&](const auto& c) {
      if constexpr (std::is_same_v<std::decay_t<decltype(c)>, std::array<double, 3>>) {
        return std::pair<double, double>{er[0] * c[0] + er[1] * c[1] + er[2] * c[2],
                                         eu[0] * c[0] + eu[1] * c[1] + eu[2] * c[2]};
      } else {
        std::vector<double> u(c[0].size()), v(c[0].size());
        for (std::size_t k = 0; k < u.size(); ++k) {
          u[k] = er[0] * c[0][k] + er[1] * c[1][k] + er[2] * c[2][k];
          v[k] = eu[0] * c[0][k] + eu[1] * c[1][k] + eu[2] * c[2][k];
        }
        return std::pair<std::vector<double>, std::vector<double>>{u, v};
      }
    };
    auto e = extents(proj);
    const double span = std::max(e[1] - e[0], e[3] - e[2]);
    // The triad (x, y, z of a nice length, labelled) below the orbit's lower right corner.
    const double len = nice_tick_step(0.2 * span, 2);
    std::array<std::pair<double, double>, 3> axis;
    double tu0 = 0, tu1 = 0, tv0 = 0, tv1 = 0;
    for (int i = 0; i < 3; ++i) {
      std::array<double, 3> d{0, 0, 0};
      d[i] = len;
      axis[i] = proj(d);
      tu0 = std::min(tu0, 1.3 * axis[i].first), tu1 = std::max(tu1, 1.3 * axis[i].first);
      tv0 = std::min(tv0, 1.3 * axis[i].second), tv1 = std::max(tv1, 1.3 * axis[i].second);
    }
    const double gap = 0.05 * span;
    const double ox = e[1] - gap - tu1, oy = e[2] - gap - tv1;
    e[2] = oy + tv0 - 0.12 * span;  // room for the scale's text
    view3.set_limits(e[0], e[1], e[2], e[3], true);
    view3.fill_box();
    view3.hide_axes();
    view3.set_labels("", "", "oblique view, tethers at t = 0");
    if (cylinder) {
      // The constraint's ellipse (red) and the cylinder's section (grey) in the plane ⟂ the
      // cylinder axis e_t = (cos θe, 0, sin θe) at the kites' mean axial position.
      const auto [ry, rz] = model::ellipse_axes(s.radius, te, study::problem_aircraft(p).b_ref,
                                                p.system.options.ellipse_margin);
      double lm = 0;
      int n = 0;
      for (const auto& l : kite_names)
        for (std::size_t k = 0; k < s.time.size(); ++k, ++n)
          lm += q[l][0][k] * std::cos(te) + q[l][2][k] * std::sin(te);
      lm /= std::max(n, 1);
      auto ring = [&](double a, double b, Color c, double w) {
        std::array<std::vector<double>, 3> r;
        for (int k = 0; k <= 120; ++k) {
          const double f = 2 * std::numbers::pi * k / 120, yh = a * std::cos(f),
                       zh = b * std::sin(f);
          r[0].push_back(lm * std::cos(te) - zh * std::sin(te));
          r[1].push_back(yh);
          r[2].push_back(lm * std::sin(te) + zh * std::cos(te));
        }
        const auto [u, v] = proj(r);
        view3.line(u, v, c, w);
      };
      ring(s.radius, s.radius * std::sin(te), colors::kGrey, 1.0);
      if (ry > 0 && rz > 0) ring(ry, rz, detail::kBoundary, 1.2);
    }
    tether(view3, proj, false);
    paths(view3, proj);
    const char* names[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
      const auto [u, v] = axis[i];
      view3.arrow(ox, oy, ox + u, oy + v, colors::kBlack, 1.0);
      view3.text(ox + 1.25 * u, oy + 1.25 * v, names[i], colors::kBlack, 0.5);
    }
    view3.text(ox, oy + tv0 - 0.06 * span, fmt::format("axes {:g} m", len), colors::kBlack, 0.5);
    // The legend: kites by colour, phases by line style.
    for (std::size_t k = 0; k < kite_names.size(); ++k)
      detail::legend_entry(view3, detail::kite_color(k), LineStyle::kSolid, 1.6,
                           "kite " + kite_names[k]);
    detail::legend_entry(view3, colors::kBlack, LineStyle::kSolid, 1.6, "reel-out");
    detail::legend_entry(view3, colors::kBlack, LineStyle::kDashed, 1.6, "reel-in");
    detail::legend_entry(view3, colors::kBlack, LineStyle::kSolid, 1.0, "tether");
  }

  // Side view x–z zoomed to the orbit; the whole system (ground station, tether, z_min) as an
  // inset in the emptiest corner, the zoomed region marked.
  {
    const auto e = extents(of_columns(0, 2));
    side.set_limits(e[0], e[1], e[2], e[3], true);
    side.fill_box();
    side.set_labels("x (downwind) [m]", "z (altitude) [m]", "side view; inset: whole tether");
    if (zmin > e[2] && zmin < e[3])
      side.line({e[0] - 1e3, e[1] + 1e3}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed);
    tether(side, of_columns(0, 2), false);
    paths(side, of_columns(0, 2));
    // Corner with the fewest grid points (fractions of the requested limits).
    int best = 0, fewest = std::numeric_limits<int>::max();
    for (int corner = 0; corner < 4; ++corner) {
      int n = 0;
      for (const auto& l : labels)
        for (std::size_t k = 0; k < s.time.size(); ++k) {
          const double u = (q[l][0][k] - e[0]) / (e[1] - e[0]),
                       v = (q[l][2][k] - e[2]) / (e[3] - e[2]);
          n += ((corner & 1) ? u > 0.55 : u < 0.45) && ((corner & 2) ? v > 0.55 : v < 0.45);
        }
      // The tether enters from the ground station (lower left): count it as data there.
      if (corner == 0) n += static_cast<int>(s.time.size());
      if (n < fewest) fewest = n, best = corner;
    }
    const double ix = (best & 1) ? 0.58 : 0.02, iy = (best & 2) ? 0.58 : 0.02;
    Panel& in = side.inset({ix, ix + 0.4, iy, iy + 0.4});
    double ax1 = 0, az1 = 0;
    for (const auto& [l, c] : q) {
      ax1 = std::max(ax1, *std::max_element(c[0].begin(), c[0].end()));
      az1 = std::max(az1, *std::max_element(c[2].begin(), c[2].end()));
    }
    const double ax0 = std::min(0.0, e[0]), pad = 0.08 * std::max(ax1 - ax0, az1);
    in.set_limits(ax0 - pad, ax1 + pad, -pad, az1 + pad, true);
    in.line({ax0 - 2 * pad, ax1 + 2 * pad}, {0, 0}, colors::kBlack, 1.0);
    tether(in, of_columns(0, 2), false);
    in.polygon({e[0], e[1], e[1], e[0]}, {e[2], e[2], e[3], e[3]}, Color{0, 0, 0, 0.25});
    in.markers({0.0}, {0.0}, colors::kBlack);
  }

  // Front view y–z (looking upwind), zoomed to the orbit.
  {
    const auto e = extents(of_columns(1, 2));
    front.set_limits(e[0], e[1], e[2], e[3], true);
    front.fill_box();
    front.set_labels("y [m]", "z (altitude) [m]", "front view (looking upwind)");
    if (zmin > e[2] && zmin < e[3])
      front.line({e[0] - 1e3, e[1] + 1e3}, {zmin, zmin}, colors::kGrey, 1.0, LineStyle::kDashed,
                 fmt::format("z#dmin#u = {:g} m", zmin));
    tether(front, of_columns(1, 2), false);
    paths(front, of_columns(1, 2));
  }
  // Ellipse frame ŷ = q_y, ẑ = q_z cos θe − q_x sin θe (paper eqs. (8)–(12)).
  if (cylinder) {
    auto& ell = fig.panel(1, 1);
    const double R = s.radius, b = study::problem_aircraft(p).b_ref;
    const auto [ry, rz] = model::ellipse_axes(R, te, b, p.system.options.ellipse_margin);
    const double lim = 1.1 * std::max({R, std::abs(ry), std::abs(rz)});
    ell.set_limits(-lim, lim, -lim * std::sin(te) - 0.1 * lim, lim * std::sin(te) + 0.1 * lim,
                   true);
    ell.fill_box();
    ell.set_labels("ŷ [m]", "ẑ [m]", fmt::format("ellipse frame, θ#de#u = {:.1f}°", te / kDeg));
    ell.ellipse(0, 0, R, R * std::sin(te), 0, colors::kGrey, false, 1.0);
    detail::legend_entry(ell, colors::kGrey, LineStyle::kSolid, 1.0,
                         fmt::format("cylinder R = {:.1f} m", R));
    if (ry > 0 && rz > 0) {
      ell.ellipse(0, 0, ry, rz, 0, detail::kBoundary, false, 1.8);
      detail::legend_entry(
          ell, detail::kBoundary, LineStyle::kSolid, 1.8,
          fmt::format("boundary ({} margin)", to_string(p.system.options.ellipse_margin)));
    }
    paths(ell, [&](const std::array<std::vector<double>, 3>& c) {
      std::vector<double> yh(c[0].size()), zh(c[0].size());
      for (std::size_t k = 0; k < zh.size(); ++k) {
        const auto pt = model::cylinder_point(c[0][k], c[1][k], c[2][k], te);
        yh[k] = pt.y;
        zh[k] = pt.z;
      }
      return std::pair{yh, zh};
    });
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
