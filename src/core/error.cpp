#include "awefarm/core/error.hpp"

#include <fmt/format.h>

namespace awefarm {

std::string printable(std::string_view text, std::size_t max_chars) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= max_chars) {
      out += fmt::format("... ({} bytes in all)", text.size());
      break;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  return out;
}

InputError::InputError(std::string field, std::string value, std::string rule)
    : std::runtime_error(fmt::format("{} = {}: {}", printable(field, 240), printable(value, 240),
                                     printable(rule, 400))),
      field_(std::move(field)),
      value_(std::move(value)),
      rule_(std::move(rule)) {}

InputError::InputError(const std::string& message) : std::runtime_error(printable(message, 600)) {}

SolverError::SolverError(std::string status, const std::string& message)
    : std::runtime_error(message), status_(std::move(status)) {}

void require(bool cond, std::string_view field, double value, std::string_view rule) {
  if (!cond) throw InputError(std::string(field), fmt::format("{:g}", value), std::string(rule));
}

}  // namespace awefarm
