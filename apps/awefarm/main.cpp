// awefarm command-line interface: a thin layer over the library (never calls IPOPT itself).
// Exit codes (awefarm/core/exit_codes.hpp): 0 success, 2 bad input (nothing written), 3 solver
// failure, 4 an output that could not be written (with the OS error), 1 an internal error.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include "awefarm/core/error.hpp"
#include "awefarm/core/exit_codes.hpp"
#include "awefarm/io/atomic_file.hpp"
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

/// CLI11's "Could not convert: --intervals = 4.5" as `--intervals = 4.5: must be an integer`
/// (field = value: rule), the rule from the option's type; any other conversion message as it is.
std::string conversion_message(CLI::App& app, const std::string& msg) {
  const std::string prefix = "Could not convert: ";
  const auto eq = msg.find(" = ");
  if (msg.rfind(prefix, 0) != 0 || eq == std::string::npos) return "not a valid value: " + msg;
  const std::string name = msg.substr(prefix.size(), eq - prefix.size());
  const std::string value = msg.substr(eq + 3);
  std::string type;
  for (auto* sub : app.get_subcommands())
    if (const auto* opt = sub->get_option_no_throw(name)) type = opt->get_type_name();
  if (type.empty())
    if (const auto* opt = app.get_option_no_throw(name)) type = opt->get_type_name();
  const std::string rule = type == "INT"     ? "must be an integer"
                           : type == "UINT"  ? "must be an integer >= 0"
                           : type == "FLOAT" ? "must be a number"
                                             : "is not a valid value";
  return name + " = " + value + ": " + rule;
}

/// Every option given with an empty value (`--intervals ""`, `--cases ""`, a positional "") is
/// refused before anything runs: `--out` must name a folder, every other value must not be empty.
void refuse_empty_values(CLI::App& app) {
  for (auto* sub : app.get_subcommands())
    for (const auto* opt : sub->get_options()) {
      if (opt->count() == 0 || opt->get_type_size() == 0) continue;  // not given, or a flag
      for (const auto& v : opt->results())
        if (v.empty()) {
          const std::string name = opt->get_name();
          throw awefarm::InputError(name, "\"\"",
                                    name == "--out" ? "must name a folder" : "must not be empty");
        }
    }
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
    msg = conversion_message(app, msg);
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
    // An empty --out would write into the current folder under no name, an empty number or list
    // would be read as its default: refused for every command before anything runs.
    refuse_empty_values(app);
    return awefarm::cli::dispatch(app, global);
  } catch (const awefarm::InputError& e) {
    std::cerr << "awefarm: error: " << input_error_message(app, e) << "\n";
    return 2;
  } catch (const awefarm::SolverError& e) {
    std::cerr << "awefarm: solver failure (" << e.status() << "): " << e.what() << "\n";
    return 3;
  } catch (const awefarm::io::WriteError& e) {  // an output that could not be written
    std::cerr << "awefarm: error: could not write the output: " << awefarm::printable(e.what(), 600)
              << "\n";
    return awefarm::kExitWriteError;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder that could not be made
    std::cerr << "awefarm: error: could not write the output: " << awefarm::printable(e.what(), 600)
              << "\n";
    return awefarm::kExitWriteError;
  } catch (const std::exception& e) {
    std::cerr << "awefarm: internal error: " << awefarm::printable(e.what(), 600) << "\n";
    return 1;
  }
}
