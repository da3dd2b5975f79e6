// IDAS adapter of the simulator (SUNDIALS headers stay in this file).
#include "awefarm/sim/simulator.hpp"

#include <fmt/format.h>
#include <idas/idas.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>

#include "awefarm/core/error.hpp"

namespace awefarm::sim {

// ------------------------------------------------------------------------------------------------
// Options, stats, trajectory

void SimulationOptions::validate() const {
  require(std::isfinite(t_start), "simulation.t_start", t_start, "must be finite [s]");
  require(std::isfinite(t_end) && t_end > t_start, "simulation.t_end", t_end,
          fmt::format("must be > simulation.t_start = {:g} [s]", t_start));
  require(std::isfinite(output_step) && output_step > 0, "simulation.output_step", output_step,
          "must be > 0 [s]");
  require(rtol > 0 && rtol < 1, "simulation.rtol", rtol, "must be in (0, 1)");
  require(std::isfinite(atol) && atol > 0, "simulation.atol", atol, "must be > 0");
  require(max_steps > 0, "simulation.max_steps", static_cast<double>(max_steps), "must be > 0");
  require(std::isfinite(max_step) && max_step >= 0, "simulation.max_step", max_step,
          "must be >= 0 [s] (0: no limit)");
  require(std::isfinite(invariant_tol) && invariant_tol > 0, "simulation.invariant_tol",
          invariant_tol, "must be > 0");
  require(std::isfinite(residual_tol) && residual_tol > 0, "simulation.residual_tol", residual_tol,
          "must be > 0");
  const double n_samples = (t_end - t_start) / output_step;
  require(n_samples <= 1e7, "simulation.output_step", output_step,
          fmt::format("gives {:.3g} samples; at most 1e7 are stored", n_samples));
}

std::string SimulationStats::brief_report() const {
  return fmt::format(
      "IDAS: {} steps, {} residual and {} Jacobian evaluations, {} Newton "
      "iterations ({} failures), {} error-test failures, {} restarts, last step "
      "{:.3g} s (order {}), {:.3f} s wall time",
      steps, residual_evals, jacobian_evals, nonlinear_iters, nonlinear_fails, error_test_fails,
      restarts, last_step, last_order, wall_time);
}

std::vector<double> Trajectory::point(const model::SystemModel& model, int i) const {
  const auto& L = model.layout();
  AWEFARM_DEMAND(i >= 0 && i < size());
  std::vector<double> pt(L.point_size());
  for (int k = 0; k < L.x.size(); ++k) {
    pt[L.off_xdot() + k] = xdot(i, k);
    pt[L.off_x() + k] = x(i, k);
  }
  for (int k = 0; k < L.u.size(); ++k) pt[L.off_u() + k] = u(i, k);
  for (int k = 0; k < L.z.size(); ++k) pt[L.off_z() + k] = z(i, k);
  for (int k = 0; k < L.theta.size(); ++k) pt[L.off_theta() + k] = theta[k];
  for (int k = 0; k < L.p.size(); ++k) pt[L.off_p() + k] = p[k];
  return pt;
}

// ------------------------------------------------------------------------------------------------
// Input checks

namespace {

/// "x.q10[2]" style name of entry i of the point vector.
std::string point_entry_name(const model::VariableLayout& L, int i) {
  const model::VariableSet* sets[] = {&L.xdot, &L.x, &L.u, &L.z, &L.theta, &L.p};
  const int offs[] = {L.off_xdot(), L.off_x(), L.off_u(), L.off_z(), L.off_theta(), L.off_p()};
  for (int s = 5; s >= 0; --s)
    if (i >= offs[s] && sets[s]->size() > 0 && i < offs[s] + sets[s]->size())
      return sets[s]->cls() + "." + sets[s]->component_name(i - offs[s]);
  return fmt::format("point[{}]", i);
}

void check_point(const model::SystemModel& model, std::span<const double> pt) {
  const auto& L = model.layout();
  if (static_cast<int>(pt.size()) != L.point_size())
    throw InputError("initial_point", fmt::format("{} entries", pt.size()),
                     fmt::format("expected layout().point_size() = {} entries ([xdot, x, u, z, "
                                 "theta, p] of {})",
                                 L.point_size(), model.architecture().name()));
  for (int i = 0; i < L.point_size(); ++i)
    if (!std::isfinite(pt[i]))
      throw InputError("initial_point." + point_entry_name(L, i), fmt::format("{}", pt[i]),
                       "must be finite");
  // Parameters without which the DAE has no physical meaning (the other θ entries only enter
  // the OCP's path constraints).
  const auto& o = model.offsets();
  const double* th = pt.data() + L.off_theta();
  require(th[o.diam_t] > 0, "theta.diam_t", th[o.diam_t], "main-tether diameter must be > 0 [m]");
  if (o.diam_s >= 0)
    require(th[o.diam_s] > 0, "theta.diam_s", th[o.diam_s],
            "secondary-tether diameter must be > 0 [m]");
  if (o.l_s >= 0)
    require(th[o.l_s] > 0, "theta.l_s", th[o.l_s], "secondary-tether length must be > 0 [m]");
  require(th[o.a] >= 0 && th[o.a] < 1, "theta.a", th[o.a], "induction factor must be in [0, 1)");
  const double lt = pt[L.off_x() + o.l_t];
  require(lt > 0, "x.l_t", lt, "main-tether length must be > 0 [m]");
}

}  // namespace

void check_invariants(const model::SystemModel& model, std::span<const double> pt, double tol) {
  const auto& L = model.layout();
  const auto& o = model.offsets();
  const auto& arch = model.architecture();
  AWEFARM_DEMAND(static_cast<int>(pt.size()) == L.point_size());
  std::vector<double> c(model.num_invariants());
  model.invariants(pt.data(), c.data());
  const double v_ref = model.hints().airspeed;
  // docs/model-formulation.md §5.6: c_j = ½(‖q_n − q_p‖² − ℓ_j²), ċ_j, then RᵀR − I per kite
  // (column-major).
  int row = 0;
  for (int n = 1; n < arch.num_nodes(); ++n) {
    const double len = n == 1 ? pt[L.off_x() + o.l_t] : pt[L.off_theta() + o.l_s];
    const std::string lbl = arch.label(n);
    const double c_rel = c[row] / (len * len), dc_rel = c[row + 1] / (len * v_ref);
    if (!(std::abs(c_rel) <= tol))
      throw InputError(
          "initial_state.c" + lbl, fmt::format("{:.3g}", c[row]),
          fmt::format("tether constraint c = ½(‖q_n − q_p‖² − ℓ²) [m²] must be ≈ 0: |c|/ℓ² = "
                      "{:.3g} > {:.3g} (ℓ = {:g} m; docs/model-formulation.md §5.6)",
                      std::abs(c_rel), tol, len));
    if (!(std::abs(dc_rel) <= tol))
      throw InputError(
          "initial_state.dc" + lbl, fmt::format("{:.3g}", c[row + 1]),
          fmt::format("tether constraint rate ċ [m²/s] must be ≈ 0 (relative velocity along the "
                      "tether): |ċ|/(ℓ v_ref) = {:.3g} > {:.3g} (ℓ = {:g} m, v_ref = {:g} m/s; "
                      "docs/model-formulation.md §5.6)",
                      std::abs(dc_rel), tol, len, v_ref));
    row += 2;
  }
  for (int k : arch.kites()) {
    double worst = 0;
    int wi = 0;
    for (int e = 0; e < 9; ++e)
      if (!(std::abs(c[row + e]) <= worst)) {
        worst = std::abs(c[row + e]);
        wi = e;
      }
    if (!(worst <= tol))
      throw InputError(
          fmt::format("initial_state.RtR_minus_I{}[{},{}]", arch.label(k), wi % 3, wi / 3),
          fmt::format("{:.3g}", c[row + wi]),
          fmt::format("rotation matrix r{} must be orthonormal: max |RᵀR − I| = {:.3g} > {:.3g} "
                      "(docs/model-formulation.md §5.6)",
                      arch.label(k), worst, tol));
    row += 9;
  }
}

// ------------------------------------------------------------------------------------------------
// IDAS

namespace {

/// Owns the SUNDIALS objects of one run.
struct Ida {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, yp = nullptr, atol = nullptr, id = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* mem = nullptr;
  ~Ida() {
    if (mem) IDAFree(&mem);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector v : {y, yp, atol, id})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

std::string flag_name(long flag) {
  char* s = IDAGetReturnFlagName(flag);
  std::string out = s ? s : fmt::format("flag {}", flag);
  std::free(s);
  return out;
}

/// The residual and its Jacobian in IDAS form, with u from the controls.
struct Problem {
  const model::SystemModel& model;
  const model::ModelFunctions& fns;
  const Controls& controls;
  std::vector<double> point;  // [ẋ, x, u, z, θ, p], u/θ/p maintained here
  ad::Workspace ws;
  int nx, nz, n;
  double seg_begin = 0, seg_end = 0;  // the current control segment
  // Per Jacobian entry: target column in y (or −1) and whether it is a ẋ column.
  std::vector<int> jac_col;
  std::vector<char> jac_is_dot;
  std::vector<double> f, jac;
  std::exception_ptr error;
  std::string last_message;

