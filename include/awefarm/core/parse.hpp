#pragma once
/// @file parse.hpp
/// Numbers in command-line texts (FROM:TO:STEP ranges of radii and wind speeds): one reader.

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace awefarm {

/// Reads all of `text` as a finite number (std::from_chars: no leading '+' or spaces, no "inf"
/// or "nan"); returns false, `value` unspecified, for anything else.
inline bool parse_number(std::string_view text, double& value) {
  const char* e = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), e, value);
  return ec == std::errc() && p == e && std::isfinite(value);
}

}  // namespace awefarm
