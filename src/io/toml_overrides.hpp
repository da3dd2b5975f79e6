#pragma once
// Private to the io layer: overrides applied to a parsed scenario table (scenario_overrides.cpp).
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "awefarm/io/scenario_overrides.hpp"

namespace awefarm::io::detail {

/// Printable, bounded echo of user text (control characters escaped, at most 80 characters).
std::string shown(const std::string& text);

/// Sets every override in `doc` (creating tables on the way). @throws InputError("set", ...)
/// when a key's path runs through a value that is not a table.
void apply_overrides(toml::table& doc, const std::vector<ScenarioOverride>& overrides);

}  // namespace awefarm::io::detail
