#pragma once
/// @file params.hpp
/// Immutable physical parameters of the environment, the aircraft and the tethers
/// (docs/physics.md; docs/model-formulation.md §2, §3, §4, §6). Plain aggregates (Ceres `Options`
/// style): build one, call `validate()`, then hand it around by `const&`. Every `validate()` throws
/// awefarm::InputError "field = value: rule" naming the offending field.

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "awefarm/core/error.hpp"

namespace awefarm::physics {

// ------------------------------------------------------------------------------------------------
// Options that appear in data files (enum <-> string, STYLE.md "Names")

/// Wind-shear profile (docs/model-formulation.md §2.2).
enum class WindModel {
  power,    ///< u_ref (z̃/z_ref)^c_f (paper eq. for u∞, used by the paper)
  log,      ///< u_ref log(z̃/z0)/log(z_ref/z0) (awebox 'log_wind')
  uniform,  ///< u_ref
};
std::string_view to_string(WindModel m);
/// Accepts "power", "log" (alias "log_wind"), "uniform"; throws InputError(field, ...) otherwise.
WindModel wind_model_from_string(std::string_view s, std::string_view field = "wind.model");

/// Sign of the side-slip input of the stability-derivative model (docs/model-formulation.md §3.5,
/// OPEN §12.8).
enum class SideSlipSign {
  head,  ///< β_in = −β (awebox HEAD, consistent with the control-frame derivatives)
  p22,   ///< β_in = +β (awebox 2022 code that produced the paper; the default)
};
std::string_view to_string(SideSlipSign s);
SideSlipSign side_slip_sign_from_string(std::string_view s,
                                        std::string_view field = "aero.beta_sign");

/// Which control-surface deflection limits bound δ (docs/model-formulation.md §3.8, OPEN §12.11).
enum class DeflectionLimitSet {
  data,          ///< aircraft data, [5, 10, 5]° for the AP2
  ap2_settings,  ///< awebox AP2 settings / author's scripts, [20, 30, 30]° (the default)
};
std::string_view to_string(DeflectionLimitSet s);
DeflectionLimitSet deflection_limit_set_from_string(
    std::string_view s, std::string_view field = "aircraft.control_surfaces.delta_limits");

// ------------------------------------------------------------------------------------------------
// Atmosphere and wind

/// International standard atmosphere, troposphere (docs/model-formulation.md §2.1; paper eq. for
/// ρ(z)).
struct AtmosphereParams {
  double g = 9.81;              ///< gravitational acceleration [m/s^2]
  double t_ref = 288.15;        ///< sea-level temperature T_0 [K]
  double rho_ref = 1.225;       ///< sea-level density ρ_0 [kg/m^3]
  double p_ref = 101325.0;      ///< sea-level pressure [Pa] (reference only)
  double lapse_rate = 6.5e-3;   ///< temperature lapse rate T_L = γ_air [K/m]
  double r_gas = 287.053;       ///< specific gas constant of air R [J/(kg K)]
  double mu_ref = 1.789e-5;     ///< sea-level dynamic viscosity [kg/(m s)]
  double c_sutherland = 120.0;  ///< Sutherland constant [K]

  /// Exponent g/(T_L R) − 1 of the density law [-] (= 4.257672866 for the defaults).
  double density_exponent() const { return g / (lapse_rate * r_gas) - 1.0; }
  /// @throws InputError for non-positive or non-finite constants ("atmosphere.<field>").
  void validate() const;
  bool operator==(const AtmosphereParams&) const = default;
};

/// Free-stream wind u_w(z) = u∞(z) e_x (docs/model-formulation.md §2.2).
struct WindParams {
  WindModel model = WindModel::power;  ///< paper: power law
  double u_ref = 10.0;    ///< reference wind speed at z_ref [m/s] (paper: OPEN, §12.1)
  double z_ref = 100.0;   ///< reference altitude [m] (paper: 100 m)
  double exp_ref = 0.15;  ///< power-law exponent c_f [-] (paper: 0.15)
  double z0 = 0.1;        ///< roughness length of the log law [m]
  /// Smoothing of |z|: z̃ = sqrt(z² + eps_z) [m^2] (docs/model-formulation.md §11.1; P22 1.0, HEAD
  /// 1e-8).
  double eps_z = 1.0;

