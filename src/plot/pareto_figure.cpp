#include "awefarm/plot/pareto_figure.hpp"

#include <algorithm>

namespace awefarm::plot {

Figure pareto_figure(const std::vector<ParetoFront>& fronts,
                     const std::vector<MarkedPoint>& marks) {
  Figure fig(kColumnWidthIn, 3.2);
  Panel& p = fig.panel(0, 0);
  const Color palette[] = {colors::kBlue,   colors::kOrange, colors::kGreen,
                           colors::kPurple, colors::kRed,    colors::kGrey};
  double xmax = 0, ymax = 0;
  int ci = 0;
  for (const auto& f : fronts) {
    std::vector<double> x, y;
    for (const auto& pt : io::sorted_by_radius(f.points))
      if (pt.converged) {
        x.push_back(pt.power_per_wing_area / 1e3);
        y.push_back(pt.power_density);
      }
    const Color c = palette[ci++ % 6];
    if (!x.empty()) {
      p.line(x, y, c, 2.0, LineStyle::kSolid, f.label);
      p.markers(x, y, c);
      xmax = std::max(xmax, *std::max_element(x.begin(), x.end()));
      ymax = std::max(ymax, *std::max_element(y.begin(), y.end()));
    }
  }
  for (const auto& m : marks) {
    xmax = std::max(xmax, m.power_per_wing_area / 1e3);
    ymax = std::max(ymax, m.power_density);
  }
  if (xmax <= 0) xmax = 1;
  if (ymax <= 0) ymax = 1;
  for (const auto& m : marks) {
    p.markers({m.power_per_wing_area / 1e3}, {m.power_density}, colors::kBlack);
    p.text(m.power_per_wing_area / 1e3 + 0.012 * xmax, m.power_density + 0.02 * ymax, m.label,
           colors::kBlack, 0.0);
  }
  p.set_limits(0, 1.1 * xmax, 0, 1.12 * ymax);
  p.set_labels("power per wing area P_S [kW/m²]", "power density PD [MW/km²]",
               "Pareto front (paper Fig. 4)");  // fits the column (docs/figures.md)
  return fig;
}

}  // namespace awefarm::plot
