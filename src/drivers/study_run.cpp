#include "awefarm/drivers/study_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/paper_case_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/study_io.hpp"
#include "awefarm/plot/figure.hpp"
#include "awefarm/runs/engine.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "run_tables.hpp"

namespace awefarm::drivers {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// A factor level's text for a CSV cell: TOML strings without their quotes.
std::string cell_text(const std::string& level) {
  if (level.size() >= 2 && level.front() == '"' && level.back() == '"')
    return level.substr(1, level.size() - 2);
  return level;
}

struct Quantity {
  const char* column;  // CSV / JSON name
  const char* label;   // figure axis
};
const std::vector<Quantity>& quantities() {
  static const std::vector<Quantity> q = {
      {"PD_MW_per_km2", "PD [MW/km2]"},
      {"P_kW", "P [kW]"},
      {"R_m", "R [m]"},
      {"a", "a [-]"},
      {"theta_e_deg", "theta_e [deg]"},
      {"period_s", "T [s]"},
      {"ellipse_share", "ellipse swept [-]"},  // ellipse_use.swept_share (solution.json)
      {"F_max_kN", "peak tether force [kN]"}};
  return q;
}

/// Table I quantities of a solution (null where the solve did not converge or has no value).
json quantities_of(const runs::RunRecord& r) {
  json q = json::object();
  const json& sol = r.solution;
  const bool ok = r.outcome == runs::RunOutcome::kConverged && sol.is_object() &&
                  sol.value("succeeded", false) && sol["summary"].is_object();
  auto get = [&](const char* k, double scale) -> json {
    if (!ok) return nullptr;
    const json& v = sol["summary"].value(k, json());
    return v.is_number() ? json(v.get<double>() * scale) : json(nullptr);
  };
  q["PD_MW_per_km2"] = get("power_density_W_per_m2", 1.0);
  q["P_kW"] = get("average_power_W", 1e-3);
  q["R_m"] = get("radius_m", 1.0);
  q["a"] = get("induction_factor", 1.0);
  q["theta_e_deg"] = get("elevation_deg", 1.0);
  q["period_s"] = get("period_s", 1.0);
  const json eu = ok ? sol.value("ellipse_use", json()) : json();
  q["ellipse_share"] = eu.is_object() && eu.value("swept_share", json()).is_number()
                           ? eu["swept_share"]
                           : json(nullptr);
  q["F_max_kN"] = get("max_tension_N", 1e-3);
  return q;
}

double num_or(const json& v, double fallback) { return v.is_number() ? v.get<double>() : fallback; }

}  // namespace

