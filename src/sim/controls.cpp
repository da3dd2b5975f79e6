#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "awefarm/core/error.hpp"
#include "awefarm/sim/simulator.hpp"

namespace awefarm::sim {

Controls Controls::constant(std::vector<double> u) {
  Controls c;
  c.kind_ = Kind::constant;
  c.values_ = {std::move(u)};
  return c;
}

Controls Controls::piecewise_constant(std::vector<double> times,
                                      std::vector<std::vector<double>> values) {
  Controls c;
  c.kind_ = Kind::table;
  c.times_ = std::move(times);
  c.values_ = std::move(values);
  return c;
}

Controls Controls::function(Callback fn, std::vector<double> breakpoints) {
  Controls c;
  c.kind_ = Kind::callback;
  c.fn_ = std::move(fn);
  c.times_ = std::move(breakpoints);
  std::sort(c.times_.begin(), c.times_.end());
  return c;
}

std::vector<double> Controls::breakpoints(double t0, double t1) const {
  std::vector<double> b;
  if (kind_ == Kind::table || kind_ == Kind::callback)
    for (double t : times_)
      if (t > t0 && t < t1 && (b.empty() || t > b.back())) b.push_back(t);
  return b;
}

void Controls::eval(double t, double seg_begin, double seg_end, std::span<double> u) const {
  switch (kind_) {
    case Kind::from_point:
      return;  // the caller keeps the initial point's u
    case Kind::constant:
      std::copy(values_[0].begin(), values_[0].end(), u.begin());
      return;
    case Kind::table: {
      // Row of the segment: the last i with times[i] ≤ seg_begin.
      const auto it = std::upper_bound(times_.begin(), times_.end(), seg_begin);
      const std::size_t i =
          it == times_.begin() ? 0 : static_cast<std::size_t>(it - times_.begin()) - 1;
      std::copy(values_[i].begin(), values_[i].end(), u.begin());
      return;
    }
    case Kind::callback: {
      t = std::clamp(t, seg_begin, std::max(seg_begin, std::nextafter(seg_end, seg_begin)));
      fn_(t, u);
      for (std::size_t i = 0; i < u.size(); ++i)
        if (!std::isfinite(u[i]))
          throw InputError(fmt::format("controls(t = {:g})[{}]", t, i), fmt::format("{}", u[i]),
                           "the control callback must return finite values");
      return;
    }
  }
}

void Controls::validate(int n_u, double t0) const {
  if (kind_ == Kind::from_point) return;
  if (kind_ == Kind::callback) {
    if (!fn_) throw InputError("controls", "empty", "the control callback must be callable");
    for (double t : times_)
      if (!std::isfinite(t))
        throw InputError("controls.breakpoints", fmt::format("{}", t), "must be finite [s]");
    return;
  }
  if (values_.empty()) throw InputError("controls.values", "0 rows", "must have at least one row");
  if (kind_ == Kind::table) {
    if (times_.size() != values_.size())
      throw InputError(
          "controls.times", fmt::format("{} entries", times_.size()),
          fmt::format("must have one entry per row of values ({} rows)", values_.size()));
    if (times_[0] > t0)
      throw InputError("controls.times[0]", fmt::format("{:g}", times_[0]),
                       fmt::format("must be <= the start time {:g} [s]", t0));
    for (std::size_t i = 0; i < times_.size(); ++i) {
      if (!std::isfinite(times_[i]))
        throw InputError(fmt::format("controls.times[{}]", i), fmt::format("{}", times_[i]),
                         "must be finite [s]");
      if (i > 0 && !(times_[i] > times_[i - 1]))
        throw InputError(fmt::format("controls.times[{}]", i), fmt::format("{:g}", times_[i]),
                         fmt::format("must be > controls.times[{}] = {:g} (strictly increasing)",
                                     i - 1, times_[i - 1]));
    }
  }
  for (std::size_t r = 0; r < values_.size(); ++r) {
    if (static_cast<int>(values_[r].size()) != n_u)
      throw InputError(fmt::format("controls.values[{}]", r),
                       fmt::format("{} entries", values_[r].size()),
                       fmt::format("expected n_u = {} entries", n_u));
    for (std::size_t i = 0; i < values_[r].size(); ++i)
      if (!std::isfinite(values_[r][i]))
        throw InputError(fmt::format("controls.values[{}][{}]", r, i),
                         fmt::format("{}", values_[r][i]), "must be finite");
  }
}

}  // namespace awefarm::sim
