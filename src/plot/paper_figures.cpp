#include "awefarm/plot/paper_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "plot_util.hpp"

namespace awefarm::plot {
namespace {
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180;

std::vector<double> column(const json& block, const std::string& name) {
  if (!block.contains(name)) throw InputError("solution", name, "is missing from the grid");
  return block[name]["values"].get<std::vector<double>>();
}
}  // namespace

EllipseView ellipse_view(const json& sol, const std::string& label) {
  if (!sol.is_object() || !sol.value("succeeded", false) || !sol["grid"].is_object())
    throw InputError("solution", label, "must be a converged solve (succeeded: true, with a grid)");
  const auto& mopt = sol["problem"]["model"];
  if (!mopt.value("flight_cylinder", false))
    throw InputError("solution", label, "must have the flight cylinder (model.flight_cylinder)");
  EllipseView v;
  v.label = label;
  const auto& th = sol["grid"]["theta"];
  v.radius = th["ell_radius"]["value"];
  v.elevation = th["ell_elevation"]["value"];
  v.phi0 = th["ell_theta"]["value"];
  const auto& sys = sol["problem"]["system"];
  const auto arch = model::Architecture::of(
      model::architecture_kind_from_string(sys.value("architecture", ""),
                                           "solution.problem.system.architecture"),
      sys.value("kites", 0));  // absent before N-kite units: single / dual
  v.kites = arch.num_kites();
  v.no_overlap = arch.num_kites() > 1 && mopt.value("no_overlap", false);
  const double b = sol["problem"]["aircraft"]["span"];
  const auto margin = model::ellipse_margin_from_string(mopt.value("ellipse_margin", "paper"),
                                                        "solution.problem.model.ellipse_margin");
  const auto axes = model::ellipse_axes(v.radius, v.elevation, b, margin);
  v.ry = axes.y;
  v.rz = axes.z;
  v.nodes = arch.node_labels();
  for (int n = 1; n < arch.num_nodes(); ++n) v.is_kite.push_back(arch.is_kite(n));
  const auto& x = sol["grid"]["x"];
  for (const auto& n : v.nodes) {
    const auto qx = column(x, "q" + n + "[0]"), qy = column(x, "q" + n + "[1]"),
               qz = column(x, "q" + n + "[2]");
    std::vector<double> yh(qx.size()), zh(qx.size());
    for (std::size_t i = 0; i < qx.size(); ++i) {
      const auto c = model::cylinder_point(qx[i], qy[i], qz[i], v.elevation);
      yh[i] = c.y;
      zh[i] = c.z;
    }
    v.yh.push_back(yh);
    v.zh.push_back(zh);
  }
  v.phase = sol["grid"]["phase"]["values"].get<std::vector<int>>();
  return v;
}

Figure trajectories_figure(const std::vector<EllipseView>& views, const std::string& title) {
  AWEFARM_DEMAND(!views.empty());
  const int n = static_cast<int>(views.size());
  // One view fills a column; two or three share the text width, square boxes under a legend of
  // up to six entries.
  Figure fig(n == 1 ? kColumnWidthIn : kTextWidthIn, n == 1 ? 4.2 : kTextWidthIn / n + 1.9, 1, n);
  for (int i = 0; i < n; ++i) {
    const auto& v = views[i];
    Panel& p = fig.panel(0, i);
    const double lim = 1.15 * v.radius;
    p.set_limits(-lim, lim, -lim, lim, true);
    const double off = -10 * lim;  // legend-only lines, outside the plotted area
    p.set_labels("ŷ [m]", "ẑ [m]", i == 0 ? fmt::format("{}: {}", title, v.label) : v.label);
    p.ellipse(0, 0, v.radius, v.radius * std::sin(v.elevation), 0, colors::kGrey, false, 1.0);
    p.line({off, off}, {off, off}, colors::kGrey, 1.0, LineStyle::kSolid,
           fmt::format("cylinder R = {:.1f} m, θ#de#u = {:.1f}°", v.radius, v.elevation / kDeg));
    if (v.ry > 0 && v.rz > 0) {
      p.ellipse(0, 0, v.ry, v.rz, 0, detail::kBoundary, false, 1.8);
      p.line({off, off}, {off, off}, detail::kBoundary, 1.8, LineStyle::kSolid,
             "boundary (wing inside)");
    }
    if (v.no_overlap && v.kites == 2) {
      // h_no = ẑ cos φ0 − ŷ sin φ0 = 0: the line through the origin along (cos φ0, sin φ0).
      const double c = std::cos(v.phi0), s = std::sin(v.phi0), L = v.radius;
      p.line({-L * c, L * c}, {-L * s, L * s}, colors::kGrey, 1.2, LineStyle::kDashed,
             fmt::format("no-overlap plane, φ#d0#u = {:.0f}°", v.phi0 / kDeg));
    } else if (v.no_overlap) {
      // The sector edges φ0 + 2πk/N (docs/model-formulation.md §9.2): rays from the centre.
      const double L = v.radius;
      for (int k = 0; k < v.kites; ++k) {
        const double a = v.phi0 + 2 * std::numbers::pi * k / v.kites;
        p.line({0.0, L * std::cos(a)}, {0.0, L * std::sin(a)}, colors::kGrey, 1.2,
               LineStyle::kDashed,
               k == 0 ? fmt::format("sector edges, φ#d0#u = {:.0f}°", v.phi0 / kDeg) : "");
      }
    }
    // Kites by colour, the phases by line style.
    std::size_t kite = 0;
    for (std::size_t k = 0; k < v.nodes.size(); ++k) {
      if (v.is_kite[k]) {
        detail::phase_paths(p, v.phase, v.yh[k], v.zh[k], detail::kite_color(kite));
        p.line({off, off}, {off, off}, detail::kite_color(kite), 1.6, LineStyle::kSolid,
               "kite " + v.nodes[k]);
        ++kite;
      } else {
        auto y = v.yh[k], z = v.zh[k];
        y.insert(y.begin(), y.back());
        z.insert(z.begin(), z.back());
        p.line(y, z, colors::kBlack, 0.8, LineStyle::kDotted, "juncture node");
      }
    }
    p.line({off, off}, {off, off}, colors::kBlack, 1.6, LineStyle::kSolid, "reel-out");
    p.line({off, off}, {off, off}, colors::kBlack, 1.6, LineStyle::kDashed, "reel-in");
  }
  return fig;
}

study::FarmStudyResult farm_of_solution(const json& sol, int units) {
  const auto v = ellipse_view(sol, sol.value("name", "solution"));
  study::FarmStudyInput in;
  auto& L = in.layout;
  L.unit_diameter = 2 * v.radius;  // d = 2R (paper Sec. IV-B)
  L.elevation = v.elevation;
  L.unit_count = 0;  // from the sizing rule N = ρ D²/d²
  L.park_diameter = L.unit_diameter * std::sqrt(units / L.packing_density);
  L.l_min = sol["summary"]["l_t_min_m"];
  return study::run_farm_study(in);
}

}  // namespace awefarm::plot
