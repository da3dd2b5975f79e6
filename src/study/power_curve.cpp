#include "awefarm/study/power_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"
#include "awefarm/core/parse.hpp"
#include "awefarm/physics/wind.hpp"
#include "awefarm/study/farm_layout.hpp"
#include "awefarm/study/number_list.hpp"

namespace awefarm::study {
namespace {

/// Weibull(k, A): density and distribution function.
double weibull_pdf(double v, double k, double a) {
  if (v <= 0) return 0;
  const double x = v / a;
  return k / a * std::pow(x, k - 1) * std::exp(-std::pow(x, k));
}
double weibull_cdf(double v, double k, double a) {
  return v <= 0 ? 0 : 1 - std::exp(-std::pow(v / a, k));
}
/// Annual energy needs a distribution: a single cubic-mean speed is refused.
[[noreturn]] void refuse_cubic_mean() {
  throw InputError("site.wind.kind", "\"cubic_mean\"",
                   "must be \"weibull\" or \"table\" for annual energy (a single cubic-mean "
                   "speed has no distribution)");
}
}  // namespace

std::vector<double> parse_wind_speeds(const std::string& text) {
  if (text.find(',') != std::string::npos)  // U1,U2,...
    return parse_increasing_list(text, "wind_speeds", "m/s", kMaxWindSpeed, 200);
  const auto c1 = text.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  double from = 0, to = 0, step = 0;
  if (c1 == std::string::npos || c2 == std::string::npos ||
      text.find(':', c2 + 1) != std::string::npos || !parse_number(text.substr(0, c1), from) ||
      !parse_number(text.substr(c1 + 1, c2 - c1 - 1), to) ||
      !parse_number(text.substr(c2 + 1), step))
    throw InputError("wind_speeds", text, "must be FROM:TO:STEP with three numbers [m/s]");
  if (!(from > 0)) throw InputError("wind_speeds", text, "FROM must be > 0 [m/s]");
  if (!(to >= from)) throw InputError("wind_speeds", text, "TO must be >= FROM (empty range)");
  if (!(step > 0)) throw InputError("wind_speeds", text, "STEP must be > 0 [m/s]");
  if (!(to <= kMaxWindSpeed))
    throw InputError("wind_speeds", text, fmt::format("TO must be <= {:g} m/s", kMaxWindSpeed));
  if (!((to - from) / step < 200)) throw InputError("wind_speeds", text, "gives over 200 speeds");
  std::vector<double> out;
  for (int i = 0;; ++i) {
    const double v = from + i * step;
    if (v > to * (1 + 1e-12)) break;
    out.push_back(std::round(v * 1e9) / 1e9);  // 4 + 0.1·i without binary noise in folder names
  }
  return out;
}

std::size_t design_index(const std::vector<double>& speeds, double design_speed) {
  AWEFARM_DEMAND(!speeds.empty());
  std::size_t best = 0;
  for (std::size_t i = 1; i < speeds.size(); ++i)
    if (std::abs(speeds[i] - design_speed) < std::abs(speeds[best] - design_speed) - 1e-12)
      best = i;
  return best;
}

CurveSchedule::CurveSchedule(std::size_t n_speeds, std::size_t design)
    : n_(n_speeds),
      design_(design),
      sides_{{+1, static_cast<long>(design) + 1, {}, {}},
             {-1, static_cast<long>(design) - 1, {}, {}}},
      attempted_(n_speeds, false) {
  AWEFARM_DEMAND(design < n_speeds);
}

std::vector<CurveSchedule::Task> CurveSchedule::take_ready() {
  std::vector<Task> out;
  if (!design_taken_) {
    design_taken_ = true;
    attempted_[design_] = true;
    ++running_;
    out.push_back({design_, std::nullopt, std::nullopt});
    return out;
  }
  if (!design_ok_) return out;
  for (auto& sd : sides_) {
    if (sd.ended || sd.busy || sd.next < 0 || sd.next >= static_cast<long>(n_)) continue;
    const auto i = static_cast<std::size_t>(sd.next);
    sd.next += sd.step;
    sd.busy = true;
    attempted_[i] = true;
    ++running_;
    out.push_back({i, sd.from, sd.before});
  }
  return out;
}

void CurveSchedule::finished(std::size_t index, bool operating) {
  AWEFARM_DEMAND(index < n_ && attempted_[index] && running_ > 0);
  --running_;
  if (index == design_) {
    design_done_ = true;
    design_ok_ = operating;
    for (auto& sd : sides_) sd.from = index;
    return;
  }
  Side& sd = index > design_ ? sides_[0] : sides_[1];
  sd.busy = false;
  if (operating) {
    sd.before = sd.from;
    sd.from = index;
    sd.failures = 0;
  } else if (++sd.failures >= 2) {
    sd.ended = true;  // two speeds in a row without an orbit: the curve ends on this side
  }
}

bool CurveSchedule::done() const {
  if (running_ > 0) return false;
  if (!design_taken_) return false;
  if (!design_ok_) return design_done_;
  for (const auto& sd : sides_)
    if (!sd.ended && sd.next >= 0 && sd.next < static_cast<long>(n_)) return false;
  return true;
}

std::vector<double> secant_extrapolate(const std::vector<double>& near, double p_near,
                                       const std::vector<double>& far, double p_far, double p) {
  if (near.size() != far.size())
    throw InputError("predictor", fmt::format("{} and {} values", near.size(), far.size()),
                     "needs two points of one size (the same problem structure)");
  if (!(p_near != p_far) || !std::isfinite(p_near) || !std::isfinite(p_far) || !std::isfinite(p))
    throw InputError("predictor", fmt::format("{:g} and {:g}", p_near, p_far),
                     "needs two different finite parameter values");
  const double s = (p - p_near) / (p_near - p_far);
  std::vector<double> out(near.size());
  for (std::size_t i = 0; i < near.size(); ++i) out[i] = near[i] + s * (near[i] - far[i]);
  return out;
}

std::string to_string(CurveRegion r) {
  switch (r) {
    case CurveRegion::kOperating:
      return "operating";
    case CurveRegion::kRated:
      return "rated";
    case CurveRegion::kBelowCutIn:
      return "below_cut_in";
    case CurveRegion::kBeyondLimit:
      return "beyond_limit";
    case CurveRegion::kNotSolved:
      return "not_solved";
  }
  return "?";
}

void classify_points(std::vector<PowerCurvePoint>& points, const std::vector<bool>& attempted,
                     double design_speed, double rated_power) {
  AWEFARM_DEMAND(points.size() == attempted.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& p = points[i];
    if (p.converged && p.average_power > 0)
      p.region = rated_power > 0 && p.max_reel_out_power >= (1 - 5e-3) * rated_power
                     ? CurveRegion::kRated
                     : CurveRegion::kOperating;
    else if (!attempted[i])
      p.region = CurveRegion::kNotSolved;
    else
      p.region = p.wind_speed < design_speed ? CurveRegion::kBelowCutIn : CurveRegion::kBeyondLimit;
  }
}

PowerCurve::PowerCurve(std::vector<double> speeds, std::vector<double> values)
    : speeds_(std::move(speeds)), values_(std::move(values)) {
  AWEFARM_DEMAND(speeds_.size() == values_.size());
  for (std::size_t i = 0; i < speeds_.size(); ++i) {
    AWEFARM_DEMAND(std::isfinite(values_[i]) && values_[i] >= 0);
    AWEFARM_DEMAND(i == 0 || speeds_[i] > speeds_[i - 1]);
  }
}

double PowerCurve::operator()(double v) const {
  if (speeds_.empty() || v < speeds_.front() || v > speeds_.back()) return 0;
  if (speeds_.size() == 1) return values_.front();
  const auto it = std::upper_bound(speeds_.begin(), speeds_.end(), v);
  if (it == speeds_.end()) return values_.back();
  const std::size_t j = static_cast<std::size_t>(it - speeds_.begin());
  const double t = (v - speeds_[j - 1]) / (speeds_[j] - speeds_[j - 1]);
  return values_[j - 1] + t * (values_[j] - values_[j - 1]);
}

double PowerCurve::rated() const {
  return values_.empty() ? 0 : *std::max_element(values_.begin(), values_.end());
}

PowerCurve curve_of(const std::vector<PowerCurvePoint>& points, double design_speed,
                    bool power_density) {
  std::vector<PowerCurvePoint> p = points;
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.wind_speed < b.wind_speed; });
  if (p.empty()) return {};
  std::vector<double> speeds;
  for (const auto& x : p) speeds.push_back(x.wind_speed);
  const std::size_t d = design_index(speeds, design_speed);
  auto ok = [&](std::size_t i) {
    return p[i].region == CurveRegion::kOperating || p[i].region == CurveRegion::kRated;
  };
  if (!ok(d)) return {};
  std::size_t lo = d, hi = d;
  while (lo > 0 && ok(lo - 1)) --lo;
  while (hi + 1 < p.size() && ok(hi + 1)) ++hi;
  std::vector<double> v, y;
  for (std::size_t i = lo; i <= hi; ++i) {
    v.push_back(p[i].wind_speed);
    y.push_back(power_density ? p[i].power_density : p[i].average_power);
  }
  return {v, y};
}

