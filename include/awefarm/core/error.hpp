#pragma once
/// @file error.hpp
/// Error types of awefarm (STYLE.md "Errors"): user-input errors are typed exceptions whose
/// message names the field, the value and the rule; internal invariants are checked separately.

#include <stdexcept>
#include <string>
#include <string_view>

namespace awefarm {

/// `text` fit for a terminal: control characters escaped (\n, \t, \xNN) and at most
/// `max_chars` characters kept (the rest is summarised as "... (N bytes in all)").
std::string printable(std::string_view text, std::size_t max_chars = 80);

/// Bad user input (scenario file, CLI option, parameter): "field = value: rule"; the message
/// shows the field and the value escaped and truncated to 240 characters (file paths fit)
/// (printable()). The CLI maps it to exit code 2 and writes no output files.
class InputError : public std::runtime_error {
 public:
  InputError(std::string field, std::string value, std::string rule);
  /// For errors that are not about one field (e.g. a file that cannot be parsed).
  explicit InputError(const std::string& message);

  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& rule() const { return rule_; }

 private:
  std::string field_;
  std::string value_;
  std::string rule_;
};

/// A violated internal invariant (a bug in awefarm, not bad input).
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A numerical solver that did not succeed; carries the solver's status text.
class SolverError : public std::runtime_error {
 public:
  SolverError(std::string status, const std::string& message);
  const std::string& status() const { return status_; }

 private:
  std::string status_;
};

/// Throws InternalError with file/line when `cond` is false (never for user input).
#define AWEFARM_DEMAND(cond)                                                                  \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw ::awefarm::InternalError(std::string(__FILE__) + ":" + std::to_string(__LINE__) + \
                                     ": invariant violated: " #cond);                         \
  } while (0)

/// Throws InputError("field", value, rule) unless `cond` holds.
void require(bool cond, std::string_view field, double value, std::string_view rule);

}  // namespace awefarm
