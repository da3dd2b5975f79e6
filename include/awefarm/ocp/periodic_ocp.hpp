#pragma once
/// @file periodic_ocp.hpp
/// The periodic two-phase lift-mode OCP of paper Sec. IV-C (docs/ocp-formulation.md §1–§2),
/// transcribed by Radau collocation into a sparse NLP (ocp::Nlp).
///
/// Decision variables (scaled, v_SI = s ⊙ w):
///   globals: model θ, the phase durations T_ro and T_ri, and the three integrals I_E (energy),
///            I_F (reel-out tension integral), I_A (reel-out swept-area integral);
///   per interval k = 0..N−1: controls u_k (zero-order hold) and, at the collocation points
///            j = 1..d, states X_kj and algebraic variables Z_kj.
/// Radau's last point is the interval end, so the node state x_{k+1} is X_{k,d} itself and the
/// periodicity x(0) = x(T) is built in by x_0 ≡ X_{N−1,d} (no continuity or periodicity rows;
/// the Baumgarte-stabilised invariants then vanish on the periodic orbit, docs/model-formulation.md
/// §5.6). Constraints: the DAE at every collocation point with ẋ = (1/h_k) Σ_r C_rj X_kr; the
/// model's path constraints at every collocation point (the no-overlap rows with the phase rule of
/// paper eq. (14)); the integral definitions I = Σ_k h_k Σ_j b_j f_kj; the averaged induction
/// equality I_F/T − 4a(1 − a) I_A = 0 (paper Sec. III-B). Phase fixing: l̇_t ≥ 0 on reel-out, ≤ 0 on
/// reel-in, = 0 at the switch and at the cycle start (docs/ocp-formulation.md §1.7), at all
/// collocation points. Objective: −ρ_circle P̄/(π R²) (the paper's OCP objective, Sec. IV-C) or −P̄,
/// plus regularisation and, during the homotopy, tracking of a reference and fictitious inputs.
///
/// Every block of rows is one taped function evaluated at its points; the input of a tape is a
/// fixed sparse linear map of w (plus offsets), so Jacobian and Hessian follow exactly by the
/// chain rule with constant coefficients, assembled through precomputed index maps.

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "awefarm/model/flight_cylinder.hpp"
#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"
#include "awefarm/ocp/collocation.hpp"
#include "awefarm/ocp/nlp.hpp"
#include "awefarm/ocp/variable_index.hpp"

