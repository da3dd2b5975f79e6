#include "awefarm/plot/powercurve_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace awefarm::plot {
using nlohmann::json;

Figure powercurve_figure(const json& doc) {
  Figure fig(kTextWidthIn, 2.8, 1, 2);
  std::vector<double> u, p, pd, fu, ru, rp, rpd;
  double umin = 1e9, umax = 0, pmax = 0, pdmax = 0;
  for (const auto& x : doc["points"]) {
    const double v = x["wind_speed_m_per_s"].get<double>();
    umin = std::min(umin, v);
    umax = std::max(umax, v);
    if (x["converged"].get<bool>() && x["average_power_kW"].is_number()) {
      u.push_back(v);
      p.push_back(x["average_power_kW"].get<double>());
      pd.push_back(x["power_density_MW_per_km2"].get<double>());
      if (x["region"] == "rated") {
        ru.push_back(v);
        rp.push_back(p.back());
        rpd.push_back(pd.back());
      }
      pmax = std::max(pmax, p.back());
      pdmax = std::max(pdmax, pd.back());
    } else {
      fu.push_back(v);
    }
  }
  if (umax <= umin) {
    umin -= 1;
    umax += 1;
  }
  const std::string name = doc.value("name", "");
  for (int c = 0; c < 2; ++c) {
    auto& pan = fig.panel(0, c);
    const auto& y = c == 0 ? p : pd;
    const double ymax = std::max(c == 0 ? pmax : pdmax, 1e-3) * 1.15;
    pan.set_limits(umin - 0.5, umax + 0.5, 0, ymax);
    pan.set_labels("wind speed u_ref [m/s]", c == 0 ? "P [kW]" : "PD [MW/km²]",
                   fmt::format("{} ({} cylinder): {}", name, doc.value("mode", "?"),
                               c == 0 ? "mean power" : "power density"));
    if (!u.empty()) {
      pan.line(u, y, colors::kBlue, 1.5);
      pan.markers(u, y, colors::kBlue, "converged");
    }
    if (!ru.empty())
      pan.markers(ru, c == 0 ? rp : rpd, colors::kOrange, "rated (peak reel-out power)");
    if (!fu.empty())
      pan.markers(fu, std::vector<double>(fu.size(), 0.0), colors::kRed,
                  "no orbit (below cut-in / beyond limit)");
  }
  return fig;
}

Figure resource_figure(const json& doc) {
  Figure fig(kTextWidthIn, 2.8, 1, 2);
  const auto& bins = doc["annual"]["bins"];
  double hmax = 0, emax = 0, vmax = 1;
  double width = 1;
  std::vector<double> centres;
  for (const auto& b : bins) {
    hmax = std::max(hmax, b["hours_per_year"].get<double>());
    emax = std::max(emax, b["energy_MWh_per_year"].get<double>());
    vmax = std::max(vmax, b["to_m_per_s"].get<double>());
    centres.push_back(0.5 * (b["from_m_per_s"].get<double>() + b["to_m_per_s"].get<double>()));
  }
  for (std::size_t i = 1; i < centres.size(); ++i)
    width = std::min(width, 0.8 * (centres[i] - centres[i - 1]));
  for (int c = 0; c < 2; ++c) {
    auto& pan = fig.panel(0, c);
    const double ymax = std::max(c == 0 ? hmax : emax, 1e-6) * 1.15;
    pan.set_limits(0, vmax + 0.5, 0, ymax);
    pan.set_labels("wind speed at the reference height [m/s]",
                   c == 0 ? "hours per year" : "energy per unit [MWh/yr]",
                   c == 0 ? fmt::format("resource at {:g} m: hours per bin",
                                        doc["site"].value("reference_height_m", 0.0))
                          : fmt::format("energy per bin: {:.1f} MWh/yr in total",
                                        doc["annual"]["energy_per_unit_MWh"].get<double>()));
    for (const auto& b : bins) {
      const double lo = b["from_m_per_s"].get<double>(), hi = b["to_m_per_s"].get<double>();
      const double a = hi > lo ? lo : lo - width / 2, z = hi > lo ? hi : lo + width / 2;
      const double h =
          c == 0 ? b["hours_per_year"].get<double>() : b["energy_MWh_per_year"].get<double>();
      if (h <= 0) continue;
      pan.polygon({a, z, z, a}, {0, 0, h, h}, c == 0 ? colors::kSky : colors::kOrange);
    }
  }
  return fig;
}

std::string coverage_sentence(const json& c) {
  if (!c.is_object()) return "coverage: not stated (a powercurve.json written before it was)";
  const auto number = [&c](const char* key, std::size_t i = 0) {
    const auto it = c.find(key);
    const json* v = it == c.end() ? nullptr : &*it;
    if (v && v->is_array()) v = i < v->size() ? &(*v)[i] : nullptr;
    return v && v->is_number() ? v->get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  if (!std::isfinite(number("u_min"))) return "coverage: the curve is empty";
  const double below = number("share_hours_below"), above = number("share_hours_above");
  const std::string range =
      fmt::format("{:g}-{:g} m/s (resource quantiles {:.3f}-{:.3f})", number("u_min"),
                  number("u_max"), number("quantiles_covered", 0), number("quantiles_covered", 1));
  const auto lb = c.find("annual_energy_is_lower_bound");
  if (lb != c.end() && *lb == true)
    return fmt::format(
        "annual energy is a LOWER BOUND: {:.1f} % of the wind hours lie outside the curve's {} "
        "({:.1f} % below, {:.1f} % above) and count as zero",
        100 * (below + above), range, 100 * below, 100 * above);
  return fmt::format(
      "coverage: the curve spans {}; the {:.1f} % of hours outside it are below "
      "cut-in or beyond the limit",
      range, 100 * (below + above));
}

}  // namespace awefarm::plot
