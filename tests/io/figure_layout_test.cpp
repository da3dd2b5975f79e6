// Layout of io::Figure (issue 11 item 14): legends never intersect the data box (they get a band
// above it), tick labels never collide, and algebraic series of the time-series figure are drawn
// per collocation interval. The boxes are the ones the renderer used (Figure::layouts() after
// save(); the legend's size is PLplot's own, from pllegend).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "awefarm/io/figure.hpp"
#include "awefarm/io/orbit_io.hpp"

namespace awefarm::io {
namespace {
namespace fs = std::filesystem;

bool intersects(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return a[0] < b[1] && b[0] < a[1] && a[2] < b[3] && b[2] < a[3];
}

fs::path temp(const std::string& stem) {
  const auto dir = fs::temp_directory_path() / "awefarm_figure_layout_test";
  fs::create_directories(dir);
  return dir / stem;
}

void expect_legends_clear(const Figure& fig, const std::string& what) {
  ASSERT_FALSE(fig.layouts().empty()) << what;
  for (std::size_t i = 0; i < fig.layouts().size(); ++i) {
    const auto& L = fig.layouts()[i];
    EXPECT_LT(L.data[0], L.data[1]) << what << " panel " << i;
    EXPECT_LT(L.data[2], L.data[3]) << what << " panel " << i;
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
  Figure fig(1650, 620, 1, 3);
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

/// A solution on 3 intervals of degree 2 with a power that jumps at every interval start.
study::OrbitSolution stepped_solution() {
  study::OrbitSolution s;
  s.succeeded = true;
  s.period = 3;
  s.t_ro = 1.5;
  s.average_power = 1000;
  s.x_names = {"l_t", "dl_t"};
  s.output_names = {"tension10", "power"};
  s.output_units = {"N", "W"};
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

TEST(FigureLayout, TimeseriesDrawsAlgebraicSeriesPerIntervalAndKeepsLegendsClear) {
  const auto s = stepped_solution();
  auto fig = timeseries_figure(s, 2);
  // Power panel: one line per interval through its 2 points; none spans a boundary.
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
    if (q.kind == Panel::Prim::kLine && !q.legend.empty()) ++power_lines;
  EXPECT_EQ(power_lines, 1);
}

}  // namespace
}  // namespace awefarm::io
