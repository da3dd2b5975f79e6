// Solution checks of study::solve_orbit (src/study/orbit_build.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/study/swept_area.hpp"
#include "orbit_build.hpp"

namespace awefarm::study::detail {

void check_solution(const OrbitBuild& build, const ocp::PeriodicOcp& onlp,
                    std::span<const double> w, OrbitSolution& sol) {
  const auto& model = build.model();
  const auto& params = build.params();
  const auto& arch = build.architecture();
  const auto& problem = build.problem();
  const auto sm = onlp.summary(w);
  const auto& L = model.layout();
  const auto& o = model.offsets();
  const int N = onlp.options().n_intervals, d = onlp.options().degree;
  const auto& cons = model.path_constraints();
  std::vector<double> r(model.num_residuals()), g(cons.size());
  const auto xl = L.x.lower(), xu = L.x.upper(), zl = L.z.lower();
  double q_energy = 0, q_force = 0, q_area = 0;
  // Active constraints (OrbitSolution::active_constraints): path rows, then x, u, θ bounds.
  constexpr double kActive = 1e-5;
  std::vector<bool> row_active(cons.size(), false);
  const auto ul = L.u.lower(), uu = L.u.upper(), tl = L.theta.lower(), tu = L.theta.upper();
  std::vector<bool> x_lo(L.x.size()), x_hi(L.x.size()), u_lo(L.u.size()), u_hi(L.u.size()),
      t_lo(L.theta.size()), t_hi(L.theta.size());
  const auto near = [&](double v, double b) {
    return std::isfinite(b) && std::abs(v - b) <= kActive * std::max(1.0, std::abs(b));
  };
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      const auto pt = onlp.point(w, k, j);
      const bool ro = k < onlp.n_reel_out();
      {
        // Quadrature of the integrands from the grid (Radau weights × interval length).
        double iq[model::kNumIntegrands];
        model.integrands(pt.data(), iq);
        const double h = ro ? sm.t_ro / onlp.n_reel_out() : sm.t_ri / (N - onlp.n_reel_out());
        const double wq = h * onlp.collocation().quadrature_weights()(j - 1);
        q_energy += wq * iq[model::kPower];
        if (ro) {
          q_force += wq * iq[model::kInductionForce];
          q_area += wq * iq[model::kSweptArea];
        }
      }
      // Independent re-evaluation of the model constraints at this point.
      model.residual(pt.data(), r.data());
      for (double v : r) sol.max_dae_residual = std::max(sol.max_dae_residual, std::abs(v));
      model.path_constraint_values(pt.data(), g.data());
      for (std::size_t c = 0; c < cons.size(); ++c) {
        const auto [lb, ub] = ocp::path_constraint_bounds(cons[c], !ro, params.options);
        if (cons[c].name.starts_with("ellipse"))
          sol.max_ellipse_ratio = std::max(sol.max_ellipse_ratio, g[c] + 1.0);
        if ((std::isfinite(lb) && std::abs(g[c] - lb) <= kActive) ||
            (std::isfinite(ub) && std::abs(g[c] - ub) <= kActive))
          row_active[c] = true;
        const double viol = std::max({0.0, lb - g[c], g[c] - ub});
        if (viol > sol.max_path_violation) {
          sol.max_path_violation = viol;
          sol.worst_path_constraint = cons[c].name;
        }
      }
      const double* x = pt.data() + L.off_x();
      for (int i = 0; i < L.x.size(); ++i)
        sol.max_bound_violation = std::max({sol.max_bound_violation, xl[i] - x[i], x[i] - xu[i]});
      for (int i = 0; i < L.x.size(); ++i) {
        if (near(x[i], xl[i])) x_lo[i] = true;
        if (near(x[i], xu[i])) x_hi[i] = true;
      }
      const double* u = pt.data() + L.off_u();
      for (int i = 0; i < L.u.size(); ++i) {
        if (near(u[i], ul[i])) u_lo[i] = true;
        if (near(u[i], uu[i])) u_hi[i] = true;
      }
      const double* th = pt.data() + L.off_theta();
      for (int i = 0; i < L.theta.size(); ++i) {
        if (near(th[i], tl[i])) t_lo[i] = true;
        if (near(th[i], tu[i])) t_hi[i] = true;
      }
      const double* z = pt.data() + L.off_z();
      for (int i = 0; i < L.z.size(); ++i)
        sol.max_bound_violation = std::max(sol.max_bound_violation, zl[i] - z[i]);
    }
  for (std::size_t c = 0; c < cons.size(); ++c)
    if (row_active[c]) sol.active_constraints.push_back(cons[c].name);
  const auto add_bounds = [&](const model::VariableSet& set, const std::vector<bool>& lo,
                              const std::vector<bool>& hi) {
    for (int i = 0; i < set.size(); ++i) {
      if (lo[i]) sol.active_constraints.push_back(set.component_name(i) + " lower");
      if (hi[i]) sol.active_constraints.push_back(set.component_name(i) + " upper");
    }
  };
  add_bounds(L.x, x_lo, x_hi);
  add_bounds(L.u, u_lo, u_hi);
  add_bounds(L.theta, t_lo, t_hi);
  // Independent re-evaluation of the objective and the induction relation from the grid
  // (the paper's OCP objective, Sec. IV-C, and Sec. III-B): P̄ = (1/T)∫P, PD = ρ_c P̄/(πR²), F̄ − 4a(1
  // − a)ΣA_s.
  sol.check_average_power = q_energy / sm.period;
  if (params.options.flight_cylinder && sol.radius > 0)
    sol.check_power_density =
        model::power_density(sol.check_average_power, sol.radius, problem.ocp.packing_density);
  if (params.options.averaged_induction) {
    const double fbar = q_force / sm.period;
    const double rhs = 4 * sol.induction * (1 - sol.induction) * q_area;
    sol.induction_residual = std::abs(fbar - rhs) / std::max(std::abs(fbar), 1e-12);
  }
  // A-posteriori check of the induction model (paper Sec. III-B): the reel-out swept areas in
  // the plane perpendicular to the wind do not overlap (between aircraft, or with themselves).
  // Each kite's reel-out path (the periodic node x(T) = x(0) starts the reel-out phase), its
  // points projected onto a plane by `plane`.
  const auto reel_out_paths = [&](const auto& plane) {
    std::vector<std::vector<PlanePoint>> out;
    for (int kite : arch.kites()) {
      std::vector<PlanePoint> p;
      const auto add = [&](std::size_t i) {
        p.push_back(plane(sol.x[i][o.q[kite]], sol.x[i][o.q[kite] + 1], sol.x[i][o.q[kite] + 2]));
      };
      add(sol.x.size() - 1);
      for (std::size_t i = 0; i < sol.x.size() && sol.phase[i] == 0; ++i) add(i);
      out.push_back(std::move(p));
    }
    return out;
  };
  const auto paths = reel_out_paths([](double, double y, double z) { return PlanePoint{y, z}; });
  const auto ov = swept_area_overlap(paths, params.aircraft.b_ref);
  sol.swept_area = ov.swept_area;
  sol.swept_overlap_fraction = ov.fraction();
  // Ellipse use (§9.4): the same reel-out paths in the ellipse frame of the cylinder.
  if (params.options.flight_cylinder) {
    const auto hat = reel_out_paths([&](double x, double y, double z) {
      const auto c = model::cylinder_point(x, y, z, sol.elevation);
      return PlanePoint{c.y, c.z};
    });
    sol.ellipse_use =
        ellipse_use(hat, params.aircraft.b_ref, sol.radius, sol.radius * std::sin(sol.elevation));
  }
}

}  // namespace awefarm::study::detail
