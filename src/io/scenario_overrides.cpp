#include "awefarm/io/scenario_overrides.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "toml_overrides.hpp"

namespace awefarm::io {
namespace {

bool valid_segment(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
  return true;
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

}  // namespace

ScenarioOverride parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("set", detail::shown(text),
                     "must be KEY=VALUE with a dotted scenario key (e.g. bounds.ddl_t_max=8)");
  ScenarioOverride o;
  o.key = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  while (!o.key.empty() && o.key.back() == ' ') o.key.pop_back();
  while (!o.key.empty() && o.key.front() == ' ') o.key.erase(0, 1);
  while (!o.value.empty() && o.value.front() == ' ') o.value.erase(0, 1);
  while (!o.value.empty() && o.value.back() == ' ') o.value.pop_back();
  const auto parts = split_key(o.key);
  for (const auto& p : parts)
    if (!valid_segment(p))
      throw InputError("set", detail::shown(text),
                       "KEY must be a dotted scenario key of letters, digits, '_' and '-' (e.g. "
                       "model.acceleration_limit)");
  if (parts.size() < 2)
    throw InputError("set", detail::shown(text),
                     "KEY must name a table and a key (e.g. wind.u_ref), as in the scenario file");
  if (o.value.empty()) throw InputError("set", detail::shown(text), "VALUE must not be empty");
  return o;
}

std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<ScenarioOverride> out;
  std::set<std::string> keys;
  for (const auto& t : texts) {
    auto o = parse_override(t);
    if (!keys.insert(o.key).second)
      throw InputError("set", detail::shown(t), fmt::format("sets {} a second time", o.key));
    out.push_back(std::move(o));
  }
  return out;
}

namespace detail {

std::string shown(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() > 80) {
      out += "...";
      break;
    }
    if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  return out;
}

void apply_overrides(toml::table& doc, const std::vector<ScenarioOverride>& overrides) {
  for (const auto& o : overrides) {
    // The value as TOML (true, 8, 2.4, "main", [1, 2]); anything TOML cannot read is a bare
    // string (kite_tethers).
    toml::table parsed;
    bool ok = true;
    try {
      parsed = toml::parse("v = " + o.value);
    } catch (const toml::parse_error&) {
      ok = false;
    }
    if (!ok || !parsed.contains("v") || parsed.size() != 1) {
      parsed = toml::table{};
      parsed.insert("v", o.value);
    }
    const auto parts = split_key(o.key);
    toml::table* t = &doc;
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      path += (path.empty() ? "" : ".") + parts[i];
      toml::node* n = t->get(parts[i]);
      if (!n) {
        t->insert(parts[i], toml::table{});
        n = t->get(parts[i]);
      }
      if (!n->is_table())
        throw InputError("set", detail::shown(o.text()),
                         fmt::format("{} is a value, not a table", path));
      t = n->as_table();
    }
    toml::node* v = parsed.get("v");
    t->insert_or_assign(parts.back(), std::move(*v));
  }
}

}  // namespace detail

}  // namespace awefarm::io