namespace {

/// Main effect of each factor on `q`: one panel per factor, one line per case (or one line),
/// the mean of the converged runs at each level.
plot::Figure main_effect_figure(const io::StudyPlan& plan, const json& runs, const Quantity& q) {
  const int nf = static_cast<int>(plan.factors.size());
  // Two panels per row across the text width (one in a column): factor keys as axis labels.
  const int cols = std::min(2, nf), rows = (nf + cols - 1) / cols;
  plot::Figure fig(cols == 1 ? plot::kColumnWidthIn : plot::kTextWidthIn, 2.6 * rows, rows, cols);
  const std::vector<plot::Color> palette = {plot::colors::kBlue, plot::colors::kOrange,
                                            plot::colors::kGreen, plot::colors::kRed,
                                            plot::colors::kPurple};
  std::vector<std::string> series;
  if (plan.cases.empty()) series.push_back("");
  for (char c : plan.cases) series.push_back(std::string(1, c));
  for (int f = 0; f < nf; ++f) {
    const auto& fac = plan.factors[f];
    plot::Panel& p = fig.panel(f / cols, f % cols);
    // Numeric levels on a numeric axis; others (booleans, names) at 0, 1, 2 ... with labels.
    std::vector<double> x;
    bool numeric = true;
    for (const auto& l : fac.levels) {
      char* end = nullptr;
      const double v = std::strtod(l.c_str(), &end);
      numeric = numeric && end && *end == '\0' && std::isfinite(v);
      x.push_back(v);
    }
    if (!numeric)
      for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i);
    double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
    std::vector<std::vector<double>> ys(series.size());
    for (std::size_t s = 0; s < series.size(); ++s) {
      for (const auto& lv : fac.levels)
        ys[s].push_back(io::study_level_mean(runs, series[s], fac.key, cell_text(lv), q.column));
      for (double y : ys[s])
        if (std::isfinite(y)) ylo = std::min(ylo, y), yhi = std::max(yhi, y);
    }
    if (!std::isfinite(ylo)) ylo = 0, yhi = 1;
    if (yhi - ylo < 1e-12 * std::max(1.0, std::abs(yhi)))
      ylo -= 0.5 * std::max(1e-3, std::abs(ylo)), yhi += 0.5 * std::max(1e-3, std::abs(yhi));
    const double pad = 0.12 * (yhi - ylo);
    double xlo = *std::min_element(x.begin(), x.end()), xhi = *std::max_element(x.begin(), x.end());
    if (xhi - xlo < 1e-12) xlo -= 0.5, xhi += 0.5;
    const double xpad = 0.08 * (xhi - xlo);
    p.set_limits(xlo - xpad, xhi + xpad, ylo - pad, yhi + pad);
    p.set_labels(fac.key, q.label, "");  // the figure is the main effect of each key
    for (std::size_t s = 0; s < series.size(); ++s) {
      std::vector<double> xs, yv;
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::isfinite(ys[s][i])) xs.push_back(x[i]), yv.push_back(ys[s][i]);
      if (xs.empty()) continue;
      const plot::Color c = palette[s % palette.size()];
      const std::string legend = series[s].empty() ? "" : "case " + series[s];
      if (xs.size() > 1) p.line(xs, yv, c, 1.5, plot::LineStyle::kSolid, legend);
      p.markers(xs, yv, c, xs.size() > 1 ? "" : legend);
    }
    if (!numeric)
      for (std::size_t i = 0; i < x.size(); ++i)
        p.text(x[i], ylo - 0.6 * pad, cell_text(fac.levels[i]), plot::colors::kBlack, 0.5);
  }
  return fig;
}

plot::Figure distance_figure(const json& points) {
  plot::Figure fig(plot::kColumnWidthIn, 2.6);
  plot::Panel& p = fig.panel(0, 0);
  std::vector<double> x, y;
  double best = std::numeric_limits<double>::infinity();
  int best_i = 0;
  for (const auto& pt : points) {
    if (!pt["distance"].is_number()) continue;
    x.push_back(pt["point"].get<int>());
    y.push_back(pt["distance"].get<double>());
    if (y.back() < best) best = y.back(), best_i = pt["point"].get<int>();
  }
  double yhi = y.empty() ? 1 : *std::max_element(y.begin(), y.end());
  const double n = static_cast<double>(points.size());
  p.set_limits(0.5, n + 0.5, 0, 1.1 * std::max(yhi, 1e-6));
  p.set_labels("study point", "distance to Table I", "distance to Table I (lower is closer)");
  for (std::size_t i = 0; i < x.size(); ++i)
    p.line({x[i], x[i]}, {0, y[i]}, plot::colors::kSky, 6.0);
  p.markers(x, y, plot::colors::kBlue);
  if (!x.empty())
    p.text(best_i, best + 0.04 * yhi, fmt::format("best p{:04d}", best_i), plot::colors::kRed, 0.5);
  return fig;
}

}  // namespace

