#include "awefarm/io/paper_case_scenario.hpp"

#include <fmt/format.h>

#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "awefarm/study/paper_cases.hpp"

namespace awefarm::io {

char parse_case_label(const std::string& s, const std::string& field) {
  for (const auto& r : study::paper_table())
    if (s.size() == 1 && r.label == s[0]) return s[0];
  throw InputError(field, s, "must be one of A, B, C, D, E (paper Table I)");
}

std::vector<char> parse_case_labels(const std::string& text) {
  std::vector<char> labels;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    // Exactly "A,B,C": no empty entry (A,,B or a trailing comma), no spaces.
    if (item.empty())
      throw InputError("cases", text, "must be labels separated by single commas (A,B,C)");
    if (item.find_first_of(" \t") != std::string::npos)
      throw InputError("cases", text, "must be labels separated by commas without spaces (A,B,C)");
    const char l = parse_case_label(item, "cases");
    for (char o : labels)
      if (o == l) throw InputError("cases", text, fmt::format("lists case {} twice", l));
    labels.push_back(l);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return labels;
}

namespace {

study::OrbitProblem base_case(char label, const CaseSettings& s) {
  study::PaperSettings ps;
  if (s.u_ref) {
    require(*s.u_ref > 0, "wind_speed", *s.u_ref, "must be > 0 [m/s]");
    ps.u_ref = *s.u_ref;
  }
  if (s.no_acceleration_limit) ps.acceleration_limit = false;  // the reading's default is off
  if (s.omega_max_deg) {
    require(*s.omega_max_deg > 0 && *s.omega_max_deg <= 36000, "omega_max", *s.omega_max_deg,
            "must be in (0, 36000] [deg/s]");
    ps.omega_max = *s.omega_max_deg * std::numbers::pi / 180;
  }
  auto p = study::paper_case(label, ps);
  SolveSettings{s.intervals, s.max_iter}.apply(p);  // checked with the problem
  return p;
}

/// The settings' grid and iteration options, for naming the problem check's errors; a key that
/// an override (--set) also sets is the override's.
SolveSettings solve_settings(const CaseSettings& s, const std::vector<ScenarioOverride>& ov) {
  SolveSettings o{s.intervals, s.max_iter};
  for (const auto& x : ov) {
    if (x.key == "ocp.n_intervals") o.intervals.reset();
    if (x.key == "solver.max_iter") o.max_iter.reset();
  }
  return o;
}

}  // namespace

std::string paper_case_scenario(char label, const CaseSettings& s) {
  return fmt::format("# Paper Table I, case {} (awefarm case / table)\n", label) +
         scenario_toml(base_case(label, s));
}

study::ValidatedProblem paper_case_problem(char label, const CaseSettings& s) {
  const auto ov = parse_overrides(s.overrides);
  const SolveSettings named = solve_settings(s, ov);
  if (ov.empty()) return named.named([&] { return study::ValidatedProblem(base_case(label, s)); });
  return named.named([&] {
    return study::ValidatedProblem(
        read_orbit_scenario(paper_case_scenario(label, s), fmt::format("case {}", label), {}, ov));
  });
}

}  // namespace awefarm::io
