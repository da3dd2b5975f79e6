#include "toml_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "awefarm/core/error.hpp"

namespace awefarm::io::detail {

namespace {
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}
std::string show(const toml::node& n) {
  if (const auto* str = n.as_string()) return "\"" + str->get() + "\"";
  if (n.is_table()) return "(a table)";
  if (n.is_array()) return fmt::format("(an array of {})", n.as_array()->size());
  std::ostringstream os;
  n.visit([&](auto&& v) { os << v; });
  std::string s = os.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}
}  // namespace

const toml::table& TomlReader::empty() {
  static const toml::table t;
  return t;
}

TomlReader::TomlReader(const toml::table& table, std::string path)
    : table_(&table), path_(std::move(path)) {}

std::string TomlReader::path_of(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

bool TomlReader::has(const std::string& key) const { return table_->contains(key); }

const toml::node* TomlReader::node(const std::string& key) {
  used_.insert(key);
  return table_->get(key);
}

void TomlReader::type_error(const std::string& key, const toml::node& n,
                            const std::string& expected) const {
  throw InputError(path_of(key), show(n),
                   fmt::format("must be {} (got {})", expected, type_name(n)));
}

std::optional<double> TomlReader::get_double(const std::string& key) {
  const auto* n = node(key);
  if (!n) return std::nullopt;
  if (auto v = n->as_floating_point()) {
    if (!std::isfinite(v->get())) type_error(key, *n, "a finite number");
    return v->get();
  }
  if (auto v = n->as_integer()) return static_cast<double>(v->get());
  type_error(key, *n, "a number");
}

double TomlReader::get_double(const std::string& key, double fallback) {
  return get_double(key).value_or(fallback);
}

int TomlReader::get_int(const std::string& key, int fallback) {
  const auto* n = node(key);
  if (!n) return fallback;
  if (auto v = n->as_integer()) {
    if (v->get() < INT32_MIN || v->get() > INT32_MAX) type_error(key, *n, "a 32-bit integer");
    return static_cast<int>(v->get());
  }
  type_error(key, *n, "an integer");
}

bool TomlReader::get_bool(const std::string& key, bool fallback) {
  const auto* n = node(key);
  if (!n) return fallback;
  if (auto v = n->as_boolean()) return v->get();
  type_error(key, *n, "true or false");
}

std::optional<bool> TomlReader::get_if_bool(const std::string& key) {
  const auto* n = table_->get(key);
  if (!n || !n->as_boolean()) return std::nullopt;
  used_.insert(key);
  return n->as_boolean()->get();
}

std::string TomlReader::get_string(const std::string& key, const std::string& fallback) {
  const auto* n = node(key);
  if (!n) return fallback;
  if (auto v = n->as_string()) return v->get();
  type_error(key, *n, "a string");
}

const toml::node& TomlReader::required_node(const std::string& key) {
  const auto* n = node(key);
  if (!n) throw InputError(path_of(key), "<missing>", "required key");
  return *n;
}

std::vector<double> TomlReader::numbers(const std::string& key, const toml::node& n,
                                        std::size_t min_size, std::size_t max_size) const {
  const auto* a = n.as_array();
  if (!a) type_error(key, n, "an array of numbers");
  if (a->size() < min_size || a->size() > max_size)
    throw InputError(path_of(key), show(n),
                     min_size == max_size
                         ? fmt::format("must have {} entries", min_size)
                         : fmt::format("must have {} to {} entries", min_size, max_size));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto& e = *a->get(i);
    const std::string ki = fmt::format("{}[{}]", key, i);
    if (auto v = e.as_floating_point()) {
      if (!std::isfinite(v->get())) type_error(ki, e, "a finite number");
      out.push_back(v->get());
    } else if (auto w = e.as_integer()) {
      out.push_back(static_cast<double>(w->get()));
    } else {
      type_error(ki, e, "a number");
    }
  }
  return out;
}

std::vector<double> TomlReader::get_double_array(const std::string& key) {
  const auto* n = node(key);
  if (!n) return {};
  return numbers(key, *n, 0, std::numeric_limits<std::size_t>::max());
}

std::vector<double> TomlReader::get_double_array(const std::string& key, std::size_t min_size,
                                                 std::size_t max_size) {
  const auto* n = node(key);
  if (!n) return {};
  return numbers(key, *n, min_size, max_size);
}

double TomlReader::require_double(const std::string& key) {
  (void)required_node(key);
  return *get_double(key);
}

std::string TomlReader::require_string(const std::string& key) {
  (void)required_node(key);
  return get_string(key, "");
}

std::vector<double> TomlReader::require_double_array(const std::string& key, std::size_t min_size,
                                                     std::size_t max_size) {
  return numbers(key, required_node(key), min_size, max_size);
}

std::vector<std::vector<double>> TomlReader::require_double_matrix(const std::string& key,
                                                                   std::size_t rows,
                                                                   std::size_t cols) {
  const auto& n = required_node(key);
  const auto* a = n.as_array();
  if (!a || a->size() != rows)
    throw InputError(path_of(key), show(n),
                     fmt::format("must be a {}x{} array of arrays of numbers", rows, cols));
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < rows; ++r)
    out.push_back(numbers(fmt::format("{}[{}]", key, r), *a->get(r), cols, cols));
  return out;
}

TomlReader TomlReader::require_table(const std::string& key) {
  (void)required_node(key);
  return table(key);
}

TomlReader TomlReader::table(const std::string& key) {
  const auto* n = node(key);
  if (!n) return TomlReader(empty(), path_of(key));
  if (const auto* t = n->as_table()) return TomlReader(*t, path_of(key));
  type_error(key, *n, "a table");
}

void TomlReader::finish() const {
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (!used_.count(key)) {
      std::string known;
      for (const auto& u : used_) known += (known.empty() ? "" : ", ") + u;
      throw InputError(
          path_of(key), show(v),
          "unknown key" + (known.empty() ? std::string() : " (known here: " + known + ")"));
    }
  }
}

toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(
        fmt::format("{}:{}:{}: TOML syntax error: {}", source, b.line, b.column, e.description()));
  }
}

}  // namespace awefarm::io::detail
