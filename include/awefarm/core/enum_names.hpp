#pragma once
/// @file enum_names.hpp
/// The one enum ↔ string facility: a constexpr table of (value, name) pairs per enum, looked up
/// both ways. A name that is not in the table is bad input (InputError naming the field and
/// listing the accepted names); a value without a name is a bug (InternalError).

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "awefarm/core/error.hpp"

namespace awefarm {

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

/// The name of `e` in `names`.
template <class E, std::size_t N>
std::string_view enum_name(const EnumNames<E, N>& names, E e) {
  for (const auto& [k, n] : names)
    if (k == e) return n;
  throw InternalError("enum value without a name");
}

/// How enum_name_list writes the names: "a", "b" (quoted) or a, b (none).
enum class NameQuotes { quoted, none };

/// The accepted names, comma-separated: "a", "b", "c" (or a, b, c).
template <class E, std::size_t N>
std::string enum_name_list(const EnumNames<E, N>& names, NameQuotes quotes = NameQuotes::quoted) {
  const std::string q = quotes == NameQuotes::quoted ? "\"" : "";
  std::string all;
  for (const auto& [e, n] : names) all += (all.empty() ? "" : ", ") + q + std::string(n) + q;
  return all;
}

/// The value named `s` (a table may give several names to one value: the first is the one
/// enum_name returns). @throws InputError(field, "\"s\"", "must be one of …").
template <class E, std::size_t N>
E enum_from_name(const EnumNames<E, N>& names, std::string_view s, std::string_view field,
                 NameQuotes quotes = NameQuotes::quoted) {
  for (const auto& [e, n] : names)
    if (n == s) return e;
  throw InputError(std::string(field), "\"" + std::string(s) + "\"",
                   "must be one of " + enum_name_list(names, quotes));
}

}  // namespace awefarm
