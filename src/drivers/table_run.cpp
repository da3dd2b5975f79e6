#include "awefarm/drivers/table_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/runs/engine.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "run_tables.hpp"

namespace awefarm::drivers {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double rel(double ours, double paper) { return paper != 0 ? (ours - paper) / paper : 0.0; }

}  // namespace

TableSummary summarise_table(const std::vector<runs::RunRecord>& records,
                             const io::CaseSettings& settings) {
  // ---- rows: every case's outcome, from its own folder ----
  json rows = json::array();
  std::vector<std::string> check_keys;
  std::vector<std::vector<std::pair<std::string, json>>> checks_of;
  std::string csv_rows;
  std::vector<std::size_t> warning_counts;  // per row, for the CSV's warnings column
  std::string table = fmt::format("{:<5}{:<8}{:>6}  {:<10}{:>14}{:>16}{:>16}{:>18}{:>8}{:>8}\n",
                                  "case", "system", "b[m]", "status", "a (paper)", "R[m] (paper)",
                                  "PD (paper)", "P[kW] (paper)", "th_e", "T[s]");
  bool all_ok = true;
  for (const auto& rec : records) {
    const char l = rec.spec.tag["case"].get<std::string>()[0];
    const auto& pr = study::paper_row(l);
    const json& sol = rec.solution;
    const bool ok = rec.outcome == runs::RunOutcome::kConverged && sol.is_object() &&
                    sol.value("succeeded", false) && sol["summary"].is_object();
    all_ok = all_ok && ok;
    const std::string status = ok ? "converged" : to_string(rec.outcome);
    json row{{"case", std::string(1, l)},
             {"system", pr.system},
             {"span_m", pr.span},
             {"succeeded", ok},
             {"status", status},
             {"outcome", to_string(rec.outcome)},
             {"exit_code", rec.exit_code},
             {"signal", rec.signal ? json(runs::signal_name(rec.signal)) : json(nullptr)},
             {"folder", rec.spec.id},
             {"log", rec.spec.id + "/solve.log"},
             {"resumed", rec.resumed},
             {"wall_time_s", rec.wall_time},
             {"paper",
              {{"a", pr.induction},
               {"R_m", pr.radius},
               {"PD_MW_per_km2", pr.power_density},
               {"P_kW", pr.power_kw}}}};
    // Every check of the solution, whatever it holds (grid checks, simulation checks, ...).
    const json checks = sol.is_object() && sol.contains("checks") ? sol["checks"] : json(nullptr);
    row["checks"] = checks;
    const json warnings = io::solution_warnings(sol);  // docs/envelope.md
    row["warnings"] = warnings;
    warning_counts.push_back(warnings.size());
    io::print_warnings(warnings, fmt::format("case {}: ", l));
    std::vector<std::pair<std::string, json>> flat;
    if (checks.is_object()) detail::flatten(checks, "", flat);
    for (const auto& [k, v] : flat) detail::add_key(check_keys, k);
    checks_of.push_back(flat);
    std::string csv;
    if (ok) {
      const auto& s = sol["summary"];
      const double a = s["induction_factor"], R = s["radius_m"], pd = s["power_density_W_per_m2"],
                   p = s["average_power_W"].get<double>() / 1e3, th = s["elevation_deg"],
                   T = s["period_s"];
      // Independent check: PD = ρ_circle P̄/(π R²) from the reported numbers (the objective of the
      // paper's OCP, Sec. IV-C).
      const double rho =
          sol["problem"]["ocp"].value("packing_density", model::kPaperPackingDensity);
      const double pd_check = model::power_density(p * 1e3, R, rho);
      row["ours"] = {{"a", a},
                     {"R_m", R},
                     {"PD_MW_per_km2", pd},
                     {"P_kW", p},
                     {"theta_e_deg", th},
                     {"period_s", T},
                     {"pd_identity_error", std::abs(pd_check - pd) / pd}};
      // Ellipse use (docs/model-formulation.md §9.4), null where not computed.
      const json eu = sol.value("ellipse_use", json());
      row["ours"]["ellipse_swept_share"] =
          eu.is_object() ? eu.value("swept_share", json()) : json(nullptr);
      row["ours"]["ellipse_swept_more_than_once_share"] =
          eu.is_object() ? eu.value("swept_more_than_once_share", json()) : json(nullptr);
      row["relative_difference"] = {{"a", rel(a, pr.induction)},
                                    {"R", rel(R, pr.radius)},
                                    {"PD", rel(pd, pr.power_density)},
                                    {"P", rel(p, pr.power_kw)}};
      row["iterations"] = sol["total_iterations"];
      row["solve_time_s"] = sol["solve_time_s"];
      table += fmt::format(
          "{:<5}{:<8}{:>6.1f}  {:<10}{:>6.3f} ({:>4.2f}){:>8.1f} ({:>5.1f}){:>8.2f} "
          "({:>4.1f}){:>9.2f} "
          "({:>6.1f}){:>8.1f}{:>8.2f}{}{}\n",
          l, pr.system, pr.span, status, a, pr.induction, R, pr.radius, pd, pr.power_density, p,
          pr.power_kw, th, T, rec.resumed ? "  (resumed)" : "",
          warnings.empty() ? "" : fmt::format("  ! {} warning(s)", warnings.size()));
      const auto& ck = sol["checks"];
      // A check that was not computed is null in solution.json (e.g. the bounded swept-area
      // check of an absurd orbit): shown as nan, never a crash.
      auto check = [&ck](const char* key) {
        const auto it = ck.find(key);
        return it != ck.end() && it->is_number() ? it->get<double>()
                                                 : std::numeric_limits<double>::quiet_NaN();
      };
      auto share = [](const json& v) {
        return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
      };
      const auto verified = ck.find("verified");
      const std::string idas = verified == ck.end() || !verified->is_boolean()
                                   ? "not run"
                                   : (verified->get<bool>() ? "passed" : "FAILED");
      table += fmt::format(
          "{:<21}vs paper: a {:+.0f} %, R {:+.0f} %, PD {:+.0f} %, P {:+.0f} %;  IPOPT {}, "
          "max path violation {:.1e}, DAE residual {:.1e}, PD = rho P/(pi R^2) to {:.0e}, "
          "swept area overlapping {:.1f} %, ellipse swept {:.1f} % ({:.1f} % more than once), "
          "IDAS verification {}\n",
          "", 100 * rel(a, pr.induction), 100 * rel(R, pr.radius), 100 * rel(pd, pr.power_density),
          100 * rel(p, pr.power_kw), sol["stages"].back().value("ipopt_status", "?"),
          check("max_path_violation"), check("max_dae_residual"), std::abs(pd_check - pd) / pd,
          100 * check("swept_area_overlap_fraction"),
          100 * share(row["ours"]["ellipse_swept_share"]),
          100 * share(row["ours"]["ellipse_swept_more_than_once_share"]), idas);
      csv = fmt::format(
          "{},{},{},converged,{:.4f},{},{:.3f},{},{:.4f},{},{:.4f},{},{:.2f},{:.4f},{},{:.2f},{:."
          "3g}",
          l, pr.system, pr.span, a, pr.induction, R, pr.radius, pd, pr.power_density, p,
          pr.power_kw, th, T, sol["total_iterations"].get<int>(), sol["solve_time_s"].get<double>(),
          ck.value("max_path_violation", 0.0));
    } else {
      std::string why = rec.detail.empty() ? std::string(to_string(rec.outcome)) : rec.detail;
      why += fmt::format(" (see {}/solve.log)", rec.spec.id);
      row["failure"] = why;
      table += fmt::format("{:<5}{:<8}{:>6.1f}  {:<10}{}   (paper: a {}, R {}, PD {}, P {} kW)\n",
                           l, pr.system, pr.span, status, why, pr.induction, pr.radius,
                           pr.power_density, pr.power_kw);
      csv = fmt::format("{},{},{},{},,{},,{},,{},,{},,,,,", l, pr.system, pr.span, status,
                        pr.induction, pr.radius, pr.power_density, pr.power_kw);
    }
    rows.push_back(row);
    csv_rows += csv + "\n";
  }
  // CSV: the fixed columns, then outcome and detail, then every check key seen in any case.
  std::string csv =
      "case,system,b_m,status,a,a_paper,R_m,R_paper_m,PD_MW_per_km2,PD_paper,P_kW,P_paper_kW,"
      "theta_e_deg,period_s,iterations,solve_time_s,max_path_violation,outcome,detail,warnings";
  for (const auto& k : check_keys) csv += ",check." + k;
  csv += "\n";
  {
    std::size_t i = 0, start = 0;
    for (const auto& rec : records) {
      const std::size_t end = csv_rows.find('\n', start);
      csv += csv_rows.substr(start, end - start);
      start = end + 1;
      // Appended piecewise (GCC 12 -Wrestrict misfires on "," + std::string here).
      csv.append(",").append(to_string(rec.outcome)).append(",");
      csv += detail::csv_field(rec.detail);
      csv.append(",").append(std::to_string(warning_counts[i]));
      for (const auto& k : check_keys) {
        json v;
        for (const auto& [kk, vv] : checks_of[i])
          if (kk == k) v = vv;
        csv.append(",").append(detail::csv_field(v));
      }
      csv += "\n";
      ++i;
    }
  }
  const auto& st = settings;
  json doc{{"schema", "awefarm.table/1"},
           {"source", "paper Table I (De Schutter, Harzer, Diehl, Sec. V-A) recomputed"},
           {"settings",
            {{"u_ref_m_per_s", st.u_ref.value_or(study::PaperSettings{}.u_ref)},
             {"acceleration_limit_12g",
              study::PaperSettings{}.acceleration_limit && !st.no_acceleration_limit},
             {"omega_max_deg_per_s", st.omega_max_deg.value_or(360.0)},
             {"intervals", st.intervals ? json(*st.intervals) : json("paper (40 / 100)")},
             {"max_iter", st.max_iter ? json(*st.max_iter) : json(nullptr)},
             {"overrides", st.overrides}}},
           {"all_converged", all_ok},
           {"rows", rows}};
  return {std::move(doc), std::move(csv), std::move(table), all_ok};
}