  Problem(const model::SystemModel& m, const model::ModelFunctions& fn, const Controls& c,
          std::span<const double> pt)
      : model(m),
        fns(fn),
        controls(c),
        point(pt.begin(), pt.end()),
        ws(fn.residual.make_workspace()) {
    const auto& L = m.layout();
    nx = L.x.size();
    nz = L.z.size();
    n = nx + nz;
    AWEFARM_DEMAND(m.num_residuals() == n);
    AWEFARM_DEMAND(static_cast<int>(fn.residual.n_in()) == L.point_size() &&
                   static_cast<int>(fn.residual.n_out()) == n);
    const auto& pat = fn.residual.jacobian_pattern();
    jac_col.assign(pat.nnz(), -1);
    jac_is_dot.assign(pat.nnz(), 0);
    for (std::size_t e = 0; e < pat.nnz(); ++e) {
      const int c = static_cast<int>(pat.cols[e]);
      if (c >= L.off_xdot() && c < L.off_xdot() + nx) {
        jac_col[e] = c - L.off_xdot();
        jac_is_dot[e] = 1;
      } else if (c >= L.off_x() && c < L.off_x() + nx) {
        jac_col[e] = c - L.off_x();
      } else if (c >= L.off_z() && c < L.off_z() + nz) {
        jac_col[e] = nx + c - L.off_z();
      }
    }
    f.resize(n);
    jac.resize(pat.nnz());
  }