namespace {
/// ∫_a^b P(v) w(v) dv for P linear on [a, b] and a smooth weight: Simpson, 64 panels.
template <class W>
double simpson(const PowerCurve& c, const W& w, double a, double b) {
  if (!(b > a)) return 0;
  constexpr int n = 64;
  const double h = (b - a) / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    // Values at the ends of the interval from inside (the curve is zero just outside its knots).
    double v = a + i * h;
    if (i == 0) v = a + 1e-12 * (b - a);
    if (i == n) v = b - 1e-12 * (b - a);
    const double f = c(v) * w(v);
    s += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return s * h / 3;
}
}  // namespace

CurveCoverage curve_coverage(const PowerCurve& curve, const WindResource& resource,
                             bool no_orbit_below, bool no_orbit_above) {
  resource.validate();
  CurveCoverage c;
  if (!curve.empty()) {
    c.u_min = curve.speeds().front();
    c.u_max = curve.speeds().back();
  }
  switch (resource.kind) {
    case WindResourceKind::kCubicMean:
      refuse_cubic_mean();
    case WindResourceKind::kTable: {
      double total = 0, below = 0, above = 0;
      for (std::size_t i = 0; i < resource.speeds.size(); ++i) {
        const double v = resource.speeds[i], f = resource.frequencies[i];
        total += f;
        if (curve.empty() || v < c.u_min)
          below += f;
        else if (v > c.u_max)
          above += f;
      }
      c.share_hours_below = below / total;
      c.share_hours_above = above / total;
      c.quantile_min = c.share_hours_below;
      c.quantile_max = 1 - c.share_hours_above;
      break;
    }
    case WindResourceKind::kWeibull:
      c.quantile_min =
          curve.empty() ? 1 : weibull_cdf(c.u_min, resource.weibull_k, resource.weibull_a);
      c.quantile_max =
          curve.empty() ? 1 : weibull_cdf(c.u_max, resource.weibull_k, resource.weibull_a);
      c.share_hours_below = c.quantile_min;
      c.share_hours_above = 1 - c.quantile_max;
      break;
  }
  c.share_hours_covered = std::max(0.0, 1 - c.share_hours_below - c.share_hours_above);
  c.annual_energy_is_lower_bound =
      (c.share_hours_below > 0 && !no_orbit_below) || (c.share_hours_above > 0 && !no_orbit_above);
  return c;
}

