#pragma once
/// @file paper_figures.hpp
/// The paper's figures drawn from saved results (solution.json files): Figs. 2–3, PD-optimal
/// trajectories in the ellipse (cylinder) frame ŷ = q_y, ẑ = q_z cos θe − q_x sin θe with the
/// ellipse boundary and the no-overlap half plane; and Fig. 1's farm with the unit size d = 2R
/// of a computed case.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/plot/figure.hpp"
#include "awefarm/study/farm_study.hpp"

namespace awefarm::plot {

/// One solution seen in the ellipse frame.
struct EllipseView {
  std::string label;
  double radius = 0, elevation = 0;  ///< R [m], θe [rad]
  double ry = 0, rz = 0;             ///< the boundary's semi-axes (margin applied) [m]
  bool no_overlap = false;
  int kites = 1;                   ///< number of kites (N ≥ 3: sector edges, not one line)
  double phi0 = 0;                 ///< no-overlap half-plane angle φ0 [rad]
  std::vector<std::string> nodes;  ///< node labels ("10", "21", "31")
  std::vector<bool> is_kite;
  std::vector<std::vector<double>> yh, zh;  ///< [node][grid point]
  std::vector<int> phase;
};

/// @throws InputError("solution", label, rule) for a failed solve or one without the cylinder.
EllipseView ellipse_view(const nlohmann::json& solution, const std::string& label);

/// Paper Figs. 2–3: one panel per view, side by side, equal aspect: the cylinder section
/// (R, R sin θe, grey), the boundary with margin (red), the no-overlap line ẑ cos φ0 = ŷ sin φ0
/// (grey dashed), every node's path (kites by colour, reel-out solid and reel-in dashed, the
/// M-AWES juncture node thin black dotted).
Figure trajectories_figure(const std::vector<EllipseView>& views, const std::string& title);

/// Paper Fig. 1 with a computed unit: d = 2R and θe of `solution`, about `units` units, the
/// lowest tether length from the solution's minimum l_t. Returns the study (for its numbers).
study::FarmStudyResult farm_of_solution(const nlohmann::json& solution, int units = 40);

}  // namespace awefarm::plot
