#pragma once
// Plot helpers shared by the figures (private to src/plot).
#include <string>
#include <vector>

#include "awefarm/plot/figure.hpp"

namespace awefarm::plot::detail {

/// The colour of kite i (0-based) in every figure: kites are told apart by colour, the phases
/// by line style (phase_paths).
inline Color kite_color(std::size_t i) {
  constexpr Color palette[] = {colors::kBlue, colors::kRed, colors::kGreen, colors::kPurple,
                               colors::kOrange};
  return palette[i % 5];
}

/// The flight-cylinder constraint's ellipse boundary (dark slate, as on the results page; red
/// and orange are kite colours).
inline constexpr Color kBoundary{51, 85, 85};

/// The path (a[i], b[i]) of one node in colour `c`, reel-out solid and reel-in dashed, closed
/// over the period: the last grid point is the periodic node x_N = x_0, so the path starts
/// there. `phase[i]` is 0 on reel-out, 1 on reel-in. No legend (legend_entry).
inline void phase_paths(Panel& p, const std::vector<int>& phase, const std::vector<double>& a,
                        const std::vector<double>& b, Color c, double width = 1.6) {
  const std::size_t n = a.size();
  if (n == 0) return;
  std::vector<double> xa{a[n - 1]}, xb{b[n - 1]};
  int ph = phase[0];
  auto flush = [&] { p.line(xa, xb, c, width, ph == 0 ? LineStyle::kSolid : LineStyle::kDashed); };
  for (std::size_t i = 0; i < n; ++i) {
    if (phase[i] != ph) {
      flush();
      xa = {xa.back()};
      xb = {xb.back()};
      ph = phase[i];
    }
    xa.push_back(a[i]);
    xb.push_back(b[i]);
  }
  flush();
}

/// A legend entry only: a zero-length line outside the panel's limits (set them first).
inline void legend_entry(Panel& p, Color c, LineStyle style, double width, std::string text) {
  const double x = p.xmin_ - 10 * (p.xmax_ - p.xmin_), y = p.ymin_ - 10 * (p.ymax_ - p.ymin_);
  p.line({x, x}, {y, y}, c, width, style, std::move(text));
}

}  // namespace awefarm::plot::detail
