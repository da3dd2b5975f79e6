#include "awefarm/io/study_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace awefarm::io {
namespace {
using nlohmann::json;

double num_or(const json& v, double fallback) { return v.is_number() ? v.get<double>() : fallback; }

}  // namespace

std::vector<StudySummaryRow> study_summary_rows(const json& s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool cases = s.at("base").contains("cases");
  std::vector<StudySummaryRow> rows;
  for (const auto& p : s.at("points")) {
    StudySummaryRow row;
    row.point = p.at("point").get<int>();
    for (const auto& [k, v] : p.at("settings").items())
      row.settings +=
          fmt::format("{}{}={}", row.settings.empty() ? "" : " ", k, v.get<std::string>());
    row.paper_cases = cases;
    row.distance = num_or(p.value("distance", json()), nan);
    row.converged = p.at("converged").get<int>();
    row.runs = p.at("runs").get<int>();
    if (!cases) {
      const json& r = s.at("runs").at(p.at("runs_index").at(0).get<std::size_t>());
      const json& q = r.at("quantities");
      row.outcome = r.at("outcome").get<std::string>();
      row.pd = num_or(q.value("PD_MW_per_km2", json()), nan);
      row.p_kw = num_or(q.value("P_kW", json()), nan);
      row.r = num_or(q.value("R_m", json()), nan);
      row.a = num_or(q.value("a", json()), nan);
      row.theta_e_deg = num_or(q.value("theta_e_deg", json()), nan);
    }
    rows.push_back(std::move(row));
  }
  if (cases)  // best first
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      const double inf = std::numeric_limits<double>::infinity();
      return (std::isnan(a.distance) ? inf : a.distance) <
             (std::isnan(b.distance) ? inf : b.distance);
    });
  return rows;
}

std::string study_summary(const json& s) {
  std::string out =
      fmt::format("awefarm study '{}': {} design, {} point(s), {} run(s)\n", s.value("name", "?"),
                  s.value("design", "?"), s["points"].size(), s["runs"].size());
  const auto shown = [](double v, const char* spec) {
    return std::isnan(v) ? std::string("-") : fmt::format(fmt::runtime(spec), v);
  };
  for (const auto& r : study_summary_rows(s)) {
    const std::string set = fmt::format(" {}", r.settings.empty() ? "(base)" : r.settings);
    if (r.paper_cases)
      out += fmt::format("  p{:04d} distance to Table I {:>9}  converged {}/{}  {}\n", r.point,
                         shown(r.distance, "{:.3f}"), r.converged, r.runs, set);
    else
      out += fmt::format("  p{:04d} {:<10} PD {:>8} P {:>9} kW R {:>7} m a {:>6} th_e {:>5}  {}\n",
                         r.point, r.outcome, shown(r.pd, "{:.3f}"), shown(r.p_kw, "{:.3f}"),
                         shown(r.r, "{:.2f}"), shown(r.a, "{:.3f}"), shown(r.theta_e_deg, "{:.1f}"),
                         set);
  }
  return out;
}

double study_level_mean(const json& runs, const std::string& series, const std::string& key,
                        const std::string& level, const char* column) {
  double sum = 0;
  int n = 0;
  for (const auto& r : runs) {
    if (!series.empty() && r.value("case", "") != series) continue;
    const json& set = r["settings"];
    if (!set.contains(key) || set[key].get<std::string>() != level) continue;
    const json& v = r["quantities"][column];
    if (!v.is_number()) continue;
    sum += v.get<double>();
    ++n;
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

json study_main_effects(const json& s) {
  json out = json::array();
  std::vector<std::string> series;
  const json cases = s.contains("base") ? s["base"].value("cases", json()) : json();
  if (cases.is_array() && !cases.empty())
    for (const auto& c : cases) series.push_back(c.get<std::string>());
  else
    series.push_back("");
  const json& runs = s.at("runs");
  std::vector<std::string> columns;  // in the order the runs record them
  for (const auto& r : runs)
    if (r.contains("quantities"))
      for (const auto& [k, v] : r["quantities"].items())
        if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
  for (const auto& f : s.value("factors", json::array())) {
    const std::string key = f.at("key").get<std::string>();
    const auto levels = f.at("levels").get<std::vector<std::string>>();
    json qs = json::array();
    for (const auto& col : columns) {
      json lines = json::array();
      bool any = false;
      for (const auto& c : series) {
        json means = json::array();
        for (const auto& l : levels) {
          const double m = study_level_mean(runs, c, key, l, col.c_str());
          any = any || std::isfinite(m);
          means.push_back(std::isfinite(m) ? json(m) : json(nullptr));
        }
        lines.push_back(
            {{"name", c.empty() ? std::string("mean") : "case " + c}, {"means", means}});
      }
      if (any) qs.push_back({{"column", col}, {"label", col}, {"series", lines}});
    }
    out.push_back({{"factor", key}, {"levels", levels}, {"quantities", qs}});
  }
  return out;
}

}  // namespace awefarm::io