int run_table(const TableRequest& o) {
  const auto labels = io::parse_case_labels(o.cases);
  // Everything is checked before anything runs or is written.
  std::map<char, std::string> scenario;
  std::vector<study::ValidatedProblem> problems;  // each checked once
  for (char l : labels) {
    problems.push_back(io::paper_case_problem(l, o.settings));
    scenario[l] = io::paper_case_scenario(l, o.settings);
  }
  require(o.jobs >= 0, "jobs", o.jobs, "must be >= 0 (0: number of cores)");
  if (o.dry_run) {
    const auto ov = io::parse_overrides(o.settings.overrides);
    for (std::size_t i = 0; i < labels.size(); ++i)
      fmt::print("{}\n", io::resolved_scenario_text(problems[i].get(),
                                                    fmt::format("case {}", labels[i]), ov));
    return 0;
  }
  if (fs::exists(o.out) && !fs::is_directory(o.out))
    throw InputError("out", o.out.string(), "exists and is not a folder");

  runs::EngineOptions eo = detail::engine_options(o, "table");
  eo.replace_existing = true;
  eo.describe = [](const runs::RunRecord& r) {
    if (r.outcome != runs::RunOutcome::kConverged || !r.solution.is_object() ||
        !r.solution["summary"].is_object())
      return std::string(to_string(r.outcome)) + (r.detail.empty() ? "" : ": " + r.detail);
    const auto& s = r.solution["summary"];
    return fmt::format("converged: PD {:.2f} MW/km², P {:.2f} kW, R {:.1f} m, a {:.3f}",
                       s.value("power_density_W_per_m2", 0.0),
                       s.value("average_power_W", 0.0) / 1e3, s.value("radius_m", 0.0),
                       s.value("induction_factor", 0.0));
  };
  const auto t0 = std::chrono::steady_clock::now();
  runs::RunEngine engine(o.out, eo);
  // Longest first, so that the last case to start is a short one: the solve times measured on an
  // idle machine with 2 jobs (docs/notes/speed-targets.md) are B 30.9, C 28.9, E 28.3, A 24.1 and
  // D 21.3 s; A and C (100 intervals) start first, then B, E, and D last.
  const std::map<char, double> cost = {{'A', 5}, {'C', 4}, {'B', 3}, {'E', 2}, {'D', 1}};
  for (char l : labels) {
    runs::RunSpec s;
    s.id = fmt::format("case_{}", l);
    s.scenario_text = scenario[l];
    s.overrides = o.settings.overrides;
    s.cost = cost.at(l);
    s.tag = {{"case", std::string(1, l)}};
    engine.add(std::move(s));
  }
  const auto records = engine.run();
  if (engine.interrupted()) return runs::interrupted_exit_code(engine.interrupted());

  TableSummary summary = summarise_table(records, o.settings);
  summary.doc["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::OutputDir files(o.out);
  io::write_text(files.stage("table.json"), summary.doc.dump(2) + "\n");
  io::write_text(files.stage("table.csv"), summary.csv);
  files.commit();
  fmt::print("awefarm table: paper Table I recomputed (ours, paper in parentheses)\n{}",
             summary.text);
  fmt::print("  files: {}/table.json, table.csv, case_*/ (solution.json, solve.log, ...)\n",
             o.out.string());
  return summary.all_converged ? 0 : 3;
}

}  // namespace awefarm::drivers
