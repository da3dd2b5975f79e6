#include "commands.hpp"

#include <memory>
#include <stdexcept>
#include <vector>

namespace awefarm::cli {
namespace {
std::vector<std::unique_ptr<Command>>& registry() {
  static std::vector<std::unique_ptr<Command>> r;
  return r;
}
}  // namespace

Command* register_command(CLI::App* sub, std::function<int()> run) {
  registry().push_back(std::make_unique<Command>(Command{sub, std::move(run)}));
  return registry().back().get();
}

void add_set_option(CLI::App* sub, std::vector<std::string>& overrides) {
  sub->add_option("--set", overrides,
                  "KEY=VALUE: set a scenario key by its dotted name (e.g. bounds.ddl_t_max=8, "
                  "model.acceleration_limit=false); repeatable")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

int dispatch(CLI::App&, const GlobalOptions&) {
  for (const auto& c : registry())
    if (c->app->parsed()) return c->run();
  return 2;
}

}  // namespace awefarm::cli
