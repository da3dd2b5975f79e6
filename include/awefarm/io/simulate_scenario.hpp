#pragma once
/// @file simulate_scenario.hpp
/// Scenario file and result files of `awefarm simulate` (docs/simulation.md): a TOML scenario
/// (system, wind, tethers, compact initial state, controls, integration settings) → a model,
/// a consistent initial point and a control history; a trajectory → trajectory.csv / .json.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/model/model_functions.hpp"
#include "awefarm/model/system_model.hpp"
#include "awefarm/sim/initial_state.hpp"
#include "awefarm/sim/simulator.hpp"

namespace awefarm::io {

/// Physical controls of the scenario, the same for every kite: constant, or piecewise constant
/// on `times` (one entry per time in every non-empty vector).
struct ScenarioControls {
  bool tabulated = false;
  std::vector<double> times;                         ///< switching times [s] (tabulated only)
  std::vector<double> ddl_t;                         ///< reel acceleration [m/s²]
  std::vector<double> ddelta_a, ddelta_e, ddelta_r;  ///< deflection rates [rad/s]
};

/// A parsed `awefarm simulate` scenario. Tables and keys (defaults in brackets):
///   [system] architecture = "single"|"dual"|"multi" ["single"], kites = N (multi: 1..6), profile =
///   "paper"|"awebox2022"
///     ["paper"], span [5.5 m] (mass upscaled, paper Sec. III-A), aerodynamics, tether_drag,
///     gravity [true];
///   [wind] u_ref [10 m/s] (power law, z_ref = 100 m, paper);
///   [tether] diameter [0.004 m]; dual only: secondary_diameter [0.002 m], secondary_length
///     [20 m];
///   [initial] tether_length [400 m], elevation_deg [30], azimuth_deg [0], ground_speed
///     [0 m/s], heading_deg [0], reel_speed [0 m/s], angle_of_attack_deg [5], induction [0];
///     dual only: cone_angle_deg [70], loop_rate [1 rad/s], phase_deg [0];
///   [controls] kind = "constant"|"table" ["constant"]; ddl_t, ddelta_a, ddelta_e, ddelta_r
///     (numbers; for "table" arrays with one entry per element of `times`) [0];
///   [simulation] t_end [10 s], output_step [0.1 s], rtol [1e-6], atol [1e-6], max_steps
///     [20000], max_step [0 = none].
struct SimulateScenario {
  model::ArchitectureKind architecture = model::ArchitectureKind::single;
  int kites = 0;  ///< `system.kites` (architecture "multi": 1..6; docs/model-formulation.md §1.1)
  model::Profile profile = model::Profile::paper;
  double span = 5.5;
  bool aerodynamics = true, tether_drag = true, gravity = true;
  double u_ref = 10.0;
  sim::InitialState initial;
  ScenarioControls controls;
  sim::SimulationOptions options;

  SimulateScenario();
  /// Every rule of the scenario, with its key names. @throws InputError ("table.key = value:
  /// rule") for the first invalid value.
  void validate() const;
};

/// A SimulateScenario that passed SimulateScenario::validate(): the constructor runs the check
/// and the scenario cannot change afterwards, so it is checked once, where it is complete
/// (parse_simulate_scenario), and build_simulation takes it as it is.
class ValidatedSimulateScenario {
 public:
  /// @throws InputError naming the scenario key of the first rule `scenario` breaks.
  explicit ValidatedSimulateScenario(SimulateScenario scenario);
  const SimulateScenario& get() const { return scenario_; }
  const SimulateScenario* operator->() const { return &scenario_; }

 private:
  SimulateScenario scenario_;
};

/// @throws InputError for syntax errors, unknown keys, wrong types and invalid values.
ValidatedSimulateScenario parse_simulate_scenario(const std::string& toml_text,
                                                  const std::string& source);
ValidatedSimulateScenario load_simulate_scenario(const std::filesystem::path& path);

/// Everything a simulation needs, built from a scenario.
struct SimulationSetup {
  model::SystemModel model;
  model::ModelFunctions fns;
  std::vector<double> initial_point;  ///< consistent [ẋ, x, u, z, θ, p]
  sim::Controls controls;
};
/// Builds the model (upscaled aircraft, profile options), records its functions, builds the
/// consistent initial point (sim::initial_point) and the control history.
/// @throws InputError for invalid input, SolverError if (ẋ, z) cannot be solved at the start.
SimulationSetup build_simulation(const ValidatedSimulateScenario& scenario);

/// CSV with a header "time [s],q10[0] [m],...,lambda10 [N/m],tension10 [N],...,power [W],
/// energy [J]" and one row per sample.
std::string trajectory_csv(const model::SystemModel& model, const sim::Trajectory& traj);
/// JSON (schema "awefarm.simulate/1"): scenario, IDAS statistics, summary (final state,
/// extremes of tensions, airspeeds, mean power, worst invariants) and the CSV columns.
nlohmann::json trajectory_json(const SimulateScenario& s, const model::SystemModel& model,
                               const sim::Trajectory& traj);
/// A short human-readable summary of the run.
std::string simulation_summary(const SimulateScenario& s, const model::SystemModel& model,
                               const sim::Trajectory& traj);

}  // namespace awefarm::io
