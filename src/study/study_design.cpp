#include "awefarm/study/study_design.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace awefarm::study {

namespace {
constexpr EnumNames<DesignKind, 3> kDesignKinds{{{DesignKind::kFull, "full"},
                                                 {DesignKind::kOneAtATime, "one_at_a_time"},
                                                 {DesignKind::kPoints, "points"}}};
}  // namespace

DesignKind design_kind_from_string(const std::string& text, const std::string& field) {
  return enum_from_name(kDesignKinds, text, field);
}

const char* to_string(DesignKind kind) { return enum_name(kDesignKinds, kind).data(); }

double design_size(DesignKind kind, const std::vector<Factor>& factors, std::size_t given) {
  if (kind == DesignKind::kPoints) return static_cast<double>(given);
  double n = kind == DesignKind::kFull ? 1 : 1;
  if (kind == DesignKind::kFull) {
    for (const auto& f : factors) n *= static_cast<double>(f.levels.size());
  } else {
    for (const auto& f : factors) n += static_cast<double>(f.levels.size());
  }
  return n;
}

std::vector<DesignPoint> expand_design(DesignKind kind, const std::vector<Factor>& factors,
                                       const std::vector<DesignPoint>& given) {
  std::vector<DesignPoint> pts;
  switch (kind) {
    case DesignKind::kPoints:
      pts = given;
      break;
    case DesignKind::kOneAtATime:
      pts.push_back({});
      for (const auto& f : factors)
        for (const auto& l : f.levels) pts.push_back({{{f.key, l}}});
      break;
    case DesignKind::kFull: {
      std::vector<std::size_t> idx(factors.size(), 0);
      for (const auto& f : factors)
        if (f.levels.empty()) return {};
      while (true) {
        DesignPoint p;
        for (std::size_t i = 0; i < factors.size(); ++i)
          p.settings.emplace_back(factors[i].key, factors[i].levels[idx[i]]);
        pts.push_back(std::move(p));
        std::size_t k = factors.size();
        while (k > 0) {
          --k;
          if (++idx[k] < factors[k].levels.size()) break;
          idx[k] = 0;
          if (k == 0) return pts;
        }
        if (factors.empty()) return pts;
      }
    }
  }
  std::vector<DesignPoint> unique;
  std::set<std::vector<std::pair<std::string, std::string>>> seen;
  for (auto& p : pts) {
    auto key = p.settings;
    std::sort(key.begin(), key.end());
    if (seen.insert(key).second) unique.push_back(std::move(p));
  }
  return unique;
}

double table_distance_term(const CaseResult& r) {
  if (!r.converged || !(r.power_density > 0) || !(r.power_kw > 0) || !(r.radius > 0))
    return std::numeric_limits<double>::infinity();
  const PaperRow& p = paper_row(r.label);
  auto l2 = [](double x, double ref) {
    const double l = std::log(x / ref);
    return l * l;
  };
  double d = l2(r.power_density, p.power_density) + l2(r.power_kw, p.power_kw);
  if (r.label != 'E') d += l2(r.radius, p.radius);  // E: R fixed at the paper's value
  const double da = (r.induction - p.induction) / 0.05;
  d += da * da;
  if (r.label != 'E') {  // θe* ≈ 40° stated for the PD optima A–D (paper Sec. V-A)
    const double dt = (r.elevation_deg - 40.0) / 5.0;
    d += dt * dt;
  }
  return d;
}

double table_distance(const std::vector<CaseResult>& results) {
  double d = 0;
  for (const auto& r : results) d += table_distance_term(r);
  return d;
}

}  // namespace awefarm::study
