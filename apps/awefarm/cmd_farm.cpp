// `awefarm farm [scenario.toml] [options] --out DIR`: farm-level analysis of paper Sec. II.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

#include "awefarm/io/farm_io.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/plot/farm_figure.hpp"
#include "commands.hpp"

namespace awefarm::cli {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct FarmOptions {
  std::string scenario;
  std::string out = "awefarm-out/farm";
  std::optional<double> wind_speed, elevation_deg, wind_direction_deg, park_diameter, unit_diameter,
      l_min, packing_density;
  std::optional<int> unit_count;
};

void add_farm_options(CLI::App* sub, FarmOptions& o) {
  sub->add_option("scenario", o.scenario, "farm scenario (TOML); default: paper Fig. 1");
  sub->add_option("-o,--out", o.out, "output folder (farm.json, farm.svg/.png/.pdf)");
  sub->add_option("--wind-speed", o.wind_speed, "cubic-mean wind speed [m/s]");
  sub->add_option("--elevation", o.elevation_deg, "tether elevation theta_e [deg]");
  sub->add_option("--wind-direction", o.wind_direction_deg, "direction the wind blows to [deg]");
  sub->add_option("--park-diameter", o.park_diameter, "park diameter D [m]");
  sub->add_option("--units", o.unit_count, "number of units N (0: sizing rule)");
  sub->add_option("--unit-diameter", o.unit_diameter,
                  "ground-circle diameter d [m] (0: sizing rule)");
  sub->add_option("--l-min", o.l_min, "tether length to the sky ellipse's lowest point [m]");
  sub->add_option("--packing-density", o.packing_density, "rho_circle of the sizing rule");
}

int run_farm(const FarmOptions& o, const GlobalOptions& g, const char* title) {
  study::FarmStudyInput in =
      o.scenario.empty() ? study::FarmStudyInput{} : io::load_farm_scenario(o.scenario);
  if (o.wind_speed) {
    in.wind = study::WindResource{};
    in.wind.speed = *o.wind_speed;
  }
  if (o.elevation_deg) in.layout.elevation = *o.elevation_deg * kDeg;
  if (o.wind_direction_deg) in.layout.wind_direction = *o.wind_direction_deg * kDeg;
  if (o.park_diameter) in.layout.park_diameter = *o.park_diameter;
  if (o.unit_count) in.layout.unit_count = *o.unit_count;
  if (o.unit_diameter) in.layout.unit_diameter = *o.unit_diameter;
  if (o.l_min) in.layout.l_min = *o.l_min;
  if (o.packing_density) in.layout.packing_density = *o.packing_density;
  in.validate();  // all input checked before anything is written

  if (!g.quiet)
    fmt::print(stderr, "[farm] packing {} units and computing the layout\n",
               in.layout.resolved().unit_count);
  io::OutputDir out(o.out);  // checked before the work starts
  const auto result = study::run_farm_study(in);
  // The summary reaches stdout even if writing the files fails afterwards (exit 1, OS error).
  fmt::print("{}\n{}", title, io::farm_summary(result));
  std::fflush(stdout);
  io::write_text(out.stage("farm.json"), io::farm_json(result) + "\n");
  if (!g.quiet) fmt::print(stderr, "[farm] drawing the farm figure\n");
  for (const auto& f : plot::farm_figure(result).save(out.staging() / "farm")) out.add(f);
  const auto files = out.commit();
  fmt::print("  files                   ");
  for (const auto& f : files) fmt::print(" {}", f.string());
  fmt::print("\n");
  return 0;
}

}  // namespace

Command* add_farm_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub =
      app.add_subcommand("farm", "farm-level power-density bound and layout (paper Sec. II)");
  auto opts = std::make_shared<FarmOptions>();
  add_farm_options(sub, *opts);
  set_examples(sub, {{"awefarm farm", "the paper's Fig. 1 farm: PD bound, layout and farm.*"},
                     {"awefarm farm scenarios/farm_weibull.toml --elevation 30",
                      "a farm on a Weibull site with the tethers at 30 deg"}});
  return register_command(sub, [opts, &global] { return run_farm(*opts, global, "awefarm farm"); });
}

}  // namespace awefarm::cli
