#include "commands.hpp"

#include <memory>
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

int dispatch(CLI::App&, const GlobalOptions&) {
  for (const auto& c : registry())
    if (c->app->parsed()) return c->run();
  return 2;
}

}  // namespace awefarm::cli
