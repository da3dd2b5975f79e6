// Scenario files of `awefarm solve`: parsing, defaults, overrides and bad input.
#include "awefarm/io/orbit_scenario.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "awefarm/core/error.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/scenario_overrides.hpp"
#include "awefarm/io/scenario_text.hpp"
#include "awefarm/plot/orbit_figures.hpp"
#include "awefarm/study/paper_cases.hpp"
#include "temp_dir.hpp"

namespace {

using awefarm::InputError;
using awefarm::io::parse_orbit_scenario;
constexpr double kDeg = std::numbers::pi / 180;

std::string error_of(const std::string& toml) {
  try {
    (void)parse_orbit_scenario(toml, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(OrbitScenario, EmptyFileGivesTheLibraryDefaults) {
  const auto p = parse_orbit_scenario("", "empty.toml");
  const awefarm::study::OrbitProblem d;
  EXPECT_EQ(p.name, d.name);
  EXPECT_EQ(p.architecture, awefarm::model::ArchitectureKind::single);
  EXPECT_EQ(p.system.options.profile, awefarm::model::Profile::paper);
  EXPECT_DOUBLE_EQ(p.span, d.span);
  EXPECT_DOUBLE_EQ(p.upscaling_exponent, d.upscaling_exponent);
  EXPECT_FALSE(p.reference_mass.has_value());
  EXPECT_FALSE(p.inertia_exponent.has_value());
  EXPECT_EQ(p.system.wind, d.system.wind);
  EXPECT_EQ(p.system.tether, d.system.tether);
  EXPECT_EQ(p.system.aircraft, d.system.aircraft);
  EXPECT_EQ(p.system.options.flight_cylinder, d.system.options.flight_cylinder);
  EXPECT_EQ(p.system.options.averaged_induction, d.system.options.averaged_induction);
  EXPECT_DOUBLE_EQ(p.system.options.bounds.omega_max, d.system.options.bounds.omega_max);
  EXPECT_DOUBLE_EQ(p.system.options.bounds.elevation_min, d.system.options.bounds.elevation_min);
  EXPECT_EQ(p.ocp.n_intervals, d.ocp.n_intervals);
  EXPECT_EQ(p.ocp.degree, d.ocp.degree);
  EXPECT_EQ(p.ocp.objective, d.ocp.objective);
  EXPECT_DOUBLE_EQ(p.guess.l_t, d.guess.l_t);
  EXPECT_DOUBLE_EQ(p.guess.elevation, d.guess.elevation);
  EXPECT_DOUBLE_EQ(p.guess.diam_t, d.guess.diam_t);
  EXPECT_FALSE(p.fixed_radius.has_value());
  EXPECT_FALSE(p.fixed_elevation.has_value());
  EXPECT_EQ(p.max_iter, d.max_iter);
}

TEST(OrbitScenario, EveryTableIsRead) {
  const auto p = parse_orbit_scenario(R"(
[system]
name = "case_b"
architecture = "dual"
profile = "awebox2022"
[aircraft]
span = 26.0
upscaling_exponent = 2.2
reference_mass = 36.8
inertia_exponent = 2.0
delta_limits = "data"
[wind]
model = "log"
u_ref = 7
z_ref = 10.0
exponent = 0.1
z0 = 0.2
[tether]
density = 970.0
cd = 1.0
safety_factor = 1.5
diameter = 0.006
[model]
averaged_induction = true
flight_cylinder = true
no_overlap = true
ellipse_margin = "paper"
induction_force = "main_tether"
no_overlap_reel_in = "reversed"
tether_energy = "head"
kappa = 10.0
beta_sign = "head"
[bounds]
z_min = 50
l_t_min = 20
l_t_max = 800
dl_t_min = -10
dl_t_max = 12
ddl_t_max = 20
omega_max_deg = 360
rotation_max_angle_deg = 90
l_s_min = 1
l_s_max = 200
a_min = 0.0
a_max = 0.4
radius_min = 10
elevation_min_deg = 10
elevation_max_deg = 70
[ocp]
n_intervals = 30
degree = 3
reel_out_fraction = 0.6
objective = "power_density"
packing_density = 0.8
phase_time_min = 0.5
phase_time_max = 50
fixed_radius = 30.4
fixed_elevation_deg = 40
fixed_tether_diameter = true
threads = 2
[guess]
l_t = 500
elevation_deg = 40
cone_deg = 20
l_s = 50
groundspeed = 40
clockwise = false
radius = 80
induction = 0.2
diam_t = 0.007
diam_s = 0.004
[solver]
max_iter = 77
)");
  EXPECT_EQ(p.name, "case_b");
  EXPECT_EQ(p.architecture, awefarm::model::ArchitectureKind::dual);
  EXPECT_EQ(p.system.options.profile, awefarm::model::Profile::awebox2022);
  EXPECT_DOUBLE_EQ(p.span, 26.0);
  EXPECT_DOUBLE_EQ(p.upscaling_exponent, 2.2);
  EXPECT_DOUBLE_EQ(*p.reference_mass, 36.8);
  EXPECT_DOUBLE_EQ(*p.inertia_exponent, 2.0);
  EXPECT_EQ(p.system.aircraft.delta_limits, awefarm::physics::DeflectionLimitSet::data);
  EXPECT_EQ(p.system.wind.model, awefarm::physics::WindModel::log);
  EXPECT_DOUBLE_EQ(p.system.wind.u_ref, 7);
  EXPECT_DOUBLE_EQ(p.system.wind.z_ref, 10);
  EXPECT_DOUBLE_EQ(p.system.wind.exp_ref, 0.1);
  EXPECT_DOUBLE_EQ(p.system.wind.z0, 0.2);
  EXPECT_DOUBLE_EQ(p.system.tether.rho, 970);
  EXPECT_DOUBLE_EQ(p.system.tether.cd, 1.0);
  EXPECT_DOUBLE_EQ(p.system.tether.stress_safety_factor, 1.5);
  EXPECT_DOUBLE_EQ(p.system.tether.diameter, 0.006);
  const auto& o = p.system.options;
  // Explicit keys override the profile's choices.
  EXPECT_EQ(o.ellipse_margin, awefarm::model::EllipseMargin::paper);
  EXPECT_EQ(o.induction_force, awefarm::model::InductionForce::main_tether);
  EXPECT_EQ(o.no_overlap_reel_in, awefarm::model::NoOverlapReelIn::reversed);
  EXPECT_EQ(o.tether_energy, awefarm::model::TetherEnergy::head);
  EXPECT_EQ(o.beta_sign, awefarm::physics::SideSlipSign::head);
  EXPECT_DOUBLE_EQ(o.kappa, 10);
  const auto& b = o.bounds;
  EXPECT_DOUBLE_EQ(b.z_min, 50);
  EXPECT_DOUBLE_EQ(b.l_t_min, 20);
  EXPECT_DOUBLE_EQ(b.l_t_max, 800);
  EXPECT_DOUBLE_EQ(b.dl_t_min, -10);
  EXPECT_DOUBLE_EQ(b.dl_t_max, 12);
  EXPECT_DOUBLE_EQ(b.ddl_t_max, 20);
  EXPECT_NEAR(b.omega_max, 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(b.rotation_max_angle, std::numbers::pi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(b.l_s_min, 1);
  EXPECT_DOUBLE_EQ(b.l_s_max, 200);
  EXPECT_DOUBLE_EQ(b.a_max, 0.4);
  EXPECT_DOUBLE_EQ(b.radius_min, 10);
  EXPECT_NEAR(b.elevation_min, 10 * kDeg, 1e-12);
  EXPECT_NEAR(b.elevation_max, 70 * kDeg, 1e-12);
  EXPECT_EQ(p.ocp.n_intervals, 30);
  EXPECT_EQ(p.ocp.degree, 3);
  EXPECT_DOUBLE_EQ(p.ocp.reel_out_fraction, 0.6);
  EXPECT_EQ(p.ocp.objective, awefarm::ocp::ObjectiveKind::power_density);
  EXPECT_DOUBLE_EQ(p.ocp.packing_density, 0.8);
  EXPECT_DOUBLE_EQ(p.ocp.phase_time_min, 0.5);
  EXPECT_DOUBLE_EQ(p.ocp.phase_time_max, 50);
  EXPECT_EQ(p.ocp.threads, 2);
  EXPECT_DOUBLE_EQ(*p.fixed_radius, 30.4);
  EXPECT_NEAR(*p.fixed_elevation, 40 * kDeg, 1e-12);
  EXPECT_TRUE(p.fixed_tether_diameter);
  EXPECT_DOUBLE_EQ(p.guess.l_t, 500);
  EXPECT_NEAR(p.guess.elevation, 40 * kDeg, 1e-12);
  EXPECT_NEAR(p.guess.cone, 20 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.guess.l_s, 50);
  EXPECT_DOUBLE_EQ(p.guess.groundspeed, 40);
  EXPECT_FALSE(p.guess.clockwise);
  EXPECT_DOUBLE_EQ(p.guess.radius, 80);
  EXPECT_DOUBLE_EQ(p.guess.induction, 0.2);
  EXPECT_DOUBLE_EQ(p.guess.diam_t, 0.007);
  EXPECT_DOUBLE_EQ(p.guess.diam_s, 0.004);
  EXPECT_EQ(p.max_iter, 77);
}

TEST(OrbitScenario, ProfileDefaultsApplyWithoutOverrides) {
  const auto p = parse_orbit_scenario("[system]\nprofile = \"awebox2022\"\n");
  const auto ref = awefarm::model::ModelOptions::from_profile(awefarm::model::Profile::awebox2022);
  EXPECT_EQ(p.system.options.ellipse_margin, ref.ellipse_margin);
  EXPECT_EQ(p.system.options.induction_force, ref.induction_force);
  EXPECT_DOUBLE_EQ(p.system.options.bounds.omega_max, ref.bounds.omega_max);
  EXPECT_DOUBLE_EQ(p.system.options.bounds.ddl_t_max, ref.bounds.ddl_t_max);
}

TEST(OrbitScenario, TetherDiameterIsAlsoTheDiameterGuess) {
  auto p =
      parse_orbit_scenario("[tether]\ndiameter = 0.002\n[ocp]\nfixed_tether_diameter = true\n");
  EXPECT_DOUBLE_EQ(p.guess.diam_t, 0.002);
  p = parse_orbit_scenario("[tether]\ndiameter = 0.002\n[guess]\ndiam_t = 0.003\n");
  EXPECT_DOUBLE_EQ(p.guess.diam_t, 0.003);
}

TEST(OrbitScenario, AircraftDataFileResolvesAgainstTheScenarioFolder) {
  namespace fs = std::filesystem;
  const auto dir = awefarm::testing::temp_dir("awefarm_orbit_scenario_test");
  fs::create_directories(dir / "sub");
  fs::copy_file(fs::path(AWEFARM_DATA_DIR) / "aircraft" / "ap2.toml", dir / "sub" / "kite.toml",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "s.toml") << "[system]\n[aircraft]\ndata = \"sub/kite.toml\"\n";
  const auto p = awefarm::io::load_orbit_scenario(dir / "s.toml");
  EXPECT_EQ(p.system.aircraft, awefarm::physics::ap2());
  EXPECT_DOUBLE_EQ(p.span, awefarm::physics::ap2().b_ref);  // the file's span by default
  std::ofstream(dir / "bad.toml") << "[system]\n[aircraft]\ndata = \"missing.toml\"\n";
  try {
    (void)awefarm::io::load_orbit_scenario(dir / "bad.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("aircraft.data = \"missing.toml\""), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(OrbitScenario, EchoUsesTheScenarioKeys) {
  const auto p =
      parse_orbit_scenario("[guess]\nelevation_deg = 35\n[bounds]\nomega_max_deg = 50\n");
  const auto j = awefarm::io::problem_to_json(p);
  EXPECT_NEAR(j["guess"]["elevation_deg"].get<double>(), 35, 1e-12);
  EXPECT_NEAR(j["bounds"]["omega_max_deg"].get<double>(), 50, 1e-12);
  EXPECT_TRUE(j["ocp"]["fixed_radius"].is_null());
  // Re-reading the echo of a table gives the same values (the keys are the scenario's).
  EXPECT_EQ(j["wind"]["exponent"].get<double>(), p.system.wind.exp_ref);
}

TEST(OrbitScenario, TheLinearSolverIsReadEchoedAndMumpsByDefault) {
  EXPECT_FALSE(parse_orbit_scenario("").ipopt.linear_solver.has_value());
  EXPECT_EQ(awefarm::io::problem_to_json(parse_orbit_scenario(""))["solver"]["linear_solver"],
            "mumps");
  const auto p = parse_orbit_scenario("[solver]\nlinear_solver = \"mumps\"\n");
  ASSERT_TRUE(p.ipopt.linear_solver.has_value());
  EXPECT_EQ(*p.ipopt.linear_solver, awefarm::solver::LinearSolver::mumps);
  // The resolved scenario (awefarm check) carries the key and reads back to the same choice.
  const std::string text = awefarm::io::scenario_toml(p);
  EXPECT_NE(text.find("linear_solver = \"mumps\""), std::string::npos) << text;
  EXPECT_EQ(parse_orbit_scenario(text).ipopt.linear_solver, awefarm::solver::LinearSolver::mumps);
}

TEST(OrbitScenario, IntermediateGridsAreReadEchoedAndNoneByDefault) {
  EXPECT_TRUE(parse_orbit_scenario("").intermediate_intervals.empty());
  const auto p =
      parse_orbit_scenario("[solver]\ncoarse_intervals = 10\nintermediate_intervals = [20, 30]\n");
  EXPECT_EQ(p.intermediate_intervals, (std::vector<int>{20, 30}));
  // The resolved scenario (awefarm check) carries the list and reads back to it.
  const std::string text = awefarm::io::scenario_toml(p);
  EXPECT_NE(text.find("intermediate_intervals = [20,30]"), std::string::npos) << text;
  EXPECT_EQ(parse_orbit_scenario(text).intermediate_intervals, p.intermediate_intervals);
  EXPECT_EQ(parse_orbit_scenario(awefarm::io::scenario_toml(parse_orbit_scenario("")))
                .intermediate_intervals,
            std::vector<int>{});
}

struct BadCase {
  const char* toml;
  const char* message;  // expected part of the error message
};

TEST(OrbitScenario, BadInputNamesFieldValueAndRule) {
  const BadCase cases[] = {
      {"[ocp]\nn_interval = 40\n", "ocp.n_interval = 40: unknown key"},
      {"[solverr]\nmax_iter = 3\n", "solverr = "},
      {"[ocp]\nn_intervals = \"forty\"\n",
       "ocp.n_intervals = \"forty\": must be an integer (got a string)"},
      {"[ocp]\nn_intervals = 40.5\n", "ocp.n_intervals = 40.5: must be an integer"},
      {"[ocp]\nn_intervals = 2\n", "ocp.n_intervals = 2: must be in [4, 2000]"},
      {"[ocp]\nobjective = \"energy\"\n", "ocp.objective = \"energy\": must be"},
      {"[system]\narchitecture = \"triple\"\n", "system.architecture = \"triple\": must be one of"},
      {"[system]\nprofile = \"mine\"\n", "system.profile = \"mine\": must be one of"},
      {"[aircraft]\nspan = -1\n", "aircraft.span = -1: must be > 0 [m]"},
      {"[aircraft]\ndelta_limits = \"wide\"\n", "aircraft.delta_limits = \"wide\": must be one of"},
      {"[aircraft]\ninertia_exponent = 0\n", "aircraft.inertia_exponent = 0: must be in (0, 10)"},
      {"[wind]\nexponent = 1.5\n", "wind.exponent = 1.5: must be in [0, 1)"},
      {"[wind]\nmodel = \"gauss\"\n", "wind.model = \"gauss\": must be one of"},
      {"[tether]\nsafety_factor = 0.5\n", "tether.safety_factor = 0.5: must be >= 1"},
      {"[model]\nflight_cylinder = 1\n", "model.flight_cylinder = 1: must be true or false"},
      {"[model]\nellipse_margin = \"none\"\n", "model.ellipse_margin = \"none\": must be one of"},
      {"[bounds]\nl_t_max = 5\n", "bounds.l_t_max = 5: must be > bounds.l_t_min"},
      {"[bounds]\ndl_t_min = 3\n", "bounds.dl_t_min = 3: must be <= 0"},
      {"[bounds]\nelevation_max_deg = 95\n", "bounds.elevation_max_deg = 95: must be in (0, 90)"},
      {"[bounds]\nrotation_max_angle_deg = 0\n",
       "bounds.rotation_max_angle_deg = 0: must be in (0, 180]"},
      {"[guess]\nelevation_deg = 90\n", "guess.elevation_deg = 90: must be in (0, 90)"},
      {"[guess]\nl_t = 900\n", "guess.l_t = 900: must be in [bounds.l_t_min, bounds.l_t_max]"},
      {"[guess]\ngroundspeed = 0\n", "guess.groundspeed = 0: must be > 0 [m/s]"},
      {"[ocp]\nfixed_radius = 2\n", "ocp.fixed_radius = 2: must be >= bounds.radius_min"},
      {"[ocp]\nreel_out_fraction = 0.01\n",
       "ocp.reel_out_fraction = 0.01: must leave at least one"},
      {"[solver]\nmax_iter = 0\n", "solver.max_iter = 0: must be >= 1"},
      {"[solver]\nlinear_solver = \"superlu\"\n",
       "solver.linear_solver = \"superlu\": must be one of \"mumps\", \"ma27\""},
      {"[solver]\nlinear_solver = \"ma77\"\n",
       "solver.linear_solver = \"ma77\": not offered: must be one of mumps, ma27, ma57, ma86, "
       "ma97"},
      {"[solver]\nlinear_solver = \"ma57\"\nhsl_library = \"/nonexistent/libhsl.so\"\n",
       "solver.hsl_library = \"/nonexistent/libhsl.so\": cannot be loaded as the HSL library for "
       "ma57"},
      {"[solver]\nlinear_solver = \"ma27\"\nhsl_library = \"libm.so.6\"\n",
       "solver.linear_solver = \"ma27\": needs HSL's MA27, but libm.so.6 does not define its "
       "routine ma27id"},
      {"[solver]\nhsl_library = \"libm.so.6\"\n",
       "solver.hsl_library = \"libm.so.6\": needs an HSL solver.linear_solver"},
      {"[solver]\ncoarse_intervals = 10\nintermediate_intervals = [20.5]\n",
       "solver.intermediate_intervals = [20.5]: must be whole numbers of intervals in [1, 2000]"},
      {"[solver]\ncoarse_intervals = 10\nintermediate_intervals = 20\n",
       "solver.intermediate_intervals = 20: must be an array"},
      {"[solver]\ncoarse_intervals = 10\nintermediate_intervals = [30, 20]\n",
       "solver.intermediate_intervals = [30, 20]: must ascend strictly between "
       "solver.coarse_intervals (10) and ocp.n_intervals (40); 20 does not"},
      {"[solver]\nintermediate_intervals = [20]\n",
       "solver.intermediate_intervals = [20]: needs the mesh continuation"},
      {"[ocp\nn_intervals = 4\n", "TOML syntax error"},
      {"ocp = 3\n", "ocp = 3: must be a table"},
  };
  for (const auto& c : cases) {
    const auto msg = error_of(c.toml);
    EXPECT_NE(msg.find(c.message), std::string::npos)
        << "input:\n"
        << c.toml << "message: " << msg << "\nexpected: " << c.message;
  }
}

// ---- results (orbit_io) on a synthetic solution: a circle at θe on a fixed tether ----

awefarm::study::OrbitSolution synthetic_solution(bool succeeded) {
  awefarm::study::OrbitSolution s;
  s.name = "synthetic";
  s.succeeded = succeeded;
  s.period = 10;
  s.t_ro = 5;
  s.t_ri = 5;
  s.average_power = 1234;
  s.radius = 60;
  s.elevation = 35 * kDeg;
  s.l_t_min = s.l_t_max = 300;
  s.max_tension = 5000;
  s.x_names = {"q10[0]", "q10[1]", "q10[2]", "l_t", "dl_t"};
  s.x_units = {"m", "m", "m", "m", "m/s"};
  s.z_names = {"lambda10"};
  s.z_units = {"N/m"};
  s.u_names = {"ddl_t"};
  s.u_units = {"m/s^2"};
  s.theta_names = {"diam_t"};
  s.theta_units = {"m"};
  s.theta = {0.004};
  s.output_names = {"tension10", "power"};
  s.output_units = {"N", "W"};
  const int n = 20;
  for (int k = 1; k <= n; ++k) {
    const double t = s.period * k / n, psi = 2 * std::numbers::pi * k / n;
    const double r = 40, l = 300, te = s.elevation;
    // Circle of radius r about the axis (cos θe, 0, sin θe) at distance l.
    const double ax = l * std::cos(te) - r * std::cos(psi) * std::sin(te);
    const double az = l * std::sin(te) + r * std::cos(psi) * std::cos(te);
    s.time.push_back(t);
    s.phase.push_back(t <= s.t_ro ? 0 : 1);
    s.x.push_back({ax, r * std::sin(psi), az, l, 0.0});
    s.z.push_back({5000 / l});
    s.u.push_back({0.0});
    s.outputs.push_back({5000, 1234 * (1 + std::sin(psi))});
  }
  s.homotopy.stages.push_back({});
  auto& st = s.homotopy.stages.back();
  st.name = "tracking";
  st.succeeded = succeeded;
  st.status_name = succeeded ? "Solve_Succeeded" : "Maximum_Iterations_Exceeded";
  st.iterations = 12;
  st.worst_constraint = succeeded ? "" : "collocation[3,1].dynamics_constraint10";
  st.worst_violation = succeeded ? 0 : 0.5;
  return s;
}

TEST(OrbitIo, JsonHasSummaryStagesChecksAndGrid) {
  const auto p = parse_orbit_scenario("");
  const auto j = awefarm::io::to_json(synthetic_solution(true), p);
  EXPECT_EQ(j["schema"], "awefarm.solution/1");
  EXPECT_TRUE(j["succeeded"].get<bool>());
  EXPECT_FALSE(j.contains("note"));
  EXPECT_DOUBLE_EQ(j["summary"]["average_power_W"].get<double>(), 1234);
  EXPECT_NEAR(j["summary"]["elevation_deg"].get<double>(), 35, 1e-12);
  EXPECT_TRUE(j["summary"]["l_s_m"].is_null());  // S-AWES
  EXPECT_EQ(j["stages"][0]["ipopt_status"], "Solve_Succeeded");
  EXPECT_EQ(j["grid"]["x"]["q10[1]"]["values"].size(), 20u);
  EXPECT_EQ(j["grid"]["outputs"]["power"]["unit"], "W");
  EXPECT_EQ(j["grid"]["theta"]["diam_t"]["unit"], "m");
  EXPECT_EQ(j["problem"]["system"]["architecture"], "single");
  const auto csv = awefarm::io::trajectory_csv(synthetic_solution(true));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "time [s],phase [-],q10[0] [m],q10[1] [m],q10[2] [m],l_t [m],dl_t [m/s],"
            "lambda10 [N/m],ddl_t [m/s^2],tension10 [N],power [W]");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 21);
}

// convergence[].grid names the grid each stage ran on, by the stage's report name (prefixes of
// the fallback and the retry aside): coarse, an intermediate grid ("grid N …"), the problem's.
TEST(OrbitIo, ConvergenceNamesTheGridOfEveryStage) {
  auto sol = synthetic_solution(true);
  const auto one = sol.homotopy.stages.front();
  sol.homotopy.stages.clear();
  for (const char* name : {"coarse final", "grid 20 objective", "retry grid 20 final",
                           "fallback grid 20 resampled", "objective", "retry final"}) {
    sol.homotopy.stages.push_back(one);
    sol.homotopy.stages.back().name = name;
  }
  const auto j = awefarm::io::to_json(sol, parse_orbit_scenario(""));
  std::vector<std::string> grids;
  for (const auto& c : j["convergence"]) grids.push_back(c["grid"].get<std::string>());
  const std::vector<std::string> expected = {"coarse",       "intermediate", "intermediate",
                                             "intermediate", "problem",      "problem"};
  EXPECT_EQ(grids, expected);
}

TEST(OrbitIo, FailedSolveIsReportedAsSuch) {
  const auto p = parse_orbit_scenario("");
  const auto s = synthetic_solution(false);
  const auto j = awefarm::io::to_json(s, p);
  EXPECT_FALSE(j["succeeded"].get<bool>());
  EXPECT_NE(j["note"].get<std::string>().find("not an optimal orbit"), std::string::npos);
  EXPECT_EQ(j["failure"]["stage"], "tracking");
  EXPECT_EQ(j["failure"]["worst_constraint"], "collocation[3,1].dynamics_constraint10");
  const auto text = awefarm::io::orbit_summary(s, p);
  EXPECT_NE(text.find("FAILED in stage 'tracking': Maximum_Iterations_Exceeded"), std::string::npos)
      << text;
  EXPECT_NE(text.find("[last iterate]"), std::string::npos) << text;
}

TEST(OrbitIo, FiguresShowPathsPhasesAndTheEllipseBoundary) {
  auto p = parse_orbit_scenario("");  // flight cylinder on, paper margin
  const auto s = synthetic_solution(true);
  auto fig = awefarm::plot::orbit_figure(s, p);
  const double b = awefarm::study::problem_aircraft(p).b_ref;
  bool boundary = false;
  for (const auto& prim : fig.panel(1, 1).prims())  // the ellipse frame, below the side view
    if (prim.kind == awefarm::plot::Panel::Prim::kEllipse &&
        std::abs(prim.a - (60 - b / 2)) < 1e-9) {
      EXPECT_NEAR(prim.b, 60 * std::sin(35 * kDeg) - b / 2, 1e-9);
      boundary = true;
    }
  EXPECT_TRUE(boundary);
  // The kite's path in the side view in its colour, reel-out solid and reel-in dashed.
  int solid = 0, dashed = 0;
  for (const auto& prim : fig.panel(0, 1).prims()) {
    if (prim.kind != awefarm::plot::Panel::Prim::kLine || prim.x.size() < 3) continue;
    EXPECT_EQ(prim.color.r, awefarm::plot::colors::kBlue.r);
    EXPECT_EQ(prim.color.b, awefarm::plot::colors::kBlue.b);
    solid += prim.style == awefarm::plot::LineStyle::kSolid;
    dashed += prim.style == awefarm::plot::LineStyle::kDashed;
  }
  EXPECT_GE(solid, 1);
  EXPECT_GE(dashed, 1);
  p.system.options.flight_cylinder = false;
  const auto plain = awefarm::plot::orbit_figure(s, p);  // 3-D, side and front view
  EXPECT_EQ(plain.rows(), 1);
  EXPECT_EQ(plain.cols(), 3);
  auto ts = awefarm::plot::timeseries_figure(s);
  EXPECT_EQ(ts.panel(3, 0).xlabel_, "time t [s] (reel-out shaded)");
  // Rendered by PLplot (the folder is cleared first, not last, so the images can be looked at).
  namespace fs = std::filesystem;
  const auto dir = awefarm::testing::temp_dir("awefarm_orbit_io_test");
  fs::remove_all(dir);
  fs::create_directories(dir);
  p.system.options.flight_cylinder = true;
  for (const auto& f : awefarm::plot::orbit_figure(s, p).save(dir / "orbit"))
    EXPECT_GT(fs::file_size(f), 1000u);
  for (const auto& f : ts.save(dir / "timeseries", {awefarm::plot::ImageFormat::kPng}))
    EXPECT_GT(fs::file_size(f), 1000u);
}

}  // namespace

// The shipped scenarios of the paper's cases describe exactly the problems of `awefarm case L`
// (study::paper_case), key by key in the scenario layout.
TEST(OrbitScenario, PaperCaseScenariosEqualThePaperCases) {
  namespace fs = std::filesystem;
  for (char label : {'A', 'B', 'C', 'D', 'E'}) {
    const fs::path file =
        fs::path(AWEFARM_SOURCE_DIR) / "scenarios" / fmt::format("paper_case_{}.toml", label);
    const auto from_file = awefarm::io::load_orbit_scenario(file);
    const auto from_code = awefarm::study::paper_case(label);
    EXPECT_EQ(awefarm::io::problem_to_json(from_file).dump(1),
              awefarm::io::problem_to_json(from_code).dump(1))
        << "scenario " << file;
  }
}
