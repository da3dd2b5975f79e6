#pragma once
/// @file number_list.hpp
/// Numbers in option texts (`--radii`, `--wind-speeds`): one number, and the comma list
/// `X1,X2,...` that both options take.

#include <string>
#include <vector>

namespace awefarm::study {

/// `text` as one finite number (the whole text, no spaces); false if it is not one.
bool parse_number(const std::string& text, double& value);

/// A comma list `X1,X2,...` of finite numbers in (0, `max`], strictly increasing, at most
/// `max_count` of them. @throws InputError(field, text, rule) naming `unit` otherwise.
std::vector<double> parse_increasing_list(const std::string& text, const std::string& field,
                                          const std::string& unit, double max,
                                          std::size_t max_count);

}  // namespace awefarm::study