AnnualEnergy annual_energy(const PowerCurve& curve, const WindResource& resource,
                           double bin_width) {
  resource.validate();
  AWEFARM_DEMAND(bin_width > 0);
  AnnualEnergy out;
  out.rated = curve.rated();
  switch (resource.kind) {
    case WindResourceKind::kCubicMean:
      refuse_cubic_mean();
    case WindResourceKind::kTable: {
      double total = 0;
      for (double f : resource.frequencies) total += f;
      for (std::size_t i = 0; i < resource.speeds.size(); ++i) {
        ResourceBin b;
        b.from = b.to = resource.speeds[i];
        b.hours = kHoursPerYear * resource.frequencies[i] / total;
        b.energy = b.hours * curve(resource.speeds[i]);
        out.mean_power += resource.frequencies[i] / total * curve(resource.speeds[i]);
        out.bins.push_back(b);
      }
      break;
    }
    case WindResourceKind::kWeibull: {
      const double k = resource.weibull_k, a = resource.weibull_a;
      const auto pdf = [&](double v) { return weibull_pdf(v, k, a); };
      // Bins up to the 1 - 1e-6 quantile or the curve's last speed, whichever is larger.
      const double q = a * std::pow(-std::log(1e-6), 1 / k);
      const double top =
          std::min(std::max(q, curve.empty() ? 0.0 : curve.speeds().back()), kMaxWindSpeed);
      const int nbins = static_cast<int>(std::ceil(top / bin_width - 1e-9));
      const auto& knots = curve.speeds();
      for (int j = 0; j < nbins; ++j) {
        ResourceBin b;
        b.from = j * bin_width;
        b.to = (j + 1) * bin_width;
        b.hours = kHoursPerYear * (weibull_cdf(b.to, k, a) - weibull_cdf(b.from, k, a));
        double mean = 0;
        if (!knots.empty()) {
          const double lo = std::max(b.from, knots.front()), hi = std::min(b.to, knots.back());
          double x = lo;
          for (double kn : knots)
            if (kn > lo && kn < hi) {
              mean += simpson(curve, pdf, x, kn);
              x = kn;
            }
          mean += simpson(curve, pdf, x, hi);
        }
        b.energy = kHoursPerYear * mean;
        out.mean_power += mean;
        out.bins.push_back(b);
      }
      break;
    }
  }
  out.energy = out.mean_power * kHoursPerYear;
  out.capacity_factor = out.rated > 0 ? out.mean_power / out.rated : 0;
  return out;
}

