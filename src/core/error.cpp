#include "awefarm/core/error.hpp"

#include <fmt/format.h>

namespace awefarm {

InputError::InputError(std::string field, std::string value, std::string rule)
    : std::runtime_error(fmt::format("{} = {}: {}", field, value, rule)),
      field_(std::move(field)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

SolverError::SolverError(std::string status, const std::string& message)
    : std::runtime_error(message), status_(std::move(status)) {}

void require(bool cond, std::string_view field, double value, std::string_view rule) {
  if (!cond) throw InputError(std::string(field), fmt::format("{:g}", value), std::string(rule));
}

}  // namespace awefarm
