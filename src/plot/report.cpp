#include "awefarm/plot/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"
#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/pareto_io.hpp"
#include "awefarm/io/result_check.hpp"
#include "awefarm/io/study_io.hpp"
#include "awefarm/plot/farm_figure.hpp"
#include "awefarm/plot/paper_figures.hpp"
#include "awefarm/plot/pareto_figure.hpp"
#include "awefarm/plot/powercurve_figures.hpp"
#include "awefarm/plot/report_page.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace awefarm::plot {

std::string prefix_svg_ids(const std::string& svg, const std::string& prefix) {
  std::string out;
  out.reserve(svg.size() + svg.size() / 20);
  // The three places an id occurs in cairo's SVG: the definition id="X" (after white space, so
  // that e.g. data-id= is left alone), a reference href="#X" (also as xlink:href) and a paint
  // or clip reference url(#X).
  const auto is_space = [](char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; };
  std::size_t i = 0;
  const std::size_t n = svg.size();
  while (i < n) {
    const auto at = [&](std::string_view w) { return svg.compare(i, w.size(), w) == 0; };
    if ((at("id=\"") || at("id='")) && i > 0 && is_space(svg[i - 1])) {
      out.append(svg, i, 4);
      out += prefix;
      i += 4;
    } else if (at("href=\"#") || at("href='#")) {
      out.append(svg, i, 7);
      out += prefix;
      i += 7;
    } else if (at("url(#")) {
      out.append(svg, i, 5);
      out += prefix;
      i += 5;
    } else {
      out += svg[i++];
    }
  }
  return out;
}

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '&':
        o += "&amp;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

/// Files named `name` in dir and up to two levels below (sorted), skipping staging folders.
std::vector<fs::path> find(const fs::path& dir, const std::string& name) {
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() &&
        (it.depth() >= 2 || it->path().filename().string().starts_with("."))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().filename() == name) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The SVG of a saved figure, inlined (its XML declaration removed), every internal id prefixed
/// with `prefix` (see prefix_svg_ids).
std::string inline_svg(const fs::path& svg, const std::string& prefix) {
  std::string s = io::read_text(svg);
  const auto p = s.find("<svg");
  if (p == std::string::npos)
    throw std::runtime_error("figure " + svg.string() + " is not an SVG document");
  return prefix_svg_ids(s.substr(p), prefix);
}

/// The JSON document at `path` (a result `what` describes); InputError naming the file if it
/// cannot be read or parsed.
json load_result(const fs::path& path, const std::string& what) {
  json doc = io::read_json(path);
  if (doc.is_discarded())
    throw InputError(path.string(), fs::exists(path) ? "not valid JSON" : "missing",
                     "must be " + what);
  io::check_result_document(doc, path);  // schema and number types (io/result_check.hpp)
  return doc;
}

/// o[key] if o is an object holding it, else null (never inserts, never throws).
json member(const json& o, const char* key) {
  if (!o.is_object()) return json();
  const auto it = o.find(key);
  return it == o.end() ? json() : *it;
}

/// A number member of `o`, or 0 (missing, null).
double number(const json& o, const char* key) {
  const json v = member(o, key);
  return v.is_number() ? v.get<double>() : 0.0;
}

/// A string member's text, or "?".
std::string text(const json& v) { return v.is_string() ? v.get<std::string>() : "?"; }