double shear_factor(const physics::WindParams& wind, double from_height, double to_height) {
  require(std::isfinite(from_height) && from_height > 0 && from_height <= 1e4, "site.wind.height",
          from_height, "must be in (0, 10000] [m]");
  physics::WindParams w = wind;
  w.u_ref = 1.0;
  w.eps_z = physics::WindParams::kEpsZHead;  // the profile itself, without the smoothing of |z|
  return physics::wind_speed(w, to_height) / physics::wind_speed(w, from_height);
}

WindResource scaled_resource(const WindResource& resource, double factor) {
  AWEFARM_DEMAND(std::isfinite(factor) && factor > 0);
  WindResource r = resource;
  r.speed *= factor;
  r.weibull_a *= factor;
  for (double& v : r.speeds) v *= factor;
  r.validate();
  return r;
}

int units_per_km2(double radius, double packing_density) {
  FarmLayoutParams p;
  p.park_diameter = 2 * std::sqrt(1e6 / std::numbers::pi);  // a park of 1 km²
  p.unit_count = 0;                                         // from the sizing rule
  p.unit_diameter = 2 * radius;
  p.packing_density = packing_density;
  return p.resolved().unit_count;
}

double GenericTurbine::normalised_power(double v) const {
  if (v < cut_in || v > cut_out) return 0;
  if (v >= rated_speed) return 1;
  const double c3 = cut_in * cut_in * cut_in, r3 = rated_speed * rated_speed * rated_speed;
  return (v * v * v - c3) / (r3 - c3);
}

PowerCurve GenericTurbine::curve(double rated) const {
  AWEFARM_DEMAND(cut_in > 0 && rated_speed > cut_in && cut_out > rated_speed && rated >= 0);
  std::vector<double> v, y;
  const int n = static_cast<int>(std::ceil((rated_speed - cut_in) / 0.05));
  for (int i = 0; i <= n; ++i) {
    const double s = cut_in + (rated_speed - cut_in) * i / n;
    v.push_back(s);
    y.push_back(rated * normalised_power(s));
  }
  v.push_back(cut_out);
  y.push_back(rated);
  return {v, y};
}

}  // namespace awefarm::study
