#pragma once
/// @file powercurve_run.hpp
/// `awefarm powercurve` as a library function (docs/powercurve.md): the orbit re-optimised at
/// each wind speed u_ref, each a run of the run engine (runs/engine.hpp) warm-started from the
/// neighbouring converged speed: first the design point (the speed nearest the scenario's
/// u_ref), then outward both ways. Two modes: the flight cylinder fixed (R and θe of a design
/// point: a unit of a built farm) or free (the PD-optimal design at each speed). The curve is
/// combined with a wind resource into annual energy per unit, capacity factor and annual energy
/// per km² of the farm layout, beside a conventional farm.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "awefarm/runs/engine.hpp"
#include "awefarm/study/farm_study.hpp"
#include "awefarm/study/orbit.hpp"
#include "awefarm/study/power_curve.hpp"

namespace awefarm::drivers {

/// The predicted step's default iteration limit per stage: measured on case B's paper-grid
/// curve (docs/powercurve.md "Predicted step"), a step that needs more is cheaper handed to the
/// two steps.
inline constexpr int kPredictedMaxIter = 150;

struct PowercurveRequest {
  std::filesystem::path scenario;
  std::filesystem::path out = "awefarm-out/powercurve";
  std::string wind_speeds;  ///< FROM:TO:STEP [m/s] (required)
  /// The cylinder: "" (default: fixed if the scenario fixes R or --fixed-radius/--design is
  /// given, free otherwise) or "free".
  std::string radius;
  std::optional<double> fixed_radius;   ///< --fixed-radius R [m]
  std::optional<double> elevation_deg;  ///< --elevation θe [deg] (fixed mode)
  std::filesystem::path design;         ///< --design solution.json: R and θe of a design point
  std::filesystem::path site;  ///< --site: a farm scenario ([site], [farm] packing_density)
  int jobs = 0;
  bool resume = false;
  bool quiet = false;
  std::optional<int> intervals, max_iter;
  std::vector<std::string> overrides;  ///< KEY=VALUE (--set) for every point
  std::shared_ptr<runs::RunLauncher> launcher;
  /// Free cylinder: "off" (default) solves every point but the design point in the two steps;
  /// "secant" starts a point whose side has two operating points from their secant, watched,
  /// with the two steps as its fallback (docs/powercurve.md "Predicted step": measured, it saves
  /// iterations but ends on other points of the flat PD(R) valley, some lower than the two
  /// steps' by more than 1e-6, so it is not the default).
  std::string predictor = "off";
  /// The predicted step's iteration limit per stage (the smaller of this and the problem's
  /// max_iter; --predicted-max-iter).
  int predicted_max_iter = kPredictedMaxIter;
};

/// A predicted step is rejected if its PD is below this share of the secant's prediction of the
/// PD (the degenerate orbit has PD → 0) …
inline constexpr double kPredictedMinPdShare = 0.9;
/// … or its R above this multiple of the neighbour's R (the degenerate orbit has R → ∞).
inline constexpr double kPredictedMaxRadiusRatio = 1.5;

/// Whether a predicted step's point is kept (docs/powercurve.md "Predicted step"): converged
/// (not stopped at the degenerate orbit, not at the iteration limit), P̄ > 0, not failing its IDAS
/// verification, PD ≥ kPredictedMinPdShare × `predicted_pd` (if that is > 0) and
/// R ≤ kPredictedMaxRadiusRatio × `neighbour_radius`. Otherwise `reason` says why.
struct PredictedCheck {
  bool accepted = false;
  std::string reason;
};
PredictedCheck check_predicted(const study::PowerCurvePoint& point, double predicted_pd,
                               double neighbour_radius);

/// The predicted start of a speed u from the optima `near` (at u_near, the neighbour) and `far`
/// (at u_far) of its side: every primal variable in SI units (nlp_point.json's w_si: states,
/// controls, algebraic variables at every node, the period, R, θe, the diameters, a, …)
/// extrapolated along the secant (study::secant_extrapolate); the scales and scaling hints of
/// `near`, no multipliers (a primal start). @throws InputError for points of two structures.
study::NlpPoint predicted_start(const study::NlpPoint& near, double u_near,
                                const study::NlpPoint& far, double u_far, double u);

/// How the cylinder is set at each speed: `radius` "" (fixed if the scenario fixes R or a
/// fixed radius or design is given, free otherwise) or "free"; `design` a solution.json document
/// whose R and θe are fixed (`design_name` names it in messages).
struct PowercurveCylinder {
  std::string radius;
  std::optional<double> fixed_radius;   ///< R [m]
  std::optional<double> elevation_deg;  ///< θe [deg] (fixed mode)
  std::optional<nlohmann::json> design;
  std::string design_name;
};

/// A power curve's checked settings, shared by run_powercurve and the Python package.
struct PowercurvePlan {
  std::string name;         ///< the scenario's name
  std::string wind_speeds;  ///< FROM:TO:STEP as given
  std::vector<double> speeds;
  std::size_t design = 0;  ///< index of the design point (the speed nearest the scenario's u_ref)
  bool fixed_mode = false;
  std::optional<double> radius;         ///< fixed mode: R [m]
  std::optional<double> elevation_deg;  ///< fixed mode: θe [deg], given or the design point's
  double rated_power = 0;               ///< bounds.rated_power [W] (0: none)
  study::FarmStudyInput site;           ///< the wind resource and the packing density
  double resource_height = 0;           ///< where the resource is given [m]
  double z_ref = 0;                     ///< the scenario's reference height [m]
  double shear = 1;                     ///< u(z_ref) / u(resource_height) of the scenario's profile
  study::WindResource resource;         ///< the resource carried to z_ref
  /// The scenario keys of point i beside the user's: wind.u_ref and, in fixed mode,
  /// ocp.fixed_radius and (once known) ocp.fixed_elevation_deg.
  std::vector<std::pair<std::string, double>> point_keys(std::size_t i) const;
  /// Whether a point warm-started from `neighbour` is solved in two steps: with the cylinder
  /// free, a neighbour's optimum is far from feasible at the new speed, and a direct warm start
  /// falls into the degenerate orbit (R → ∞, P̄ → 0; docs/powercurve.md). So first the new
  /// speed on the neighbour's cylinder (R and θe fixed: start_keys), then the cylinder freed
  /// from there (point_keys).
  bool two_step(std::optional<std::size_t> neighbour) const {
    return !fixed_mode && neighbour.has_value();
  }
  /// The scenario keys of the first step of point i: point_keys(i) with the cylinder of the
  /// neighbour's orbit (`radius` [m], `elevation_deg`) fixed.
  std::vector<std::pair<std::string, double>> start_keys(std::size_t i, double radius,
                                                         double elevation_deg) const;
};

/// Checks everything of a power curve before anything is solved or written and fixes the
/// cylinder of `problem` in fixed mode. `site_text` is a farm scenario ([site.wind], [farm]
/// packing_density; "" = Weibull k 2, mean 7 m/s at 100 m).
/// @throws InputError with the option names (wind_speeds, radius, fixed_radius, elevation,
/// design) or the scenario's keys.
PowercurvePlan plan_powercurve(study::OrbitProblem& problem, const std::string& wind_speeds,
                               const PowercurveCylinder& cylinder, const std::string& site_text,
                               const std::string& site_source);

/// The powercurve.json document (schema awefarm.powercurve/1): `points[i]` is the point of
/// speed i if it was attempted (none: not solved because its side had ended); regions, the
/// curve, annual figures and the conventional comparison are derived here.
nlohmann::json powercurve_document(const PowercurvePlan& plan,
                                   std::vector<std::optional<study::PowerCurvePoint>> points,
                                   const std::string& scenario,
                                   const std::vector<std::string>& overrides);

/// powercurve.csv of a document's points.
std::string powercurve_csv(const nlohmann::json& doc);

/// Writes powercurve.json, powercurve.csv and (`figures`) the powercurve.* and resource.* figures
/// of `doc` into `out`, all or nothing (io::OutputDir); returns the paths.
std::vector<std::filesystem::path> write_powercurve_files(const nlohmann::json& doc,
                                                          const std::filesystem::path& out,
                                                          bool figures = true);

/// Returns 0 if the design point converged (the curve is written; points beyond its ends are
/// marked in the files), 3 if it did not, 128 + signal when interrupted.
/// @throws InputError (nothing written) for bad input.
int run_powercurve(const PowercurveRequest& request);

/// One point from its solution.json at wind speed `u` (a missing solution: status only).
study::PowerCurvePoint powercurve_point_from_solution(const nlohmann::json& solution, double u);

}  // namespace awefarm::drivers
