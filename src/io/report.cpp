#include "awefarm/io/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/paper_figures.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace awefarm::io {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

/// Files named `name` in dir and up to two levels below (sorted), skipping staging folders.
std::vector<fs::path> find(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && (it.depth() >= 2 || it->path().filename().string().starts_with("."))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().filename() == name) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The SVG of a saved figure, inlined (its XML declaration removed).
std::string inline_svg(const fs::path& svg) {
  std::string s = read_text(svg);
  const auto p = s.find("<svg");
  return p == std::string::npos ? std::string() : s.substr(p);
}

std::string num(const json& v, const char* fmt_spec) {
  return v.is_number() ? fmt::format(fmt::runtime(fmt_spec), v.get<double>()) : "–";
}
}  // namespace

ReportResult write_report(const fs::path& dir, char farm_label) {
  if (!fs::is_directory(dir)) throw InputError("DIR", dir.string(), "must be a folder of results");
  const auto tables = find(dir, "table.json");
  const auto sweeps = find(dir, "pareto.json");
  if (tables.empty() && sweeps.empty())
    throw InputError("DIR", dir.string(),
                     "holds neither a table.json (awefarm table/run) nor a pareto.json (awefarm pareto)");
  ReportResult res;
  res.tables = static_cast<int>(tables.size());
  res.sweeps = static_cast<int>(sweeps.size());

  // Cases of the (first) table: label → solution.json.
  std::map<char, json> cases;
  json table;
  if (!tables.empty()) {
    table = read_json(tables.front());
    for (const auto& row : table["rows"]) {
      const std::string l = row.value("case", "?");
      const json sol = read_json(tables.front().parent_path() / ("case_" + l) / "solution.json");
      if (sol.is_object() && sol.value("succeeded", false)) cases[l[0]] = sol;
    }
  }
  res.cases = static_cast<int>(cases.size());
  if (farm_label != 0 && !cases.contains(farm_label))
    throw InputError("--farm-case", std::string(1, farm_label),
                     "must be a converged case of the table found in DIR");

  OutputDir out(dir, "report DIR");  // report has no --out: name its argument
  const fs::path fig_dir = out.staging() / "report_figures";
  fs::create_directories(fig_dir);
  std::vector<std::pair<std::string, fs::path>> figures;  // caption, svg
  auto save = [&](const Figure& f, const std::string& stem, const std::string& caption) {
    for (const auto& p : f.save(fig_dir / stem, {ImageFormat::kSvg, ImageFormat::kPng}))
      res.figures.push_back(dir / "report_figures" / p.filename());
    figures.emplace_back(caption, fig_dir / (stem + ".svg"));
  };

  std::string body;
  // ---- Table I ----
  if (!table.is_null()) {
    body += "<h2>Table I: PD-optimal (A–D) and recommended (E) solutions</h2>\n";
    body += fmt::format("<p>From <code>{}</code>; settings: <code>{}</code>. Ours, with the paper's "
                        "published value below each number.</p>\n",
                        html_escape(fs::relative(tables.front(), dir).string()),
                        html_escape(table["settings"].dump()));
    body += "<table><tr><th>case</th><th>system</th><th>b [m]</th><th>status</th><th>a</th>"
            "<th>R [m]</th><th>PD [MW/km²]</th><th>P̄ [kW]</th><th>θe [°]</th><th>T [s]</th>"
            "<th>iterations</th><th>time [s]</th></tr>\n";
    for (const auto& row : table["rows"]) {
      const auto& o = row.contains("ours") ? row["ours"] : json::object();
      const auto& pp = row["paper"];
      body += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}<br><i>{}</i></td>"
          "<td>{}<br><i>{}</i></td><td>{}<br><i>{}</i></td><td>{}<br><i>{}</i></td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td></tr>\n",
          row.value("case", "?"), row.value("system", "?"), num(row["span_m"], "{:.1f}"),
          row.value("succeeded", false) ? "converged" : html_escape(row.value("failure", "FAILED")),
          num(o.value("a", json()), "{:.3f}"), num(pp["a"], "{:.2f}"),
          num(o.value("R_m", json()), "{:.1f}"), num(pp["R_m"], "{:.1f}"),
          num(o.value("PD_MW_per_km2", json()), "{:.2f}"), num(pp["PD_MW_per_km2"], "{:.1f}"),
          num(o.value("P_kW", json()), "{:.2f}"), num(pp["P_kW"], "{:.1f}"),
          num(o.value("theta_e_deg", json()), "{:.1f}"), num(o.value("period_s", json()), "{:.2f}"),
          row.contains("iterations") ? row["iterations"].dump() : "–",
          num(row.value("solve_time_s", json()), "{:.0f}"));
    }
    body += "</table>\n";
  }
  // ---- Figs. 2–3 ----
  auto views_of = [&](std::initializer_list<char> labels) {
    std::vector<EllipseView> v;
    for (char l : labels)
      if (cases.contains(l))
        v.push_back(ellipse_view(cases[l], fmt::format("case {} ({}, b = {} m)", l,
                                                       study::paper_row(l).system,
                                                       study::paper_row(l).span)));
    return v;
  };
  if (auto v = views_of({'A', 'B'}); !v.empty())
    save(trajectories_figure(v, "b = 5.5 m"), "fig2_trajectories_small",
         "Paper Fig. 2: PD-optimal trajectories in ellipsoidal coordinates, b = 5.5 m.");
  if (auto v = views_of({'C', 'D'}); !v.empty())
    save(trajectories_figure(v, "b = 26 m"), "fig3_trajectories_moderate",
         "Paper Fig. 3: PD-optimal trajectories in ellipsoidal coordinates, b = 26 m.");
  if (auto v = views_of({'E'}); !v.empty())
    save(trajectories_figure(v, "recommended point"), "trajectory_case_E",
         "Case E (fixed R = 30.4 m) in ellipsoidal coordinates.");
  // ---- Fig. 4 ----
  std::vector<ParetoFront> fronts;
  std::string sweep_html;
  for (const auto& f : sweeps) {
    const json doc = read_json(f);
    if (!doc.is_object() || !doc["points"].is_array()) continue;
    ParetoFront front;
    front.label = doc.value("name", f.parent_path().filename().string());
    sweep_html += fmt::format("<h3>Sweep {} (<code>{}</code>)</h3>\n<p>R* = {} m; P̄ gain ×{}, "
                              "PD loss ×{}; trends: {}</p>\n<table><tr><th>R [m]</th><th>PD</th>"
                              "<th>P̄_S [kW/m²]</th><th>P̄ [kW]</th><th>θe [°]</th><th>a</th>"
                              "<th>status</th></tr>\n",
                              html_escape(front.label), html_escape(fs::relative(f, dir).string()),
                              num(doc["seed_radius_m"], "{:.2f}"), num(doc["power_gain"], "{:.2f}"),
                              num(doc["power_density_loss"], "{:.2f}"),
                              html_escape(doc.value("trends", "?")));
    for (const auto& p : doc["points"]) {
      const auto pt = pareto_point_from_json(p);
      front.points.push_back(pt);
      sweep_html += fmt::format(
          "<tr><td>{:.2f}</td><td>{:.3f}</td><td>{:.3f}</td><td>{:.2f}</td><td>{:.1f}</td>"
          "<td>{:.3f}</td><td>{}{}</td></tr>\n",
          pt.radius, pt.power_density, pt.power_per_wing_area / 1e3, pt.average_power / 1e3,
          pt.elevation_deg, pt.induction, pt.seed ? "seed, " : "", html_escape(pt.status));
    }
    sweep_html += "</table>\n";
    fronts.push_back(front);
  }
  if (!fronts.empty() || !cases.empty()) {
    std::vector<MarkedPoint> marks;
    for (const auto& [l, sol] : cases)
      marks.push_back({std::string(1, l), sol["summary"].value("power_per_wing_area_W_per_m2", 0.0),
                       sol["summary"].value("power_density_W_per_m2", 0.0)});
    if (!fronts.empty())
      save(pareto_figure(fronts, marks), "fig4_pareto",
           "Paper Fig. 4: Pareto fronts of power density against power per wing area, with the "
           "Table I cases marked.");
  }
  // ---- Fig. 1 with a computed unit ----
  const char pick = farm_label != 0 ? farm_label : (cases.contains('B') ? 'B' : 0);
  const json* farm_case = pick != 0 ? &cases[pick] : (cases.empty() ? nullptr : &cases.begin()->second);
  std::string farm_html;
  if (farm_case) {
    const auto farm = farm_of_solution(*farm_case);
    const auto& lp = farm.layout.params;
    save(farm_figure(farm), "fig1_farm_computed_unit",
         fmt::format("Paper Fig. 1 with the computed unit of {}: d = 2R = {:.1f} m, θe = {:.1f}°, "
                     "{} units in a park of D = {:.0f} m.",
                     farm_case->value("name", "?"), lp.unit_diameter, lp.elevation * 180 / std::numbers::pi,
                     lp.unit_count, lp.park_diameter));
    farm_html = fmt::format(
        "<p>Farm of {}: PD of the unit {} MW/km², {} units on {:.3f} km² give {:.2f} MW "
        "(ρ_circle P̄/(π R²) per unit).</p>\n",
        html_escape(farm_case->value("name", "?")),
        num((*farm_case)["summary"]["power_density_W_per_m2"], "{:.2f}"), lp.unit_count,
        farm.park_area / 1e6,
        (*farm_case)["summary"].value("power_density_W_per_m2", 0.0) * farm.park_area / 1e6);
  }

  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>awefarm report</title>\n"
      "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;}"
      "table{border-collapse:collapse;margin:1em 0;}td,th{border:1px solid #bbb;padding:3px 8px;"
      "text-align:right;}th{background:#eee;}figure{margin:2em 0;}svg{max-width:100%;height:auto;}"
      "i{color:#777;}</style></head><body>\n"
      "<h1>awefarm report</h1>\n<p>Results in <code>" + html_escape(fs::absolute(dir).string()) +
      "</code>: vertical airborne-wind-energy farms after De Schutter, Harzer, Diehl. Paper values "
      "in italics.</p>\n" + body + farm_html;
  if (!sweep_html.empty()) html += "<h2>Pareto sweeps (paper Sec. V-B)</h2>\n" + sweep_html;
  for (const auto& [caption, svg] : figures)
    html += "<figure>" + inline_svg(svg) + "<figcaption>" + html_escape(caption) +
            "</figcaption></figure>\n";
  html += "</body></html>\n";
  write_text(out.stage("report.html"), html);
  out.add(fig_dir);
  out.commit();
  res.html = dir / "report.html";
  return res;
}

}  // namespace awefarm::io
