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
  /// The value of `key` if it is a boolean (read), else nothing (not read: read it as another
  /// type).
  std::optional<bool> get_if_bool(const std::string& key);
  std::vector<double> get_double_array(const std::string& key);
  /// As get_double_array, and a present array must have min_size to max_size entries.
  std::vector<double> get_double_array(const std::string& key, std::size_t min_size,
                                       std::size_t max_size);

  /// Required keys: absent is an InputError "path.key = <missing>: required key".
  double require_double(const std::string& key);
  std::string require_string(const std::string& key);
  std::vector<double> require_double_array(const std::string& key, std::size_t min_size,
                                           std::size_t max_size);
  /// A rows × cols array of arrays of numbers.
  std::vector<std::vector<double>> require_double_matrix(const std::string& key, std::size_t rows,
                                                         std::size_t cols);
  TomlReader require_table(const std::string& key);
  /// Sub-table `key` (empty reader if absent); a non-table value is a type error.
  TomlReader table(const std::string& key);

  /// @throws InputError for the first key of this table that was never read.
  void finish() const;

 private:
  const toml::node* node(const std::string& key);
  const toml::node& required_node(const std::string& key);
  std::vector<double> numbers(const std::string& field, const toml::node& n, std::size_t min_size,
                              std::size_t max_size) const;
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