  static constexpr double kEpsZHead = 1e-8;  ///< awebox HEAD smoothing [m^2]
  static constexpr double kEpsZP22 = 1.0;    ///< awebox 2022 smoothing [m^2]

  /// @throws InputError ("wind.<field>") for u_ref < 0, z_ref <= 0, z0 <= 0, eps_z <= 0, ...
  void validate() const;
  bool operator==(const WindParams&) const = default;
};

// ------------------------------------------------------------------------------------------------
// Aircraft

/// Outputs of the stability-derivative model, in the order of the force/moment vectors.
enum class AeroCoefficient { cx, cy, cz, cl, cm, cn };
inline constexpr int kNumAeroCoefficients = 6;
/// Inputs of the stability-derivative model (docs/model-formulation.md §3.5).
enum class AeroInput { one, alpha, beta, p, q, r, delta_a, delta_e, delta_r };
inline constexpr int kNumAeroInputs = 9;
/// "CX", "CY", "CZ", "Cl", "Cm", "Cn" (data-file names).
std::string_view to_string(AeroCoefficient c);
/// "0", "alpha", "beta", "p", "q", "r", "deltaa", "deltae", "deltar" (data-file names).
std::string_view to_string(AeroInput i);

/// Polynomial-in-α stability derivatives: coefficient C receives
/// input_i · Σ_k poly(C, i)[k] α^k for every input i with a non-empty list
/// (docs/model-formulation.md §3.5).
struct StabilityDerivatives {
  /// poly[C][i], indexed by AeroCoefficient and AeroInput; empty = input not listed.
  std::array<std::array<std::vector<double>, kNumAeroInputs>, kNumAeroCoefficients> poly;

  const std::vector<double>& operator()(AeroCoefficient c, AeroInput i) const {
    return poly[static_cast<int>(c)][static_cast<int>(i)];
  }
  std::vector<double>& operator()(AeroCoefficient c, AeroInput i) {
    return poly[static_cast<int>(c)][static_cast<int>(i)];
  }
  bool operator==(const StabilityDerivatives&) const = default;
};

/// A rigid aircraft with a 6-DOF stability-derivative aerodynamic model (docs/model-formulation.md
/// §3, §6). Data-file schema: data/aircraft/ap2.toml, docs/physics.md (read by
/// io/aircraft_file.hpp).
struct AircraftParams {
  std::string name;
  double b_ref = 0.0;  ///< wing span [m]
  double s_ref = 0.0;  ///< wing reference area [m^2]
  double c_ref = 0.0;  ///< reference chord [m]
  double m_k = 0.0;    ///< kite mass [kg]
  /// Reference mass of the upscaling law (paper Sec. III-A) [kg]; AP2: 36.5 (paper text).
  double m_ref_upscaling = 0.0;
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();  ///< inertia tensor, body frame [kg m^2]

  std::array<double, 3> delta_max_data{};      ///< deflection limits of the data [rad]
  std::array<double, 3> delta_max_settings{};  ///< AP2-settings deflection limits [rad]
  DeflectionLimitSet delta_limits = DeflectionLimitSet::ap2_settings;  ///< active set
  std::array<double, 3> ddelta_max{};  ///< deflection-rate limits [rad/s]

  double alpha_min = 0.0;  ///< lower bound of α (small-angle ratio) [rad]
  double alpha_max = 0.0;  ///< upper bound of α [rad]
  double beta_min = 0.0;   ///< lower bound of β [rad]
  double beta_max = 0.0;   ///< upper bound of β [rad]

  StabilityDerivatives stab;  ///< control-frame stability derivatives
  double moment_factor =
      1.0;  ///< weight of the δ terms of Cl, Cm, Cn [-] (docs/model-formulation.md §3.5)