namespace awefarm::ocp {

enum class ObjectiveKind { power_density, average_power };
std::string to_string(ObjectiveKind k);
ObjectiveKind objective_kind_from_string(const std::string& s, const std::string& field);

struct OcpOptions {
  int n_intervals = 40;            ///< N (paper: 40 M-AWES, 100 S-AWES)
  int degree = 4;                  ///< Radau degree d (paper: 4)
  double reel_out_fraction = 0.5;  ///< n_ro = round(N f): "half a loop" (paper Sec. IV-B)
  ObjectiveKind objective = ObjectiveKind::power_density;
  double packing_density = model::kPaperPackingDensity;  ///< ρ_circle (paper eq. (1), (15))
  double phase_time_min = 0.05;                          ///< lower bound of T_ro and T_ri [s]
  double phase_time_max = 200.0;                         ///< upper bound of T_ro and T_ri [s]
  /// OpenMP threads for the point evaluations (0: all cores). Default 1: the evaluations take
  /// ~5 % of a solve, and idle OpenMP workers spin against MUMPS; parallel solves (table cases,
  /// sweep points) use the cores better.
  int threads = 1;
  /// Dynamics slacks (docs/solver.md, "Dynamics slacks"): one slack variable s per DAE row at
  /// every collocation point, appended after the transcription's own variables, entering the
  /// row as F − s = 0. A stage with StageSettings::slack_weight > 0 frees and penalises them
  /// (the homotopy's first stage: any guess within the bounds satisfies every DAE row with
  /// s = F at the guess); every other stage fixes them at 0, which is the problem without them.
  bool dynamics_slacks = false;
  void validate() const;
};

/// What a homotopy stage changes without rebuilding the NLP.
struct StageSettings {
  double gamma = 0.0;              ///< fictitious-input factor γ (model p)
  double power_weight = 1.0;       ///< weight of the power (density) term
  double tracking_weight = 0.0;    ///< weight of Σ (w − w_ref)² over states and algebraics
  double fictitious_weight = 1.0;  ///< weight of Σ b_j f_fict², m_fict² (scaled)
  double control_weight = 1e-2;  ///< weight of Σ deflection-rate² and reel-acceleration² (scaled)
  double beta_weight = 1.0;      ///< weight of the side-slip integral Σ b_j β²
  bool phase_fix = true;         ///< enforce the sign of l̇_t per phase
  bool induction = true;         ///< impose the averaged induction equality (else a is fixed)
  /// Average power instead of the problem's power density for this stage: with P̄ < 0 early in
  /// the homotopy, −ρP̄/(πR²) would reward R → ∞.
  bool power_instead_of_density = false;
  /// Hold the cylinder R and θe at their current values: before the power-density stage nothing
  /// prices R, and the interior-point barrier of the ellipse rows alone would push R → ∞.
  bool freeze_cylinder = false;
  /// Weight of the dynamics slacks' penalty Σ b_j s² / N (OcpOptions::dynamics_slacks); 0 fixes
  /// them at 0.
  double slack_weight = 0.0;
};

/// Bounds of path constraint `c` at a point of the reel-out (reel_in = false) or reel-in phase:
/// the model's bounds, except the no-overlap rows on reel-in, reversed (g ≤ 0, paper eq. (14))
/// or dropped as `options.no_overlap_reel_in` says, and the rows of one phase only (the sector
/// rows of N ≥ 3 kites, docs/model-formulation.md §9.2), free in the other phase. The one
/// implementation of that rule.
std::pair<double, double> path_constraint_bounds(const model::ConstraintInfo& c, bool reel_in,
                                                 const model::ModelOptions& options);

class PeriodicOcp final : public Nlp {
 public:
  PeriodicOcp(const model::SystemModel& model, const model::ModelFunctions& functions,
              OcpOptions options);
  ~PeriodicOcp() override;

  const model::SystemModel& model() const { return model_; }
  const OcpOptions& options() const { return opt_; }
  const Collocation& collocation() const { return coll_; }
  int n_reel_out() const { return n_ro_; }

  // ---- variable indices (into w) ----
  const VariableIndex& index() const { return index_; }
  int idx_x(int k, int j, int i) const { return index_.x(k, j, i); }  ///< X_kj, j = 1..d
  /// Node state x_k = X_{k−1,d} (x_0 = X_{N−1,d}).
  int idx_node_x(int k, int i) const { return index_.node_x(k, i); }
  int idx_z(int k, int j, int i) const { return index_.z(k, j, i); }
  int idx_u(int k, int i) const { return index_.u(k, i); }
  int idx_theta(int i) const { return index_.theta(i); }
  int idx_t_phase(int phase) const { return index_.t_phase(phase); }  ///< 0: T_ro, 1: T_ri
  /// 0: I_E [J], 1: I_F [N s], 2: I_A [N m] (VariableIndex::Integral).
  int idx_integral(int q) const { return index_.integral(q); }
  const std::vector<double>& scales() const { return scale_; }

  // ---- constraint sets ----
  /// A named set of constraint rows (in the style of ifopt's constraint sets): the DAE
  /// "collocation" rows, the model's "path" constraints, the "integrals" definitions and the
  /// "averaged_induction" equality. Each set owns its rows (indices into g, in the order they
  /// were built: per collocation point its DAE rows, then its path rows), with their names
  /// (constraint_name) and bounds. The rows are evaluated by taped blocks, one per point
  /// function and place, each owning its Jacobian and Hessian entries.
  struct ConstraintSetInfo {
    std::string name;
    std::vector<int> rows;
  };
  const std::vector<ConstraintSetInfo>& constraint_sets() const { return sets_; }
  /// The set named `name`. @throws std::out_of_range if there is none.
  const ConstraintSetInfo& constraint_set(const std::string& name) const;

