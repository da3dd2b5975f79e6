#include "awefarm/io/paper_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "plot_util.hpp"

namespace awefarm::io {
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
  const auto& model = sol["problem"]["model"];
  if (!model.value("flight_cylinder", false))
    throw InputError("solution", label, "must have the flight cylinder (model.flight_cylinder)");
  EllipseView v;
  v.label = label;
  const auto& th = sol["grid"]["theta"];
  v.radius = th["ell_radius"]["value"];
  v.elevation = th["ell_elevation"]["value"];
  v.phi0 = th["ell_theta"]["value"];
  const bool dual = sol["problem"]["system"]["architecture"] == "dual";
  v.no_overlap = dual && model.value("no_overlap", false);
  const double b = sol["problem"]["aircraft"]["span"];
  if (model.value("ellipse_margin", "paper") == "paper") {
    v.ry = v.radius - 0.5 * b;  // paper eqs. (10)–(11)
    v.rz = v.radius * std::sin(v.elevation) - 0.5 * b;
  } else {
    v.ry = v.radius - b;
    v.rz = (v.radius - b) * std::sin(v.elevation);
  }
  v.nodes = dual ? std::vector<std::string>{"10", "21", "31"} : std::vector<std::string>{"10"};
  v.is_kite = dual ? std::vector<bool>{false, true, true} : std::vector<bool>{true};
  const auto& x = sol["grid"]["x"];
  for (const auto& n : v.nodes) {
    const auto qx = column(x, "q" + n + "[0]"), qy = column(x, "q" + n + "[1]"),
               qz = column(x, "q" + n + "[2]");
    std::vector<double> zh(qx.size());
    for (std::size_t i = 0; i < qx.size(); ++i)
      zh[i] = qz[i] * std::cos(v.elevation) - qx[i] * std::sin(v.elevation);  // paper eq. (9)
    v.yh.push_back(qy);
    v.zh.push_back(zh);
  }
  v.phase = sol["grid"]["phase"]["values"].get<std::vector<int>>();
  return v;
}

Figure trajectories_figure(const std::vector<EllipseView>& views, const std::string& title) {
  AWEFARM_DEMAND(!views.empty());
  const int n = static_cast<int>(views.size());
  Figure fig(520 * n, 560, 1, n);
  for (int i = 0; i < n; ++i) {
    const auto& v = views[i];
    Panel& p = fig.panel(0, i);
    const double lim = 1.15 * v.radius;
    p.set_limits(-lim, lim, -lim, lim, true);
    const double off = -10 * lim;  // legend-only lines, outside the plotted area
    p.set_labels("y^ [m]", "z^ [m]", i == 0 ? fmt::format("{}: {}", title, v.label) : v.label);
    p.ellipse(0, 0, v.radius, v.radius * std::sin(v.elevation), 0, colors::kGrey, false, 1.0);
    p.line(
        {off, off}, {off, off}, colors::kGrey, 1.0, LineStyle::kSolid,
        fmt::format("cylinder R = {:.1f} m, theta_e = {:.1f} deg", v.radius, v.elevation / kDeg));
    if (v.ry > 0 && v.rz > 0) {
      p.ellipse(0, 0, v.ry, v.rz, 0, colors::kRed, false, 1.8);
      p.line({off, off}, {off, off}, colors::kRed, 1.8, LineStyle::kSolid,
             "boundary (wing inside)");
    }
    if (v.no_overlap) {
      // h_no = ẑ cos φ0 − ŷ sin φ0 = 0: the line through the origin along (cos φ0, sin φ0).
      const double c = std::cos(v.phi0), s = std::sin(v.phi0), L = v.radius;
      p.line({-L * c, L * c}, {-L * s, L * s}, colors::kBlack, 1.2, LineStyle::kDashed,
             fmt::format("no-overlap plane, phi_0 = {:.0f} deg", v.phi0 / kDeg));
    }
    bool legend = true;
    for (std::size_t k = 0; k < v.nodes.size(); ++k) {
      if (v.is_kite[k]) {
        detail::phase_paths(p, v.phase, v.yh[k], v.zh[k], legend);
        legend = false;
      } else {
        auto y = v.yh[k], z = v.zh[k];
        y.insert(y.begin(), y.back());
        z.insert(z.begin(), z.back());
        p.line(y, z, colors::kBlack, 0.8, LineStyle::kDotted, "juncture node");
      }
    }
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

}  // namespace awefarm::io
