#include "awefarm/io/study_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <set>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_scenario.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/io/paper_case_scenario.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "toml_reader.hpp"

namespace awefarm::io {
namespace fs = std::filesystem;

namespace {

std::string toml_text(const toml::node& n) {
  if (const auto* d =
          n.as_floating_point()) {  // shortest round-trip text: 3.3, not 3.2999999999999998
    std::string s = fmt::format("{}", d->get());
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a TOML float
    return s;
  }
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  return os.str();
}

std::string shown(const std::string& s) { return s.size() > 60 ? s.substr(0, 57) + "..." : s; }

/// Longest study.name [bytes]: below the 255 of a file-name component (NAME_MAX).
constexpr std::size_t kMaxStudyNameBytes = 200;

/// Leaves of a TOML table as (dotted key, node); tables are walked, arrays are leaves.
void leaves(const toml::table& t, const std::string& prefix,
            std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table(); sub && !sub->empty())
      leaves(*sub, key, out);
    else  // a value, or an empty table {} (reported as not a list of values, never dropped)
      out.emplace_back(key, &v);
  }
}

}  // namespace

StudyPlan load_study(const fs::path& file, bool force) {
  StudyPlan plan;
  {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw InputError("study", file.string(), "cannot be read (no such file?)");
    if (fs::file_size(file, ec) > (1u << 20))
      throw InputError("study", file.string(), "is larger than 1 MB");
  }
  plan.text = read_text(file);
  const toml::table doc = detail::parse_toml(plan.text, file.string());
  for (const auto& [k, v] : doc) {
    const std::string key(k.str());
    if (key != "study" && key != "base" && key != "factors" && key != "points")
      throw InputError(key, shown(toml_text(v)),
                       "unknown key (known: study, base, factors, points)");
  }
  // ---- [study] ----
  std::string design = "full";
  plan.name = file.stem().string();
  if (doc.contains("study")) {
    const auto* t = doc["study"].as_table();
    if (!t) throw InputError("study", shown(toml_text(*doc.get("study"))), "must be a table");
    detail::TomlReader st(*t, "study");
    plan.name = st.get_string("name", plan.name);
    design = st.get_string("design", design);
    st.finish();
  }
  if (plan.name.empty() || plan.name.find_first_of("/\\") != std::string::npos ||
      plan.name.starts_with("."))
    throw InputError("study.name", "\"" + shown(plan.name) + "\"",
                     "must be a plain non-empty name");
  // It names the default output folder: a file-name component has at most 255 bytes.
  if (plan.name.size() > kMaxStudyNameBytes)
    throw InputError("study.name", "\"" + shown(plan.name) + "\"",
                     fmt::format("must be at most {} bytes (it names the output folder; it has {})",
                                 kMaxStudyNameBytes, plan.name.size()));
  plan.design = study::design_kind_from_string(design, "study.design");
  // ---- [base] ----
  const toml::table* base = doc["base"].as_table();
  if (!base)
    throw InputError("base",
                     doc.contains("base") ? shown(toml_text(*doc.get("base"))) : "<missing>",
                     "must be a table with scenario = \"FILE\" or cases = [\"A\", ...]");
  for (const auto& [k, v] : *base) {
    const std::string key(k.str());
    if (key == "scenario") {
      const auto* s = v.as_string();
      if (!s)
        throw InputError("base.scenario", shown(toml_text(v)),
                         "must be a string (a scenario file)");
      fs::path p(s->get());
      if (p.is_relative()) p = fs::absolute(file).parent_path() / p;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec))
        throw InputError(
            "base.scenario", "\"" + shown(s->get()) + "\"",
            "cannot be read (no such file? relative paths start at the study file's folder)");
      plan.scenario = fs::absolute(p).lexically_normal();
    } else if (key == "cases") {
      const auto* a = v.as_array();
      if (!a || a->empty())
        throw InputError("base.cases", shown(toml_text(v)),
                         "must be a non-empty list of Table I labels (\"A\" ... \"E\")");
      std::string list;
      for (const auto& e : *a) {
        const auto* s = e.as_string();
        if (!s)
          throw InputError("base.cases", shown(toml_text(v)),
                           "must list strings (\"A\" ... \"E\")");
        list += (list.empty() ? "" : ",") + s->get();
      }
      try {
        plan.cases = parse_case_labels(list);
      } catch (const InputError& e) {
        throw InputError("base.cases", shown(toml_text(v)), e.rule());
      }
    } else if (key == "set") {
      const auto* t = v.as_table();
      if (!t) throw InputError("base.set", shown(toml_text(v)), "must be a table of scenario keys");
      std::vector<std::pair<std::string, const toml::node*>> ls;
      leaves(*t, "", ls);
      for (const auto& [kk, n] : ls) plan.base_set.push_back(kk + "=" + toml_text(*n));
    } else {
      throw InputError("base." + key, shown(toml_text(v)),
                       "unknown key (known: scenario, cases, set)");
    }
  }
  if (plan.scenario.empty() == plan.cases.empty())
    throw InputError("base", plan.scenario.empty() ? "{}" : "scenario and cases",
                     "must name exactly one of scenario = \"FILE\" and cases = [\"A\", ...]");
  // ---- [factors] / [[points]] ----
  if (doc.contains("factors")) {
    const auto* t = doc["factors"].as_table();
    if (!t)
      throw InputError("factors", shown(toml_text(*doc.get("factors"))),
                       "must be a table KEY = [levels]");
    std::vector<std::pair<std::string, const toml::node*>> ls;
    leaves(*t, "", ls);
    for (const auto& [k, n] : ls) {
      const auto* a = n->as_array();
      if (!a)
        throw InputError("factors." + k, shown(toml_text(*n)),
                         "must be a list of values (e.g. [2.4, 8])");
      if (a->empty()) throw InputError("factors." + k, "[]", "must list at least one value");
      study::Factor f{k, {}};
      std::set<std::string> seen;
      for (const auto& e : *a) {
        const std::string lv = toml_text(e);
        if (!seen.insert(lv).second)
          throw InputError("factors." + k, shown(toml_text(*n)), "lists " + lv + " twice");
        f.levels.push_back(lv);
      }
      plan.factors.push_back(std::move(f));
    }
  }
  if (doc.contains("points")) {
    const auto* a = doc["points"].as_array();
    if (!a || !a->is_array_of_tables())
      throw InputError("points", shown(toml_text(*doc.get("points"))),
                       "must be an array of tables [[points]]");
    if (plan.design != study::DesignKind::kPoints)
      throw InputError("points", "[[points]]", "needs study.design = \"points\"");
    for (const auto& e : *a) {
      std::vector<std::pair<std::string, const toml::node*>> ls;
      leaves(*e.as_table(), "", ls);
      study::DesignPoint p;
      for (const auto& [k, n] : ls) p.settings.emplace_back(k, toml_text(*n));
      plan.points.push_back(std::move(p));
    }
  }
  if (plan.design == study::DesignKind::kPoints) {
    if (plan.points.empty())
      throw InputError("points", "<missing>",
                       "study.design = \"points\" needs at least one [[points]] table");
    if (!plan.factors.empty())
      throw InputError(
          "factors", plan.factors.front().key,
          "must be empty for study.design = \"points\" (each [[points]] sets its keys)");
    for (const auto& p : plan.points)  // the keys the points set are the study's factors
      for (const auto& [k, v] : p.settings) {
        const std::string& key =
            k;  // (a structured binding cannot be captured before C++20 in clang 14)
        auto it = std::find_if(plan.factors.begin(), plan.factors.end(),
                               [&](const auto& f) { return f.key == key; });
        if (it == plan.factors.end()) plan.factors.push_back({k, {}}), it = plan.factors.end() - 1;
        if (std::find(it->levels.begin(), it->levels.end(), v) == it->levels.end())
          it->levels.push_back(v);
      }
  } else if (plan.factors.empty()) {
    throw InputError("factors", "<missing>", "must list at least one scenario key with its levels");
  }
  for (const auto& f : plan.factors)
    for (const auto& s : plan.base_set)
      if (s.substr(0, s.find('=')) == f.key)
        throw InputError("factors." + f.key, "",
                         "is also set in base.set (a key is either fixed or a factor)");
  // ---- size, then every run resolved and validated ----
  const double n_runs = study::design_size(plan.design, plan.factors, plan.points.size()) *
                        std::max<std::size_t>(1, plan.cases.size());
  if (n_runs > kMaxStudyRuns && !force)
    throw InputError("design", fmt::format("{:.0f} runs", n_runs),
                     fmt::format("is larger than {} runs: pass --force to run it", kMaxStudyRuns));
  plan.points = study::expand_design(plan.design, plan.factors, plan.points);
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    std::vector<std::string> ov = plan.base_set;
    for (const auto& [k, v] : plan.points[i].settings) ov.push_back(k + "=" + v);
    const auto where = [&](const std::string& c) {
      std::string s = fmt::format(" (study point {}", i + 1);
      for (const auto& [k, v] : plan.points[i].settings) s += " " + k + "=" + shown(v);
      return s + (c.empty() ? "" : ", case " + c) + ")";
    };
    try {
      if (plan.cases.empty()) {
        (void)load_orbit_scenario(plan.scenario, parse_overrides(ov));
      } else {
        for (char l : plan.cases) {
          CaseSettings cs;
          cs.overrides = ov;
          try {
            (void)paper_case_problem(l, cs);
          } catch (const InputError& e) {
            if (e.field().empty()) throw;
            throw InputError(e.field(), e.value(), e.rule() + where(std::string(1, l)));
          }
        }
      }
    } catch (const InputError& e) {
      if (e.field().empty() || !plan.cases.empty()) throw;
      throw InputError(e.field(), e.value(), e.rule() + where(""));
    }
  }
  return plan;
}

}  // namespace awefarm::io
