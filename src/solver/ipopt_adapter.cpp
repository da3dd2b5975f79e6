// The only file of awefarm that includes IPOPT headers (CONTRIBUTING.md "Layers"): a TNLP
// adapter around ocp::Nlp, option handling and result extraction. Contract: docs/solver.md.

#include <coin/HSLLoader.h>
#include <dlfcn.h>
#include <fmt/format.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/solver/ipopt_solver.hpp"
#include "solver/mumps_hooks.hpp"

// --- MUMPS serialisation -----------------------------------------------------------------
// Debian's MUMPS is not thread-safe (docs/solver.md "Threads"). Two ways to make concurrent
// solves safe:
//  * opt-in: an executable links awefarm::mumps_serialised (src/mumps_serialised/dmumps_c.cpp),
//    whose dmumps_c replaces MUMPS's entry point for the whole process and runs every MUMPS
//    call under mumps_mutex(); only the linear algebra waits, and MUMPS work is counted;
//  * default: solve() serialises whole IPOPT runs (fallback_solve_mutex()); no MUMPS counts.
// The library itself never defines dmumps_c, so linking awefarm changes nothing in a binary.

extern "C" void* awefarm_serialised_dmumps_c() __attribute__((weak));

namespace {
std::mutex& fallback_solve_mutex() {
  static std::mutex m;
  return m;
}
/// MUMPS work of the calling thread (IPOPT calls MUMPS from the thread that runs the solve):
/// counted per solve() to see how many factorisations an IPOPT iteration costs.
struct MumpsCounters {
  int factorizations = 0, solves = 0;
  double factorization_time = 0, solve_time = 0;
  double flops = 0, estimated_flops = 0;
  long delayed_pivots = 0;
};
thread_local MumpsCounters mumps_counters;
}  // namespace

namespace awefarm::solver::detail {
std::mutex& mumps_mutex() {
  static std::mutex m;
  return m;
}
void count_mumps_call(int job, double seconds, const FactorisationStats& stats) {
  if (job == 2) {
    ++mumps_counters.factorizations;
    mumps_counters.factorization_time += seconds;
    mumps_counters.flops += stats.flops;
    mumps_counters.estimated_flops += stats.estimated_flops;
    mumps_counters.delayed_pivots += stats.delayed_pivots;
  } else if (job == 3) {
    ++mumps_counters.solves;
    mumps_counters.solve_time += seconds;
  }
}
}  // namespace awefarm::solver::detail

namespace awefarm::solver {

namespace {
// MUMPS runs on OpenBLAS (Debian's libblas.so.3 alternative). Its own threads slow the small
// dense kernels of these KKT systems down and fight the model evaluations for the cores
// (measured in docs/solver.md), so BLAS is set to one thread unless the user chose otherwise
// with OPENBLAS_NUM_THREADS. Looked up at run time: no link dependency on OpenBLAS itself.
void single_threaded_blas() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
    using SetThreads = void (*)(int);
    if (auto f = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
      f(1);
  });
}

// The heap kept between factorisations. glibc starts with a mmap threshold and a trim threshold
// of 128 KiB and raises them only as mmapped blocks are freed, so during a solve the MUMPS and
// IPOPT work arrays of a few MiB are mapped, freed, trimmed and faulted in again, page by page.
// Fixed from the first solve at 32 MiB (the largest mmap threshold glibc's own rule reaches) and
// 64 MiB (twice that, its trim rule): the AP2 orbit 41.8k -> 13.8k page faults, 2.06 -> 1.80 s
// wall on the development machine (docs/solver.md, "BLAS / MUMPS setup"). Left alone
// when the user tunes malloc (GLIBC_TUNABLES with glibc.malloc, or MALLOC_*_ variables).
void retained_heap() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    if (tunables != nullptr && std::string(tunables).find("glibc.malloc") != std::string::npos)
      return;
    for (const char* v : {"MALLOC_MMAP_THRESHOLD_", "MALLOC_TRIM_THRESHOLD_", "MALLOC_TOP_PAD_",
                          "MALLOC_MMAP_MAX_"})
      if (std::getenv(v) != nullptr) return;
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
  });
#endif
}
}  // namespace

bool mumps_calls_serialised() {
  // Linked, and the definition the process resolves dmumps_c to (what libipopt calls).
  static const bool interposed = awefarm_serialised_dmumps_c != nullptr &&
                                 dlsym(RTLD_DEFAULT, "dmumps_c") == awefarm_serialised_dmumps_c();
  return interposed;
}