  /// Active deflection limits [aileron, elevator, rudder] [rad] (docs/model-formulation.md §3.8).
  std::array<double, 3> delta_max() const {
    return delta_limits == DeflectionLimitSet::data ? delta_max_data : delta_max_settings;
  }
  /// Aspect ratio b_ref²/s_ref [-].
  double aspect_ratio() const { return b_ref * b_ref / s_ref; }

  /// @throws InputError ("aircraft.<table>.<key>") for a non-positive span, area, chord or mass,
  ///   a non-symmetric or non-positive-definite inertia, non-positive limits, an α/β box that does
  ///   not contain 0, or non-finite coefficients.
  void validate() const;
  bool operator==(const AircraftParams&) const = default;
};

/// Paper's upscaling exponent κ (paper Sec. III-A).
inline constexpr double kUpscalingExponent = 2.4;

/// Aircraft of span `b` built from `ref` by the paper's mass upscaling (paper Sec. III-A,
/// docs/model-formulation.md §6): constant aspect ratio AR = b_ref²/s_ref, c = b/AR, S = b²/AR,
/// m = m_ref (b/b_ref)^κ, J = J_ref (b/b_ref)^(κ+2). Aerodynamic coefficients and all limits are
/// unchanged. The result's m_ref_upscaling is its own mass.
/// @param ref   reference aircraft (validated here)
/// @param b     new span [m], > 0
/// @param kappa upscaling exponent κ [-] (paper: 2.4)
/// @param m_ref reference mass [kg]; default `ref.m_ref_upscaling` (AP2: 36.5, paper text; pass
///              `ref.m_k` = 36.8 for the awebox data value)
/// @param inertia_exponent J = J_ref (b/b_ref)^inertia_exponent; default κ + 2 (the paper).
///              The paper-era awebox code, when a span is overwritten without a mass and an
///              inertia, scales both with the wing area: κ = 2 and inertia_exponent = 2, from
///              m_ref = 36.8 kg (docs/notes/reading-study.md, "Stage 5").
/// @throws InputError for b <= 0, non-finite κ or inertia exponent, m_ref <= 0 or an invalid
///         `ref`.
AircraftParams upscale(const AircraftParams& ref, double b, double kappa = kUpscalingExponent,
                       std::optional<double> m_ref = {},
                       std::optional<double> inertia_exponent = {});

// ------------------------------------------------------------------------------------------------
// Tether

/// Tether material, drag and stress parameters (docs/model-formulation.md §4). Defaults: awebox AP2
/// settings / the author's 2022 scripts for ρ_t and C_D, the paper for the safety factor.
struct TetherParams {
  double rho = 1464.2254764454372;    ///< material density ρ_t [kg/m^3] (4.6 g/m at 2 mm)
  double cd = 1.2;                    ///< drag coefficient C_D,t [-]
  double max_stress = 3.6e9;          ///< σ_max [Pa]
  double stress_safety_factor = 3.0;  ///< SF [-] (paper: 3)
  int n_elements = 5;                 ///< drag elements per segment N_e ('multi' model)
  double diameter = 0.005;            ///< fixed value / initial guess of a diameter [m]
  double diameter_min = 1e-4;         ///< lower bound of the free diameters [m]
  double diameter_max = 0.1;          ///< upper bound of the free diameters [m]

  /// Admissible stress σ_max/SF [Pa].
  double allowed_stress() const { return max_stress / stress_safety_factor; }
  /// awebox's own defaults (ρ_t 970 kg/m³, C_D 1.0, SF 1.5; docs/model-formulation.md §4).
  static TetherParams awebox_defaults();
  /// @throws InputError ("tether.<field>") for non-positive density, diameter, stress, ...
  void validate() const;
  bool operator==(const TetherParams&) const = default;
};

// ------------------------------------------------------------------------------------------------
// Built-in data

/// The Ampyx AP2 (src/physics/ap2.cpp): the numbers of data/aircraft/ap2.toml as a struct, equal
/// to what io::parse_aircraft_toml reads from that file (tests/io/aircraft_file_test.cpp).
/// Aircraft data files are read by the io layer (io/aircraft_file.hpp).
const AircraftParams& ap2();

}  // namespace awefarm::physics
