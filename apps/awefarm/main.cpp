// awefarm command-line interface: a thin layer over the library (never calls IPOPT itself).
// Exit codes: 0 success, 2 bad input (nothing written), 3 solver failure, 1 internal error or a
// file that could not be written (with the OS error).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <system_error>

#include "awefarm/core/error.hpp"
#include "commands.hpp"

#ifndef AWEFARM_VERSION
#define AWEFARM_VERSION "unknown"
#endif

namespace {

/// The sub-command named in argv (for the hint after a parse error), or "".
std::string parsed_command(CLI::App& app) {
  for (const auto* sub : app.get_subcommands())
    if (sub->parsed()) return sub->get_name();
  return "";
}

/// A CLI11 parse error as a plain sentence: which argument, what was wrong, where the options are
/// listed. Arguments are escaped and truncated (awefarm::printable).
int report_parse_error(CLI::App& app, const CLI::ParseError& e) {
  std::string msg = e.what();
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    const std::string prefix = "The following argument";
    const auto colon = msg.find(':');
    msg =
        "unexpected argument(s)" +
        (msg.rfind(prefix, 0) == 0 && colon != std::string::npos ? msg.substr(colon) : ": " + msg);
  } else if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    msg = "missing argument: " + msg;
  } else if (dynamic_cast<const CLI::ConversionError*>(&e)) {
    msg = "not a number of the right kind: " + msg;
  }
  const std::string cmd = parsed_command(app);
  std::cerr << "awefarm: error: " << awefarm::printable(msg, 300) << "\n"
            << "Run 'awefarm " << (cmd.empty() ? "" : cmd + " ") << "--help' for the options.\n";
  return 2;
}

/// The library names an option by its key (`out`, `max_iter`, `farm_case`): the message of the
/// command that was run names it by its flag (`--out`, `--max-iter`, `--farm-case`) when the
/// command has that option; any other field (a scenario key, a file) is shown as it is.
std::string input_error_message(CLI::App& app, const awefarm::InputError& e) {
  const std::string& f = e.field();
  const bool key =
      !f.empty() && f.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string::npos;
  if (key)
    for (const auto* sub : app.get_subcommands()) {
      std::string flag = "--" + f;
      for (char& c : flag)
        if (c == '_') c = '-';
      if (sub->get_option_no_throw(flag) != nullptr)
        return awefarm::InputError(flag, e.value(), e.rule()).what();
    }
  return e.what();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"awefarm: power-density-optimal vertical airborne-wind-energy farms"};
  app.require_subcommand(1);
  app.fallthrough();  // global options (--quiet) also after the sub-command
  awefarm::cli::GlobalOptions global;
  global.argv.assign(argv, argv + argc);
  app.add_flag("-q,--quiet", global.quiet, "silence progress output on stderr");
  app.set_version_flag("--version", std::string("awefarm ") + AWEFARM_VERSION);

  awefarm::cli::add_run_command(app, global);
  awefarm::cli::add_farm_command(app, global);
  awefarm::cli::add_simulate_command(app, global);
  awefarm::cli::add_solve_command(app, global);
  awefarm::cli::add_case_command(app, global);
  awefarm::cli::add_table_command(app, global);
  awefarm::cli::add_pareto_command(app, global);
  awefarm::cli::add_powercurve_command(app, global);
  awefarm::cli::add_report_command(app, global);
  awefarm::cli::add_check_command(app, global);
  awefarm::cli::add_study_command(app, global);
  awefarm::cli::set_examples(
      &app, {{"awefarm run", "the main job: case B of the paper's Table I (docs/paper.md)"},
             {"awefarm solve scenarios/paper_case_B.toml --intervals 20",
              "one orbit from a scenario file (docs/solve.md)"},
             {"awefarm <command> --help", "the options of one command, with an example"}});
  // Every sub-command lists --quiet in its own help and shows the default of --out.
  for (auto* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (!sub->get_option_no_throw("--quiet"))
      sub->add_flag("-q,--quiet", global.quiet, "silence progress output on stderr");
    if (auto* out = sub->get_option_no_throw("--out")) out->capture_default_str();
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e);
  }
  try {
    // An empty --out would write into the current folder under no name: refused for every
    // command before anything runs.
    for (const auto* sub : app.get_subcommands())
      if (const auto* out = sub->get_option_no_throw("--out"); out && out->count() > 0)
        for (const auto& v : out->results())
          if (v.empty()) throw awefarm::InputError("--out", "\"\"", "must name a folder");
    return awefarm::cli::dispatch(app, global);
  } catch (const awefarm::InputError& e) {
    std::cerr << "awefarm: error: " << input_error_message(app, e) << "\n";
    return 2;
  } catch (const awefarm::SolverError& e) {
    std::cerr << "awefarm: solver failure (" << e.status() << "): " << e.what() << "\n";
    return 3;
  } catch (const std::system_error& e) {  // a file that could not be written (io::WriteError)
    std::cerr << "awefarm: error: " << awefarm::printable(e.what(), 600) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "awefarm: internal error: " << awefarm::printable(e.what(), 600) << "\n";
    return 1;
  }
}
