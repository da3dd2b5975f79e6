// `awefarm case L` (one case of the paper's Table I) and `awefarm table` (all of them, in
// parallel child processes, side by side with the published values).
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <thread>

#include "awefarm/io/output_dir.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

namespace fs = std::filesystem;

struct CaseSettings {
  std::optional<int> intervals, max_iter;
  std::optional<double> u_ref, omega_max_deg;
  bool no_acceleration_limit = false;
};

void add_case_settings(CLI::App* sub, CaseSettings& s) {
  sub->add_option("--intervals", s.intervals, "collocation intervals (default: paper's 40 / 100)");
  sub->add_option("--max-iter", s.max_iter, "IPOPT iterations per homotopy stage");
  sub->add_option("--u-ref", s.u_ref, "reference wind speed at 100 m [m/s] (default 10)");
  sub->add_option("--omega-max", s.omega_max_deg,
                  "body angular-rate bound per axis [deg/s] (default 360; awebox's default 50)");
  sub->add_flag("--no-acceleration-limit", s.no_acceleration_limit,
                "drop the 12 g node-acceleration limit (docs/paper.md)");
}

std::vector<std::string> case_args(const CaseSettings& s) {
  std::vector<std::string> a;
  if (s.intervals) a.insert(a.end(), {"--intervals", std::to_string(*s.intervals)});
  if (s.max_iter) a.insert(a.end(), {"--max-iter", std::to_string(*s.max_iter)});
  if (s.u_ref) a.insert(a.end(), {"--u-ref", fmt::format("{}", *s.u_ref)});
  if (s.omega_max_deg) a.insert(a.end(), {"--omega-max", fmt::format("{}", *s.omega_max_deg)});
  if (s.no_acceleration_limit) a.push_back("--no-acceleration-limit");
  return a;
}

study::OrbitProblem make_case(char label, const CaseSettings& s) {
  study::PaperSettings ps;
  if (s.u_ref) {
    require(*s.u_ref > 0, "--u-ref", *s.u_ref, "must be > 0 [m/s]");
    ps.u_ref = *s.u_ref;
  }
  ps.acceleration_limit = !s.no_acceleration_limit;
  if (s.omega_max_deg) {
    require(*s.omega_max_deg > 0 && *s.omega_max_deg <= 36000, "--omega-max", *s.omega_max_deg,
            "must be in (0, 36000] [deg/s]");
    ps.omega_max = *s.omega_max_deg * std::numbers::pi / 180;
  }
  if (s.intervals)
    require(*s.intervals >= 4 && *s.intervals <= 2000, "--intervals", *s.intervals,
            "must be in [4, 2000]");
  auto p = study::paper_case(label, ps, s.intervals.value_or(0));
  if (s.max_iter) {
    require(*s.max_iter >= 1, "--max-iter", *s.max_iter, "must be >= 1");
    p.max_iter = *s.max_iter;
  }
  return p;
}

char parse_label(const std::string& s, const std::string& field) {
  for (const auto& r : study::paper_table())
    if (s.size() == 1 && r.label == s[0]) return s[0];
  throw InputError(field, s, "must be one of A, B, C, D, E (paper Table I)");
}

struct CaseOptions {
  std::string label;
  std::string out = "awefarm-out/case";
  CaseSettings settings;
};

struct TableOptions {
  std::string cases = "A,B,C,D,E";
  std::string out = "awefarm-out/table";
  int jobs = 0;
  CaseSettings settings;
};

double rel(double ours, double paper) { return paper != 0 ? (ours - paper) / paper : 0.0; }

