#pragma once
/// @file power_curve.hpp
/// Power curves of a vertical AWE unit and what a wind resource makes of them over a year
/// (docs/powercurve.md): the wind speeds of a sweep and the order they are solved in (the design
/// point first, then outward), one point's record and its region of the curve, the curve used for
/// annual figures (piecewise linear through the operating points, zero outside them: never
/// extrapolated), annual energy and capacity factor for a Weibull or tabulated resource, the
/// farm's units per km², and the generic conventional turbine the farm is compared with.

#include <optional>
#include <string>
#include <vector>

#include "awefarm/physics/params.hpp"
#include "awefarm/study/envelope.hpp"
#include "awefarm/study/wind_resource.hpp"

namespace awefarm::study {

/// Hours of an average year (365.25 days).
inline constexpr double kHoursPerYear = 8766.0;

/// `--wind-speeds FROM:TO:STEP` [m/s]: FROM, FROM + STEP, ... <= TO (at most 200 speeds); or
/// a comma list U1,U2,... (increasing).
/// @throws InputError("--wind-speeds", text, rule) for an empty range, a speed <= 0, STEP <= 0.
std::vector<double> parse_wind_speeds(const std::string& text);

/// Index of the speed nearest to `design_speed` (the first point of the sweep; ties: the lower).
std::size_t design_index(const std::vector<double>& speeds, double design_speed);

/// The order a power curve is solved in (docs/powercurve.md), shared by `awefarm powercurve` and
/// the Python package: the design point first, cold; once it operates, each side outward, one
/// point at a time per side, each warm-started from its side's last operating point; two speeds
/// in a row without an operating orbit end a side. A side of a failed design point never starts.
class CurveSchedule {
 public:
  struct Task {
    std::size_t index = 0;                  ///< speed index to solve
    std::optional<std::size_t> warm_start;  ///< index of the point it starts from (none: cold)
    /// The operating point before `warm_start` on the same side (the design point counts on
    /// both): with it a secant predictor through the two (secant_extrapolate) can start the
    /// task. None for the design point and the first point of each side.
    std::optional<std::size_t> secant_from;
  };
  CurveSchedule(std::size_t n_speeds, std::size_t design);
  /// The tasks that can start now, each returned once (the design point first).
  std::vector<Task> take_ready();
  /// Point `index` (a task taken before) finished; `operating`: converged with P̄ > 0.
  void finished(std::size_t index, bool operating);
  std::size_t design() const { return design_; }
  bool design_finished() const { return design_done_; }
  bool design_operating() const { return design_ok_; }
  /// Whether every taken task has finished and none can follow.
  bool done() const;
  /// Which points were taken (solved or being solved).
  const std::vector<bool>& attempted() const { return attempted_; }

 private:
  struct Side {
    int step;
    long next;
    std::optional<std::size_t> from, before;  ///< the last two operating points of the side
    int failures = 0;
    bool ended = false;
    bool busy = false;
  };
  std::size_t n_, design_;
  bool design_taken_ = false, design_done_ = false, design_ok_ = false;
  Side sides_[2];
  std::vector<bool> attempted_;
  int running_ = 0;
};

/// The secant predictor of a sweep in one parameter p (the power curve's wind speed,
/// docs/powercurve.md "Predicted step"): from the solutions `near` at p_near and `far` at p_far,
/// every component linearly extrapolated (or interpolated) to p:
/// near + s (near − far), s = (p − p_near)/(p_near − p_far).
/// @throws InputError("predictor", …) if the two differ in size or p_near == p_far.
std::vector<double> secant_extrapolate(const std::vector<double>& near, double p_near,
                                       const std::vector<double>& far, double p_far, double p);

/// Where a point lies on the curve.
enum class CurveRegion {
  kOperating,    ///< converged with positive mean power
  kRated,        ///< converged with the reel-out power at the rated limit (bounds.rated_power)
  kBelowCutIn,   ///< below the design speed: no converged positive-power orbit
  kBeyondLimit,  ///< above the design speed: no converged orbit (structural or rated limit)
  kNotSolved,    ///< not attempted: its side of the sweep had already ended
};
std::string to_string(CurveRegion r);

/// One point of the curve (SI units unless named).
struct PowerCurvePoint {
  double wind_speed = 0;  ///< u_ref at z_ref [m/s]
  bool converged = false;
  std::string status;  ///< "converged" or the failure (IPOPT status and stage, outcome)
  CurveRegion region = CurveRegion::kNotSolved;
  double average_power = 0;       ///< P̄ [W]
  double power_density = 0;       ///< PD [W/m² = MW/km²]
  double induction = 0;           ///< a [-]
  double elevation_deg = 0;       ///< θe [deg]
  double radius = 0;              ///< R [m]
  double period = 0;              ///< [s]
  double max_tension = 0;         ///< peak main-tether force [N]
  double max_stress = 0;          ///< peak main-tether stress [Pa]
  double max_airspeed = 0;        ///< [m/s]
  double max_reel_out_power = 0;  ///< peak λ10 l_t l̇_t [W]
  std::optional<bool> verified;   ///< the IDAS verification (none: not run)
  int iterations = 0;             ///< of the run whose solution is the point (`folder`)
  double solve_time = 0;          ///< [s], of that run
  /// How the point was solved (docs/powercurve.md): "cold" (the design point), "warm start"
  /// (fixed cylinder), "two steps", "predicted", or "predicted step rejected (why), then two
  /// steps"; the run folder of its solution (relative to the curve's folder); the iterations and
  /// solve time of all its runs.
  std::string path, folder;
  int path_iterations = 0;
  double path_solve_time = 0;  ///< [s]
  /// The run's envelope warnings (solution.json "warnings", docs/envelope.md).
  std::vector<EnvelopeWarning> warnings;
};

/// Sets every point's region: converged with P̄ > 0 → operating (rated if `rated_power` > 0 and
/// the peak reel-out power is within 0.5 % of it); otherwise below cut-in under the design
/// speed, beyond the limit above it; a point that was not attempted stays kNotSolved.
/// `attempted[i]` says whether point i was solved.
void classify_points(std::vector<PowerCurvePoint>& points, const std::vector<bool>& attempted,
                     double design_speed, double rated_power);

/// A power curve P(v) [W] (or a power density): linear between its knots, zero outside
/// [first knot, last knot] (never extrapolated).
class PowerCurve {
 public:
  PowerCurve() = default;
  /// @param speeds strictly increasing [m/s]; @param values >= 0, one per speed.
  PowerCurve(std::vector<double> speeds, std::vector<double> values);
  double operator()(double v) const;
  bool empty() const { return speeds_.empty(); }
  double rated() const;  ///< the largest value
  const std::vector<double>& speeds() const { return speeds_; }

