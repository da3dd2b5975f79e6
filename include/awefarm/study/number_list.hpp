#pragma once
/// @file number_list.hpp
/// The comma list `X1,X2,...` that `--radii` and `--wind-speeds` take (one number:
/// core/parse.hpp).

#include <string>
#include <vector>

namespace awefarm::study {

/// A comma list `X1,X2,...` of finite numbers in (0, `max`], strictly increasing, at most
/// `max_count` of them. @throws InputError(field, text, rule) naming `unit` otherwise.
std::vector<double> parse_increasing_list(const std::string& text, const std::string& field,
                                          const std::string& unit, double max,
                                          std::size_t max_count);

}  // namespace awefarm::study
