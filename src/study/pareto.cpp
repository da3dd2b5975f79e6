#include "awefarm/study/pareto.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include "awefarm/core/error.hpp"
#include "awefarm/core/parse.hpp"
#include "awefarm/study/number_list.hpp"

namespace awefarm::study {
RadiiSpec parse_radii(const std::string& text) {
  RadiiSpec r;
  if (text == "auto") return r;
  if (text.find(',') != std::string::npos) {  // R1,R2,...
    r.kind = RadiiSpec::Kind::kValues;
    r.values = parse_increasing_list(text, "radii", "m", std::numeric_limits<double>::max(), 1000);
    return r;
  }
  const auto c1 = text.find(':');
  if (c1 == std::string::npos) {
    int n = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (ec != std::errc() || p != text.data() + text.size() || n < 1 || n > 100)
      throw InputError("radii", text,
                       "must be FROM:TO:STEP [m], a count of radii in [1, 100], or auto");
    r.kind = RadiiSpec::Kind::kCount;
    r.count = n;
    return r;
  }
  const auto c2 = text.find(':', c1 + 1);
  if (c2 == std::string::npos || text.find(':', c2 + 1) != std::string::npos ||
      !parse_number(text.substr(0, c1), r.from) ||
      !parse_number(text.substr(c1 + 1, c2 - c1 - 1), r.to) ||
      !parse_number(text.substr(c2 + 1), r.step))
    throw InputError("radii", text,
                     "must be FROM:TO:STEP with three numbers [m], a count, or auto");
  r.kind = RadiiSpec::Kind::kList;
  if (!(r.from > 0)) throw InputError("radii", text, "FROM must be > 0 [m]");
  if (!(r.to >= r.from)) throw InputError("radii", text, "TO must be >= FROM");
  if (!(r.step > 0)) throw InputError("radii", text, "STEP must be > 0 [m]");
  if (!((r.to - r.from) / r.step <= 1000))
    throw InputError("radii", text, "must give at most 1000 radii");
  return r;
}

std::vector<double> sweep_radii(const RadiiSpec& spec, double r_star) {
  std::vector<double> out;
  switch (spec.kind) {
    case RadiiSpec::Kind::kList:
      for (int i = 0;; ++i) {
        const double r = spec.from + i * spec.step;
        if (r > spec.to * (1 + 1e-12)) break;
        if (r > r_star * (1 + 1e-6)) out.push_back(r);
      }
      break;
    case RadiiSpec::Kind::kValues:
      for (const double r : spec.values)
        if (r > r_star * (1 + 1e-6)) out.push_back(r);
      break;
    case RadiiSpec::Kind::kCount:
      for (int i = 1; i <= spec.count; ++i)
        out.push_back(r_star * std::pow(3.0, static_cast<double>(i) / spec.count));
      break;
    case RadiiSpec::Kind::kAuto:
      for (int i = 1; i <= 30; ++i) out.push_back(r_star * std::pow(1.15, i));
      break;
  }
  return out;
}

std::string check_front_trends(std::vector<ParetoPoint> points, double rel_tol) {
  std::erase_if(points, [](const ParetoPoint& p) { return !p.converged; });
  std::sort(points.begin(), points.end(),
            [](const ParetoPoint& a, const ParetoPoint& b) { return a.radius < b.radius; });
  for (std::size_t i = 1; i < points.size(); ++i) {
    const auto& a = points[i - 1];
    const auto& b = points[i];
    if (b.power_density > a.power_density * (1 + rel_tol))
      return fmt::format("PD rises from {:.4g} at R = {:.4g} m to {:.4g} at R = {:.4g} m",
                         a.power_density, a.radius, b.power_density, b.radius);
    if (b.average_power < a.average_power * (1 - rel_tol))
      return fmt::format("P falls from {:.6g} W at R = {:.4g} m to {:.6g} W at R = {:.4g} m",
                         a.average_power, a.radius, b.average_power, b.radius);
  }
  return {};
}

}  // namespace awefarm::study
