#pragma once
/// @file options.hpp
/// Model options: the OPEN choices of docs/model-formulation.md §12 as named fields, grouped into
/// named profiles
/// (`paper`: the paper's wording where it says something, the 2022 awebox code otherwise;
/// `awebox2022`: the 2022 awebox code throughout). docs/model.md gives the argument for each.

#include <string>
#include <string_view>

#include "awefarm/physics/params.hpp"

namespace awefarm::model {

/// Tether mass/energy bookkeeping (docs/model-formulation.md §5.1 vs §5.8).
enum class TetherEnergy {
  head,  ///< awebox HEAD: m_j = ρAL with L = ‖q_n − q_p‖, gravity on every segment
  p22,   ///< awebox 2022: m_j = ρAℓ (length variable), no gravity on kite segments, winch mass
};
std::string_view to_string(TetherEnergy e);
TetherEnergy tether_energy_from_string(std::string_view s, std::string_view field);

/// Wing-span margin of the flight-cylinder ellipse (paper Sec. IV-B vs docs/model-formulation.md
/// §9.1).
enum class EllipseMargin {
  paper,   ///< R̂_y = R − b/2, R̂_z = R sin θe − b/2
  awebox,  ///< r = R − b, R̂_y = r, R̂_z = r sin θe
};
std::string_view to_string(EllipseMargin m);
EllipseMargin ellipse_margin_from_string(std::string_view s, std::string_view field);

/// Which force the averaged induction model balances (paper Sec. III-B vs docs/model-formulation.md
/// §8).
enum class InductionForce {
  main_tether,   ///< the paper: F_t = main-tether tension
  kite_tethers,  ///< awebox: Σ tensions of the segments ending at a kite
};
std::string_view to_string(InductionForce f);
InductionForce induction_force_from_string(std::string_view s, std::string_view field);

/// No-overlap half planes during reel-in (paper eq. (14) and OCP vs docs/model-formulation.md
/// §9.2).
enum class NoOverlapReelIn {
  reversed,  ///< the paper: −h_no ≥ 0 on (T_ro, T]
  dropped,   ///< awebox: the rows are relaxed during reel-in
};
std::string_view to_string(NoOverlapReelIn n);
NoOverlapReelIn no_overlap_reel_in_from_string(std::string_view s, std::string_view field);

/// The named option sets (docs/model.md): `paper` (the paper's wording where it says something,
/// the 2022 awebox code otherwise) and `awebox2022` (the 2022 awebox code throughout).
enum class Profile {
  paper,       ///< default
  awebox2022,  ///< induction on the kite tethers, awebox ellipse margin, no-overlap dropped on
               ///< reel-in, awebox rate limits
};
std::string_view to_string(Profile p);
Profile profile_from_string(std::string_view s, std::string_view field);

/// Bounds of the flight envelope and of the variables (paper Sec. IV-A, docs/model-formulation.md
/// §10).
struct EnvelopeBounds {
  double z_min = 100.0;                            ///< altitude of every node [m] (paper)
  double l_t_min = 10.0;                           ///< main-tether length [m]
  double l_t_max = 700.0;                          ///< [m] (paper)
  double dl_t_min = -30.0;                         ///< reel speed [m/s]
  double dl_t_max = 30.0;                          ///< [m/s]
  double ddl_t_max = 100.0;                        ///< |reel acceleration| [m/s²]
  double omega_max = 6.283185307179586;            ///< |ω_i| per body axis [rad/s]
  double rotation_max_angle = 1.5707963267948966;  ///< angle tether ↔ kite e3 ("yaw" type) [rad]
  double l_s_min = 0.01, l_s_max = 1000.0;         ///< secondary-tether length [m]
  double a_min = 0.0, a_max = 0.5;                 ///< induction factor [-] (paper)
  double radius_min = 5.0;                         ///< ground-circle radius R [m]
  double elevation_min = 0.08726646259971647;      ///< θe [rad] (5°)
  double elevation_max = 1.4835298641951802;       ///< θe [rad] (85°)
  double acceleration_max = 12 * 9.81;  ///< node acceleration limit [m/s²] (awebox 12 g)
  double airspeed_min = 10.0, airspeed_max = 32.0;  ///< airspeed limits [m/s] (AP2 settings)
  double anticollision_factor = 5.0;                ///< min. kite distance / b_ref [-] (awebox)
  double tether_force_min = 50.0,
         tether_force_max = 1800.0;  ///< kite-segment tension [N] (AP2 settings)
  /// Rated power of the generator [W]: the reel-out power λ10 l_t l̇_t ≤ rated_power at every
  /// point (docs/model-formulation.md §10); 0 (default): no limit.
  double rated_power = 0.0;
  void validate() const;
};

struct ModelOptions {
  Profile profile = Profile::paper;  ///< the profile these options started from
  physics::SideSlipSign beta_sign = physics::SideSlipSign::p22;
  TetherEnergy tether_energy = TetherEnergy::p22;
  double winch_mass =
      50.0;              ///< P22 ground-station mass m_gs [kg] (docs/model-formulation.md §5.8.4)
  double kappa = 1.0;    ///< Baumgarte constant κ of the tether constraints [1/s]
  double kappa_r = 1.0;  ///< orthonormality stabilisation κ_r of R [1/s]
  bool averaged_induction = true;  ///< a enters u_k = (1 − a) u∞ e_x − q̇ (paper Sec. III-B)
  InductionForce induction_force = InductionForce::main_tether;
  bool flight_cylinder = true;  ///< ellipse constraint on every node (paper Sec. IV-B)
  EllipseMargin ellipse_margin = EllipseMargin::paper;
  bool no_overlap = true;  ///< half-plane rows (M-AWES only)
  NoOverlapReelIn no_overlap_reel_in = NoOverlapReelIn::reversed;
  /// Optional envelope rows of awebox that the paper does not list (docs/model-formulation.md §10,
  /// §12.13).
  bool acceleration_limit = false;  ///< ‖q̈_i‖ ≤ acceleration_max on every node
  bool airspeed_limits = false;     ///< airspeed_min ≤ V_k ≤ airspeed_max
  bool anticollision = false;  ///< ‖q_a − q_b‖ ≥ anticollision_factor b_ref for kite pairs
  bool tether_stress = true;   ///< stress ≤ σ_max/SF on every segment (paper Sec. IV-A)
  bool tether_force_limits = false;  ///< F_min ≤ T ≤ F_max on the segments ending at a kite
  EnvelopeBounds bounds;

  /// The options of a named profile.
  static ModelOptions from_profile(Profile profile);
  void validate() const;
};

}  // namespace awefarm::model
