// PeriodicOcp: construction, the options and names, the no-overlap phase rule, the stage
// control and the NLP bounds. The rest of the transcription, by responsibility:
//   periodic_ocp_variables.cpp  the variables w: scales, bounds, phase fixing, names
//   point_tapes.cpp             the taped point functions (DAE, path, quadrature, global)
//   periodic_ocp_blocks.cpp     the constraint sets and blocks, their rows, sparsity patterns
//   periodic_ocp_eval.cpp       objective, constraints and derivatives (the Nlp callbacks)
//   periodic_ocp_resample.cpp   primal and dual points carried to another grid (warm start)
//   periodic_ocp_report.cpp     points, times and the summary of a solution
#include "awefarm/ocp/periodic_ocp.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"
#include "awefarm/ocp/intervals.hpp"
#include "periodic_ocp_block.hpp"

namespace awefarm::ocp {

using namespace detail;

namespace {
constexpr EnumNames<ObjectiveKind, 2> kObjectiveKinds{
    {{ObjectiveKind::power_density, "power_density"},
     {ObjectiveKind::average_power, "average_power"}}};
}  // namespace

std::string to_string(ObjectiveKind k) { return std::string(enum_name(kObjectiveKinds, k)); }
ObjectiveKind objective_kind_from_string(const std::string& s, const std::string& field) {
  return enum_from_name(kObjectiveKinds, s, field);
}

std::pair<double, double> path_constraint_bounds(const model::ConstraintInfo& c, bool reel_in,
                                                 const model::ModelOptions& options) {
  if (c.phase == model::ConstraintPhase::no_overlap && reel_in)
    return {-kInf, options.no_overlap_reel_in == model::NoOverlapReelIn::reversed ? 0.0 : kInf};
  if ((c.phase == model::ConstraintPhase::reel_out && reel_in) ||
      (c.phase == model::ConstraintPhase::reel_in && !reel_in))
    return {-kInf, kInf};  // the other phase's row (N ≥ 3 kites)
  return {c.lb, c.ub};
}

void OcpOptions::validate() const {
  require_interval_count(n_intervals, "ocp.n_intervals");
  require(degree >= 1 && degree <= Collocation::kMaxDegree, "ocp.degree", degree,
          "must be in [1, 9]");
  require(reel_out_fraction > 0 && reel_out_fraction < 1, "ocp.reel_out_fraction",
          reel_out_fraction, "must be in (0, 1)");
  require(packing_density > 0 && packing_density <= 1, "ocp.packing_density", packing_density,
          "must be in (0, 1]");
  require(phase_time_min > 0, "ocp.phase_time_min", phase_time_min, "must be > 0 [s]");
  require(phase_time_max > phase_time_min, "ocp.phase_time_max", phase_time_max,
          "must be > ocp.phase_time_min");
  require(threads >= 0, "ocp.threads", threads, "must be >= 0");
}

PeriodicOcp::~PeriodicOcp() = default;

PeriodicOcp::PeriodicOcp(const model::SystemModel& model, const model::ModelFunctions& functions,
                         OcpOptions options)
    : model_(model), fn_(functions), opt_(options), coll_(options.degree) {
  opt_.validate();
  const auto& L = model_.layout();
  nx_ = L.x.size();
  nu_ = L.u.size();
  nz_ = L.z.size();
  nth_ = L.theta.size();
  np_ = L.p.size();
  n_ro_ = static_cast<int>(std::lround(opt_.n_intervals * opt_.reel_out_fraction));
  require(n_ro_ >= 1 && n_ro_ < opt_.n_intervals, "ocp.reel_out_fraction", opt_.reel_out_fraction,
          "must leave at least one interval in each phase");
  build_variables();
  build_blocks();
  build_patterns();
  // One workspace per (thread, tape): evaluation is allocation-free and thread-safe.
  threads_ = opt_.threads > 0 ? opt_.threads : omp_get_max_threads();
  const int threads = threads_;
  const ad::Function* tapes[4] = {&tapes_[0], &tapes_[1], &tapes_[2], &tapes_[3]};
  workspaces_.resize(threads);
  for (auto& per_thread : workspaces_)
    for (const auto* f : tapes) per_thread.push_back(f->make_workspace());
  set_stage(StageSettings{});
}

const PeriodicOcp::ConstraintSetInfo& PeriodicOcp::constraint_set(const std::string& name) const {
  for (const auto& c : sets_)
    if (c.name == name) return c;
  throw std::out_of_range("PeriodicOcp: no constraint set \"" + name + "\"");
}

// ------------------------------------------------------------------------------------------
// Stage control

void PeriodicOcp::set_stage(const StageSettings& s) {
  stage_.settings = s;
  for (auto& b : blocks_)
    if (b->gamma_input >= 0) b->offset[b->gamma_input] = s.gamma;
  // Quadratic weights per variable: tracking on X and Z, regularisation of controls.
  const int N = opt_.n_intervals, d = opt_.degree;
  stage_.weights.assign(n_w_, 0.0);
  const auto& bq = coll_.quadrature_weights();
  const double nn = static_cast<double>(N) * model_.architecture().num_nodes();
  for (int k = 0; k < N; ++k)
    for (int j = 1; j <= d; ++j) {
      for (int i = 0; i < nx_; ++i)
        stage_.weights[idx_x(k, j, i)] = s.tracking_weight * bq(j - 1) / nn;
      for (int i = 0; i < nz_; ++i)
        stage_.weights[idx_z(k, j, i)] = s.tracking_weight * bq(j - 1) / nn;
    }
  const double nk = static_cast<double>(N) * model_.architecture().num_kites();
  for (int i : diag_fict_) stage_.weights[i] = s.fictitious_weight / nk;
  // Dynamics slacks, per collocation point (k, j) the model's residuals: Σ b_j s² / N.
  const int nr = model_.num_residuals();
  for (int e = 0; e < n_slack_; ++e)
    stage_.weights[n_w_ - n_slack_ + e] = s.slack_weight * bq(e / nr % d) / N;
  for (int i : diag_ctrl_) stage_.weights[i] = s.control_weight / nk;
  cache_valid_ = false;
}

void PeriodicOcp::set_reference(std::vector<double> w_ref) {
  AWEFARM_DEMAND(static_cast<int>(w_ref.size()) == n_w_);
  stage_.w_ref = std::move(w_ref);
  // Controls regularise towards zero, whatever the reference.
  for (int i : diag_fict_) stage_.w_ref[i] = 0.0;
  for (int i : diag_ctrl_) stage_.w_ref[i] = 0.0;
  for (int i = n_w_ - n_slack_; i < n_w_; ++i) stage_.w_ref[i] = 0.0;
  cache_valid_ = false;
}

std::vector<double> PeriodicOcp::with_residuals_in_slacks(std::vector<double> w, bool zero) {
  AWEFARM_DEMAND(static_cast<int>(w.size()) == n_w_);
  if (n_slack_ == 0) return w;
  if (zero) {
    std::fill(w.end() - n_slack_, w.end(), 0.0);
    return w;
  }
  // g = F − s is linear in s: s + g is the residual F.
  evaluate_first_order(w);
  for (int e = 0, i = n_w_ - n_slack_; e < n_slack_; ++e, ++i) w[i] += g_cache_[slack_row_[e]];
  return w;
}

void PeriodicOcp::fix_theta(int theta_index, double value) {
  AWEFARM_DEMAND(theta_index >= 0 && theta_index < nth_);
  const int i = idx_theta(theta_index);
  w_lb_[i] = w_ub_[i] = value / scale_[i];
  w0_[i] = value / scale_[i];
}

void PeriodicOcp::set_initial_point(std::vector<double> w0) {
  AWEFARM_DEMAND(static_cast<int>(w0.size()) == n_w_);
  w0_ = std::move(w0);
}

double PeriodicOcp::objective_weight(int group) const {
  switch (group) {
    case kGroupPowerDensity:
      return opt_.objective == ObjectiveKind::power_density &&
                     !stage_.settings.power_instead_of_density
                 ? stage_.settings.power_weight
                 : 0.0;
    case kGroupPower:
      return opt_.objective == ObjectiveKind::average_power ||
                     stage_.settings.power_instead_of_density
                 ? stage_.settings.power_weight
                 : 0.0;
    case kGroupBeta:
      return stage_.settings.beta_weight;
    default:
      return 0.0;
  }
}

// ------------------------------------------------------------------------------------------
// Bounds and initial point (the Nlp)

void PeriodicOcp::bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
                         std::span<double> g_ub) const {
  std::copy(w_lb_.begin(), w_lb_.end(), w_lb.begin());
  std::copy(w_ub_.begin(), w_ub_.end(), w_ub.begin());
  std::copy(g_lb_.begin(), g_lb_.end(), g_lb.begin());
  std::copy(g_ub_.begin(), g_ub_.end(), g_ub.begin());
  if (stage_.settings.phase_fix) {
    for (std::size_t e = 0; e < dl_t_vars_.size(); ++e) {
      const int i = dl_t_vars_[e];
      if (dl_t_code_[e] == 0) w_lb[i] = std::max(w_lb[i], 0.0);
      if (dl_t_code_[e] == 1) w_ub[i] = std::min(w_ub[i], 0.0);
      if (dl_t_code_[e] == 2) w_lb[i] = w_ub[i] = 0.0;
    }
  }
  // No-overlap rows during reel-in: reversed (paper eq. (14)) or dropped (awebox).
  const auto& cons = model_.path_constraints();
  for (std::size_t e = 0; e < no_overlap_rows_.size(); ++e) {
    if (!no_overlap_reel_in_[e]) continue;
    const int r = no_overlap_rows_[e];
    const auto [lb, ub] =
        path_constraint_bounds(cons[no_overlap_cons_[e]], true, model_.params().options);
    g_lb[r] = lb;
    g_ub[r] = ub;
  }
  if (stage_.settings.freeze_cylinder) {
    for (int r : {idx_theta(model_.offsets().radius), idx_theta(model_.offsets().elevation)})
      w_lb[r] = w_ub[r] = w0_[r];
  }
  if (stage_.settings.slack_weight == 0.0)
    for (int i = n_w_ - n_slack_; i < n_w_; ++i) w_lb[i] = w_ub[i] = 0.0;
  if (!stage_.settings.induction) {
    const int a = idx_theta(model_.offsets().a);
    w_lb[a] = w_ub[a] = w0_[a];
    g_lb[induction_row_] = -kInf;
    g_ub[induction_row_] = kInf;
  }
}

void PeriodicOcp::initial_point(std::span<double> w) const {
  std::copy(w0_.begin(), w0_.end(), w.begin());
}

}  // namespace awefarm::ocp