  /// Time of collocation point (k, j) (j = 0: interval start) for phase durations (SI).
  double time(int k, int j, double t_ro, double t_ri) const;

  // ---- stage control (no rebuild) ----
  void set_stage(const StageSettings& s);
  const StageSettings& stage() const { return stage_.settings; }
  /// Reference for the tracking term (scaled w).
  void set_reference(std::vector<double> w_ref);
  /// Fixes θ component `theta_index` (a model::SystemModel::Offsets θ entry) at `value` (SI)
  /// through its bounds, and moves the initial point there.
  void fix_theta(int theta_index, double value);
  /// θ component `theta_index` of w in SI units.
  double theta_si(std::span<const double> w, int theta_index) const {
    return w[idx_theta(theta_index)] * scale_[idx_theta(theta_index)];
  }
  /// Initial point (scaled w).
  void set_initial_point(std::vector<double> w0);
  /// Number of dynamics slacks (OcpOptions::dynamics_slacks; 0 without them). They are the last
  /// variables of w, per collocation point (k, j) the model's residuals in order.
  int num_slacks() const { return n_slack_; }
  /// `w` with the dynamics slacks set to the DAE residuals at w under the current stage (its γ),
  /// so that every collocation row holds there, or (`zero`) set to 0. Without slacks: `w`.
  std::vector<double> with_residuals_in_slacks(std::vector<double> w, bool zero = false);
  const std::vector<double>& initial_point_ref() const { return w0_; }

