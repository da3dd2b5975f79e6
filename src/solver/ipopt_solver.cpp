// IPOPT-independent parts of the solver API: settings validation, status names, reports.
// (IPOPT itself is only touched in ipopt_adapter.cpp.)

#include "awefarm/solver/ipopt_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"

namespace awefarm::solver {

namespace {

constexpr EnumNames<LinearSolver, 8> kLinearSolvers{{{LinearSolver::mumps, "mumps"},
                                                     {LinearSolver::ma27, "ma27"},
                                                     {LinearSolver::ma57, "ma57"},
                                                     {LinearSolver::ma77, "ma77"},
                                                     {LinearSolver::ma86, "ma86"},
                                                     {LinearSolver::ma97, "ma97"},
                                                     {LinearSolver::pardiso, "pardiso"},
                                                     {LinearSolver::wsmp, "wsmp"}}};
constexpr EnumNames<MuStrategy, 2> kMuStrategies{
    {{MuStrategy::monotone, "monotone"}, {MuStrategy::adaptive, "adaptive"}}};
constexpr EnumNames<NlpScalingMethod, 4> kNlpScalingMethods{
    {{NlpScalingMethod::none, "none"},
     {NlpScalingMethod::gradient_based, "gradient-based"},
     {NlpScalingMethod::equilibration_based, "equilibration-based"},
     {NlpScalingMethod::user_scaling, "user-scaling"}}};

}  // namespace

std::string_view to_string(LinearSolver v) { return enum_name(kLinearSolvers, v); }
std::string_view to_string(MuStrategy v) { return enum_name(kMuStrategies, v); }
std::string_view to_string(NlpScalingMethod v) { return enum_name(kNlpScalingMethods, v); }
LinearSolver linear_solver_from_string(std::string_view s, std::string_view field) {
  return enum_from_name(kLinearSolvers, s, field);
}
MuStrategy mu_strategy_from_string(std::string_view s, std::string_view field) {
  return enum_from_name(kMuStrategies, s, field);
}
NlpScalingMethod nlp_scaling_method_from_string(std::string_view s, std::string_view field) {
  return enum_from_name(kNlpScalingMethods, s, field);
}

void IpoptSettings::validate() const {
  require(max_iter >= 0, "ipopt.max_iter", max_iter, "must be >= 0");
  require(max_cpu_time > 0, "ipopt.max_cpu_time", max_cpu_time, "must be > 0");
  require(tol > 0, "ipopt.tol", tol, "must be > 0");
  require(constr_viol_tol > 0, "ipopt.constr_viol_tol", constr_viol_tol, "must be > 0");
  require(dual_inf_tol > 0, "ipopt.dual_inf_tol", dual_inf_tol, "must be > 0");
  require(compl_inf_tol > 0, "ipopt.compl_inf_tol", compl_inf_tol, "must be > 0");
  require(acceptable_tol > 0, "ipopt.acceptable_tol", acceptable_tol, "must be > 0");
  require(acceptable_iter >= 0, "ipopt.acceptable_iter", acceptable_iter, "must be >= 0");
  require(acceptable_constr_viol_tol > 0, "ipopt.acceptable_constr_viol_tol",
          acceptable_constr_viol_tol, "must be > 0");
  require(acceptable_dual_inf_tol > 0, "ipopt.acceptable_dual_inf_tol", acceptable_dual_inf_tol,
          "must be > 0");
  require(acceptable_compl_inf_tol > 0, "ipopt.acceptable_compl_inf_tol", acceptable_compl_inf_tol,
          "must be > 0");
  require(mu_init > 0, "ipopt.mu_init", mu_init, "must be > 0");
  require(mu_target >= 0, "ipopt.mu_target", mu_target, "must be >= 0");
  require(print_level >= 0 && print_level <= 12, "ipopt.print_level", print_level,
          "must be in 0..12");
  require(warm_start_bound_push > 0, "ipopt.warm_start_bound_push", warm_start_bound_push,
          "must be > 0");
  require(warm_start_bound_frac > 0 && warm_start_bound_frac <= 0.5, "ipopt.warm_start_bound_frac",
          warm_start_bound_frac, "must be in (0, 0.5]");
  require(warm_start_slack_bound_push > 0, "ipopt.warm_start_slack_bound_push",
          warm_start_slack_bound_push, "must be > 0");
  require(warm_start_slack_bound_frac > 0 && warm_start_slack_bound_frac <= 0.5,
          "ipopt.warm_start_slack_bound_frac", warm_start_slack_bound_frac, "must be in (0, 0.5]");
  require(warm_start_mult_bound_push > 0, "ipopt.warm_start_mult_bound_push",
          warm_start_mult_bound_push, "must be > 0");
  require(bound_relax_factor >= 0, "ipopt.bound_relax_factor", bound_relax_factor, "must be >= 0");
  if (linear_solver != LinearSolver::mumps && !is_hsl_solver(linear_solver))
    throw InputError("ipopt.linear_solver", "\"" + std::string(to_string(linear_solver)) + "\"",
                     "not offered: must be one of mumps, ma27, ma57, ma86, ma97");
}

std::string to_string(SolveStatus status) {
  static constexpr std::array<std::string_view, 19> kNames = {
      "Solve_Succeeded",
      "Solved_To_Acceptable_Level",
      "Infeasible_Problem_Detected",
      "Search_Direction_Becomes_Too_Small",
      "Diverging_Iterates",
      "User_Requested_Stop",
      "Feasible_Point_Found",
      "Maximum_Iterations_Exceeded",
      "Restoration_Failed",
      "Error_In_Step_Computation",
      "Maximum_CpuTime_Exceeded",
      "Not_Enough_Degrees_Of_Freedom",
      "Invalid_Problem_Definition",
      "Invalid_Option",
      "Invalid_Number_Detected",
      "Unrecoverable_Exception",
      "NonIpopt_Exception_Thrown",
      "Insufficient_Memory",
      "Internal_Error",
  };
  const auto i = static_cast<std::size_t>(status);
  AWEFARM_DEMAND(i < kNames.size());
  return std::string(kNames[i]);
}

bool SolveResult::succeeded(bool allow_acceptable) const {
  return status == SolveStatus::kSolveSucceeded ||
         (allow_acceptable && status == SolveStatus::kSolvedToAcceptableLevel);
}

std::string SolveResult::brief_report() const {
  std::string s = fmt::format(
      "IPOPT {}: {} iterations, objective {:.10g}, inf_pr {:.2e}, inf_du {:.2e}, compl {:.2e}, "
      "time {:.3f} s ({:.3f} s in NLP callbacks, {:.3f} s in IPOPT)",
      status_name, iterations, objective, primal_infeasibility, dual_infeasibility, complementarity,
      wall_time, callback_times.total(), solver_time());
  if (worst_constraint >= 0)
    s += fmt::format("; worst constraint {} = {:.6g} (violation {:.2e})", worst_constraint_name,
                     worst_constraint_value, worst_constraint_violation);
  return s;
}

WarmStart warm_start_from(const SolveResult& result) {
  return WarmStart{result.w, result.lambda, result.z_l, result.z_u};
}

StageReport stage_report(const std::string& name, const SolveResult& r, bool allow_acceptable) {
  StageReport rep;
  rep.name = name;
  rep.status = r.status;
  rep.status_name = r.status_name;
  rep.succeeded = r.succeeded(allow_acceptable);
  rep.iterations = r.iterations;
  rep.wall_time = r.wall_time;
  rep.callback_time = r.callback_times.total();
  rep.factorizations = r.factorizations;
  rep.factorization_time = r.factorization_time;
  rep.linear_solves = r.linear_solves;
  rep.linear_solve_time = r.linear_solve_time;
  rep.factorization_flops = r.factorization_flops;
  rep.estimated_factorization_flops = r.estimated_factorization_flops;
  rep.delayed_pivots = r.delayed_pivots;
  rep.objective = r.objective;
  rep.primal_infeasibility = r.primal_infeasibility;
  rep.dual_infeasibility = r.dual_infeasibility;
  rep.worst_constraint = r.worst_constraint_name;
  rep.worst_violation = r.worst_constraint_violation;
  rep.history = r.history;
  return rep;
}

}  // namespace awefarm::solver
