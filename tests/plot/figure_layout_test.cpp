// Layout of plot::Figure (issue 11 item 14, issue 26): legends never intersect the data box (they
// get a band above it), tick labels never collide, stacked time axes align to a pixel in the
// written SVG, algebraic series of the time-series figure break only where they jump, and Greek
// letters are drawn as their glyphs. The boxes are the ones the renderer used
// (Figure::layouts() after save()).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/plot/figure.hpp"
#include "awefarm/plot/orbit_figures.hpp"
#include "awefarm/plot/paper_figures.hpp"
#include "awefarm/plot/pareto_figure.hpp"
#include "png_size.hpp"
#include "temp_dir.hpp"

namespace awefarm::plot {
namespace {
namespace fs = std::filesystem;

bool intersects(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return a[0] < b[1] && b[0] < a[1] && a[2] < b[3] && b[2] < a[3];
}

fs::path temp(const std::string& stem) {
  const auto dir = awefarm::testing::temp_dir("awefarm_figure_layout_test");
  fs::create_directories(dir);
  return dir / stem;
}

void expect_legends_clear(const Figure& fig, const std::string& what) {
  ASSERT_FALSE(fig.layouts().empty()) << what;
  for (std::size_t i = 0; i < fig.layouts().size(); ++i) {
    const auto& L = fig.layouts()[i];
    EXPECT_LT(L.data[0], L.data[1]) << what << " panel " << i;
    EXPECT_LT(L.data[2], L.data[3]) << what << " panel " << i;
    // The title (estimated width) stays on the panel's share of the figure.
    EXPECT_GE(L.title_span[0], -1e-6) << what << " panel " << i << ": title too long";
    EXPECT_LE(L.title_span[1], 1 + 1e-6) << what << " panel " << i << ": title too long";
    if (L.legend_entries == 0) continue;
    const auto& g = L.legend;
    EXPECT_GT(g[1] - g[0], 0) << what << " panel " << i << ": legend not drawn";
    EXPECT_GT(g[3] - g[2], 0) << what << " panel " << i;
    EXPECT_FALSE(intersects(g, L.data))
        << what << " panel " << i << ": legend [" << g[0] << ", " << g[1] << "] x [" << g[2] << ", "
        << g[3] << "] covers the data box [" << L.data[0] << ", " << L.data[1] << "] x ["
        << L.data[2] << ", " << L.data[3] << "]";
    // Inside the panel's share of the figure (not on a neighbour).
    EXPECT_GE(g[0], -1e-6) << what << " panel " << i;
    EXPECT_LE(g[1], 1 + 1e-6) << what << " panel " << i;
    EXPECT_LE(g[3], 1 + 1e-6) << what << " panel " << i;
  }
}

TEST(FigureLayout, LegendsOfEveryShapeStayOffTheDataBox) {
  // Equal-aspect panels (the orbit views) and wide ones, with 1 to 6 legend entries; the data
  // fill the whole box, so a legend inside it would cover data.
  Figure fig(kTextWidthIn, 3.4, 1, 3);
  for (int c = 0; c < 3; ++c) {
    auto& p = fig.panel(0, c);
    p.set_limits(-30, 30, -20, 20 + 20 * c, c != 1);
    p.set_labels("y [m]", "z [m]", "panel " + std::to_string(c));
    for (int e = 0; e < 2 * c + 1; ++e)
      p.line({-30, 30}, {-20.0 + e, 20.0 - e}, colors::kBlue, 1.0, LineStyle::kSolid,
             "entry " + std::to_string(e) + (c == 2 ? ", a longer legend text" : ""));
  }
  fig.save(temp("shapes"), {ImageFormat::kPng});
  expect_legends_clear(fig, "shapes");
  EXPECT_EQ(fig.layouts()[2].legend_entries, 5);
  EXPECT_GE(fig.layouts()[2].legend_rows * fig.layouts()[2].legend_columns, 5);
}

TEST(FigureLayout, TickStepsLeaveRoomForEveryLabel) {
  EXPECT_DOUBLE_EQ(nice_tick_step(450, 10), 50);
  EXPECT_DOUBLE_EQ(nice_tick_step(450, 4), 200);
  EXPECT_DOUBLE_EQ(nice_tick_step(1, 6), 0.2);
  // The side view of case B: x from −40 to 450 m in a 40 mm wide box with 3 mm characters.
  // PLplot's automatic step (100) gives "0 100 200 300 400": 5 labels of 3 characters need
  // 5 × (3 × 0.62 + 1) × 3 mm = 43 mm > 40 mm, so they ran together.
  Panel p;
  p.set_limits(-40, 450, 0, 600, false);
  LayoutMetrics m;
  m.vsta = {0.2, 0.6, 0.2, 0.8};  // 40 mm of a 100 mm subpage
  m.width_mm = 100;
  m.height_mm = 100;
  m.char_mm = 3;
  const auto L = compute_layout(p, m);
  EXPECT_DOUBLE_EQ(L.x_tick, 200);  // "0 200 400"
  m.vsta = {0.1, 0.9, 0.2, 0.8};    // 80 mm: room for a label every 100 m
  EXPECT_DOUBLE_EQ(compute_layout(p, m).x_tick, 100);
}

/// An empty converged solution with the columns the time-series figure reads (l_t, dl_t,
/// tension10, power).
study::OrbitSolution synthetic_solution(double period, double t_ro, double average_power) {
  study::OrbitSolution s;
  s.succeeded = true;
  s.period = period;
  s.t_ro = t_ro;
  s.average_power = average_power;
  s.x_names = {"l_t", "dl_t"};
  s.output_names = {"tension10", "power"};
  s.output_units = {"N", "W"};
  return s;
}

/// A solution on 3 intervals of degree 2 with a power that jumps at every interval start.
study::OrbitSolution stepped_solution() {
  auto s = synthetic_solution(3, 1.5, 1000);
  const double tau[] = {1.0 / 3, 1.0};  // Radau, d = 2
  for (int k = 0; k < 3; ++k)
    for (double t : tau) {
      s.time.push_back(k + t);
      s.phase.push_back(k + t <= 1.5 ? 0 : 1);
      s.x.push_back({400 + k + t, 1.0});
      s.outputs.push_back({1000.0 * (k + 1) + 100 * t, 2000.0 * (k + 1) - 300 * t});
    }
  return s;
}

/// A solution on 8 intervals of degree 3 (Radau points 0.155, 0.645, 1) over T = 4 s whose power
/// and tension are smooth and periodic except for the power, 20 kW lower from t = 2 (the start
/// of interval 4) to T, so that it steps at t = 2 and at T = 0; the power's tick labels ("-100")
/// are wider than the tension's ("5").
study::OrbitSolution smooth_solution() {
  auto s = synthetic_solution(4, 2, 0);
  const double tau[] = {0.155051, 0.644949, 1.0};
  const double w = 2 * std::acos(-1.0) / 4;
  for (int k = 0; k < 8; ++k)
    for (double t : tau) {
      const double tt = 0.5 * (k + t);
      s.time.push_back(tt);
      s.phase.push_back(tt <= 2 ? 0 : 1);
      s.x.push_back({400 + 2 * std::sin(w * tt), 2 * w * std::cos(w * tt)});
      s.outputs.push_back(
          {5500 + 400 * std::cos(w * tt), 100e3 * std::sin(w * tt) + (k >= 4 ? -20e3 : 0.0)});
    }
  return s;
}

/// The data boxes' frames in a written SVG: {x0, x1} [pt] of each pair of black vertical lines
/// of equal extent, matched to the layout's data boxes by their y extent (the SVG's drawing is
/// flipped: path y is measured from the bottom, as the layout's normalised y).
std::vector<std::array<double, 2>> svg_box_edges(const fs::path& path, const Figure& fig) {
  std::ifstream in(path);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  const auto root = s.find("<svg");
  const auto vb = s.find("viewBox=\"", root);
  double box[4] = {};
  std::istringstream(s.substr(vb + 9, 64)) >> box[0] >> box[1] >> box[2] >> box[3];
  const double units_per_pt = box[2] / (fig.width_in() * 72);
  struct Seg {
    double x, y0, y1;
  };
  std::vector<Seg> vertical;
  const std::string black = "stroke:rgb(0%,0%,0%)";
  for (auto at = s.find("<path style=\"fill:none;"); at != std::string::npos;
       at = s.find("<path style=\"fill:none;", at + 1)) {
    const auto end = s.find('>', at);
    const std::string tag = s.substr(at, end - at);
    if (tag.find(black) == std::string::npos) continue;
    const auto d = tag.find(" d=\"");
    std::istringstream line(tag.substr(d + 4));
    std::string m, l;
    double x0, y0, x1, y1;
    if (!(line >> m >> x0 >> y0 >> l >> x1 >> y1) || m != "M" || l != "L") continue;
    std::string rest;
    line >> rest;
    if (rest != "\"") continue;  // a polyline of more than two points
    if (std::abs(x0 - x1) < 1e-6) vertical.push_back({x0, std::min(y0, y1), std::max(y0, y1)});
  }
  std::vector<std::array<double, 2>> edges;
  for (const auto& L : fig.layouts()) {
    const double y0 = L.data_page[2] * box[3], y1 = L.data_page[3] * box[3];
    double lo = 1e300, hi = -1e300;
    for (const auto& v : vertical)
      if (std::abs(v.y0 - y0) < 2 && std::abs(v.y1 - y1) < 2) {
        lo = std::min(lo, v.x);
        hi = std::max(hi, v.x);
      }
    edges.push_back({lo / units_per_pt, hi / units_per_pt});
  }
  return edges;
}

TEST(FigureLayout, StackedTimeSeriesShareOneTimeAxisToAPixel) {
  // Issue 26: the force panel's axis started 21 px (300 dpi) left of the others because each
  // panel's left margin followed its own tick labels. Measured in the written SVG: the left and
  // right frame lines of the four data boxes lie within 1 px (72/300 pt) of each other.
  const auto fig = timeseries_figure(smooth_solution(), 3);
  const auto stem = temp("aligned");
  fig.save(stem, {ImageFormat::kSvg});
  const auto edges = svg_box_edges(stem.string() + ".svg", fig);
  ASSERT_EQ(edges.size(), 4u);
  const double px = 72.0 / kPngDpi;  // one PNG pixel [pt]
  for (std::size_t i = 0; i < edges.size(); ++i) {
    ASSERT_LT(edges[i][0], edges[i][1]) << "panel " << i << ": no frame found in the SVG";
    EXPECT_NEAR(edges[i][0], edges[0][0], px) << "panel " << i << ": left edge [pt]";
    EXPECT_NEAR(edges[i][1], edges[0][1], px) << "panel " << i << ": right edge [pt]";
  }
}

TEST(FigureLayout, AlgebraicSeriesAreContinuousExceptWhereTheyJump) {
  // The power steps at t = 2 and t = T = 0, the tension nowhere: the power is two polylines
  // broken at t = 2 (the first from the first collocation point on), the tension one from the
  // periodic value at t = 0 to T.
  const auto s = smooth_solution();
  auto fig = timeseries_figure(s, 3);
  std::vector<const Panel::Prim*> power, tension;
  for (const auto& q : fig.panel(0, 0).prims())
    if (q.kind == Panel::Prim::kLine && q.x.size() > 2) power.push_back(&q);
  for (const auto& q : fig.panel(1, 0).prims())
    if (q.kind == Panel::Prim::kLine && q.x.size() > 2) tension.push_back(&q);
  ASSERT_EQ(power.size(), 2u);
  EXPECT_DOUBLE_EQ(power[0]->x.front(), s.time.front());
  EXPECT_DOUBLE_EQ(power[0]->x.back(), 2.0);           // the end point of interval 1
  EXPECT_NEAR(power[1]->x.front(), 2.0775255, 1e-12);  // the first point of interval 4
  EXPECT_DOUBLE_EQ(power[1]->x.back(), 4.0);
  ASSERT_EQ(tension.size(), 1u);
  EXPECT_EQ(tension[0]->x.size(), s.time.size() + 1);
  EXPECT_DOUBLE_EQ(tension[0]->x.front(), 0.0);
}

TEST(FigureLayout, TimeseriesDrawsAlgebraicSeriesPerIntervalAndKeepsLegendsClear) {
  const auto s = stepped_solution();
  auto fig = timeseries_figure(s, 2);
  // Power panel (a jump at every interval start): one line per interval through its 2 points;
  // none spans a boundary.
  int lines = 0;
  for (const auto& q : fig.panel(0, 0).prims())
    if (q.kind == Panel::Prim::kLine && q.x.size() == 2 && q.x[0] > 0) {
      ++lines;
      EXPECT_EQ(std::floor(q.x[0] - 1e-9), std::floor(q.x[1] - 1e-9)) << "line across a boundary";
    }
  EXPECT_EQ(lines, 3);
  // States (l_t) stay one line through the periodic node and every point.
  bool l_t_line = false;
  for (const auto& q : fig.panel(2, 0).prims())
    if (q.kind == Panel::Prim::kLine && q.x.size() == s.time.size() + 1) l_t_line = true;
  EXPECT_TRUE(l_t_line);
  fig.save(temp("timeseries"), {ImageFormat::kPng});
  expect_legends_clear(fig, "timeseries");
  // Without the degree (unknown grid) the series are joined as before.
  auto joined = timeseries_figure(s);
  int power_lines = 0;
  for (const auto& q : joined.panel(0, 0).prims())
    if (q.kind == Panel::Prim::kLine && q.x.size() == s.time.size()) ++power_lines;
  EXPECT_EQ(power_lines, 1);
}

/// What an SVG written by the cairo driver says about its text: the page width [pt] (the root's
/// width="…pt") and, per font (glyph ids "glyph<font>-<glyph>"), the tallest glyph outline: the
/// glyphs are paths in page units, so at the nominal print size their heights are in points.
/// Rotated text (the y-axis labels) is a font of its own with rotated outlines, told apart by
/// its glyphs being placed one above the other: its glyphs' height is their x extent.
struct SvgText {
  double width_pt = 0;
  std::map<int, double> tallest;
};
SvgText svg_text(const fs::path& path) {
  std::ifstream in(path);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  SvgText t;
  const auto root = s.find("<svg");
  const auto w = s.find("width=\"", root);
  if (root == std::string::npos || w == std::string::npos) return t;
  char* end = nullptr;
  t.width_pt = std::strtod(s.c_str() + w + 7, &end);
  if (std::string_view(end, 2) != "pt") t.width_pt = 0;
  // Drawing units per point: the viewBox's width over the page's.
  const auto vb = s.find("viewBox=\"", root);
  double box[4] = {};
  std::istringstream(s.substr(vb + 9, 64)) >> box[0] >> box[1] >> box[2] >> box[3];
  const double units = t.width_pt > 0 && box[2] > 0 ? box[2] / t.width_pt : 1;
  std::map<int, std::vector<std::array<double, 2>>> extents;  // per font: {x, y} extents
  for (auto at = s.find("id=\"glyph"); at != std::string::npos; at = s.find("id=\"glyph", at + 1)) {
    const int font = std::atoi(s.c_str() + at + 9);
    const auto d = s.find(" d=\"", at), close = s.find("</symbol>", at);
    if (d == std::string::npos || d > close) continue;
    // Absolute commands only (M, L, C, Z): every number pair is a point.
    std::istringstream outline(s.substr(d + 4, s.find('"', d + 4) - d - 4));
    std::string tok;
    std::vector<double> v;
    while (outline >> tok)
      if (std::isdigit(static_cast<unsigned char>(tok.back()))) v.push_back(std::stod(tok));
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t i = 0; i + 1 < v.size(); i += 2) {
      x0 = std::min(x0, v[i]), x1 = std::max(x1, v[i]);
      y0 = std::min(y0, v[i + 1]), y1 = std::max(y1, v[i + 1]);
    }
    if (x1 > x0) extents[font].push_back({x1 - x0, y1 - y0});
  }
  // Orientation: successive glyphs of a font further apart in y than in x are vertical text.
  std::map<int, int> vertical;
  std::map<int, std::array<double, 2>> last;
  for (auto at = s.find("<use xlink:href=\"#glyph"); at != std::string::npos;
       at = s.find("<use xlink:href=\"#glyph", at + 1)) {
    const int font = std::atoi(s.c_str() + at + 23);
    const auto xa = s.find(" x=\"", at), ya = s.find(" y=\"", at);
    const std::array<double, 2> pos{std::atof(s.c_str() + xa + 4), std::atof(s.c_str() + ya + 4)};
    if (last.count(font)) {
      const double dx = std::abs(pos[0] - last[font][0]), dy = std::abs(pos[1] - last[font][1]);
      if (dx > 0 || dy > 0) vertical[font] += dy > dx ? 1 : -1;
    }
    last[font] = pos;
  }
  // Fonts of fewer than 3 glyphs are the markers (symbols drawn as text), not text.
  for (const auto& [font, list] : extents)
    if (list.size() >= 3)
      for (const auto& e : list)
        t.tallest[font] = std::max(t.tallest[font], (vertical[font] > 0 ? e[0] : e[1]) / units);
  return t;
}

TEST(FigureLayout, TextIsTheTargetSizeWhenPrintedAtTheNominalWidth) {
  // Issue 11 item 14: fonts readable at the paper's column width. A figure printed at its
  // nominal width (kColumnWidthIn or kTextWidthIn) has kFontPt text. Checked in the SVG itself:
  // its page is the nominal size in points, and the tallest glyph of every font, a digit,
  // capital or bracket (0.73–0.93 em in DejaVu Sans), is 0.72–1.0 kFontPt high. The PNG has
  // kPngDpi pixels per inch; PLplot's own character height gives the same size. The stacked
  // time series keeps data boxes of at least 0.9 in (scaling text up inside a fixed page had
  // shrunk them to a quarter).
  Figure grid(kTextWidthIn, 4.8, 2, 2);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c) {
      auto& p = grid.panel(r, c);
      p.set_limits(0, 1000, -0.5, 0.5);
      p.set_labels("x [m]", "y [-]", "panel " + std::to_string(2 * r + c));
      p.line({0, 1000}, {-0.4, 0.4}, colors::kBlue, 1.6, LineStyle::kSolid, "a line");
    }
  const auto series = timeseries_figure(stepped_solution(), 2);
  // A Pareto front of 3 points and two marked cases (a one-column figure).
  ParetoFront front{"case A, R from 40 m", {}};
  for (int i = 0; i < 3; ++i) {
    study::ParetoPoint pt;
    pt.radius = 40.0 + 10 * i;
    pt.converged = true;
    pt.power_density = 0.3 - 0.05 * i;
    pt.power_per_wing_area = 300.0 + 100 * i;
    front.points.push_back(pt);
  }
  const auto pareto = pareto_figure({front}, {{"A", 350, 0.28}, {"B", 420, 0.2}});
  for (const Figure* fig : {static_cast<const Figure*>(&grid), &series, &pareto}) {
    const std::string what = fig == &grid ? "grid" : fig == &series ? "timeseries" : "pareto";
    const auto stem = temp("size_" + what);
    fig->save(stem, {ImageFormat::kPng, ImageFormat::kSvg});  // the SVG last
    const double nominal_pt = fig->width_in() * 72;
    const auto [w, h] = awefarm::testing::png_size(stem.string() + ".png");
    EXPECT_EQ(w, std::lround(fig->width_in() * kPngDpi)) << what;
    EXPECT_EQ(h, std::lround(fig->height_in() * kPngDpi)) << what;
    const auto text = svg_text(stem.string() + ".svg");
    EXPECT_NEAR(text.width_pt, nominal_pt, 0.5) << what;
    expect_legends_clear(*fig, what);
    ASSERT_FALSE(text.tallest.empty()) << what << ": no glyphs in the SVG";
    for (const auto& [font, tallest] : text.tallest) {
      EXPECT_GE(tallest, 0.72 * kFontPt) << what << " font " << font;
      EXPECT_LE(tallest, 1.0 * kFontPt) << what << " font " << font;
    }
    EXPECT_NEAR(fig->rendered_font_size() / fig->rendered_page_width() * nominal_pt, kFontPt, 0.05)
        << what;
    if (fig == &series)
      for (const auto& L : fig->layouts())
        EXPECT_GE((L.data_page[3] - L.data_page[2]) * fig->height_in(), 0.9) << what;
  }
}

