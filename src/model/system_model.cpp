#include "awefarm/model/system_model.hpp"

#include <cmath>
#include <numbers>

#include "awefarm/core/error.hpp"

namespace awefarm::model {

void SystemParams::validate() const {
  aircraft.validate();
  tether.validate();
  atmosphere.validate();
  wind.validate();
  options.validate();
}

int SystemModel::num_invariants() const {
  return 2 * (arch_.num_nodes() - 1) + 9 * arch_.num_kites();
}

SystemModel::SystemModel(Architecture arch, SystemParams params, ScalingHints hints)
    : arch_(std::move(arch)), params_(std::move(params)), hints_(hints) {
  params_.validate();
  require(hints_.l_t > 0, "scaling.l_t", hints_.l_t, "must be > 0 [m]");
  require(hints_.l_s > 0, "scaling.l_s", hints_.l_s, "must be > 0 [m]");
  require(hints_.airspeed > 0, "scaling.airspeed", hints_.airspeed, "must be > 0 [m/s]");
  require(hints_.loop_period > 0, "scaling.loop_period", hints_.loop_period, "must be > 0 [s]");
  require(hints_.wind_speed >= 0, "scaling.wind_speed", hints_.wind_speed,
          "must be >= 0 [m/s] (0: wind.u_ref)");
  if (hints_.wind_speed == 0) hints_.wind_speed = std::max(1.0, params_.wind.u_ref);
  const auto& ac = params_.aircraft;
  const auto& bd = params_.options.bounds;
  const int nn = arch_.num_nodes();
  auto& L = layout_;
  off_.q.assign(nn, -1);
  off_.dq.assign(nn, -1);
  off_.omega.assign(nn, -1);
  off_.r.assign(nn, -1);
  off_.delta.assign(nn, -1);
  off_.f_fict.assign(nn, -1);
  off_.m_fict.assign(nn, -1);
  off_.ddelta.assign(nn, -1);
  off_.lambda.assign(nn, -1);

  const double w_scale = 2 * std::numbers::pi / hints_.loop_period;
  const auto dmax = ac.delta_max();
  // ---- x and ẋ (docs/model-formulation.md §1.3 order: per node q, dq, [omega, r, delta]; then
  // l_t, dl_t) ----
  auto add_state = [&](const std::string& name, int size, const std::string& unit, double scale,
                       double lb, double ub, const std::string& dunit, double dscale) {
    const int o = L.x.add(name, size, unit, scale, lb, ub);
    L.xdot.add("d" + name, size, dunit, dscale);
    return o;
  };
  for (int n = 1; n < nn; ++n) {
    const std::string lbl = arch_.label(n);
    off_.q[n] = add_state("q" + lbl, 3, "m", hints_.l_t, -kInf, kInf, "m/s", hints_.airspeed);
    L.x.block("q" + lbl).lb[2] = bd.z_min;  // altitude ≥ z_min (paper Sec. IV-A)
    off_.dq[n] = add_state("dq" + lbl, 3, "m/s", hints_.airspeed, -kInf, kInf, "m/s^2",
                           hints_.airspeed * w_scale);
    if (arch_.is_kite(n)) {
      off_.omega[n] = add_state("omega" + lbl, 3, "rad/s", w_scale, -bd.omega_max, bd.omega_max,
                                "rad/s^2", w_scale * w_scale);
      off_.r[n] = add_state("r" + lbl, 9, "-", 1.0, -kInf, kInf, "1/s", w_scale);
      off_.delta[n] = add_state("delta" + lbl, 3, "rad", 0.1, -kInf, kInf, "rad/s", 1.0);
      auto& db = L.x.block("delta" + lbl);
      for (int i = 0; i < 3; ++i) {
        db.lb[i] = -dmax[i];
        db.ub[i] = dmax[i];
        db.scale = 0.5 * (dmax[0] + dmax[1] + dmax[2]) / 3;
      }
    }
  }
  const double dl_scale = std::max(1.0, hints_.wind_speed / 3);
  off_.l_t = add_state("l_t", 1, "m", hints_.l_t, bd.l_t_min, bd.l_t_max, "m/s", dl_scale);
  off_.dl_t =
      add_state("dl_t", 1, "m/s", dl_scale, bd.dl_t_min, bd.dl_t_max, "m/s^2", dl_scale * w_scale);

  // ---- u: per kite f_fict, m_fict, ddelta; then ddl_t ----
  const double f_scale = ac.m_k * params_.atmosphere.g;
  for (int k : arch_.kites()) {
    const std::string lbl = arch_.label(k);
    off_.f_fict[k] = L.u.add("f_fict" + lbl, 3, "N", f_scale);
    off_.m_fict[k] = L.u.add("m_fict" + lbl, 3, "N m", f_scale * ac.c_ref);
    off_.ddelta[k] = L.u.add("ddelta" + lbl, 3, "rad/s", 1.0);
    auto& b = L.u.block("ddelta" + lbl);
    for (int i = 0; i < 3; ++i) {
      b.lb[i] = -ac.ddelta_max[i];
      b.ub[i] = ac.ddelta_max[i];
    }
  }
  off_.ddl_t = L.u.add("ddl_t", 1, "m/s^2", dl_scale * w_scale, -bd.ddl_t_max, bd.ddl_t_max);

  // ---- z: one multiplier per segment (tension per unit length), λ ≥ 0 (§4.4) ----
  tension_scale_ = 10.0 * f_scale * arch_.num_kites();
  for (int n = 1; n < nn; ++n) {
    const double len = n == 1 ? hints_.l_t : hints_.l_s;
    off_.lambda[n] = L.z.add("lambda" + arch_.label(n), 1, "N/m", tension_scale_ / len, 0.0, kInf);
  }

  // ---- θ ----
  const auto& tp = params_.tether;
  off_.diam_t = L.theta.add("diam_t", 1, "m", tp.diameter, tp.diameter_min, tp.diameter_max);
  if (arch_.has_secondary_tethers()) {
    off_.l_s = L.theta.add("l_s", 1, "m", hints_.l_s, bd.l_s_min, bd.l_s_max);
    off_.diam_s = L.theta.add("diam_s", 1, "m", tp.diameter, tp.diameter_min, tp.diameter_max);
  }
  off_.a = L.theta.add("a", 1, "-", 0.1, bd.a_min, bd.a_max);
  off_.radius = L.theta.add("ell_radius", 1, "m", 50.0, bd.radius_min, kInf);
  off_.elevation = L.theta.add("ell_elevation", 1, "rad", 1.0, bd.elevation_min, bd.elevation_max);
  off_.phi0 = L.theta.add("ell_theta", 1, "rad", 1.0);
  // ---- p ----
  off_.gamma = L.p.add("gamma", 1, "-", 1.0, 0.0, 1.0);

  // ---- residual names (docs/model-formulation.md §5.7) ----
  auto& rn = residual_names_;
  const char* xyz[] = {"[0]", "[1]", "[2]"};
  for (int n = 1; n < nn; ++n)
    for (auto s : xyz) rn.push_back("dynamics_translation" + arch_.label(n) + s);
  for (int n = 1; n < nn; ++n) rn.push_back("dynamics_constraint" + arch_.label(n));
  for (int k : arch_.kites())
    for (auto s : xyz) rn.push_back("rotation_dynamics" + arch_.label(k) + s);
  for (int k : arch_.kites())
    for (int i = 0; i < 9; ++i)
      rn.push_back("ref_frame_dynamics" + arch_.label(k) + "[" + std::to_string(i) + "]");
  for (int n = 1; n < nn; ++n)
    for (auto s : xyz) rn.push_back("trivial_dq" + arch_.label(n) + s);
  for (int k : arch_.kites())
    for (auto s : xyz) rn.push_back("trivial_ddelta" + arch_.label(k) + s);
  rn.push_back("trivial_dl_t");
  rn.push_back("trivial_ddl_t");
  AWEFARM_DEMAND(static_cast<int>(rn.size()) == num_residuals());

  // ---- path constraints (paper Sec. IV-A/B, docs/model-formulation.md §9–10), all g ≤ 0 unless
  // stated ----
  if (params_.options.tether_stress)
    for (int n = 1; n < nn; ++n) constraints_.push_back({"stress" + arch_.label(n), -kInf, 0.0});
  for (int k : arch_.kites()) {
    for (const char* s : {"alpha_max", "alpha_min", "beta_max", "beta_min", "rotation"})
      constraints_.push_back({s + arch_.label(k), -kInf, 0.0});
  }
  if (params_.options.flight_cylinder)
    for (int n = 1; n < nn; ++n) constraints_.push_back({"ellipse" + arch_.label(n), -kInf, 0.0});
  if (params_.options.no_overlap && arch_.num_kites() == 2)
    for (int k : arch_.kites())
      constraints_.push_back(
          {"no_overlap" + arch_.label(k), 0.0, kInf, ConstraintPhase::no_overlap});
  if (params_.options.no_overlap && arch_.num_kites() >= 3)  // sectors (§9.2)
    for (int k : arch_.kites()) {
      constraints_.push_back({"sector_lo" + arch_.label(k), 0.0, kInf, ConstraintPhase::reel_out});
      constraints_.push_back({"sector_hi" + arch_.label(k), 0.0, kInf, ConstraintPhase::reel_out});
      if (params_.options.no_overlap_reel_in == NoOverlapReelIn::reversed)
        constraints_.push_back(
            {"sector_out" + arch_.label(k), -kInf, 0.0, ConstraintPhase::reel_in});
    }
  if (params_.options.tether_force_limits)
    for (int k : arch_.kites()) {
      constraints_.push_back({"tether_force_max" + arch_.label(k), -kInf, 0.0});
      constraints_.push_back({"tether_force_min" + arch_.label(k), -kInf, 0.0});
    }
  if (params_.options.acceleration_limit)
    for (int n = 1; n < nn; ++n)
      constraints_.push_back({"acceleration" + arch_.label(n), -kInf, 0.0});
  if (params_.options.airspeed_limits)
    for (int k : arch_.kites()) {
      constraints_.push_back({"airspeed_max" + arch_.label(k), -kInf, 0.0});
      constraints_.push_back({"airspeed_min" + arch_.label(k), -kInf, 0.0});
    }
  if (params_.options.anticollision)
    for (std::size_t a = 0; a < arch_.kites().size(); ++a)
      for (std::size_t b = a + 1; b < arch_.kites().size(); ++b)
        constraints_.push_back(
            {"anticollision" + arch_.label(arch_.kites()[a]) + arch_.label(arch_.kites()[b]), -kInf,
             0.0});
  if (params_.options.bounds.rated_power > 0)  // reel-out power ≤ rated power (generator)
    constraints_.push_back({"rated_power", -kInf, 0.0});

  // ---- outputs ----
  for (int n = 1; n < nn; ++n) {
    output_names_.push_back("tension" + arch_.label(n));
    output_units_.push_back("N");
  }
  struct KiteOutput {
    const char *name, *unit;
  };
  for (int k : arch_.kites())
    for (const KiteOutput o :
         {KiteOutput{"airspeed", "m/s"}, KiteOutput{"alpha", "rad"}, KiteOutput{"beta", "rad"},
          KiteOutput{"CL", "-"}, KiteOutput{"CD", "-"}, KiteOutput{"q_dyn", "Pa"}}) {
      output_names_.push_back(o.name + arch_.label(k));
      output_units_.push_back(o.unit);
    }
  output_names_.push_back("power");
  output_units_.push_back("W");
}

}  // namespace awefarm::model
