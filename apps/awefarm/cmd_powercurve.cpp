// `awefarm powercurve scenario.toml --wind-speeds FROM:TO:STEP`: the orbit re-optimised at each
// wind speed, annual energy per unit and per km² (docs/powercurve.md). Argument parsing only; the
// sweep is drivers::run_powercurve (src/drivers/powercurve_run.cpp) on the run engine.
#include <CLI/CLI.hpp>
#include <memory>

#include "awefarm/drivers/powercurve_run.hpp"
#include "commands.hpp"

namespace awefarm::cli {

Command* add_powercurve_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand(
      "powercurve", "power curve of a unit over wind speed and its annual energy per km²");
  auto opts = std::make_shared<drivers::PowercurveRequest>();
  sub->add_option("scenario", opts->scenario, "orbit scenario with the flight cylinder")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--wind-speeds", opts->wind_speeds,
                  "FROM:TO:STEP or a list U1,U2,... [m/s] of u_ref")
      ->required();
  sub->add_option("--fixed-radius", opts->fixed_radius,
                  "fix the cylinder radius R [m] at every speed (a unit of a built farm)");
  sub->add_option("--elevation", opts->elevation_deg,
                  "fix θe [deg] with the radius (default: θe of the design point)");
  sub->add_option("--design", opts->design,
                  "solution.json of a design point: its R and θe are fixed at every speed");
  sub->add_option("--radius", opts->radius,
                  "free: the PD-optimal cylinder at each speed (default: fixed if the scenario "
                  "or an option fixes R)");
  sub->add_option("--site", opts->site,
                  "farm scenario with the wind resource ([site.wind]: weibull or table, height) "
                  "and farm.packing_density (default: Weibull k 2, mean 7 m/s at 100 m)")
      ->check(CLI::ExistingFile);
  sub->add_option("--predictor", opts->predictor,
                  "free cylinder: off (the two steps at every point) or secant (a point whose "
                  "side has two operating points starts from their secant, watched, the two "
                  "steps its fallback; docs/powercurve.md)")
      ->capture_default_str();
  sub->add_option("--predicted-max-iter", opts->predicted_max_iter,
                  "the predicted step's iteration limit per stage (above it: the two steps)")
      ->capture_default_str();
  sub->add_option("-o,--out", opts->out,
                  "folder (powercurve.json, powercurve.csv, powercurve.*, resource.*, points/)")
      ->capture_default_str();
  auto mpi = std::make_shared<bool>(false);
  add_sweep_options_of(sub, *opts, *mpi, "points");
  set_examples(sub, {{"awefarm powercurve scenarios/paper_case_B.toml --wind-speeds 4:12:2 "
                      "--intervals 20",
                      "case B's unit at u_ref = 4, 6, ..., 12 m/s, the PD-optimal cylinder at "
                      "each, and its annual energy"}});
  return register_command(sub, [opts, mpi, &global] {
    opts->quiet = global.quiet;
    opts->launcher = batch_launcher(*mpi, opts->jobs, global);
    return drivers::run_powercurve(*opts);
  });
}

}  // namespace awefarm::cli