/// The outlines ("d" of the glyph symbols, the .notdef glyphs *-0 left out) of the glyphs a
/// written SVG draws its text with: the cairo driver draws text as glyph outlines, so equal
/// text at equal size has equal outlines.
std::set<std::string> glyph_outlines(const fs::path& path) {
  std::ifstream in(path);
  const std::string s((std::istreambuf_iterator<char>(in)), {});
  std::set<std::string> out;
  for (auto at = s.find("id=\"glyph"); at != std::string::npos; at = s.find("id=\"glyph", at + 1)) {
    const auto dash = s.find('-', at), quote = s.find('"', at + 4);
    if (s.substr(dash + 1, quote - dash - 1) == "0") continue;
    const auto d = s.find(" d=\"", at), close = s.find("</symbol>", at);
    if (d == std::string::npos || d > close) continue;
    const std::string outline = s.substr(d + 4, s.find('"', d + 4) - d - 4);
    if (!outline.empty()) out.insert(outline);
  }
  return out;
}

TEST(FigureLayout, GreekLettersHatsAndDotsAreDrawnAsTheirGlyphs) {
  // Issue 26: labels were ASCII (theta_e, y^, dl_t/dt). A figure's SVG holds the outline of θ,
  // ŷ, ẑ and the dot of l̇ exactly as a figure whose only text is that character (a title at
  // the same size), and none of the ASCII spelling's is needed for that.
  // As a title, or as a y-axis label (rotated text has rotated outlines).
  auto reference = [](const std::string& text, bool y_label = false) {
    Figure fig(kColumnWidthIn, 1.0, 1, 1);
    auto& p = fig.panel(0, 0);
    p.set_limits(0, 1, 0, 1);
    p.hide_axes();
    p.set_labels("", y_label ? text : "", y_label ? "" : text);
    const auto stem = temp("glyph_reference");
    fig.save(stem, {ImageFormat::kSvg});
    return glyph_outlines(stem.string() + ".svg");
  };
  const auto theta = reference("θ"), y_hat = reference("ŷ"), z_hat = reference("ẑ", true);
  const auto l_dot = reference("l\u0307"), l = reference("l");
  ASSERT_EQ(theta.size(), 1u);
  ASSERT_FALSE(y_hat.empty());
  ASSERT_FALSE(z_hat.empty());
  // The dot's outline: the glyph(s) of l̇ that l alone has not.
  std::set<std::string> dot;
  for (const auto& g : l_dot)
    if (!l.count(g)) dot.insert(g);
  ASSERT_FALSE(dot.empty());
  auto contains = [](const std::set<std::string>& all, const std::set<std::string>& part) {
    for (const auto& g : part)
      if (!all.count(g)) return false;
    return true;
  };
  // The ellipse frame (paper Figs. 2–3): axes ŷ, ẑ; the legend's θe.
  EllipseView v;
  v.label = "test";
  v.radius = 50;
  v.elevation = 0.6;
  v.ry = 45;
  v.rz = 25;
  v.nodes = {"10"};
  v.is_kite = {true};
  v.yh.assign(1, {});
  v.zh.assign(1, {});
  for (int k = 0; k < 12; ++k) {
    v.phase.push_back(k < 6 ? 0 : 1);
    v.yh[0].push_back(40 * std::cos(k * 0.5236));
    v.zh[0].push_back(20 * std::sin(k * 0.5236));
  }
  const auto ellipse = trajectories_figure({v}, "Fig");
  const auto stem = temp("greek_ellipse");
  ellipse.save(stem, {ImageFormat::kSvg});
  const auto drawn = glyph_outlines(stem.string() + ".svg");
  EXPECT_TRUE(contains(drawn, theta)) << "no θ in the ellipse frame's legend";
  EXPECT_TRUE(contains(drawn, y_hat)) << "no ŷ on the ellipse frame's axis";
  EXPECT_TRUE(contains(drawn, z_hat)) << "no ẑ on the ellipse frame's axis";
  // The time series: the reel speed l̇_t (its title, horizontal).
  const auto series = timeseries_figure(smooth_solution(), 3);
  const auto ts = temp("greek_series");
  series.save(ts, {ImageFormat::kSvg});
  EXPECT_TRUE(contains(glyph_outlines(ts.string() + ".svg"), dot)) << "no dot of l̇ in the series";
}

}  // namespace
}  // namespace awefarm::plot