  std::span<double> u() {
    return {point.data() + model.layout().off_u(),
            static_cast<std::size_t>(model.layout().u.size())};
  }

  /// Writes y, y' and u(t) into the point.
  void load(double t, const double* y, const double* yp) {
    const auto& L = model.layout();
    std::copy(yp, yp + nx, point.begin() + L.off_xdot());
    std::copy(y, y + nx, point.begin() + L.off_x());
    std::copy(y + nx, y + n, point.begin() + L.off_z());
    controls.eval(t, seg_begin, seg_end, u());
  }

  static int residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
    auto* P = static_cast<Problem*>(data);
    try {
      P->load(t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp));
      double* r = N_VGetArrayPointer(rr);
      P->fns.residual.eval(P->point, std::span<double>(r, P->n), P->ws);
      for (int i = 0; i < P->n; ++i)
        if (!std::isfinite(r[i])) return 1;  // recoverable: IDAS retries with a smaller step
      return 0;
    } catch (...) {
      P->error = std::current_exception();
      return -1;
    }
  }

  // dF/dy + c_j dF/dy' (IDAS user guide §4.6.6) from the exact sparse Jacobian of the tape.
  static int jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector,
                      SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
    auto* P = static_cast<Problem*>(data);
    try {
      P->load(t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp));
      P->fns.residual.eval_jacobian(P->point, P->f, P->jac, P->ws);
      SUNMatZero(J);
      sunrealtype* a = SUNDenseMatrix_Data(J);
      const auto& pat = P->fns.residual.jacobian_pattern();
      const auto ld = static_cast<std::size_t>(P->n);
      for (std::size_t e = 0; e < pat.nnz(); ++e) {
        const int c = P->jac_col[e];
        if (c < 0) continue;
        const double v = P->jac_is_dot[e] ? cj * P->jac[e] : P->jac[e];
        if (!std::isfinite(v)) return 1;
        a[static_cast<std::size_t>(c) * ld + pat.rows[e]] += v;
      }
      return 0;
    } catch (...) {
      P->error = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int, const char* module, const char* function, char* msg, void* data) {
    static_cast<Problem*>(data)->last_message =
        fmt::format("{}/{}: {}", module ? module : "", function ? function : "", msg ? msg : "");
  }
};

