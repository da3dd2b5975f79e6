#pragma once
// Private helper of the io layer: a checked reader over a toml++ table that names every field by
// its dotted path, rejects wrong types and, in finish(), every key that was not read.

#include <toml++/toml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace awefarm::io::detail {

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string path);

  std::string path_of(const std::string& key) const;
  bool has(const std::string& key) const;

  double get_double(const std::string& key, double fallback);
  std::optional<double> get_double(const std::string& key);
  int get_int(const std::string& key, int fallback);
  bool get_bool(const std::string& key, bool fallback);
  std::string get_string(const std::string& key, const std::string& fallback);
  std::vector<double> get_double_array(const std::string& key);
  /// Sub-table `key` (empty reader if absent); a non-table value is a type error.
  TomlReader table(const std::string& key);

  /// @throws InputError for the first key of this table that was never read.
  void finish() const;

 private:
  const toml::node* node(const std::string& key);
  [[noreturn]] void type_error(const std::string& key, const toml::node& n,
                               const std::string& expected) const;
  const toml::table* table_;
  std::string path_;
  std::set<std::string> used_;
  static const toml::table& empty();
};

/// Parses TOML text; a syntax error becomes an InputError naming the file, line and column.
toml::table parse_toml(const std::string& text, const std::string& source);

}  // namespace awefarm::io::detail