std::string num(const json& v, const char* fmt_spec) {
  return v.is_number() ? fmt::format(fmt::runtime(fmt_spec), v.get<double>()) : "–";
}
/// A study's section: its points (best first for a paper-case study) and its figures (the SVGs
/// `awefarm study` wrote beside study.json are added to `figures`).
std::string study_html(const fs::path& file, const json& doc, const fs::path& dir,
                       std::vector<std::pair<std::string, fs::path>>& figures) {
  const auto rows = io::study_summary_rows(doc);
  const bool paper = !rows.empty() && rows.front().paper_cases;
  const std::string name = doc.value("name", file.parent_path().filename().string());
  std::string h = fmt::format(
      "<h3>Study {} (<code>{}</code>)</h3>\n<p>{} design, {} point(s), {} run(s){}.</p>\n",
      html_escape(name), html_escape(fs::relative(file, dir).string()),
      html_escape(doc.value("design", "?")), doc["points"].size(), doc["runs"].size(),
      paper ? "; points ordered by their distance to Table I (docs/paper.md)" : "");
  const auto cell = [](double v, const char* spec) {
    return std::isnan(v) ? std::string("–") : fmt::format(fmt::runtime(spec), v);
  };
  if (paper) {
    h += "<table><tr><th>point</th><th>distance to Table I</th><th>converged</th>"
         "<th>settings</th></tr>\n";
    for (const auto& r : rows)
      h += fmt::format(
          "<tr><td>p{:04d}</td><td>{}</td><td>{}/{}</td><td style=\"text-align:left\">{}</td>"
          "</tr>\n",
          r.point, cell(r.distance, "{:.3f}"), r.converged, r.runs,
          html_escape(r.settings.empty() ? "(base)" : r.settings));
  } else {
    h += "<table><tr><th>point</th><th>outcome</th><th>PD [MW/km²]</th><th>P̄ [kW]</th>"
         "<th>R [m]</th><th>a</th><th>θe [°]</th><th>settings</th></tr>\n";
    for (const auto& r : rows)
      h += fmt::format(
          "<tr><td>p{:04d}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td style=\"text-align:left\">{}</td></tr>\n",
          r.point, html_escape(r.outcome), cell(r.pd, "{:.3f}"), cell(r.p_kw, "{:.3f}"),
          cell(r.r, "{:.2f}"), cell(r.a, "{:.3f}"), cell(r.theta_e_deg, "{:.1f}"),
          html_escape(r.settings.empty() ? "(base)" : r.settings));
  }
  h += "</table>\n";
  const fs::path fig_dir = file.parent_path() / "figures";
  if (fs::is_directory(fig_dir)) {
    std::vector<fs::path> svgs;
    for (const auto& e : fs::directory_iterator(fig_dir))
      if (e.is_regular_file() && e.path().extension() == ".svg") svgs.push_back(e.path());
    std::sort(svgs.begin(), svgs.end());
    for (const auto& s : svgs)
      figures.emplace_back(fmt::format("Study {}: {}", name, s.stem().string()), s);
  }
  return h;
}