 private:
  std::vector<double> speeds_, values_;
};

/// The curve of the operating and rated points (sorted by speed); a gap in the operating range
/// (a failed point between operating ones) ends the curve at the design point's side of it, so
/// nothing is interpolated across a speed where no orbit was found.
PowerCurve curve_of(const std::vector<PowerCurvePoint>& points, double design_speed,
                    bool power_density = false);

/// One bin of the resource histogram.
struct ResourceBin {
  double from = 0, to = 0;  ///< [m/s] (a table bin: its speed twice)
  double hours = 0;         ///< [h/yr]
  double energy = 0;        ///< of the curve in the bin [Wh/yr]
};

struct AnnualEnergy {
  double energy = 0;           ///< ∫ P f dv × 8766 h [Wh/yr]
  double mean_power = 0;       ///< ∫ P f dv [W]
  double rated = 0;            ///< largest value of the curve [W]
  double capacity_factor = 0;  ///< mean_power / rated (0 for an empty curve)
  std::vector<ResourceBin> bins;
};

/// Annual energy of `curve` in `resource` (kinds weibull and table; a cubic-mean speed has no
/// distribution): Weibull: ∫ P(v) f(v) dv with f the Weibull density, integrated by Simpson's
/// rule between the curve's knots, reported in bins of `bin_width`; table: Σ f_i P(v_i) / Σ f_i.
/// @throws InputError("site.wind.kind", ...) for a cubic-mean resource.
AnnualEnergy annual_energy(const PowerCurve& curve, const WindResource& resource,
                           double bin_width = 1.0);

/// How much of a resource a power curve covers (docs/powercurve.md "Coverage"): the curve is zero
/// outside its knots, so the annual energy counts every wind hour outside them as zero.
struct CurveCoverage {
  double u_min = 0, u_max = 0;  ///< the curve's first and last knot [m/s] (0, 0: empty curve)
  double share_hours_below = 0, share_hours_above = 0, share_hours_covered = 0;  ///< [-]
  double quantile_min = 0, quantile_max = 0;  ///< resource CDF at u_min and u_max [-]
  /// Hours outside the curve where power might be possible: below u_min unless a solved speed
  /// below it found no orbit (below cut-in), above u_max unless a solved speed above it found none
  /// (beyond the limit). The annual energy is then a lower bound.
  bool annual_energy_is_lower_bound = false;
};
/// The coverage of `curve` in `resource` (Weibull: its CDF; table: the frequencies of the bin
/// speeds below, inside and above [u_min, u_max]). `no_orbit_below` / `no_orbit_above`: a speed
/// below the first / above the last knot was solved and gave no operating orbit.
/// @throws InputError("site.wind.kind", ...) for a cubic-mean resource (no distribution).
CurveCoverage curve_coverage(const PowerCurve& curve, const WindResource& resource,
                             bool no_orbit_below, bool no_orbit_above);

/// The ratio u∞(to_height) / u∞(from_height) of the wind profile `wind` (physics::wind_speed:
/// the power law of the paper), used to carry a resource measured at one height to the
/// reference height of the scenario.
double shear_factor(const physics::WindParams& wind, double from_height, double to_height);
/// The resource with every speed multiplied by `factor` (Weibull: A; table: the speeds).
WindResource scaled_resource(const WindResource& resource, double factor);

/// Units per km² of a farm of units with cylinder radius R (ground circles of diameter 2R) by
/// the sizing rule of paper eq. (1), N = ρ_circle D²/d² rounded down, for a park of 1 km²
/// (FarmLayoutParams::resolved).
int units_per_km2(double radius, double packing_density);

/// The generic conventional turbine of docs/powercurve.md: normalised power p(v) = 0 below
/// cut-in, (v³ − v_ci³)/(v_r³ − v_ci³) up to rated, 1 up to cut-out, 0 beyond.
struct GenericTurbine {
  double cut_in = 3.0;        ///< [m/s]
  double rated_speed = 12.0;  ///< [m/s]
  double cut_out = 25.0;      ///< [m/s]
  double normalised_power(double v) const;
  /// p(v) × rated as a PowerCurve (knots every 0.05 m/s on the cubic part).
  PowerCurve curve(double rated) const;
};

}  // namespace awefarm::study