int run_table(const TableOptions& o, const GlobalOptions& g) {
  std::vector<char> labels;
  {
    std::string cur;
    for (char c : o.cases + ",") {
      if (c == ',') {
        if (!cur.empty()) labels.push_back(parse_label(cur, "--cases"));
        cur.clear();
      } else if (c != ' ') {
        cur += c;
      }
    }
    if (labels.empty()) throw InputError("--cases", o.cases, "must list at least one of A-E");
  }
  for (char l : labels) (void)make_case(l, o.settings);  // validate everything first
  require(o.jobs >= 0, "--jobs", o.jobs, "must be >= 0 (0: number of cores)");
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  io::OutputDir out(o.out);
  const std::string self = self_executable();
  const auto t0 = std::chrono::steady_clock::now();
  std::map<pid_t, char> running;
  std::map<char, int> exit_codes;
  std::size_t next = 0, done = 0;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // Each case in its own process: MUMPS keeps process-global state, so separate processes are
  // what makes the cases truly parallel.
  while (done < labels.size()) {
    while (next < labels.size() && static_cast<int>(running.size()) < jobs) {
      const char l = labels[next++];
      const fs::path dir = out.staging() / fmt::format("case_{}", l);
      std::vector<std::string> args = {self, "--quiet", "case", std::string(1, l), "--out",
                                       dir.string()};
      for (const auto& a : case_args(o.settings)) args.push_back(a);
      fs::create_directories(out.staging());
      const pid_t pid = spawn_logged(args, out.staging() / fmt::format("case_{}.log", l));
      running[pid] = l;
      if (!g.quiet) fmt::print(stderr, "[table] case {} started ({:.0f} s)\n", l, elapsed());
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const char l = it->second;
    running.erase(it);
    exit_codes[l] = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    ++done;
    if (!g.quiet) {
      const double t = elapsed();
      const double eta = t / done * (labels.size() - done);
      fmt::print(stderr, "[table] case {} finished with exit code {} ({}/{} done, {:.0f} s elapsed, "
                 "~{:.0f} s to go)\n", l, exit_codes[l], done, labels.size(), t, eta);
    }
  }

  // Collect the rows from the cases' solution.json files.
  nlohmann::json rows = nlohmann::json::array();
  std::string csv =
      "case,system,b_m,status,a,a_paper,R_m,R_paper_m,PD_MW_per_km2,PD_paper,P_kW,P_paper_kW,"
      "theta_e_deg,period_s,iterations,solve_time_s,max_path_violation\n";
  std::string table = fmt::format(
      "{:<5}{:<8}{:>6}  {:<10}{:>14}{:>16}{:>16}{:>18}{:>8}{:>8}\n", "case", "system", "b[m]",
      "status", "a (paper)", "R[m] (paper)", "PD (paper)", "P[kW] (paper)", "th_e", "T[s]");
  bool all_ok = true;
  for (char l : labels) {
    const auto& pr = study::paper_row(l);
    const fs::path dir = out.staging() / fmt::format("case_{}", l);
    nlohmann::json sol;
    std::ifstream in(dir / "solution.json");
    if (in) sol = nlohmann::json::parse(in, nullptr, false);
    const bool ok = exit_codes[l] == 0 && sol.is_object() && sol.value("succeeded", false) &&
                    sol["summary"].is_object();
    all_ok = all_ok && ok;
    nlohmann::json row{{"case", std::string(1, l)}, {"system", pr.system}, {"span_m", pr.span},
                       {"succeeded", ok}, {"exit_code", exit_codes[l]},
                       {"paper", {{"a", pr.induction}, {"R_m", pr.radius},
                                  {"PD_MW_per_km2", pr.power_density}, {"P_kW", pr.power_kw}}}};
    std::string status = ok ? "converged" : "FAILED";
    if (!ok && sol.is_object() && sol.contains("failure"))
      status = "FAILED";
    if (ok) {
      const auto& s = sol["summary"];
      const double a = s["induction_factor"], R = s["radius_m"], pd = s["power_density_W_per_m2"],
                   p = s["average_power_W"].get<double>() / 1e3, th = s["elevation_deg"],
                   T = s["period_s"];
      // Independent check: PD = ρ_circle P̄/(π R²) from the reported numbers (paper eq. (15)).
      const double pd_check = 0.7 * p * 1e3 / (std::numbers::pi * R * R);
      row["ours"] = {{"a", a}, {"R_m", R}, {"PD_MW_per_km2", pd}, {"P_kW", p},
                     {"theta_e_deg", th}, {"period_s", T},
                     {"pd_identity_error", std::abs(pd_check - pd) / pd}};
      row["relative_difference"] = {{"a", rel(a, pr.induction)}, {"R", rel(R, pr.radius)},
                                    {"PD", rel(pd, pr.power_density)}, {"P", rel(p, pr.power_kw)}};
      row["iterations"] = sol["total_iterations"];
      row["solve_time_s"] = sol["solve_time_s"];
      row["checks"] = sol["checks"];
      table += fmt::format("{:<5}{:<8}{:>6.1f}  {:<10}{:>6.3f} ({:>4.2f}){:>8.1f} ({:>5.1f}){:>8.2f} ({:>4.1f}){:>9.2f} ({:>6.1f}){:>8.1f}{:>8.2f}\n",
                           l, pr.system, pr.span, status, a, pr.induction, R, pr.radius, pd,
                           pr.power_density, p, pr.power_kw, th, T);
      const auto& ck = sol["checks"];
      table += fmt::format(
          "{:<21}vs paper: a {:+.0f} %, R {:+.0f} %, PD {:+.0f} %, P {:+.0f} %;  IPOPT {}, "
          "max path violation {:.1e}, DAE residual {:.1e}, PD = rho P/(pi R^2) to {:.0e}, "
          "swept area overlapping {:.1f} %\n",
          "", 100 * rel(a, pr.induction), 100 * rel(R, pr.radius), 100 * rel(pd, pr.power_density),
          100 * rel(p, pr.power_kw), sol["stages"].back().value("ipopt_status", "?"),
          ck.value("max_path_violation", 0.0), ck.value("max_dae_residual", 0.0),
          std::abs(pd_check - pd) / pd, 100 * ck.value("swept_area_overlap_fraction", 0.0));
      csv += fmt::format("{},{},{},{},{:.4f},{},{:.3f},{},{:.4f},{},{:.4f},{},{:.2f},{:.4f},{},{:.2f},{:.3g}\n",
                         l, pr.system, pr.span, "converged", a, pr.induction, R, pr.radius, pd,
                         pr.power_density, p, pr.power_kw, th, T,
                         sol["total_iterations"].get<int>(), sol["solve_time_s"].get<double>(),
                         sol["checks"]["max_path_violation"].get<double>());
    } else {
      std::string why = sol.is_object() && sol.contains("failure")
                            ? fmt::format("{} in stage {}", sol["failure"].value("ipopt_status", "?"),
                                          sol["failure"].value("stage", "?"))
                            : fmt::format("exit code {} (see case_{}.log)", exit_codes[l], l);
      row["failure"] = why;
      table += fmt::format("{:<5}{:<8}{:>6.1f}  {:<10}{}   (paper: a {}, R {}, PD {}, P {} kW)\n", l,
                           pr.system, pr.span, status, why, pr.induction, pr.radius,
                           pr.power_density, pr.power_kw);
      csv += fmt::format("{},{},{},FAILED,,{},,{},,{},,{},,,,,\n", l, pr.system, pr.span,
                         pr.induction, pr.radius, pr.power_density, pr.power_kw);
    }
    rows.push_back(row);
  }
  nlohmann::json doc{{"schema", "awefarm.table/1"},
                     {"source", "paper Table I (De Schutter, Harzer, Diehl, Sec. V-A) recomputed"},
                     {"settings", {{"u_ref_m_per_s", o.settings.u_ref.value_or(10.0)},
                                   {"acceleration_limit_12g", !o.settings.no_acceleration_limit},
                                   {"omega_max_deg_per_s", o.settings.omega_max_deg.value_or(360.0)},
                                   {"intervals", o.settings.intervals ? nlohmann::json(*o.settings.intervals)
                                                                      : nlohmann::json("paper (40 / 100)")}}},
                     {"wall_time_s", elapsed()},
                     {"rows", rows}};
  io::write_text(out.stage("table.json"), doc.dump(2) + "\n");
  io::write_text(out.stage("table.csv"), csv);
  for (char l : labels) {
    out.add(out.staging() / fmt::format("case_{}", l));
    out.add(out.staging() / fmt::format("case_{}.log", l));
  }
  out.commit();
  fmt::print("awefarm table: paper Table I recomputed (ours, paper in parentheses)\n{}", table);
  fmt::print("  files: {}/table.json, table.csv, case_*/\n", o.out);
  return all_ok ? 0 : 3;
}

}  // namespace