void check(int flag, const char* what) {
  if (flag < 0) throw InternalError(fmt::format("IDAS setup {} failed: {}", what, flag_name(flag)));
}

}  // namespace

double output_bytes(const model::SystemModel& model, const SimulationOptions& options) {
  const auto& L = model.layout();
  const double samples = std::floor((options.t_end - options.t_start) / options.output_step) + 2;
  // Per sample: time, ẋ, x, u, z, outputs, invariants and energy, each stored in the trajectory
  // (8 bytes) and again in the files written from it (CSV text and the JSON rows, ~56 bytes
  // per value while they are built).
  const double values = 2.0 + 2.0 * L.x.size() + L.u.size() + L.z.size() +
                        static_cast<double>(model.output_names().size()) + model.num_invariants();
  return samples * values * 64.0;
}

void check_output_memory(const model::SystemModel& model, const SimulationOptions& options) {
  const double bytes = output_bytes(model, options);
  if (!(bytes <= kMaxOutputBytes))
    throw InputError(
        "simulation.output_step", fmt::format("{:g}", options.output_step),
        fmt::format("with simulation.t_end = {:g} s gives {:.3g} samples, about {:.3g} GB of "
                    "output (at most {:g} GB): raise simulation.output_step or lower "
                    "simulation.t_end",
                    options.t_end,
                    std::floor((options.t_end - options.t_start) / options.output_step) + 1,
                    bytes / 1e9, kMaxOutputBytes / 1e9));
}

