#pragma once
// The Pareto front figure (awefarm pareto's pareto.*, paper Fig. 4, docs/figures.md).
#include <string>
#include <vector>

#include "awefarm/io/pareto_io.hpp"
#include "awefarm/plot/figure.hpp"

namespace awefarm::plot {

/// One front of the figure.
struct ParetoFront {
  std::string label;
  std::vector<study::ParetoPoint> points;
};
/// A labelled point (e.g. a Table I case) drawn on top of the fronts.
struct MarkedPoint {
  std::string label;
  double power_per_wing_area = 0, power_density = 0;  ///< [W/m²], [W/m²]
};
/// Paper Fig. 4: PD [MW/km²] against P̄_S [kW/m²], one line per front (converged points only),
/// marked points labelled.
Figure pareto_figure(const std::vector<ParetoFront>& fronts,
                     const std::vector<MarkedPoint>& marks = {});

}  // namespace awefarm::plot
