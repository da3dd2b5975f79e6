#pragma once
/// @file wind_resource.hpp
/// Wind resource of a site reduced to its cubic-mean speed <v³>^(1/3), which fixes the yearly
/// average wind power density ½ ρ <v³> used by the farm bound (paper Sec. II: "cubically averaged
/// wind power density of 7 m/s").

#include <string>
#include <vector>

namespace awefarm::study {

enum class WindResourceKind { kCubicMean, kWeibull, kTable };
std::string to_string(WindResourceKind kind);
/// @throws InputError naming `field` for an unknown name.
WindResourceKind wind_resource_kind_from_string(const std::string& name, const std::string& field);

/// A wind resource: one cubic-mean speed, a Weibull distribution or a speed/frequency table.
/// Largest wind speed accepted anywhere in a wind resource [m/s] (beyond any recorded gust).
inline constexpr double kMaxWindSpeed = 100.0;

struct WindResource {
  WindResourceKind kind = WindResourceKind::kCubicMean;
  double speed = 7.0;               ///< cubic-mean speed [m/s] (kCubicMean)
  double weibull_k = 2.0;           ///< Weibull shape k [-] (kWeibull)
  double weibull_a = 8.0;           ///< Weibull scale A [m/s] (kWeibull)
  std::vector<double> speeds;       ///< bin speeds [m/s] (kTable)
  std::vector<double> frequencies;  ///< bin frequencies, any positive normalisation (kTable)
  /// Height the speeds were measured at [m]; 0: the reference height of whoever uses them (the
  /// farm bound takes the speeds as given; `awefarm powercurve` carries them to the scenario's
  /// z_ref with the wind profile, study/power_curve.hpp).
  double height = 0;

  /// @throws InputError naming the field, the value and the rule.
  void validate() const;
  /// <v³> [m³/s³]: v³, A³ Γ(1 + 3/k), or Σ f_i v_i³ / Σ f_i.
  double mean_cube() const;
  /// <v³>^(1/3) [m/s].
  double cubic_mean_speed() const;
  /// One-line description, e.g. "Weibull(k = 2, A = 8 m/s)".
  std::string describe() const;
};

}  // namespace awefarm::study