/// The power-curve folders found in DIR (docs/powercurve.md): per folder a table of its points
/// and its annual figures; the two figures are drawn from powercurve.json through `save`.
template <class Save>
std::string powercurve_section(const fs::path& dir, const std::vector<fs::path>& files,
                               Save&& save) {
  std::string html;
  int k = 0;
  for (const auto& f : files) {
    const json doc = load_result(f, "a powercurve.json written by awefarm powercurve");
    if (!doc.is_object() || doc.value("schema", "") != "awefarm.powercurve/1" ||
        !member(doc, "points").is_array() || !member(doc, "annual").is_object())
      throw InputError(f.string(), "not schema awefarm.powercurve/1",
                       "must be a powercurve.json written by awefarm powercurve");
    const json a = doc["annual"], c = member(doc, "conventional");
    html += fmt::format(
        "<h4>Power curve {} (<code>{}</code>, {} cylinder)</h4>\n<p>Site {}; per unit {} MWh/yr, "
        "capacity factor {}; {} units/km² give {} MWh/km²/yr; conventional farm (Sec. II) {} "
        "MWh/km²/yr, at the same rated power density {} MWh/km²/yr. {}.</p>\n"
        "<table><tr><th>u_ref [m/s]</th><th>region</th><th>P̄ [kW]</th><th>PD [MW/km²]</th>"
        "<th>a</th><th>θe [°]</th><th>R [m]</th><th>T [s]</th><th>F_t [kN]</th>"
        "<th>σ [MPa]</th><th>V_a [m/s]</th><th>verified</th><th>status</th></tr>\n",
        html_escape(text(member(doc, "name"))), html_escape(fs::relative(f, dir).string()),
        html_escape(text(member(doc, "mode"))),
        html_escape(text(member(member(doc, "site"), "resource"))),
        num(member(a, "energy_per_unit_MWh"), "{:.1f}"),
        num(member(a, "capacity_factor"), "{:.3f}"), html_escape(member(a, "units_per_km2").dump()),
        num(member(a, "energy_per_km2_MWh"), "{:.0f}"),
        num(member(member(c, "sec2_farm"), "annual_energy_MWh_per_km2"), "{:.0f}"),
        num(member(member(c, "same_rated_power_density"), "annual_energy_MWh_per_km2"), "{:.0f}"),
        html_escape(coverage_sentence(member(doc, "coverage"))));
    for (const auto& p : doc["points"]) {
      const json ver = member(p, "verified");
      const json force = member(p, "max_tether_force_N");
      html += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
          num(member(p, "wind_speed_m_per_s"), "{:.2f}"), html_escape(text(member(p, "region"))),
          num(member(p, "average_power_kW"), "{:.2f}"),
          num(member(p, "power_density_MW_per_km2"), "{:.3f}"),
          num(member(p, "induction_factor"), "{:.3f}"), num(member(p, "elevation_deg"), "{:.1f}"),
          num(member(p, "radius_m"), "{:.2f}"), num(member(p, "period_s"), "{:.2f}"),
          force.is_number() ? fmt::format("{:.2f}", force.get<double>() / 1e3) : "–",
          num(member(p, "max_tether_stress_MPa"), "{:.0f}"),
          num(member(p, "max_airspeed_m_per_s"), "{:.1f}"),
          ver.is_boolean() ? (ver.get<bool>() ? "passed" : "<b>FAILED</b>") : "–",
          html_escape(text(member(p, "status"))));
    }
    html += "</table>\n";
    try {
      ++k;
      save(powercurve_figure(doc), fmt::format("powercurve_{}", k),
           fmt::format("Power curve of {}: P̄ and PD against the wind speed.", text(doc["name"])));
      save(resource_figure(doc), fmt::format("resource_{}", k),
           fmt::format("Wind resource of {} and the unit's annual energy per bin.",
                       text(doc["name"])));
    } catch (const json::exception& e) {
      throw InputError(f.string(), "malformed", std::string("cannot be drawn: ") + e.what());
    }
  }
  return html.empty() ? html : "<h3>Power curves and annual energy</h3>\n" + html;
}
}  // namespace

