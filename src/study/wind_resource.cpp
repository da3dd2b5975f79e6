#include "awefarm/study/wind_resource.hpp"

#include <fmt/format.h>

#include <cmath>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::study {

namespace {
constexpr EnumNames<WindResourceKind, 3> kWindResourceKinds{
    {{WindResourceKind::kCubicMean, "cubic_mean"},
     {WindResourceKind::kWeibull, "weibull"},
     {WindResourceKind::kTable, "table"}}};
}  // namespace

std::string to_string(WindResourceKind kind) {
  return std::string(enum_name(kWindResourceKinds, kind));
}

WindResourceKind wind_resource_kind_from_string(const std::string& name, const std::string& field) {
  return enum_from_name(kWindResourceKinds, name, field);
}

void WindResource::validate() const {
  require(std::isfinite(height) && height >= 0 && height <= 1e4, "site.wind.height", height,
          "must be in [0, 10000] [m] (0: the reference height)");
  switch (kind) {
    case WindResourceKind::kCubicMean:
      require(std::isfinite(speed) && speed > 0 && speed <= kMaxWindSpeed, "site.wind.speed", speed,
              fmt::format("must be in (0, {:g}] [m/s]", kMaxWindSpeed));
      break;
    case WindResourceKind::kWeibull:
      // Wind-speed Weibull shapes lie near 1..4; k < 0.3 gives E[v³] = A³ Γ(1 + 3/k) > 10⁶ A³.
      require(std::isfinite(weibull_k) && weibull_k >= 0.3 && weibull_k <= 20, "site.wind.k",
              weibull_k, "must be in [0.3, 20]");
      require(std::isfinite(weibull_a) && weibull_a > 0 && weibull_a <= kMaxWindSpeed,
              "site.wind.A", weibull_a, fmt::format("must be in (0, {:g}] [m/s]", kMaxWindSpeed));
      require(cubic_mean_speed() <= kMaxWindSpeed, "site.wind.A", weibull_a,
              fmt::format("gives a cubic-mean speed of {:g} m/s with site.wind.k = {:g}; it must "
                          "be <= {:g} m/s",
                          cubic_mean_speed(), weibull_k, kMaxWindSpeed));
      break;
    case WindResourceKind::kTable: {
      if (speeds.empty())
        throw InputError("site.wind.speeds", "[]", "must list at least one speed");
      if (speeds.size() != frequencies.size())
        throw InputError(
            "site.wind.frequencies", fmt::format("{} entries", frequencies.size()),
            fmt::format("must have as many entries as site.wind.speeds ({})", speeds.size()));
      double total = 0;
      for (std::size_t i = 0; i < speeds.size(); ++i) {
        require(std::isfinite(speeds[i]) && speeds[i] >= 0 && speeds[i] <= kMaxWindSpeed,
                fmt::format("site.wind.speeds[{}]", i), speeds[i],
                fmt::format("must be in [0, {:g}] [m/s]", kMaxWindSpeed));
        require(std::isfinite(frequencies[i]) && frequencies[i] >= 0 && frequencies[i] <= 1e12,
                fmt::format("site.wind.frequencies[{}]", i), frequencies[i],
                "must be in [0, 1e12]");
        total += frequencies[i];
      }
      require(total > 0, "site.wind.frequencies", total, "must have a positive sum");
      require(mean_cube() > 0, "site.wind.speeds", 0.0,
              "must contain a positive speed with positive frequency");
      break;
    }
  }
}

double WindResource::mean_cube() const {
  switch (kind) {
    case WindResourceKind::kCubicMean:
      return speed * speed * speed;
    case WindResourceKind::kWeibull:  // E[v³] of Weibull(k, A) = A³ Γ(1 + 3/k)
      return std::pow(weibull_a, 3) * std::tgamma(1.0 + 3.0 / weibull_k);
    case WindResourceKind::kTable: {
      double num = 0, den = 0;
      for (std::size_t i = 0; i < speeds.size(); ++i) {
        num += frequencies[i] * std::pow(speeds[i], 3);
        den += frequencies[i];
      }
      return num / den;
    }
  }
  throw InternalError("unknown WindResourceKind");
}

double WindResource::cubic_mean_speed() const { return std::cbrt(mean_cube()); }

std::string WindResource::describe() const {
  switch (kind) {
    case WindResourceKind::kCubicMean:
      return fmt::format("cubic-mean speed {:g} m/s", speed);
    case WindResourceKind::kWeibull:
      return fmt::format("Weibull(k = {:g}, A = {:g} m/s){}", weibull_k, weibull_a,
                         height > 0 ? fmt::format(" at {:g} m", height) : "");
    case WindResourceKind::kTable:
      return fmt::format("table of {} speed bins{}", speeds.size(),
                         height > 0 ? fmt::format(" at {:g} m", height) : "");
  }
  throw InternalError("unknown WindResourceKind");
}

}  // namespace awefarm::study
