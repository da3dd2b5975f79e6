// PeriodicOcp: the NLP variables w (VariableIndex): their scales, bounds, the phase fixing of
// l̇_t, the regularised controls, and their names.
#include <fmt/format.h>

#include <algorithm>

#include "awefarm/ocp/periodic_ocp.hpp"
#include "periodic_ocp_block.hpp"

namespace awefarm::ocp {

using namespace detail;

void PeriodicOcp::build_variables() {
  const auto& L = model_.layout();
  const int N = opt_.n_intervals, d = opt_.degree;
  index_ = VariableIndex(nth_, nx_, nu_, nz_, N, d);
  off_glob_ = index_.globals();
  n_slack_ = opt_.dynamics_slacks ? N * d * model_.num_residuals() : 0;
  n_w_ = index_.size() + n_slack_;
  scale_.assign(n_w_, 1.0);
  w_lb_.assign(n_w_, -kInf);
  w_ub_.assign(n_w_, kInf);
  const auto th_s = L.theta.scales(), th_l = L.theta.lower(), th_u = L.theta.upper();
  for (int i = 0; i < nth_; ++i) {
    scale_[idx_theta(i)] = th_s[i];
    w_lb_[idx_theta(i)] = th_l[i];
    w_ub_[idx_theta(i)] = th_u[i];
  }
  const double t_scale = model_.hints().loop_period;
  for (int ph = 0; ph < 2; ++ph) {
    scale_[idx_t_phase(ph)] = t_scale;
    w_lb_[idx_t_phase(ph)] = opt_.phase_time_min;
    w_ub_[idx_t_phase(ph)] = opt_.phase_time_max;
  }
  // Integral scales from characteristic magnitudes (conditioning only).
  const auto& P = model_.params();
  const double tension = 10 * P.aircraft.m_k * P.atmosphere.g * model_.architecture().num_kites();
  const double u_ref = model_.hints().wind_speed;           // the model's: wind.u_ref unless given
  scale_[idx_integral(0)] = tension * u_ref / 3 * t_scale;  // I_E [J]
  scale_[idx_integral(1)] = tension * t_scale;              // I_F [N s]
  scale_[idx_integral(2)] = 0.5 * 1.2 * u_ref * u_ref * P.aircraft.b_ref * model_.hints().airspeed *
                            t_scale * model_.architecture().num_kites();
  const auto xs = L.x.scales(), xl = L.x.lower(), xu = L.x.upper();
  const auto zs = L.z.scales(), zl = L.z.lower(), zu = L.z.upper();
  const auto us = L.u.scales(), ul = L.u.lower(), uu = L.u.upper();
  const int dl_t = model_.offsets().dl_t;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nu_; ++i) {
      scale_[idx_u(k, i)] = us[i];
      w_lb_[idx_u(k, i)] = ul[i];
      w_ub_[idx_u(k, i)] = uu[i];
    }
    for (int j = 1; j <= d; ++j) {
      for (int i = 0; i < nx_; ++i) {
        scale_[idx_x(k, j, i)] = xs[i];
        w_lb_[idx_x(k, j, i)] = xl[i];
        w_ub_[idx_x(k, j, i)] = xu[i];
      }
      for (int i = 0; i < nz_; ++i) {
        scale_[idx_z(k, j, i)] = zs[i];
        w_lb_[idx_z(k, j, i)] = zl[i];
        w_ub_[idx_z(k, j, i)] = zu[i];
      }
      // Phase fix on l̇_t (docs/ocp-formulation.md §1.7, paper h_no third row): the switch node
      // X_{n_ro−1,d} and the cycle end X_{N−1,d} (= x_0) have l̇_t = 0; reel-out points ≥ 0, reel-in
      // ≤ 0.
      dl_t_vars_.push_back(idx_x(k, j, dl_t));
      const bool node_zero = j == d && (k == n_ro_ - 1 || k == N - 1);
      dl_t_code_.push_back(node_zero ? 2 : (k < n_ro_ ? 0 : 1));
    }
  }
  // Regularised controls.
  const auto& o = model_.offsets();
  for (int k = 0; k < N; ++k) {
    for (int kite : model_.architecture().kites()) {
      for (int i = 0; i < 3; ++i) {
        diag_fict_.push_back(idx_u(k, o.f_fict[kite] + i));
        diag_fict_.push_back(idx_u(k, o.m_fict[kite] + i));
        diag_ctrl_.push_back(idx_u(k, o.ddelta[kite] + i));
      }
    }
    diag_ctrl_.push_back(idx_u(k, o.ddl_t));
  }
  // Scaled bounds.
  for (int i = 0; i < n_w_; ++i) {
    w_lb_[i] /= scale_[i];
    w_ub_[i] /= scale_[i];
  }
  w0_.assign(n_w_, 0.0);
  for (int i = 0; i < n_w_; ++i) w0_[i] = std::clamp(0.0, w_lb_[i], w_ub_[i]);
  stage_.w_ref = w0_;
}

std::string PeriodicOcp::variable_name(int i) const {
  const auto& L = model_.layout();
  if (i < nth_) return "theta." + L.theta.component_name(i);
  if (i < nth_ + 2) return i == nth_ ? "T_ro" : "T_ri";
  if (i < off_glob_) {
    const char* n[] = {"I_E", "I_F", "I_A"};
    return n[i - nth_ - 2];
  }
  if (i >= index_.size()) {  // dynamics slack: per collocation point the model's residuals
    const int s = i - index_.size(), nr = model_.num_residuals(), d = opt_.degree;
    return fmt::format("slack[{},{}].{}", s / nr / d, s / nr % d + 1,
                       model_.residual_names()[s % nr]);
  }
  const int per = index_.per_interval();
  const int k = (i - off_glob_) / per, r = (i - off_glob_) % per;
  if (r < nu_) return fmt::format("u[{}].{}", k, L.u.component_name(r));
  const int j = (r - nu_) / (nx_ + nz_) + 1, q = (r - nu_) % (nx_ + nz_);
  if (q < nx_) return fmt::format("x[{},{}].{}", k, j, L.x.component_name(q));
  return fmt::format("z[{},{}].{}", k, j, L.z.component_name(q - nx_));
}

}  // namespace awefarm::ocp
