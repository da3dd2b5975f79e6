#include "awefarm/study/verification.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "awefarm/core/error.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/ocp/collocation.hpp"
#include "awefarm/sim/simulator.hpp"
#include "awefarm/study/initial_guess.hpp"

namespace awefarm::study {

void VerificationOptions::validate() const {
  require(rtol > 0, "verification.rtol", rtol, "must be > 0");
  require(atol > 0, "verification.atol", atol, "must be > 0");
  require(samples_per_interval >= 2 && samples_per_interval <= 10000,
          "verification.samples_per_interval", samples_per_interval, "must be in [2, 10000]");
  require(tolerances.state_defect > 0, "verification.state_defect", tolerances.state_defect,
          "must be > 0");
  require(tolerances.invariant_drift > 0, "verification.invariant_drift",
          tolerances.invariant_drift, "must be > 0");
  require(tolerances.average_power > 0, "verification.average_power", tolerances.average_power,
          "must be > 0");
  require(tolerances.peak_tension > 0, "verification.peak_tension", tolerances.peak_tension,
          "must be > 0");
}

namespace {

/// The invariants of `c` (SystemModel::invariants at the point `pt`) normalised as in
/// sim::check_invariants: c_j/ℓ_j², ċ_j/(ℓ_j v_ref), RᵀR − I.
void normalise_invariants(const model::SystemModel& m, const double* x, const double* theta,
                          std::vector<double>& c) {
  const auto& arch = m.architecture();
  const auto& o = m.offsets();
  const double v_ref = m.hints().airspeed;
  int row = 0;
  for (int n = 1; n < arch.num_nodes(); ++n) {
    const double len = n == 1 ? x[o.l_t] : theta[o.l_s];
    c[row] /= len * len;
    c[row + 1] /= len * v_ref;
    row += 2;
  }
}

std::vector<std::string> invariant_names(const model::SystemModel& m) {
  const auto& arch = m.architecture();
  std::vector<std::string> names;
  for (int n = 1; n < arch.num_nodes(); ++n) {
    names.push_back("c" + arch.label(n));
    names.push_back("dc" + arch.label(n));
  }
  for (int k : arch.kites())
    for (int e = 0; e < 9; ++e)
      names.push_back(fmt::format("RtR_minus_I{}[{},{}]", arch.label(k), e % 3, e / 3));
  return names;
}

double rel_diff(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), std::numeric_limits<double>::min());
}

}  // namespace

