#include "awefarm/study/number_list.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "awefarm/core/error.hpp"
#include "awefarm/core/parse.hpp"

namespace awefarm::study {

std::vector<double> parse_increasing_list(const std::string& text, const std::string& field,
                                          const std::string& unit, double max,
                                          std::size_t max_count) {
  std::vector<double> out;
  std::size_t begin = 0;
  while (true) {
    const auto end = text.find(',', begin);
    double v = 0;
    if (!parse_number(text.substr(begin, end - begin), v))
      throw InputError(field, text, fmt::format("must be a comma list of numbers [{}]", unit));
    if (!(v > 0)) throw InputError(field, text, fmt::format("every value must be > 0 [{}]", unit));
    if (!(v <= max))
      throw InputError(field, text, fmt::format("every value must be <= {:g} {}", max, unit));
    if (!out.empty() && !(v > out.back())) throw InputError(field, text, "must be increasing");
    out.push_back(v);
    if (out.size() > max_count)
      throw InputError(field, text, fmt::format("must give at most {} values", max_count));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return out;
}

}  // namespace awefarm::study
