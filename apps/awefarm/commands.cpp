#include "commands.hpp"

#include <fcntl.h>
#include <spawn.h>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

extern char** environ;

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

pid_t spawn_logged(const std::vector<std::string>& args, const std::filesystem::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

std::string self_executable() {
  // If the binary was replaced while running (a rebuild), the link reads "<path> (deleted)":
  // the path itself then names the new binary, which is what a child should run.
  std::string p = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string deleted = " (deleted)";
  if (p.size() > deleted.size() && p.ends_with(deleted)) p.resize(p.size() - deleted.size());
  return p;
}

int dispatch(CLI::App&, const GlobalOptions&) {
  for (const auto& c : registry())
    if (c->app->parsed()) return c->run();
  return 2;
}

}  // namespace awefarm::cli