OrbitVerification verify_orbit(const OrbitProblem& problem, const OrbitSolution& s,
                               const VerificationOptions& opt) {
  opt.validate();
  using Clock = std::chrono::steady_clock;
  const auto t_begin = Clock::now();
  OrbitVerification v;
  v.tolerances = opt.tolerances;
  if (!s.succeeded) {
    v.note = "not run: the solve did not converge";
    return v;
  }
  const int d = problem.ocp.degree;
  if (s.time.empty() || s.x.size() != s.time.size() || s.time.size() % d != 0) {
    v.note = "not run: the solution has no collocation grid";
    return v;
  }
  // The model the solution belongs to, built as study::solve_orbit builds it (the scaling hints
  // set the variables' scales, hence the normalisation and IDAS's absolute tolerances).
  model::SystemParams params = problem.system;
  params.aircraft = problem_aircraft(problem);
  const auto arch = problem.tree();
  const model::SystemModel m(arch, params, problem_scaling_hints(problem));
  const auto fns = model::ModelFunctions::record(m);
  const auto& L = m.layout();
  const int nx = L.x.size(), nu = L.u.size();
  const int N = static_cast<int>(s.time.size()) / d;
  v.intervals = N;
  if (static_cast<int>(s.theta.size()) != L.theta.size() ||
      static_cast<int>(s.u.front().size()) != nu || static_cast<int>(s.x.front().size()) != nx) {
    v.ran = true;
    v.note = "the solution's variables do not match the problem's model";
    return v;
  }
  v.ran = true;

  // Normaliser of state i: its largest magnitude over the grid, at least its layout scale.
  std::vector<double> norm = L.x.scales();
  for (const auto& row : s.x)
    for (int i = 0; i < nx; ++i) norm[i] = std::max(norm[i], std::abs(row[i]));
  const auto inv_names = invariant_names(m);
  const int n_inv = m.num_invariants();
  const auto& out_names = m.output_names();
  const int i_power =
      static_cast<int>(std::find(out_names.begin(), out_names.end(), "power") - out_names.begin());
  AWEFARM_DEMAND(i_power < static_cast<int>(out_names.size()));
  const int n_tension = arch.num_nodes() - 1;  // outputs 0..n−2: segment tensions [N]

  double energy = 0, period = 0;
  v.peak_tension_opt = s.max_tension;
  v.average_power_opt = s.average_power;
  std::vector<double> c(n_inv), c0(n_inv);
  const ocp::Collocation coll(d);
  std::vector<double> coll_nodes(coll.nodes().data(), coll.nodes().data() + d + 1);
  for (int k = 0; k < N; ++k) {
    const int i_start = k == 0 ? N * d - 1 : k * d - 1, i_end = k * d + d - 1;
    const double t0 = k == 0 ? 0.0 : s.time[i_start], h = s.time[i_end] - t0;
    period += h;
    std::vector<double> pt(L.point_size(), 0.0);
    std::copy(s.x[i_start].begin(), s.x[i_start].end(), pt.begin() + L.off_x());
    std::copy(s.u[k * d].begin(), s.u[k * d].end(), pt.begin() + L.off_u());
    std::copy(s.theta.begin(), s.theta.end(), pt.begin() + L.off_theta());
    // p: γ = 0 (the true model; every homotopy stage after 'fictitious' solves it).
    double defect = std::numeric_limits<double>::infinity();
    try {
      if (!(h > 0)) throw SolverError("interval", fmt::format("length {:g} s is not > 0", h));
      model::solve_derivatives(m, fns.residual, pt);
      m.invariants(pt.data(), c0.data());
      normalise_invariants(m, pt.data() + L.off_x(), pt.data() + L.off_theta(), c0);
      for (double ci : c0) v.max_start_invariant = std::max(v.max_start_invariant, std::abs(ci));
      // The interval in d runs, from collocation point j − 1 to j (τ_0 = 0), each continuing
      // from the state the previous one ended in (the control is the same): the simulated
      // tether forces at the collocation times are compared with the optimiser's there.
      const auto& tau = coll_nodes;
      for (int j = 1; j <= d; ++j) {
        sim::SimulationOptions so;
        so.t_start = tau[j - 1] * h;
        so.t_end = tau[j] * h;
        so.output_step = (so.t_end - so.t_start) / std::max(2, opt.samples_per_interval / d);
        so.rtol = opt.rtol;
        so.atol = opt.atol;
        // Bounded work: at most 20000 IDAS steps per piece and 200000 for the whole orbit (a
        // converged case B takes ~4000 in all); beyond that the interval counts as not
        // integrated (a failed check), never a run of minutes.
        constexpr long kStepsPerPiece = 20000, kStepsPerOrbit = 200000;
        const long left = kStepsPerOrbit - static_cast<long>(v.steps);
        if (left <= 0)
          throw SolverError(
              "verification",
              fmt::format("IDAS step budget of {} steps for the orbit exhausted", kStepsPerOrbit));
        so.max_steps = std::min(kStepsPerPiece, left);
        // The collocation orbit satisfies the invariants to discretisation accuracy only;
        // their drift along the interval is measured below instead.
        so.invariant_tol = 1.0;
        const auto traj = sim::simulate(m, fns, pt, {}, so);
        v.steps += traj.stats.steps;
        const int last = traj.size() - 1;
        std::vector<double> xr(nx);
        for (int r = 0; r < traj.size(); ++r) {
          for (int q = 0; q < n_inv; ++q) c[q] = traj.invariants(r, q);
          for (int i = 0; i < nx; ++i) xr[i] = traj.x(r, i);  // (Eigen matrices: column-major)
          normalise_invariants(m, xr.data(), pt.data() + L.off_theta(), c);
          for (int q = 0; q < n_inv; ++q) {
            // Growth only: the Baumgarte-stabilised DAE (docs/model-formulation.md §5.6) lets
            // an initial violation decay, which is not a drift.
            const double drift = std::abs(c[q]) - std::abs(c0[q]);
            if (!(drift <= v.max_invariant_drift)) {
              v.max_invariant_drift = drift;
              v.worst_invariant = inv_names[q];
            }
          }
          for (int q = 0; q < n_tension; ++q)
            v.peak_tension_sim = std::max(v.peak_tension_sim, traj.outputs(r, q));
          // Trapezoidal rule over the samples.
          if (r > 0)
            energy += 0.5 * (traj.times[r] - traj.times[r - 1]) *
                      (traj.outputs(r, i_power) + traj.outputs(r - 1, i_power));
        }
        for (int q = 0; q < n_tension; ++q)
          v.peak_tension_sim_at_points =
              std::max(v.peak_tension_sim_at_points, traj.outputs(last, q));
        // The next run starts where this one ended.
        for (int i = 0; i < nx; ++i) pt[L.off_x() + i] = traj.x(last, i);
        if (j < d) model::solve_derivatives(m, fns.residual, pt);
        if (j == d) {
          defect = 0;
          for (int i = 0; i < nx; ++i) {
            const double e = std::abs(traj.x(last, i) - s.x[i_end][i]) / norm[i];
            if (!(e <= defect)) defect = e;
            if (!(e <= v.max_state_defect)) {
              v.max_state_defect = e;
              v.worst_interval = k;
              v.worst_state = L.x.component_name(i);
            }
          }
        }
      }
    } catch (const std::runtime_error& e) {
      // InputError (an inconsistent start point) or SolverError (IDAS failed): the interval
      // cannot be reproduced, which is a failed verification, not an error of the command.
      if (v.note.empty())
        v.note = fmt::format("interval {} could not be integrated: {}", k, e.what());
      v.max_state_defect = std::numeric_limits<double>::infinity();
      v.worst_interval = k;
    }
    v.interval_defects.push_back(defect);
  }
  v.average_power_sim = period > 0 ? energy / period : 0.0;
  v.average_power_rel_diff = rel_diff(v.average_power_sim, v.average_power_opt);
  v.peak_tension_rel_diff = rel_diff(v.peak_tension_sim_at_points, v.peak_tension_opt);
  v.peak_tension_excess = v.peak_tension_opt > 0 ? v.peak_tension_sim / v.peak_tension_opt - 1 : 0;
  const auto& tol = opt.tolerances;
  std::vector<std::string> fails;
  if (!(v.max_state_defect <= tol.state_defect))
    fails.push_back(fmt::format("state defect {:.2e} at {} of interval {} > {:.0e}",
                                v.max_state_defect, v.worst_state, v.worst_interval,
                                tol.state_defect));
  if (!(v.max_invariant_drift <= tol.invariant_drift))
    fails.push_back(fmt::format("invariant drift {:.2e} ({}) > {:.0e}", v.max_invariant_drift,
                                v.worst_invariant, tol.invariant_drift));
  if (!(v.average_power_rel_diff <= tol.average_power))
    fails.push_back(fmt::format("average power differs by {:.2e} > {:.0e}",
                                v.average_power_rel_diff, tol.average_power));
  if (!(v.peak_tension_rel_diff <= tol.peak_tension))
    fails.push_back(fmt::format("peak tether force differs by {:.2e} > {:.0e}",
                                v.peak_tension_rel_diff, tol.peak_tension));
  v.passed = fails.empty() && v.note.empty();
  if (!fails.empty()) {
    std::string msg;
    for (const auto& f : fails) msg += (msg.empty() ? "" : "; ") + f;
    v.note = v.note.empty() ? msg : v.note + "; " + msg;
  }
  v.wall_time = std::chrono::duration<double>(Clock::now() - t_begin).count();
  return v;
}

std::string verification_brief(const OrbitVerification& v) {
  if (!v.ran) return v.note;
  return fmt::format(
      "{}: state defect {:.1e} (tol {:.0e}), invariant drift {:.1e} (tol {:.0e}), P {:+.1e} "
      "(tol {:.0e}), peak force at the collocation points {:+.1e} (tol {:.0e}; between them "
      "{:+.1f} %){}",
      v.passed ? "PASSED" : "FAILED", v.max_state_defect, v.tolerances.state_defect,
      v.max_invariant_drift, v.tolerances.invariant_drift,
      v.average_power_opt != 0 ? (v.average_power_sim - v.average_power_opt) / v.average_power_opt
                               : 0.0,
      v.tolerances.average_power,
      v.peak_tension_opt != 0
          ? (v.peak_tension_sim_at_points - v.peak_tension_opt) / v.peak_tension_opt
          : 0.0,
      v.tolerances.peak_tension, 100 * v.peak_tension_excess, v.passed ? "" : " -- " + v.note);
}

}  // namespace awefarm::study
