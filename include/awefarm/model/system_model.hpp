#pragma once
/// @file system_model.hpp
/// The multi-aircraft 6-DOF DAE of paper Sec. III (docs/model-formulation.md §1–§10): implicit
/// residual F(ẋ, x, u, z, θ, p) = 0 in non-minimal coordinates (Lagrangian translational dynamics
/// with Baumgarte-stabilised tether constraints, Euler equations, rotation-matrix kinematics with
/// orthonormality stabilisation), path constraints, quadrature integrands and outputs.
/// Every point function takes the concatenated vector [ẋ, x, u, z, θ, p] of layout() and is
/// templated on the scalar (instantiated for double and ad::Var).

#include <string>
#include <utility>
#include <vector>

#include "awefarm/ad/var.hpp"
#include "awefarm/model/architecture.hpp"
#include "awefarm/model/options.hpp"
#include "awefarm/model/variables.hpp"
#include "awefarm/physics/params.hpp"

namespace awefarm::model {

/// Physical parameters of one system (immutable).
struct SystemParams {
  physics::AircraftParams aircraft = physics::ap2();  ///< every kite (already upscaled)
  physics::TetherParams tether;
  physics::AtmosphereParams atmosphere;
  physics::WindParams wind;
  ModelOptions options;
  /// Physical switches for tests and simulation (all on in the OCP).
  bool aerodynamics = true, tether_drag = true, gravity = true;
  void validate() const;
};

/// Characteristic magnitudes used for default scales and constraint normalisation only.
struct ScalingHints {
  double l_t = 400.0;        ///< main-tether length [m]
  double l_s = 20.0;         ///< secondary-tether length [m]
  double airspeed = 30.0;    ///< [m/s]
  double loop_period = 3.0;  ///< [s]
  /// Wind speed of the reel-speed and integral scales [m/s]; 0: the model's wind.u_ref (at
  /// least 1 m/s; SystemModel::hints() reports the value it used).
  double wind_speed = 0.0;
};

/// How a path-constraint row depends on the phase (paper Sec. IV-C, eq. (17)).
enum class ConstraintPhase {
  always,      ///< lb ≤ g ≤ ub on the whole cycle
  no_overlap,  ///< g ≥ 0 on reel-out, then reversed (g ≤ 0) or dropped on reel-in
  reel_out,    ///< lb ≤ g ≤ ub on reel-out only (N ≥ 3 kites: the sector rows)
  reel_in,     ///< lb ≤ g ≤ ub on reel-in only (N ≥ 3 kites: outside the own sector)
};

struct ConstraintInfo {
  /// e.g. "stress10", "alpha_max21", "ellipse1", "no_overlap21"; N ≥ 3 kites: "sector_lo21",
  /// "sector_hi21" (reel-out), "sector_out21" (reel-in)
  std::string name;
  double lb, ub;
  ConstraintPhase phase = ConstraintPhase::always;
};

/// Named integrands for quadratures (docs/model-formulation.md §7, §8, §11.4).
enum Integrand : int {
  kPower = 0,       ///< P = λ10 l_t l̇_t [W]
  kInductionForce,  ///< F_t for the averaged induction model [N]
  kSweptArea,       ///< Σ_k ½ ρ(z_k) u∞(z_k)² b ‖q̇_k‖ [W/m = N/s]
  kBetaSquared,     ///< mean over kites of β² [rad²]
  kNumIntegrands
};

class SystemModel {
 public:
  /// @throws InputError if the parameters are invalid.
  SystemModel(Architecture arch, SystemParams params, ScalingHints hints = {});

  const Architecture& architecture() const { return arch_; }
  const SystemParams& params() const { return params_; }
  const VariableLayout& layout() const { return layout_; }
  const ScalingHints& hints() const { return hints_; }
  int num_residuals() const { return layout_.x.size() + layout_.z.size(); }
  /// Residual row names ("dynamics_translation10[0]", "dynamics_constraint21", ...).
  const std::vector<std::string>& residual_names() const { return residual_names_; }
  const std::vector<ConstraintInfo>& path_constraints() const { return constraints_; }
  const std::vector<std::string>& output_names() const { return output_names_; }
  /// Unit of each output, in the order of output_names() ("N", "m/s", "rad", "Pa", "W", "-").
  const std::vector<std::string>& output_units() const { return output_units_; }
  /// Characteristic tether tension [N]: 10 m_k g per kite. Scales the multipliers λ, the stress
  /// rows and the OCP's force integral (conditioning only).
  double tension_scale() const { return tension_scale_; }
  int num_invariants() const;

  template <class T>
  void residual(const T* in, T* out) const;
  template <class T>
  void path_constraint_values(const T* in, T* out) const;
  template <class T>
  void integrands(const T* in, T* out) const;
  /// Diagnostics (airspeed, α, β, tensions, ...), in the order of output_names().
  template <class T>
  void outputs(const T* in, T* out) const;
  /// C(x) (docs/model-formulation.md §5.6): per segment c_j and ċ_j, per kite the 9 entries of RᵀR
  /// − I.
  template <class T>
  void invariants(const T* in, T* out) const;
  /// Total mechanical energy T + V [J] (rods, kites incl. rotation, winch) for energy checks.
  template <class T>
  T mechanical_energy(const T* in) const;

  // Offsets (within x, u, z, θ, p) for direct access by the OCP and tests.
  struct Offsets {
    std::vector<int> q, dq, omega, r, delta;  ///< x, per node (−1 where absent)
    int l_t = -1, dl_t = -1;                  ///< x
    std::vector<int> f_fict, m_fict, ddelta;  ///< u, per node (−1 for non-kites)
    int ddl_t = -1;                           ///< u
    std::vector<int> lambda;                  ///< z, per node (segment above the ground)
    int diam_t = -1, l_s = -1, diam_s = -1, a = -1, radius = -1, elevation = -1, phi0 = -1;  ///< θ
    int gamma = -1;  ///< p (fictitious-force homotopy factor)
  };
  const Offsets& offsets() const { return off_; }

 private:
  Architecture arch_;
  SystemParams params_;
  ScalingHints hints_;
  VariableLayout layout_;
  Offsets off_;
  std::vector<std::string> residual_names_, output_names_, output_units_;
  std::vector<ConstraintInfo> constraints_;
  double tension_scale_ = 1;
};

#define AWEFARM_SYSTEM_MODEL_EXTERN(T)                                             \
  extern template void SystemModel::residual<T>(const T*, T*) const;               \
  extern template void SystemModel::path_constraint_values<T>(const T*, T*) const; \
  extern template void SystemModel::integrands<T>(const T*, T*) const;             \
  extern template void SystemModel::outputs<T>(const T*, T*) const;                \
  extern template void SystemModel::invariants<T>(const T*, T*) const;             \
  extern template T SystemModel::mechanical_energy<T>(const T*) const;
AWEFARM_SYSTEM_MODEL_EXTERN(double)
AWEFARM_SYSTEM_MODEL_EXTERN(ad::Var)
#undef AWEFARM_SYSTEM_MODEL_EXTERN

}  // namespace awefarm::model