namespace {

using Clock = std::chrono::steady_clock;

SolveStatus map_status(Ipopt::ApplicationReturnStatus s) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded:
      return SolveStatus::kSolveSucceeded;
    case A::Solved_To_Acceptable_Level:
      return SolveStatus::kSolvedToAcceptableLevel;
    case A::Infeasible_Problem_Detected:
      return SolveStatus::kInfeasibleProblemDetected;
    case A::Search_Direction_Becomes_Too_Small:
      return SolveStatus::kSearchDirectionBecomesTooSmall;
    case A::Diverging_Iterates:
      return SolveStatus::kDivergingIterates;
    case A::User_Requested_Stop:
      return SolveStatus::kUserRequestedStop;
    case A::Feasible_Point_Found:
      return SolveStatus::kFeasiblePointFound;
    case A::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaximumIterationsExceeded;
    case A::Restoration_Failed:
      return SolveStatus::kRestorationFailed;
    case A::Error_In_Step_Computation:
      return SolveStatus::kErrorInStepComputation;
    case A::Maximum_CpuTime_Exceeded:
      return SolveStatus::kMaximumCpuTimeExceeded;
    case A::Not_Enough_Degrees_Of_Freedom:
      return SolveStatus::kNotEnoughDegreesOfFreedom;
    case A::Invalid_Problem_Definition:
      return SolveStatus::kInvalidProblemDefinition;
    case A::Invalid_Option:
      return SolveStatus::kInvalidOption;
    case A::Invalid_Number_Detected:
      return SolveStatus::kInvalidNumberDetected;
    case A::Unrecoverable_Exception:
      return SolveStatus::kUnrecoverableException;
    case A::NonIpopt_Exception_Thrown:
      return SolveStatus::kNonIpoptExceptionThrown;
    case A::Insufficient_Memory:
      return SolveStatus::kInsufficientMemory;
    case A::Internal_Error:
      return SolveStatus::kInternalError;
  }
  return SolveStatus::kInternalError;
}

/// Accumulates the wall time of one callback into `slot` (no allocation).
class ScopedTimer {
 public:
  ScopedTimer(double& slot, int& count) : slot_(slot), start_(Clock::now()) { ++count; }
  ~ScopedTimer() { slot_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double& slot_;
  Clock::time_point start_;
};

/// TNLP around an ocp::Nlp. Patterns are copied once; values are written straight into IPOPT's
/// arrays through spans, so the evaluation callbacks do not allocate.
class NlpTnlp : public Ipopt::TNLP {
 public:
  NlpTnlp(ocp::Nlp& nlp, const WarmStart* warm, bool use_duals, ProgressCallback progress,
          SolveResult& result)
      : nlp_(nlp),
        warm_(warm),
        use_duals_(use_duals),
        progress_(std::move(progress)),
        result_(result),
        n_(nlp.num_variables()),
        m_(nlp.num_constraints()),
        jac_(nlp.jacobian_pattern()),
        hess_(nlp.hessian_pattern()) {
    AWEFARM_DEMAND(jac_.rows.size() == jac_.cols.size());
    AWEFARM_DEMAND(hess_.rows.size() == hess_.cols.size());
    w_lb_.resize(n_);
    w_ub_.resize(n_);
    g_lb_.resize(m_);
    g_ub_.resize(m_);
    nlp_.bounds(w_lb_, w_ub_, g_lb_, g_ub_);
  }

