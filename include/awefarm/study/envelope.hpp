#pragma once
/// @file envelope.hpp
/// The flight envelope stated with every result (docs/envelope.md): for each physical quantity
/// with a limit, its extremes over the cycle on the collocation grid, the limit and where it comes
/// from (aircraft data, tether data, scenario bounds, the model's assumptions), whether the solved
/// OCP imposed it, the share of the cycle on an imposed bound, and whether it is exceeded. A limit
/// that was not imposed but is exceeded, and a violated model assumption, give a warning.
/// A pure function of a solved orbit and its problem: it changes no result.

#include <optional>
#include <string>
#include <vector>

namespace awefarm::study {

struct OrbitProblem;
struct OrbitSolution;

/// One quantity at one place (a kite, a tether segment, a node, or the whole system).
struct EnvelopeEntry {
  std::string quantity;  ///< stable machine name: airspeed, alpha, beta, roll_pitch, ...
  std::string label;     ///< for people (UTF-8)
  std::string unit;      ///< unit of min, max, lower, upper
  std::string where;     ///< "kite 21", "tether 10", "node 1", or "" (whole system)
  /// Extremes over the cycle at the collocation points; nullopt if not computed (swept overlap
  /// of an orbit too large for the bounded check).
  std::optional<double> min, max;
  std::optional<double> lower, upper;  ///< the limit (nullopt: no limit on that side)
  /// "<aircraft> aircraft data", "tether data", "scenario bounds" or "model assumption".
  std::string limit_source;
  bool imposed = false;  ///< a constraint or variable bound of the solved OCP
  /// Time-weighted share of the cycle (Radau quadrature weights) where an imposed bound is active:
  /// |value − bound| ≤ kEnvelopeTolerance · max(1, |bound|); 0 when not imposed.
  double active_share = 0;
  /// An extreme beyond a limit by more than kEnvelopeTolerance · max(1, |limit|).
  bool exceeded = false;
};

/// A limit not imposed but exceeded, or a model assumption violated, in one sentence.
struct EnvelopeWarning {
  std::string quantity, where, message;
};

struct Envelope {
  std::vector<EnvelopeEntry> entries;
  /// Empty for a failed solve (its grid is the last iterate, not a result).
  std::vector<EnvelopeWarning> warnings;
};

/// Relative tolerance of "active" and "exceeded" [-].
inline constexpr double kEnvelopeTolerance = 1e-6;

/// The envelope of `solution` (a grid is needed: an empty grid gives an empty envelope).
/// Quantities (docs/envelope.md): per kite airspeed, alpha, beta, roll_pitch (angle between the
/// tether and the kite's e3 axis), omega_x/y/z, aileron/elevator/rudder and their _rate; per
/// pair of kites kite_distance; per segment tether_force and tether_stress; tether_length,
/// tether_speed, tether_acceleration; per node node_acceleration and ground_clearance; induction_a
/// and swept_overlap.
Envelope flight_envelope(const OrbitProblem& problem, const OrbitSolution& solution);

}  // namespace awefarm::study