Command* add_case_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("case", "one case (A-E) of the paper's Table I");
  auto opts = std::make_shared<CaseOptions>();
  sub->add_option("label", opts->label, "A, B, C, D or E")->required();
  sub->add_option("-o,--out", opts->out, "output folder");
  add_case_settings(sub, opts->settings);
  return register_command(sub, [opts, &global] {
    const char l = parse_label(opts->label, "case");
    return solve_and_write(make_case(l, opts->settings), opts->out, global,
                           fmt::format("awefarm case {}", l));
  });
}

Command* add_table_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("table", "the paper's Table I: cases A-E beside the published values");
  auto opts = std::make_shared<TableOptions>();
  sub->add_option("--cases", opts->cases, "comma-separated labels (default A,B,C,D,E)");
  sub->add_option("-o,--out", opts->out, "output folder (table.json, table.csv, case_*/)");
  sub->add_option("-j,--jobs", opts->jobs, "cases solved at once (default: number of cores)");
  add_case_settings(sub, opts->settings);
  return register_command(sub, [opts, &global] { return run_table(*opts, global); });
}

Command* add_run_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "run", "the main job: the paper's case B (PD-optimal M-AWES, b = 5.5 m) on the paper's grid, "
             "beside the published values (same as `table --cases B`)");
  auto opts = std::make_shared<TableOptions>();
  opts->cases = "B";
  opts->out = "awefarm-out/run";
  sub->add_option("--cases", opts->cases, "comma-separated Table I labels (default B)");
  sub->add_option("-o,--out", opts->out, "output folder (table.json, table.csv, case_*/)");
  sub->add_option("-j,--jobs", opts->jobs, "cases solved at once (default: number of cores)");
  add_case_settings(sub, opts->settings);
  return register_command(sub, [opts, &global] { return run_table(*opts, global); });
}

}  // namespace awefarm::cli