ReportResult write_report(const fs::path& dir, char farm_label) {
  if (!fs::is_directory(dir)) throw InputError("DIR", dir.string(), "must be a folder of results");
  const auto tables = find(dir, "table.json");
  const auto sweeps = find(dir, "pareto.json");
  const auto studies = find(dir, "study.json");
  const auto curves = find(dir, "powercurve.json");
  const auto farms = find(dir, "farm.json");
  // Solutions of their own (solve, case, the table's cases): not the points of a sweep, a power
  // curve or a study, which their own sections show.
  std::vector<fs::path> solutions;
  const fs::path top = fs::weakly_canonical(dir);
  for (const auto& f : find(dir, "solution.json")) {
    bool point = false;
    for (fs::path p = fs::weakly_canonical(f).parent_path();; p = p.parent_path()) {
      for (const char* doc : {"pareto.json", "powercurve.json", "study.json"})
        point = point || fs::exists(p / doc);
      if (point || p == top || !p.has_relative_path()) break;
    }
    if (!point) solutions.push_back(f);
  }
  if (tables.empty() && sweeps.empty() && studies.empty() && curves.empty() && farms.empty() &&
      solutions.empty())
    throw InputError("DIR", dir.string(),
                     "holds no solution.json (awefarm solve/case), table.json (awefarm table/run), "
                     "pareto.json (awefarm pareto), study.json (awefarm study), powercurve.json "
                     "(awefarm powercurve) or farm.json (awefarm farm)");
  ReportResult res;
  res.tables = static_cast<int>(tables.size());
  res.sweeps = static_cast<int>(sweeps.size());
  res.studies = static_cast<int>(studies.size());
  res.curves = static_cast<int>(curves.size());
  // Studies are read (and a damaged one refused) before anything is written.
  std::vector<std::pair<fs::path, json>> study_docs;
  for (const auto& f : studies) {
    json doc = load_result(f, "a study.json written by awefarm study");
    try {
      (void)io::study_summary_rows(doc);
    } catch (const json::exception& e) {
      throw InputError(f.string(), "malformed",
                       std::string("must be a study.json written by awefarm study: ") + e.what());
    }
    study_docs.emplace_back(f, std::move(doc));
  }

  // Cases of the (first) table: label → solution.json. A result that cannot be read is an
  // error naming the file, never skipped: the page must not silently show less than DIR holds.
  std::map<char, json> cases;
  json table;
  if (!tables.empty()) {
    const fs::path& tf = tables.front();
    table = load_result(tf, "a table.json written by awefarm table/run");
    if (!table.is_object() || !table.contains("rows") || !table["rows"].is_array())
      throw InputError(tf.string(), "without a \"rows\" array",
                       "must be a table.json written by awefarm table/run");
    for (const auto& row : table["rows"]) {
      const json l_json = member(row, "case");
      const std::string l = l_json.is_string() ? l_json.get<std::string>() : "";
      if (!row.is_object() || l.size() != 1 || l[0] < 'A' || l[0] > 'E')
        throw InputError(tf.string(), fmt::format("row {}", row.dump().substr(0, 80)),
                         "every row must be an object with \"case\": one of A, B, C, D, E");
      const bool converged = member(row, "succeeded") == json(true);
      const fs::path sf = tf.parent_path() / ("case_" + l) / "solution.json";
      // A failed case may have no solution.json (its solve never started); a converged one must.
      if (!converged && !fs::exists(sf)) continue;
      const json sol = load_result(sf, "a solution.json written by awefarm solve/case");
      if (!sol.is_object() || sol.value("schema", "") != "awefarm.solution/1")
        throw InputError(sf.string(), "not schema awefarm.solution/1",
                         "must be a solution.json written by awefarm solve/case");
      if (converged != (sol.value("succeeded", false) == true))
        throw InputError(
            sf.string(), fmt::format("succeeded = {}", sol.value("succeeded", false)),
            fmt::format("must agree with its row of {} (succeeded = {})", tf.string(), converged));
      if (!converged) continue;
      if (!member(sol, "summary").is_object() || !member(sol, "grid").is_object())
        throw InputError(sf.string(), "without summary or grid",
                         "a converged solution.json must have both");
      // What the figures read from it, checked here so that the error names the file.
      try {
        if (member(member(sol, "problem"), "model").value("flight_cylinder", false))
          (void)ellipse_view(sol, l);
      } catch (const json::exception& e) {
        throw InputError(sf.string(), "malformed", std::string("cannot be drawn: ") + e.what());
      } catch (const InputError& e) {
        throw InputError(sf.string(), "malformed", std::string("cannot be drawn: ") + e.what());
      }
      cases[l[0]] = sol;
    }
  }
  res.cases = static_cast<int>(cases.size());
  if (farm_label != 0 && !cases.contains(farm_label))
    throw InputError("farm_case", std::string(1, farm_label),
                     "must be a converged case of the table found in DIR");

  io::OutputDir out(dir, "report DIR");  // report has no --out: name its argument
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
    body += "<h3>Table I: PD-optimal (A–D) and recommended (E) solutions</h3>\n";
    // The table's settings as "key = value" (a string shown unquoted).
    std::string settings_text;
    if (const json st = member(table, "settings"); st.is_object())
      for (const auto& [k, v] : st.items())
        settings_text += (settings_text.empty() ? "" : ", ") + k + " = " +
                         (v.is_string() ? v.get<std::string>() : v.dump());
    if (settings_text.empty()) settings_text = "(defaults)";
    body += fmt::format(
        "<p>From <code>{}</code>; settings: {}. Ours, with the paper's "
        "published value below each number.</p>\n",
        html_escape(fs::relative(tables.front(), dir).string()), html_escape(settings_text));
    body +=
        "<table><tr><th>case</th><th>system</th><th>b [m]</th><th>status</th><th>a</th>"
        "<th>R [m]</th><th>PD [MW/km²]</th><th>P̄ [kW]</th><th>θe [°]</th><th>T [s]</th>"
        "<th>iterations</th><th>time [s]</th><th>IDAS verification</th></tr>\n";
    for (const auto& row : table["rows"]) {
      const json o = member(row, "ours"), pp = member(row, "paper");
      // The a-posteriori simulation check of the case's solution.json (docs/simulation.md).
      std::string verified = "–";
      if (const auto it = cases.find(text(member(row, "case"))[0]); it != cases.end()) {
        const json v = member(member(it->second, "checks"), "verification");
        if (v.is_object() && member(v, "ran") == json(true))
          verified = member(v, "passed") == json(true)
                         ? fmt::format("passed (state defect {})",
                                       num(member(v, "max_state_defect"), "{:.1e}"))
                         : "<b>FAILED</b>: " + html_escape(text(member(v, "note")));
        else
          verified = "not run";
      }
      body += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}<br><i>{}</i></td>"
          "<td>{}<br><i>{}</i></td><td>{}<br><i>{}</i></td><td>{}<br><i>{}</i></td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
          text(member(row, "case")), html_escape(text(member(row, "system"))),
          num(member(row, "span_m"), "{:.1f}"),
          member(row, "succeeded") == json(true)
              ? "converged"
              : html_escape(member(row, "failure").is_string() ? text(member(row, "failure"))
                                                               : "FAILED"),
          num(member(o, "a"), "{:.3f}"), num(member(pp, "a"), "{:.2f}"),
          num(member(o, "R_m"), "{:.1f}"), num(member(pp, "R_m"), "{:.1f}"),
          num(member(o, "PD_MW_per_km2"), "{:.2f}"), num(member(pp, "PD_MW_per_km2"), "{:.1f}"),
          num(member(o, "P_kW"), "{:.2f}"), num(member(pp, "P_kW"), "{:.1f}"),
          num(member(o, "theta_e_deg"), "{:.1f}"), num(member(o, "period_s"), "{:.2f}"),
          member(row, "iterations").is_null() ? "–" : html_escape(member(row, "iterations").dump()),
          num(member(row, "solve_time_s"), "{:.0f}"), verified);
    }
    body += "</table>\n";
  }
  // ---- Figs. 2–3 ----
  auto views_of = [&](std::initializer_list<char> labels) {
    std::vector<EllipseView> v;
    for (char l : labels)
      if (cases.contains(l))
        v.push_back(ellipse_view(
            cases[l], fmt::format("case {} ({}, b = {} m)", l, study::paper_row(l).system,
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
    const json doc = load_result(f, "a pareto.json written by awefarm pareto");
    if (!doc.is_object() || !member(doc, "points").is_array())
      throw InputError(f.string(), "without a \"points\" array",
                       "must be a pareto.json written by awefarm pareto");
    for (const auto& p : doc["points"])
      if (!p.is_object() || !member(p, "radius_m").is_number())
        throw InputError(f.string(), fmt::format("point {}", p.dump().substr(0, 80)),
                         "every point must be an object with a number radius_m");
    ParetoFront front;
    front.label = member(doc, "name").is_string() ? doc["name"].get<std::string>()
                                                  : f.parent_path().filename().string();
    sweep_html += fmt::format(
        "<h4>Sweep {} (<code>{}</code>)</h4>\n<p>R* = {} m; P̄ gain ×{}, "
        "PD loss ×{}; trends: {}</p>\n<table><tr><th>R [m]</th><th>PD</th>"
        "<th>P̄_S [kW/m²]</th><th>P̄ [kW]</th><th>θe [°]</th><th>a</th>"
        "<th>status</th></tr>\n",
        html_escape(front.label), html_escape(fs::relative(f, dir).string()),
        num(member(doc, "seed_radius_m"), "{:.2f}"), num(member(doc, "power_gain"), "{:.2f}"),
        num(member(doc, "power_density_loss"), "{:.2f}"), html_escape(text(member(doc, "trends"))));
    for (const auto& p : doc["points"]) {
      study::ParetoPoint pt;
      try {
        pt = io::pareto_point_from_json(p);
      } catch (const json::exception& e) {
        throw InputError(f.string(), fmt::format("point {}", p.dump().substr(0, 80)),
                         std::string("has a member of the wrong type: ") + e.what());
      }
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
      marks.push_back({std::string(1, l), number(sol["summary"], "power_per_wing_area_W_per_m2"),
                       number(sol["summary"], "power_density_W_per_m2")});
    if (!fronts.empty())
      save(pareto_figure(fronts, marks), "fig4_pareto",
           "Paper Fig. 4: Pareto fronts of power density against power per wing area, with the "
           "Table I cases marked.");
  }
  // ---- Fig. 1 with a computed unit ----
  const char pick = farm_label != 0 ? farm_label : (cases.contains('B') ? 'B' : 0);
  const json* farm_case =
      pick != 0 ? &cases[pick] : (cases.empty() ? nullptr : &cases.begin()->second);
  std::string farm_html;
  if (farm_case) {
    const auto farm = farm_of_solution(*farm_case);
    const auto& lp = farm.layout.params;
    save(farm_figure(farm), "fig1_farm_computed_unit",
         fmt::format("Paper Fig. 1 with the computed unit of {}: d = 2R = {:.1f} m, θe = {:.1f}°, "
                     "{} units in a park of D = {:.0f} m.",
                     farm_case->value("name", "?"), lp.unit_diameter,
                     lp.elevation * 180 / std::numbers::pi, lp.unit_count, lp.park_diameter));
    farm_html = fmt::format(
        "<p>Farm of {}: PD of the unit {} MW/km², {} units on {:.3f} km² give {:.2f} MW "
        "(ρ_circle P̄/(π R²) per unit).</p>\n",
        html_escape(farm_case->value("name", "?")),
        num(member((*farm_case)["summary"], "power_density_W_per_m2"), "{:.2f}"), lp.unit_count,
        farm.park_area / 1e6,
        number((*farm_case)["summary"], "power_density_W_per_m2") * farm.park_area / 1e6);
  }

  const std::string curves_html = powercurve_section(dir, curves, save);

  // ---- the interactive page's data (docs/figures.md, "The results page") ----
  json data = json::object();
  json sols = json::array();
  for (const auto& f : solutions) {
    const json sol = load_result(f, "a solution.json written by awefarm solve/case");
    if (!sol.is_object() || sol.value("schema", "") != "awefarm.solution/1")
      throw InputError(f.string(), "not schema awefarm.solution/1",
                       "must be a solution.json written by awefarm solve/case");
    const fs::path rel = fs::relative(f.parent_path(), dir);
    const std::string label =
        rel.empty() || rel == "." ? sol.value("name", "solution") : rel.generic_string();
    try {
      sols.push_back(solution_page_data(sol, label));
    } catch (const json::exception& e) {
      throw InputError(f.string(), "malformed", std::string("cannot be drawn: ") + e.what());
    } catch (const InputError& e) {
      throw InputError(f.string(), "malformed", std::string("cannot be drawn: ") + e.what());
    }
  }
  data["solutions"] = sols;
  res.solutions = static_cast<int>(sols.size());
  if (!table.is_null()) {
    json rows = json::array();
    for (const auto& row : table["rows"]) {
      json r = {{"case", member(row, "case")},
                {"system", member(row, "system")},
                {"succeeded", member(row, "succeeded")},
                {"failure", member(row, "failure")},
                {"verdicts", table_verdicts(row)}};
      rows.push_back(r);
    }
    data["table"] = {{"rows", rows}};
  }
  json fronts_json = json::array();
  for (const auto& f : sweeps) {
    const json doc = load_result(f, "a pareto.json written by awefarm pareto");
    fronts_json.push_back(
        {{"label", member(doc, "name").is_string() ? doc["name"].get<std::string>()
                                                   : f.parent_path().filename().string()},
         {"points", doc["points"]}});
  }
  data["pareto"] = fronts_json;
  json curves_json = json::array();
  for (const auto& f : curves) {
    const json doc = load_result(f, "a powercurve.json written by awefarm powercurve");
    curves_json.push_back({{"name", member(doc, "name")},
                           {"annual", member(doc, "annual")},
                           {"coverage", member(doc, "coverage")},
                           {"points", member(doc, "points")}});
  }
  data["powercurves"] = curves_json;
  json studies_json = json::array();
  for (const auto& [f, doc] : study_docs) {
    json points = json::array();
    for (const auto& r : io::study_summary_rows(doc))
      points.push_back({{"point", r.point},
                        {"outcome", r.outcome},
                        {"distance", std::isfinite(r.distance) ? json(r.distance) : json(nullptr)},
                        {"pd", std::isfinite(r.pd) ? json(r.pd) : json(nullptr)},
                        {"settings", r.settings}});
    studies_json.push_back({{"name", doc.value("name", f.parent_path().filename().string())},
                            {"design", doc.value("design", "?")},
                            {"points", points},
                            {"main_effects", io::study_main_effects(doc)}});
  }
  data["studies"] = studies_json;
  json farms_json = json::array();
  for (const auto& f : farms) {
    const json doc = load_result(f, "a farm.json written by awefarm farm");
    try {
      farms_json.push_back(
          farm_page_data(doc, fs::relative(f.parent_path(), dir).generic_string()));
    } catch (const json::exception& e) {
      throw InputError(f.string(), "malformed",
                       std::string("must be a farm.json written by awefarm farm: ") + e.what());
    }
  }
  data["farms"] = farms_json;
  res.farms = static_cast<int>(farms_json.size());

  // ---- the page: the interactive part, then the tables, then the print figures ----
  std::string html =
      "<h1>awefarm report</h1>\n<p>Results in <code>" + html_escape(fs::absolute(dir).string()) +
      "</code>: vertical airborne-wind-energy farms after De Schutter, Harzer, Diehl. Paper "
      "values in italics. Interactive figures: drag to rotate or zoom, hover for values; the "
      "print figures (PLplot, as written to the result folders) follow the tables.</p>\n"
      "<div id=\"interactive\"></div>\n";
  std::string tables_html = body + farm_html;
  if (!sweep_html.empty()) tables_html += "<h3>Pareto sweeps (paper Sec. V-B)</h3>\n" + sweep_html;
  for (const auto& [f, doc] : study_docs) tables_html += study_html(f, doc, dir, figures);
  tables_html += curves_html;
  if (!tables_html.empty())
    html += "<section id=\"tables\"><h2>Tables</h2>\n" + tables_html + "</section>\n";
  // Print figures in the paper's order (Fig. 1 to 4), then the rest as found.
  std::stable_sort(figures.begin(), figures.end(), [](const auto& a, const auto& b) {
    const auto rank = [](const auto& f) {
      const std::string stem = f.second.stem().string();
      for (int k = 1; k <= 4; ++k)
        if (stem.starts_with(fmt::format("fig{}_", k))) return k;
      return 5;
    };
    return rank(a) < rank(b);
  });
  // Every figure's ids get their own prefix: cairo numbers its glyphs and clip paths from 1 in
  // every file, and inlined SVGs share the page's id space (a later figure would otherwise
  // draw its text with the first figure's glyphs).
  if (!figures.empty()) {
    html += "<section id=\"print-figures\"><h2>Print figures</h2>\n";
    for (std::size_t k = 0; k < figures.size(); ++k)
      html += fmt::format("<figure id=\"figure{}\">", k + 1) +
              inline_svg(figures[k].second, fmt::format("f{}-", k + 1)) + "<figcaption>" +
              html_escape(figures[k].first) + "</figcaption></figure>\n";
    html += "</section>\n";
  }
  html = interactive_page("awefarm report", html, data);
  io::write_text(out.stage("report.html"), html);
  // report_figures/ only when the page has print figures; an older one is replaced by it, or
  // removed (the new page no longer refers to it, and it would pass for this run's figures).
  if (!figures.empty()) out.add(fig_dir);
  out.commit();
  if (figures.empty()) {
    std::error_code ec;
    fs::remove_all(dir / "report_figures", ec);
    if (ec) throw io::WriteError(ec, dir / "report_figures", "remove the older report figures");
  }
  res.html = dir / "report.html";
  return res;
}

}  // namespace awefarm::plot