  std::exception_ptr error() const { return error_; }
  const std::vector<double>& g_lb() const { return g_lb_; }
  const std::vector<double>& g_ub() const { return g_ub_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = static_cast<Ipopt::Index>(jac_.nnz());
    nnz_h_lag = static_cast<Ipopt::Index>(hess_.nnz());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::copy_n(w_lb_.data(), n, x_l);
    std::copy_n(w_ub_.data(), n, x_u);
    std::copy_n(g_lb_.data(), m, g_l);
    std::copy_n(g_ub_.data(), m, g_u);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    return guarded([&] {
      if (init_x) {
        if (warm_ != nullptr)
          std::copy_n(warm_->w.data(), n, x);
        else
          nlp_.initial_point(std::span<double>(x, n));
      }
      if (init_z) {
        AWEFARM_DEMAND(use_duals_);
        std::copy_n(warm_->z_l.data(), n, z_L);
        std::copy_n(warm_->z_u.data(), n, z_U);
      }
      if (init_lambda) {
        AWEFARM_DEMAND(use_duals_);
        std::copy_n(warm_->lambda.data(), m, lambda);
      }
    });
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override {
    ScopedTimer t(result_.callback_times.objective, result_.callback_times.n_objective);
    return guarded([&] { obj_value = nlp_.objective(std::span<const double>(x, n), new_x); });
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override {
    ScopedTimer t(result_.callback_times.gradient, result_.callback_times.n_gradient);
    return guarded(
        [&] { nlp_.gradient(std::span<const double>(x, n), new_x, std::span<double>(grad_f, n)); });
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override {
    ScopedTimer t(result_.callback_times.constraints, result_.callback_times.n_constraints);
    return guarded(
        [&] { nlp_.constraints(std::span<const double>(x, n), new_x, std::span<double>(g, m)); });
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index /*m*/,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override {
    if (values == nullptr) {  // structure, once
      std::copy(jac_.rows.begin(), jac_.rows.end(), iRow);
      std::copy(jac_.cols.begin(), jac_.cols.end(), jCol);
      return true;
    }
    ScopedTimer t(result_.callback_times.jacobian, result_.callback_times.n_jacobian);
    return guarded([&] {
      nlp_.jacobian(std::span<const double>(x, n), new_x, std::span<double>(values, nele_jac));
    });
  }

  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {  // structure, once: lower triangle (row ≥ col)
      std::copy(hess_.rows.begin(), hess_.rows.end(), iRow);
      std::copy(hess_.cols.begin(), hess_.cols.end(), jCol);
      return true;
    }
    ScopedTimer t(result_.callback_times.hessian, result_.callback_times.n_hessian);
    return guarded([&] {
      nlp_.hessian(std::span<const double>(x, n), new_x, obj_factor,
                   std::span<const double>(lambda, lambda == nullptr ? 0 : m), new_lambda,
                   std::span<double>(values, nele_hess));
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number d_norm, Ipopt::Number regularization_size,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    if (error_) return false;  // a callback threw: stop now, solve() rethrows
    IterationInfo info;
    info.iter = iter;
    info.objective = obj_value;
    info.inf_pr = inf_pr;
    info.inf_du = inf_du;
    info.mu = mu;
    info.d_norm = d_norm;
    info.regularization = regularization_size;
    info.alpha_pr = alpha_pr;
    info.alpha_du = alpha_du;
    info.ls_trials = ls_trials;
    info.restoration = mode == Ipopt::RestorationPhaseMode;
    result_.history.push_back(info);
    if (!progress_) return true;
    bool go_on = false;
    const bool ok = guarded([&] { go_on = progress_(info); });
    return ok && go_on;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    auto copy = [](const Ipopt::Number* p, Ipopt::Index k, std::vector<double>& out) {
      if (p != nullptr) out.assign(p, p + k);
    };
    copy(x, n, result_.w);
    copy(z_L, n, result_.z_l);
    copy(z_U, n, result_.z_u);
    copy(g, m, result_.g);
    copy(lambda, m, result_.lambda);
    result_.objective = obj_value;
    finalized_ = true;
  }

  bool finalized() const { return finalized_; }

 private:
  /// Runs f; an exception is stored (the first one wins) and reported to IPOPT as a failed
  /// evaluation, so that no exception crosses IPOPT's Fortran/C++ frames.
  template <class F>
  bool guarded(F&& f) {
    if (error_) return false;
    try {
      f();
      return true;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  ocp::Nlp& nlp_;
  const WarmStart* warm_;
  bool use_duals_;
  ProgressCallback progress_;
  SolveResult& result_;
  int n_, m_;
  const ocp::TripletPattern& jac_;
  const ocp::TripletPattern& hess_;
  std::vector<double> w_lb_, w_ub_, g_lb_, g_ub_;
  std::exception_ptr error_;
  bool finalized_ = false;
};

void set_option(Ipopt::OptionsList& o, const std::string& name, const std::string& v) {
  if (!o.SetStringValue(name, v))
    throw InputError("ipopt." + name, v, "rejected by IPOPT (unknown option or invalid value)");
}
void set_option(Ipopt::OptionsList& o, const std::string& name, int v) {
  if (!o.SetIntegerValue(name, v))
    throw InputError("ipopt." + name, std::to_string(v),
                     "rejected by IPOPT (unknown option or invalid value)");
}
void set_option(Ipopt::OptionsList& o, const std::string& name, double v) {
  if (!o.SetNumericValue(name, v))
    throw InputError("ipopt." + name, fmt::format("{:g}", v),
                     "rejected by IPOPT (unknown option or invalid value)");
}

void apply_settings(Ipopt::OptionsList& o, const IpoptSettings& s, bool use_duals) {
  set_option(o, "sb", std::string("yes"));  // no banner
  set_option(o, "print_level", s.print_level);
  set_option(o, "hessian_approximation", std::string("exact"));
  set_option(o, "max_iter", s.max_iter);
  set_option(o, "max_cpu_time", s.max_cpu_time);
  set_option(o, "tol", s.tol);
  set_option(o, "constr_viol_tol", s.constr_viol_tol);
  set_option(o, "dual_inf_tol", s.dual_inf_tol);
  set_option(o, "compl_inf_tol", s.compl_inf_tol);
  set_option(o, "acceptable_tol", s.acceptable_tol);
  set_option(o, "acceptable_iter", s.acceptable_iter);
  set_option(o, "acceptable_constr_viol_tol", s.acceptable_constr_viol_tol);
  set_option(o, "acceptable_dual_inf_tol", s.acceptable_dual_inf_tol);
  set_option(o, "acceptable_compl_inf_tol", s.acceptable_compl_inf_tol);
  set_option(o, "linear_solver", std::string(to_string(s.linear_solver)));
  set_option(o, "mu_strategy", std::string(to_string(s.mu_strategy)));
  set_option(o, "mu_init", s.mu_init);
  set_option(o, "mu_target", s.mu_target);
  set_option(o, "nlp_scaling_method", std::string(to_string(s.nlp_scaling_method)));
  set_option(o, "bound_relax_factor", s.bound_relax_factor);
  set_option(o, "warm_start_init_point", std::string(use_duals ? "yes" : "no"));
  set_option(o, "warm_start_bound_push", s.warm_start_bound_push);
  set_option(o, "warm_start_bound_frac", s.warm_start_bound_frac);
  set_option(o, "warm_start_slack_bound_push", s.warm_start_slack_bound_push);
  set_option(o, "warm_start_slack_bound_frac", s.warm_start_slack_bound_frac);
  set_option(o, "warm_start_mult_bound_push", s.warm_start_mult_bound_push);
  for (const auto& [k, v] : s.string_options) set_option(o, k, v);
  for (const auto& [k, v] : s.int_options) set_option(o, k, v);
  for (const auto& [k, v] : s.double_options) set_option(o, k, v);
}

/// Hands the HSL library `path` (hsl_library_for) to IPOPT's linear-solver loader, once per
/// process: IPOPT 3.11.9 has no option for the library's name and, when the solver's routines
/// are not loaded yet, loads "libhsl.so" itself (IpAlgBuilder.cpp). Loaded here by path, the
/// routines are in place and IPOPT's loader is not asked again. The loader keeps one library
/// for the whole process, so a second, different one is refused.
void load_hsl_library(const std::string& path) {
  static std::mutex m;
  static std::string loaded;
  std::lock_guard<std::mutex> lock(m);
  if (loaded == path) return;
  if (!loaded.empty())
    throw InputError(
        "ipopt.hsl_library", "\"" + path + "\"",
        "IPOPT's loader keeps one HSL library per process, and " + loaded + " is loaded");
  char msg[512] = {0};
  if (LSL_loadHSL(path.c_str(), msg, sizeof msg) != 0)
    throw InputError("ipopt.hsl_library", "\"" + path + "\"",
                     std::string("cannot be loaded by IPOPT's HSL loader: ") + msg);
  loaded = path;
}

void check_warm_start(const WarmStart& warm, int n, int m, bool& has_duals) {
  auto size_rule = [](std::size_t expected) { return "expected size " + std::to_string(expected); };
  if (warm.w.size() != static_cast<std::size_t>(n))
    throw InputError("warm_start.w", "size " + std::to_string(warm.w.size()), size_rule(n));
  has_duals = !warm.lambda.empty() || !warm.z_l.empty() || !warm.z_u.empty();
  if (!has_duals) return;
  if (warm.lambda.size() != static_cast<std::size_t>(m))
    throw InputError("warm_start.lambda", "size " + std::to_string(warm.lambda.size()),
                     size_rule(m));
  if (warm.z_l.size() != static_cast<std::size_t>(n))
    throw InputError("warm_start.z_l", "size " + std::to_string(warm.z_l.size()), size_rule(n));
  if (warm.z_u.size() != static_cast<std::size_t>(n))
    throw InputError("warm_start.z_u", "size " + std::to_string(warm.z_u.size()), size_rule(n));
}

}  // namespace

SolveResult solve(ocp::Nlp& nlp, const IpoptSettings& settings, const WarmStart* warm,
                  ProgressCallback progress) {
  settings.validate();
  // An HSL solver's library is found and checked before IPOPT starts (InputError naming it).
  const std::string hsl = hsl_library_for(settings.linear_solver, settings.hsl_library);
  single_threaded_blas();
  retained_heap();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  bool has_duals = false;
  if (warm != nullptr) check_warm_start(*warm, n, m, has_duals);
  const bool use_duals = has_duals && settings.warm_start;

  SolveResult result;
  result.history.reserve(static_cast<std::size_t>(std::min(settings.max_iter, 10000)) + 1);

  // Default mode: whole IPOPT runs are serialised, from the application's creation to its
  // destruction, because MUMPS frees its instance when the application is destroyed (dmumps_c
  // job -2): a teardown concurrent with another run double-freed inside MUMPS (found by ASan,
  // and a segfault of ConcurrentSolvesOnSeparateProblemsAgree). Declared before `app` so that
  // `app` is destroyed inside the lock on every path, exceptions included.
  // An HSL solver's solves are serialised whole as well: MA27 keeps state in COMMON blocks, and
  // nothing is known about the thread safety of a user's HSL build.
  std::unique_lock<std::mutex> whole_solve_lock(fallback_solve_mutex(), std::defer_lock);
  if (!mumps_calls_serialised() || !hsl.empty()) whole_solve_lock.lock();
  if (!hsl.empty()) load_hsl_library(hsl);
  // Own application per call (thread-safety); no console journal unless output is wanted.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
      new Ipopt::IpoptApplication(/*create_console_out=*/settings.print_level > 0);
  apply_settings(*app->Options(), settings, use_duals);
  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // "": no ipopt.opt file
  auto* tnlp_raw = new NlpTnlp(nlp, warm, use_duals, std::move(progress), result);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = tnlp_raw;

  const auto start = Clock::now();
  mumps_counters = MumpsCounters{};
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
  result.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  result.factorizations = mumps_counters.factorizations;
  result.linear_solves = mumps_counters.solves;
  result.factorization_time = mumps_counters.factorization_time;
  result.linear_solve_time = mumps_counters.solve_time;
  result.factorization_flops = mumps_counters.flops;
  result.estimated_factorization_flops = mumps_counters.estimated_flops;
  result.delayed_pivots = mumps_counters.delayed_pivots;
  if (tnlp_raw->error()) std::rethrow_exception(tnlp_raw->error());

  result.status = map_status(status);
  result.status_name = to_string(result.status);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) {
    result.iterations = stats->IterationCount();
    double kkt = 0.0;
    stats->Infeasibilities(result.dual_infeasibility, result.primal_infeasibility,
                           result.complementarity, kkt);
  } else if (!result.history.empty()) {
    result.iterations = result.history.back().iter;
    result.primal_infeasibility = result.history.back().inf_pr;
    result.dual_infeasibility = result.history.back().inf_du;
  }
  stats = nullptr;
  app = nullptr;  // the algorithm and its MUMPS instance go here, still inside the lock
  if (whole_solve_lock.owns_lock()) whole_solve_lock.unlock();
  if (!tnlp_raw->finalized() && result.w.empty()) {
    // IPOPT stopped before finalize_solution (invalid option or problem definition).
    result.w.assign(n, 0.0);
    if (warm != nullptr)
      result.w = warm->w;
    else
      nlp.initial_point(result.w);
  }
  if (result.g.size() != static_cast<std::size_t>(m)) {
    result.g.assign(m, 0.0);
    if (m > 0) nlp.constraints(result.w, true, result.g);
  }
  // Worst violated constraint, for failure reports.
  for (int i = 0; i < m; ++i) {
    const double v =
        std::max({tnlp_raw->g_lb()[i] - result.g[i], result.g[i] - tnlp_raw->g_ub()[i], 0.0});
    if (v > result.worst_constraint_violation) {
      result.worst_constraint_violation = v;
      result.worst_constraint = i;
    }
  }
  if (result.worst_constraint >= 0) {
    result.worst_constraint_name = nlp.constraint_name(result.worst_constraint);
    result.worst_constraint_value = result.g[result.worst_constraint];
  }
  return result;
}

}  // namespace awefarm::solver