Trajectory simulate(const model::SystemModel& model, const model::ModelFunctions& fns,
                    std::span<const double> initial_point, const Controls& controls,
                    const SimulationOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  options.validate();
  check_output_memory(model, options);  // before any sample is allocated
  check_point(model, initial_point);
  const auto& L = model.layout();
  controls.validate(L.u.size(), options.t_start);
  check_invariants(model, initial_point, options.invariant_tol);

  Problem P(model, fns, controls, initial_point);
  const int nx = P.nx, nz = P.nz, n = P.n;
  std::vector<double> seg_ends = controls.breakpoints(options.t_start, options.t_end);
  seg_ends.push_back(options.t_end);
  P.seg_begin = options.t_start;
  P.seg_end = seg_ends[0];
  controls.eval(options.t_start, P.seg_begin, P.seg_end, P.u());
  check_point(model, P.point);

  Ida ida;
  check(SUNContext_Create(nullptr, &ida.ctx), "SUNContext_Create");
  ida.y = N_VNew_Serial(n, ida.ctx);
  ida.yp = N_VNew_Serial(n, ida.ctx);
  ida.atol = N_VNew_Serial(n, ida.ctx);
  ida.id = N_VNew_Serial(n, ida.ctx);
  AWEFARM_DEMAND(ida.y && ida.yp && ida.atol && ida.id);
  double* y = N_VGetArrayPointer(ida.y);
  double* yp = N_VGetArrayPointer(ida.yp);
  {
    const auto xs = L.x.scales(), zs = L.z.scales();
    double* at = N_VGetArrayPointer(ida.atol);
    double* id = N_VGetArrayPointer(ida.id);
    for (int i = 0; i < nx; ++i) {
      y[i] = P.point[L.off_x() + i];
      yp[i] = P.point[L.off_xdot() + i];
      at[i] = options.atol * xs[i];
      id[i] = 1.0;  // differential
    }
    for (int i = 0; i < nz; ++i) {
      y[nx + i] = P.point[L.off_z() + i];
      yp[nx + i] = 0.0;  // ż does not enter F
      at[nx + i] = options.atol * zs[i];
      id[nx + i] = 0.0;  // algebraic
    }
  }
  // Consistency of the given (ẋ, z) in `check` mode: ‖F‖∞ at the initial point.
  if (options.initial_conditions == InitialConditions::check) {
    std::vector<double> r(n);
    fns.residual.eval(P.point, r, P.ws);
    int worst = 0;
    for (int i = 0; i < n; ++i)
      if (!(std::abs(r[i]) <= std::abs(r[worst]))) worst = i;
    if (!(std::abs(r[worst]) <= options.residual_tol))
      throw InputError("initial_point (xdot, z)", fmt::format("residual {:.3g}", r[worst]),
                       fmt::format("the DAE residual {} must be <= simulation.residual_tol = "
                                   "{:.3g} (or use initial_conditions = correct)",
                                   model.residual_names()[worst], options.residual_tol));
  }

  ida.mem = IDACreate(ida.ctx);
  AWEFARM_DEMAND(ida.mem);
  check(IDAInit(ida.mem, &Problem::residual, options.t_start, ida.y, ida.yp), "IDAInit");
  check(IDASetUserData(ida.mem, &P), "IDASetUserData");
  check(IDASetErrHandlerFn(ida.mem, &Problem::error_handler, &P), "IDASetErrHandlerFn");
  check(IDASVtolerances(ida.mem, options.rtol, ida.atol), "IDASVtolerances");
  ida.A = SUNDenseMatrix(n, n, ida.ctx);
  ida.LS = SUNLinSol_Dense(ida.y, ida.A, ida.ctx);
  AWEFARM_DEMAND(ida.A && ida.LS);
  check(IDASetLinearSolver(ida.mem, ida.LS, ida.A), "IDASetLinearSolver");
  check(IDASetJacFn(ida.mem, &Problem::jacobian), "IDASetJacFn");
  check(IDASetId(ida.mem, ida.id), "IDASetId");
  if (options.max_step > 0) check(IDASetMaxStep(ida.mem, options.max_step), "IDASetMaxStep");

  Trajectory traj;
  traj.theta = Eigen::Map<const Eigen::VectorXd>(P.point.data() + L.off_theta(), L.theta.size());
  traj.p = Eigen::Map<const Eigen::VectorXd>(P.point.data() + L.off_p(), L.p.size());
  // Output grid t_start + k·Δt, and t_end.
  std::vector<double> t_out;
  const auto n_steps = static_cast<long>(
      std::floor((options.t_end - options.t_start) / options.output_step * (1 + 1e-12)));
  for (long k = 0; k <= n_steps; ++k) t_out.push_back(options.t_start + k * options.output_step);
  if (options.t_end - t_out.back() > 1e-9 * options.output_step)
    t_out.push_back(options.t_end);
  else
    t_out.back() = options.t_end;
  const int ns = static_cast<int>(t_out.size());
  const int n_out = static_cast<int>(model.output_names().size());
  traj.times.reserve(ns);
  traj.x.resize(ns, nx);
  traj.xdot.resize(ns, nx);
  traj.u.resize(ns, L.u.size());
  traj.z.resize(ns, nz);
  traj.outputs.resize(ns, n_out);
  traj.invariants.resize(ns, model.num_invariants());
  traj.energy.reserve(ns);

  auto& st = traj.stats;
  auto add_stats = [&] {
    long v = 0;
    IDAGetNumSteps(ida.mem, &v), st.steps += v;
    IDAGetNumResEvals(ida.mem, &v), st.residual_evals += v;
    IDAGetNumJacEvals(ida.mem, &v), st.jacobian_evals += v;
    IDAGetNumNonlinSolvIters(ida.mem, &v), st.nonlinear_iters += v;
    IDAGetNumNonlinSolvConvFails(ida.mem, &v), st.nonlinear_fails += v;
    IDAGetNumErrTestFails(ida.mem, &v), st.error_test_fails += v;
    IDAGetLastStep(ida.mem, &st.last_step);
    IDAGetLastOrder(ida.mem, &st.last_order);
  };
  auto steps_now = [&] {
    long v = 0;
    IDAGetNumSteps(ida.mem, &v);
    return st.steps + v;
  };
  auto fail = [&](const char* call, int flag, double t) -> SolverError {
    if (P.error) std::rethrow_exception(P.error);
    return SolverError(flag_name(flag), fmt::format("{} failed at t = {:.6g} s with {}: {}", call,
                                                    t, flag_name(flag), P.last_message));
  };

  std::vector<double> sample_out(n_out), sample_inv(model.num_invariants());
  auto store = [&](double t) {
    P.load(t, y, yp);
    const int i = traj.size();
    traj.times.push_back(t);
    for (int k = 0; k < nx; ++k) {
      traj.x(i, k) = y[k];
      traj.xdot(i, k) = yp[k];
    }
    for (int k = 0; k < nz; ++k) traj.z(i, k) = y[nx + k];
    for (int k = 0; k < L.u.size(); ++k) traj.u(i, k) = P.point[L.off_u() + k];
    model.outputs(P.point.data(), sample_out.data());
    model.invariants(P.point.data(), sample_inv.data());
    traj.energy.push_back(model.mechanical_energy(P.point.data()));
    for (int k = 0; k < n_out; ++k) traj.outputs(i, k) = sample_out[k];
    for (int k = 0; k < model.num_invariants(); ++k) traj.invariants(i, k) = sample_inv[k];
    bool finite = std::isfinite(traj.energy.back()) && traj.x.row(i).allFinite() &&
                  traj.z.row(i).allFinite() && traj.outputs.row(i).allFinite();
    if (!finite)
      throw SolverError("non_finite", fmt::format("non-finite state or output at t = {:.6g} s", t));
  };

  // Consistent (ẋ, z) for the current x and u (IDACalcIC, IDA_YA_YDP_INIT: x fixed).
  auto calc_ic = [&](double t, double t_next) {
    const int flag = IDACalcIC(ida.mem, IDA_YA_YDP_INIT, t_next);
    if (flag < 0) throw fail("IDACalcIC", flag, t);
    check(IDAGetConsistentIC(ida.mem, ida.y, ida.yp), "IDAGetConsistentIC");
  };

  // Segments between control switches; the integrator never steps across a switch.
  double t = options.t_start;
  int next_out = 0;
  auto due = [&](double tt) {
    return next_out < ns && tt >= t_out[next_out] - 1e-12 * std::max(1.0, std::abs(tt));
  };
  for (std::size_t s = 0; s < seg_ends.size(); ++s) {
    const double t_stop = seg_ends[s];
    if (s > 0) {
      add_stats();
      ++st.restarts;
      P.seg_begin = t;
      P.seg_end = t_stop;
      check(IDAReInit(ida.mem, t, ida.y, ida.yp), "IDAReInit");
      calc_ic(t, t_stop);  // u jumps: ẋ and z jump with it (F is index 1 in (ẋ, z))
    } else if (options.initial_conditions == InitialConditions::correct) {
      calc_ic(t, t_stop);
    }
    // A sample at a switch time shows the new segment (u right-continuous, like the table).
    if (due(t)) store(t_out[next_out++]);
    check(IDASetStopTime(ida.mem, t_stop), "IDASetStopTime");
    while (t < t_stop) {
      const double target = next_out < ns ? std::min(t_out[next_out], t_stop) : t_stop;
      const long left = options.max_steps - steps_now();
      if (left <= 0)
        throw SolverError("IDA_TOO_MUCH_WORK",
                          fmt::format("IDASolve stopped at t = {:.6g} s: simulation.max_steps = "
                                      "{} steps taken before t_end = {:g} s",
                                      t, options.max_steps, options.t_end));
      check(IDASetMaxNumSteps(ida.mem, left), "IDASetMaxNumSteps");
      double t_ret = t;
      const int flag = IDASolve(ida.mem, target, &t_ret, ida.y, ida.yp, IDA_NORMAL);
      if (flag < 0) {
        IDAGetCurrentTime(ida.mem, &t_ret);
        if (flag == IDA_TOO_MUCH_WORK)
          throw SolverError("IDA_TOO_MUCH_WORK",
                            fmt::format("IDASolve failed at t = {:.6g} s with IDA_TOO_MUCH_WORK: "
                                        "simulation.max_steps = {} steps taken before t_end = "
                                        "{:g} s",
                                        t_ret, options.max_steps, options.t_end));
        throw fail("IDASolve", flag, t_ret);
      }
      t = t_ret;
      if (due(t) && !(s + 1 < seg_ends.size() && t >= t_stop)) store(t_out[next_out++]);
    }
  }
  AWEFARM_DEMAND(traj.size() == ns);
  add_stats();
  st.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return traj;
}

}  // namespace awefarm::sim
