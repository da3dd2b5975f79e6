#include "awefarm/study/envelope.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "awefarm/model/architecture.hpp"
#include "awefarm/ocp/collocation.hpp"
#include "awefarm/study/orbit.hpp"

namespace awefarm::study {

namespace {

constexpr double kRadToDeg = 180 / std::numbers::pi;

/// Column `name` of `names`, or -1.
int column(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

double tolerance(double bound) { return kEnvelopeTolerance * std::max(1.0, std::abs(bound)); }

/// The entries and the time weights of the grid they are evaluated on.
class Builder {
 public:
  Builder(const OrbitSolution& s, int degree) {
    // Radau quadrature weights h_k b_j of every point: the grid has N·d points in time order,
    // the last point of interval k is its end.
    const int n = static_cast<int>(s.time.size());
    const int d = degree >= 1 && n % degree == 0 ? degree : 1;
    const ocp::Collocation coll(d);
    weights_.resize(n);
    double t_prev = 0;
    for (int k = 0; k < n / d; ++k) {
      const double h = s.time[k * d + d - 1] - t_prev;
      for (int j = 0; j < d; ++j) weights_[k * d + j] = h * coll.quadrature_weights()(j);
      t_prev = s.time[k * d + d - 1];
    }
    for (double w : weights_) total_ += w;
  }

  /// Adds the entry of `values` (one per point) with its limit.
  void add(std::string quantity, std::string label, std::string unit, std::string where,
           const std::vector<double>& values, std::optional<double> lower,
           std::optional<double> upper, std::string source, bool imposed) {
    EnvelopeEntry e;
    e.quantity = std::move(quantity);
    e.label = std::move(label);
    e.unit = std::move(unit);
    e.where = std::move(where);
    e.lower = lower;
    e.upper = upper;
    e.limit_source = std::move(source);
    e.imposed = imposed;
    if (!values.empty()) {
      e.min = *std::min_element(values.begin(), values.end());
      e.max = *std::max_element(values.begin(), values.end());
      e.exceeded = (upper && *e.max > *upper + tolerance(*upper)) ||
                   (lower && *e.min < *lower - tolerance(*lower));
      if (imposed && total_ > 0) {
        double active = 0;
        for (std::size_t i = 0; i < values.size() && i < weights_.size(); ++i) {
          const bool at_upper = upper && std::abs(values[i] - *upper) <= tolerance(*upper);
          const bool at_lower = lower && std::abs(values[i] - *lower) <= tolerance(*lower);
          if (at_upper || at_lower) active += weights_[i];
        }
        e.active_share = active / total_;
      }
    }
    entries_.push_back(std::move(e));
  }

  /// Column `col` of `rows` times `factor` (empty if col < 0).
  std::vector<double> series(const std::vector<std::vector<double>>& rows, int col,
                             double factor = 1) const {
    std::vector<double> v;
    if (col < 0) return v;
    for (const auto& r : rows) v.push_back(r[col] * factor);
    return v;
  }
  std::vector<EnvelopeEntry> take() { return std::move(entries_); }

 private:
  std::vector<double> weights_;
  double total_ = 0;
  std::vector<EnvelopeEntry> entries_;
};

/// Four significant digits without an exponent in [1e-3, 1e7) (10130 N, 55.21 m/s, 0.169).
std::string fmt_value(double v) {
  const double a = std::abs(v);
  if (!(a >= 1e-3 && a < 1e7)) return fmt::format("{:.4g}", v);
  const int decimals = std::max(0, 3 - static_cast<int>(std::floor(std::log10(a))));
  std::string t = fmt::format("{:.{}f}", v, decimals);
  if (t.find('.') != std::string::npos) {  // no trailing zeros: 32, not 32.00
    t.erase(t.find_last_not_of('0') + 1);
    if (t.back() == '.') t.pop_back();
  }
  return t;
}

/// A limit in degrees without the binary noise of the conversion (30, not 29.999999999999996).
double limit_deg(double rad) { return std::round(rad * kRadToDeg * 1e9) / 1e9; }

/// The warning of an exceeded entry (assumes e.exceeded).
EnvelopeWarning warning_of(const EnvelopeEntry& e) {
  const std::string at = e.where.empty() ? "" : " (" + e.where + ")";
  const bool high = e.upper && e.max && *e.max > *e.upper + tolerance(*e.upper);
  const std::string unit = e.unit == "-" ? "" : (e.unit == "%" ? " %" : " " + e.unit);
  const std::string beyond = high ? fmt::format("peak {}{} exceeds {}{}", fmt_value(*e.max), unit,
                                                fmt_value(*e.upper), unit)
                                  : fmt::format("minimum {}{} is below {}{}", fmt_value(*e.min),
                                                unit, fmt_value(*e.lower), unit);
  std::string msg;
  if (e.quantity == "swept_overlap")
    msg = fmt::format(
        "{:.1f} % of the reel-out swept area is swept twice: the averaged induction model assumes "
        "none (model assumption violated; it then under-estimates a)",
        *e.max);
  else if (e.limit_source == "model assumption")
    msg = fmt::format("{}{} violates a model assumption: {} (the model assumes {} in [{}, {}])",
                      e.label, at, beyond, e.label, e.lower ? fmt_value(*e.lower) : "-inf",
                      e.upper ? fmt_value(*e.upper) : "inf");
  else if (!e.imposed)
    msg = fmt::format("{} limit not imposed{}: {} ({})", e.label, at, beyond, e.limit_source);
  else
    msg = fmt::format("{} imposed limit exceeded{}: {} ({}; beyond the solver's tolerance)",
                      e.label, at, beyond, e.limit_source);
  return {e.quantity, e.where, msg};
}

}  // namespace

Envelope flight_envelope(const OrbitProblem& problem, const OrbitSolution& s) {
  Envelope env;
  if (s.time.empty() || s.x.size() != s.time.size()) return env;
  Builder b(s, problem.ocp.degree);
  const auto arch = problem.tree();
  const auto ac = problem_aircraft(problem);
  const auto& opt = problem.system.options;
  const auto& bd = opt.bounds;
  const model::EnvelopeBounds defaults;
  const auto& T = problem.system.tether;
  const std::string ac_data =
      (ac.name.empty() ? std::string("aircraft") : ac.name) + " aircraft data";
  // The airspeed and kite-tether force limits are the AP2 settings of awebox unless the scenario
  // changed them.
  const auto ap2_or_scenario = [&](bool is_default) {
    return is_default ? std::string("AP2 aircraft data") : std::string("scenario bounds");
  };
  const auto x = [&](const std::string& n) { return column(s.x_names, n); };
  const auto u = [&](const std::string& n) { return column(s.u_names, n); };
  const auto out = [&](const std::string& n) { return column(s.output_names, n); };
  const auto theta = [&](const std::string& n) {
    const int c = column(s.theta_names, n);
    return c < 0 || c >= static_cast<int>(s.theta.size()) ? std::optional<double>()
                                                          : std::optional<double>(s.theta[c]);
  };
  const std::vector<std::string> axis = {"x", "y", "z"};
  const std::vector<std::string> surface = {"aileron", "elevator", "rudder"};
  const double deg = kRadToDeg;

  for (int k : arch.kites()) {
    const std::string l = arch.label(k), where = "kite " + l;
    b.add("airspeed", "airspeed", "m/s", where, b.series(s.outputs, out("airspeed" + l)),
          bd.airspeed_min, bd.airspeed_max,
          ap2_or_scenario(bd.airspeed_min == defaults.airspeed_min &&
                          bd.airspeed_max == defaults.airspeed_max),
          opt.airspeed_limits);
    b.add("alpha", "α", "deg", where, b.series(s.outputs, out("alpha" + l), deg),
          limit_deg(ac.alpha_min), limit_deg(ac.alpha_max), ac_data, true);
    b.add("beta", "β", "deg", where, b.series(s.outputs, out("beta" + l), deg),
          limit_deg(ac.beta_min), limit_deg(ac.beta_max), ac_data, true);
    // Roll/pitch: the angle between the tether (parent → kite) and the kite's e3 axis, the
    // "rotation" path constraint (paper Sec. IV-A: roll and pitch below 90°).
    {
      const int q = x(fmt::format("q{}[0]", l)), r = x(fmt::format("r{}[0]", l));
      const int p = arch.parent(k), qp = p == 0 ? -1 : x(fmt::format("q{}[0]", arch.label(p)));
      std::vector<double> angle;
      if (q >= 0 && r >= 0)
        for (const auto& xi : s.x) {
          double dq[3], dot = 0, norm = 0;
          for (int i = 0; i < 3; ++i) {
            dq[i] = xi[q + i] - (qp >= 0 ? xi[qp + i] : 0.0);
            dot += dq[i] * xi[r + 6 + i];  // e3 = third column of R (vec(R) column-major)
            norm += dq[i] * dq[i];
          }
          angle.push_back(std::acos(std::clamp(dot / std::sqrt(norm), -1.0, 1.0)) * deg);
        }
      b.add("roll_pitch", "roll/pitch (tether to kite e3 angle)", "deg", where, angle, std::nullopt,
            limit_deg(bd.rotation_max_angle), "scenario bounds", true);
    }
    for (int i = 0; i < 3; ++i)
      b.add("omega_" + axis[i], "body rate ω_" + axis[i], "deg/s", where,
            b.series(s.x, x(fmt::format("omega{}[{}]", l, i)), deg), -limit_deg(bd.omega_max),
            limit_deg(bd.omega_max), "scenario bounds", true);
    const auto dmax = ac.delta_max();
    for (int i = 0; i < 3; ++i)
      b.add(surface[i], surface[i], "deg", where,
            b.series(s.x, x(fmt::format("delta{}[{}]", l, i)), deg), -limit_deg(dmax[i]),
            limit_deg(dmax[i]), ac_data, true);
    for (int i = 0; i < 3; ++i)
      b.add(surface[i] + "_rate", surface[i] + " rate", "deg/s", where,
            b.series(s.u, u(fmt::format("ddelta{}[{}]", l, i)), deg), -limit_deg(ac.ddelta_max[i]),
            limit_deg(ac.ddelta_max[i]), ac_data, true);
  }

  // Kite distance (anticollision rows, M-AWES): ‖q_a − q_b‖ ≥ anticollision_factor · b.
  const auto& ks = arch.kites();
  for (std::size_t a = 0; a < ks.size(); ++a)
    for (std::size_t c = a + 1; c < ks.size(); ++c) {
      const int qa = x(fmt::format("q{}[0]", arch.label(ks[a])));
      const int qb = x(fmt::format("q{}[0]", arch.label(ks[c])));
      std::vector<double> dist;
      if (qa >= 0 && qb >= 0)
        for (const auto& xi : s.x)
          dist.push_back(
              std::hypot(xi[qa] - xi[qb], xi[qa + 1] - xi[qb + 1], xi[qa + 2] - xi[qb + 2]));
      b.add("kite_distance", "distance between kites", "m",
            fmt::format("kites {}-{}", arch.label(ks[a]), arch.label(ks[c])), dist,
            bd.anticollision_factor * ac.b_ref, std::nullopt, "scenario bounds", opt.anticollision);
    }
  const auto diam_t = theta("diam_t"), diam_s = theta("diam_s");
  for (int n = 1; n < arch.num_nodes(); ++n) {
    const std::string l = arch.label(n), where = "tether " + l;
    const bool kite_segment =
        std::find(arch.kites().begin(), arch.kites().end(), n) != arch.kites().end();
    const auto force = b.series(s.outputs, out("tension" + l));
    if (kite_segment)
      b.add("tether_force", "tether force", "N", where, force, bd.tether_force_min,
            bd.tether_force_max,
            ap2_or_scenario(bd.tether_force_min == defaults.tether_force_min &&
                            bd.tether_force_max == defaults.tether_force_max),
            opt.tether_force_limits);
    else  // a tether carries tension only (λ ≥ 0, a variable bound)
      b.add("tether_force", "tether force", "N", where, force, 0.0, std::nullopt,
            "model assumption", true);
    const auto d = n == 1 ? diam_t : diam_s;
    if (d && *d > 0) {
      std::vector<double> stress;
      const double area = std::numbers::pi * *d * *d / 4;
      for (double f : force) stress.push_back(f / area / 1e6);
      b.add("tether_stress", "tether stress", "MPa", where, stress, std::nullopt,
            T.allowed_stress() / 1e6, "tether data", opt.tether_stress);
    }
  }
  b.add("tether_length", "tether length", "m", "tether 10", b.series(s.x, x("l_t")), bd.l_t_min,
        bd.l_t_max, "scenario bounds", true);
  b.add("tether_speed", "tether speed", "m/s", "tether 10", b.series(s.x, x("dl_t")), bd.dl_t_min,
        bd.dl_t_max, "scenario bounds", true);
  b.add("tether_acceleration", "tether acceleration", "m/s^2", "tether 10",
        b.series(s.u, u("ddl_t")), -bd.ddl_t_max, bd.ddl_t_max, "scenario bounds", true);

  for (int n = 1; n < arch.num_nodes(); ++n) {
    const std::string l = arch.label(n), where = "node " + l;
    const int dq = x(fmt::format("dq{}[0]", l)), q = x(fmt::format("q{}[0]", l));
    std::vector<double> acc;
    if (dq >= 0 && s.xdot.size() == s.x.size())
      for (const auto& xd : s.xdot)
        acc.push_back(
            std::sqrt(xd[dq] * xd[dq] + xd[dq + 1] * xd[dq + 1] + xd[dq + 2] * xd[dq + 2]));
    b.add("node_acceleration", "node acceleration", "m/s^2", where, acc, std::nullopt,
          bd.acceleration_max, "scenario bounds", opt.acceleration_limit);
    b.add("ground_clearance", "altitude", "m", where,
          q < 0 ? std::vector<double>{} : b.series(s.x, q + 2), bd.z_min, std::nullopt,
          "scenario bounds", true);
  }

  if (opt.averaged_induction) {
    if (const auto a = theta("a"))
      b.add("induction_a", "induction factor a", "-", "", std::vector<double>(s.time.size(), *a),
            0.0, 0.5, "model assumption", true);
    const double f = s.swept_overlap_fraction;
    b.add("swept_overlap", "share of the reel-out swept area swept twice", "%", "",
          std::isfinite(f) ? std::vector<double>(1, 100 * f) : std::vector<double>{}, std::nullopt,
          0.0, "model assumption", false);
  }
  env.entries = b.take();
  if (!s.succeeded) return env;
  for (const auto& e : env.entries) {
    if (e.exceeded) env.warnings.push_back(warning_of(e));
    if (e.quantity == "swept_overlap" && !e.max)
      env.warnings.push_back(
          {e.quantity, e.where,
           "swept-area overlap not computed (orbit too large for the bounded check): the "
           "averaged induction model's assumption of no area swept twice is unchecked"});
  }
  return env;
}

}  // namespace awefarm::study
