#include "awefarm/ocp/intervals.hpp"

#include <fmt/format.h>

#include "awefarm/core/error.hpp"

namespace awefarm::ocp {

void require_interval_count(int n, std::string_view field) {
  require(n >= kMinIntervals && n <= kMaxIntervals, field, n,
          fmt::format("must be in [{}, {}]", kMinIntervals, kMaxIntervals));
}

}  // namespace awefarm::ocp