int run_study(const StudyRequest& o) {
  const io::StudyPlan plan = io::load_study(o.study_file, o.force);
  require(o.jobs >= 0, "jobs", o.jobs, "must be >= 0 (0: number of cores)");
  const fs::path out = o.out.empty() ? fs::path("awefarm-out/study") / plan.name : o.out;
  // The runs.
  std::vector<runs::RunSpec> specs;
  std::vector<std::string> case_text;
  for (char l : plan.cases) case_text.push_back(io::paper_case_scenario(l, io::CaseSettings{}));
  const std::map<char, double> cost = {{'A', 5}, {'C', 4}, {'B', 3}, {'D', 2}, {'E', 1}};
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    std::vector<std::string> ov = plan.base_set;
    json settings = json::object();
    for (const auto& [k, v] : plan.points[i].settings) {
      ov.push_back(k + "=" + v);
      settings[k] = cell_text(v);
    }
    const std::size_t nc = std::max<std::size_t>(1, plan.cases.size());
    for (std::size_t c = 0; c < nc; ++c) {
      runs::RunSpec s;
      s.overrides = ov;
      s.tag = {{"point", i + 1}, {"settings", settings}};
      if (plan.cases.empty()) {
        s.id = fmt::format("runs/p{:04d}", i + 1);
        s.scenario_file = plan.scenario;
      } else {
        const char l = plan.cases[c];
        s.id = fmt::format("runs/p{:04d}_{}", i + 1, l);
        s.scenario_text = case_text[c];
        s.cost = cost.at(l);
        s.tag["case"] = std::string(1, l);
      }
      specs.push_back(std::move(s));
    }
  }
  if (o.dry_run) {
    fmt::print(
        "awefarm study '{}': {} design, {} point(s), {} run(s) into {} (validated; nothing solved "
        "or written)\n",
        plan.name, to_string(plan.design), plan.points.size(), specs.size(), out.string());
    for (const auto& s : specs) {
      std::string set;
      for (const auto& v : s.overrides) set += " --set " + v;
      fmt::print(
          "  {}: {}{}\n", s.id,
          plan.cases.empty() ? plan.scenario.string() : "case " + s.tag["case"].get<std::string>(),
          set);
    }
    return 0;
  }
  const json manifest{
      {"schema", "awefarm.study_plan/1"},
      {"study_file", fs::absolute(o.study_file).string()},
      {"study_text", plan.text},
      {"scenario_text", plan.scenario.empty() ? json(nullptr) : json(io::read_text(plan.scenario))},
      {"runs", specs.size()}};
  const runs::DriverManifest study_plan{"study_plan.json",
                                        "study",
                                        manifest,
                                        {"study_text", "scenario_text"},
                                        "another study file or base scenario"};
  runs::check_manifest(out, study_plan, o.resume);
  runs::EngineOptions eo = detail::engine_options(o, "study");
  eo.describe = [](const runs::RunRecord& r) {
    const json q = quantities_of(r);
    if (!q["PD_MW_per_km2"].is_number() && !q["P_kW"].is_number())
      return std::string(to_string(r.outcome)) + (r.detail.empty() ? "" : ": " + r.detail);
    return fmt::format(
        "converged: PD {} MW/km², P {:.3f} kW, R {} m, a {}, {:.0f} s",
        q["PD_MW_per_km2"].is_number() ? fmt::format("{:.3f}", q["PD_MW_per_km2"].get<double>())
                                       : "-",
        num_or(q["P_kW"], 0.0),
        q["R_m"].is_number() ? fmt::format("{:.2f}", q["R_m"].get<double>()) : "-",
        q["a"].is_number() ? fmt::format("{:.3f}", q["a"].get<double>()) : "-", r.wall_time);
  };
  runs::RunEngine engine(out, eo);
  runs::write_manifest(out, study_plan);
  for (auto& s : specs) engine.add(std::move(s));
  const auto records = engine.run();
  if (engine.interrupted()) return runs::interrupted_exit_code(engine.interrupted());

  // ---- rows: one per run ----
  json runs = json::array();
  std::vector<std::string> check_keys;
  std::vector<std::vector<std::pair<std::string, json>>> flat_checks;
  bool all_ok = true;
  for (const auto& r : records) {
    json row{{"run", r.spec.id},
             {"point", r.spec.tag["point"]},
             {"settings", r.spec.tag["settings"]},
             {"outcome", to_string(r.outcome)},
             {"detail", r.detail},
             {"resumed", r.resumed},
             {"wall_time_s", r.wall_time},
             {"quantities", quantities_of(r)}};
    if (r.spec.tag.contains("case")) row["case"] = r.spec.tag["case"];
    const json& sol = r.solution;
    row["iterations"] = sol.is_object() ? sol.value("total_iterations", json()) : json();
    row["solve_time_s"] = sol.is_object() ? sol.value("solve_time_s", json()) : json();
    row["checks"] = sol.is_object() ? sol.value("checks", json()) : json();
    row["warnings"] = io::solution_warnings(sol);  // docs/envelope.md
    std::vector<std::pair<std::string, json>> flat;
    if (row["checks"].is_object()) detail::flatten(row["checks"], "", flat);
    for (const auto& [k, v] : flat) detail::add_key(check_keys, k);
    flat_checks.push_back(flat);
    if (r.spec.tag.contains("case")) {
      const json& q = row["quantities"];
      study::CaseResult cr{r.spec.tag["case"].get<std::string>()[0],
                           r.outcome == runs::RunOutcome::kConverged,
                           num_or(q["a"], 0),
                           num_or(q["R_m"], 0),
                           num_or(q["PD_MW_per_km2"], 0),
                           num_or(q["P_kW"], 0),
                           num_or(q["theta_e_deg"], 0)};
      const double d = study::table_distance_term(cr);
      row["distance_term"] = std::isfinite(d) ? json(d) : json(nullptr);
    }
    all_ok = all_ok && r.outcome == runs::RunOutcome::kConverged;
    runs.push_back(row);
  }
  // ---- points ----
  json points = json::array();
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    json pt{{"point", i + 1}, {"settings", json::object()}, {"runs_index", json::array()}};
    for (const auto& [k, v] : plan.points[i].settings) pt["settings"][k] = cell_text(v);
    int n = 0, conv = 0;
    double dist = 0;
    json cases = json::object(), warnings = json::array();
    for (std::size_t j = 0; j < runs.size(); ++j) {
      if (runs[j]["point"].get<std::size_t>() != i + 1) continue;
      pt["runs_index"].push_back(j);
      for (auto w : runs[j]["warnings"]) {
        w["run"] = runs[j]["run"];
        warnings.push_back(std::move(w));
      }
      ++n;
      conv += runs[j]["outcome"] == "converged" ? 1 : 0;
      if (runs[j].contains("case")) {
        dist += num_or(runs[j]["distance_term"], std::numeric_limits<double>::infinity());
        cases[runs[j]["case"].get<std::string>()] = {{"outcome", runs[j]["outcome"]},
                                                     {"quantities", runs[j]["quantities"]},
                                                     {"distance_term", runs[j]["distance_term"]}};
      }
    }
    pt["runs"] = n;
    pt["converged"] = conv;
    pt["warnings"] = warnings;
    if (!plan.cases.empty()) {
      pt["distance"] = std::isfinite(dist) ? json(dist) : json(nullptr);
      pt["cases"] = cases;
    }
    points.push_back(pt);
  }
  json ranking = json::array();
  if (!plan.cases.empty()) {
    std::vector<std::pair<double, int>> order;
    for (const auto& p : points)
      if (p["distance"].is_number())
        order.emplace_back(p["distance"].get<double>(), p["point"].get<int>());
    std::sort(order.begin(), order.end());
    for (const auto& [d, i] : order) ranking.push_back(i);
  }
  json factors = json::array();
  for (const auto& f : plan.factors) {
    json lv = json::array();
    for (const auto& l : f.levels) lv.push_back(cell_text(l));
    factors.push_back({{"key", f.key}, {"levels", lv}});
  }
  json base = json::object();
  if (plan.cases.empty())
    base["scenario"] = plan.scenario.string();
  else {
    base["cases"] = json::array();
    for (char c : plan.cases) base["cases"].push_back(std::string(1, c));
  }
  base["set"] = plan.base_set;
  json doc{{"schema", "awefarm.study/1"},
           {"name", plan.name},
           {"design", to_string(plan.design)},
           {"base", base},
           {"factors", factors},
           {"all_converged", all_ok},
           {"distance_definition",
            plan.cases.empty()
                ? json(nullptr)
                : json("sum over cases of log^2(PD/PD_paper) + log^2(P/P_paper) + "
                       "log^2(R/R_paper) (not E: R fixed) + ((a - a_paper)/0.05)^2 + "
                       "((theta_e - 40 deg)/5 deg)^2 (A-D); null if a case did not converge")},
           {"ranking_by_distance", ranking},
           {"points", points},
           {"runs", runs}};

  // ---- study.csv: one row per run ----
  std::string csv = "run,point";
  if (!plan.cases.empty()) csv += ",case";
  for (const auto& f : plan.factors) csv += "," + detail::csv_field(f.key);
  csv += ",outcome,detail";
  for (const auto& q : quantities()) csv += std::string(",") + q.column;
  csv += ",iterations,solve_time_s,wall_time_s,warnings";
  if (!plan.cases.empty()) csv += ",distance_term";
  for (const auto& k : check_keys) csv += ",check." + k;
  csv += "\n";
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const json& r = runs[j];
    csv += detail::csv_field(r["run"]) + "," + r["point"].dump();
    if (!plan.cases.empty()) csv += "," + r["case"].get<std::string>();
    for (const auto& f : plan.factors)
      csv += "," + detail::csv_field(r["settings"].value(f.key, json()));
    csv += "," + r["outcome"].get<std::string>() + "," + detail::csv_field(r["detail"]);
    for (const auto& q : quantities()) csv += "," + detail::csv_field(r["quantities"][q.column]);
    csv += "," + detail::csv_field(r["iterations"]) + "," + detail::csv_field(r["solve_time_s"]) +
           "," + detail::csv_field(r["wall_time_s"]) + "," + std::to_string(r["warnings"].size());
    if (!plan.cases.empty()) csv += "," + detail::csv_field(r["distance_term"]);
    for (const auto& k : check_keys) {
      json v;
      for (const auto& [kk, vv] : flat_checks[j])
        if (kk == k) v = vv;
      csv += "," + detail::csv_field(v);
    }
    csv += "\n";
  }
  io::OutputDir files(out);
  io::write_text(files.stage("study.json"), doc.dump(1) + "\n");
  io::write_text(files.stage("study.csv"), csv);
  // ---- study_points.csv (paper cases): one row per point, every case's quantities ----
  if (!plan.cases.empty()) {
    std::string pc = "point";
    for (const auto& f : plan.factors) pc += "," + detail::csv_field(f.key);
    pc += ",converged,runs,distance";
    for (char c : plan.cases) {
      pc += fmt::format(",{}.outcome", c);
      for (const auto& q : quantities()) pc += fmt::format(",{}.{}", c, q.column);
      pc += fmt::format(",{}.distance_term", c);
    }
    pc += "\n";
    for (const auto& p : points) {
      pc += p["point"].dump();
      for (const auto& f : plan.factors)
        pc += "," + detail::csv_field(p["settings"].value(f.key, json()));
      pc += "," + p["converged"].dump() + "," + p["runs"].dump() + "," +
            detail::csv_field(p["distance"]);
      for (char c : plan.cases) {
        const json& cj = p["cases"].value(std::string(1, c), json::object());
        pc += "," + detail::csv_field(cj.value("outcome", json()));
        for (const auto& q : quantities())
          pc += "," +
                detail::csv_field(cj.contains("quantities") ? cj["quantities"][q.column] : json());
        pc += "," + detail::csv_field(cj.value("distance_term", json()));
      }
      pc += "\n";
    }
    io::write_text(files.stage("study_points.csv"), pc);
  }
  // ---- figures ----
  const std::vector<plot::ImageFormat> fmts = {plot::ImageFormat::kSvg, plot::ImageFormat::kPng};
  const fs::path fig_dir = files.staging() / "figures";
  fs::create_directories(fig_dir);
  for (const auto& q : quantities()) {
    // A quantity no run has (e.g. PD and R without the flight cylinder) gets no figure.
    bool any = false;
    for (const auto& r : runs) any = any || r["quantities"][q.column].is_number();
    if (!any) continue;
    for (const auto& f : main_effect_figure(plan, runs, q)
                             .save(fig_dir / fmt::format("main_effect_{}", q.column), fmts))
      files.add(f);
  }
  if (!plan.cases.empty())
    for (const auto& f : distance_figure(points).save(fig_dir / "distance", fmts)) files.add(f);
  files.commit();
  fmt::print("{}", io::study_summary(doc));
  fmt::print("  files: {}/study.json, study.csv{}, figures/, runs/\n", out.string(),
             plan.cases.empty() ? "" : ", study_points.csv");
  return all_ok ? 0 : 3;
}

}  // namespace awefarm::drivers