  // ---- Nlp ----
  int num_variables() const override { return n_w_; }
  int num_constraints() const override { return n_g_; }
  void bounds(std::span<double> w_lb, std::span<double> w_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override;
  void initial_point(std::span<double> w) const override;
  double objective(std::span<const double> w, bool new_w) override;
  void gradient(std::span<const double> w, bool new_w, std::span<double> grad) override;
  void constraints(std::span<const double> w, bool new_w, std::span<double> g) override;
  const TripletPattern& jacobian_pattern() const override { return jac_pattern_; }
  void jacobian(std::span<const double> w, bool new_w, std::span<double> values) override;
  const TripletPattern& hessian_pattern() const override { return hess_pattern_; }
  void hessian(std::span<const double> w, bool new_w, double sigma, std::span<const double> lambda,
               bool new_lambda, std::span<double> values) override;
  std::string variable_name(int i) const override;
  std::string constraint_name(int i) const override;

  /// A point of this transcription (scaled w) from a solution `w_from` of `from`, another grid
  /// of the same model (mesh refinement): states from `from`'s collocation polynomials and
  /// algebraics from the polynomial through its collocation points, both at the same
  /// phase-normalised time; controls piecewise constant (the source interval containing the
  /// target interval's midpoint); θ, phase durations and integrals copied. SI values are
  /// carried across, so the two scalings may differ.
  /// @throws std::invalid_argument if the models' variable sizes differ.
  std::vector<double> resample_from(const PeriodicOcp& from, std::span<const double> w_from) const;

  /// IPOPT-convention multipliers of this transcription: λ per constraint row, z_L and z_U per
  /// variable (scaled variables).
  struct Duals {
    std::vector<double> lambda, z_l, z_u;
  };
  /// The multipliers of a solution of `from` (another grid of the same model) carried to this
  /// grid alongside resample_from (mesh refinement). Multipliers of quantities at a collocation
  /// point (DAE and path rows, bounds of X_kj and Z_kj) are quadrature-weighted densities,
  /// λ_kj ≈ h_k b_j p(t_kj) (docs/solver.md): they are divided by h b_j on `from`'s grid,
  /// interpolated at the same phase-normalised time (DAE rows: the polynomial through the
  /// source interval's collocation points; path rows and bounds, whose sign and activity can
  /// change: the nearest source point) and multiplied by this grid's h b_j; control bounds by
  /// h alike (piecewise constant, the interval holding the midpoint); the rows and bounds of
  /// θ, phase durations and integrals copied (bound multipliers in SI units).
  /// @throws std::invalid_argument if the models' sizes differ or a vector has the wrong size.
  Duals resample_duals_from(const PeriodicOcp& from, std::span<const double> lambda_from,
                            std::span<const double> z_l_from,
                            std::span<const double> z_u_from) const;

  /// The multipliers of a solution of `from` (the same model structure and grid under other
  /// scales: other scaling hints, e.g. a neighbouring wind speed) in this transcription's
  /// scaling. A row's multiplier changes with the ratio of the rows' normalisations and the
  /// objective's, a bound multiplier with the ratio of the variable scales and the objective's
  /// (the multipliers of the unscaled problem are invariant). The row ratios are read off the
  /// two Jacobians at the same SI point (each row's largest entry), the objective's off the
  /// gradient's energy-integral entry (a term only the power (density) objective has). Both
  /// transcriptions are evaluated, so both are non-const; call it before solving.
  /// @throws std::invalid_argument if the sizes or Jacobian patterns differ.
  Duals rescale_duals_from(PeriodicOcp& from, std::span<const double> w_si,
                           std::span<const double> lambda_from, std::span<const double> z_l_from,
                           std::span<const double> z_u_from);

  /// The point vector [ẋ, x, u, z, θ, p] (SI) of collocation point (k, j ≥ 1) at w.
  std::vector<double> point(std::span<const double> w, int k, int j) const;
  /// Power term parts at w: average power [W], period [s], PD [W/m²].
  struct Summary {
    double average_power = 0, period = 0, t_ro = 0, t_ri = 0, power_density = 0;
    double induction_force = 0, swept_area = 0;  ///< I_F/T [N], I_A [N m]
  };
  Summary summary(std::span<const double> w) const;

 private:
  /// One taped point function at one place of the NLP (src/ocp/periodic_ocp_block.hpp).
  struct Block;
  /// The stage state: the settings, the tracking reference and the per-variable weights of the
  /// quadratic terms (tracking, regularisation) they give.
  struct StageState {
    StageSettings settings;
    std::vector<double> w_ref, weights;
  };
  /// Appends a row to set `set` (index into sets_); returns its index in g.
  int add_row(int set, std::string name, double lb, double ub);

  void build_variables();
  void build_blocks();
  void build_patterns();
  void evaluate_first_order(std::span<const double> w);
  double objective_weight(int group) const;
  ad::Workspace& workspace(int tape);

  const model::SystemModel& model_;
  const model::ModelFunctions& fn_;
  OcpOptions opt_;
  Collocation coll_;
  int n_ro_ = 0;
  int nx_, nu_, nz_, nth_, np_;
  VariableIndex index_;
  int n_w_ = 0, n_g_ = 0;
  int off_glob_ = 0;
  int induction_row_ = -1;  ///< the row of the averaged induction equality
  std::vector<ConstraintSetInfo> sets_;
  std::vector<double> scale_, w_lb_, w_ub_, g_lb_, g_ub_, w0_;
  std::vector<std::string> g_names_;
  std::vector<int> no_overlap_rows_, no_overlap_reel_in_, no_overlap_cons_;
  std::vector<int>
      dl_t_vars_;  ///< (variable, phase code) pairs flattened: phase code in dl_t_code_
  std::vector<int> dl_t_code_;              ///< 0 reel-out ≥ 0, 1 reel-in ≤ 0, 2 = 0
  std::vector<int> diag_fict_, diag_ctrl_;  ///< variable indices of regularised controls
  int n_slack_ = 0;                         ///< dynamics slacks (the last variables of w)
  std::vector<int> slack_row_, slack_jac_;  ///< per slack: its collocation row, Jacobian entry
  StageState stage_;
  std::vector<std::unique_ptr<Block>> blocks_;
  std::vector<ad::Function> tapes_;  ///< owned derived tapes (collocation, quadrature, global)
  std::vector<std::vector<ad::Workspace>> workspaces_;  ///< [thread][tape]
  int threads_ = 1;
  TripletPattern jac_pattern_, hess_pattern_;
  // caches
  std::vector<double> w_cache_, g_cache_, jac_cache_, grad_cache_;
  double f_cache_ = 0;
  bool cache_valid_ = false;
  std::vector<int> grad_diag_;  ///< Hessian indices of the diagonal (for quadratic terms)
};

}  // namespace awefarm::ocp
