#pragma once
// A temporary folder name for one test process: <tmp>/<name>_<pid>. The process id keeps two
// checkouts (or two ctest runs) that run the same test at the same time out of each other's
// files. Every folder named here is removed when the test process exits normally, unless
// AWEFARM_KEEP_TEST_FILES is set (to look at the figures and files a test wrote).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace awefarm::testing {

inline std::filesystem::path temp_dir(const std::string& name) {
  struct Registry {
    std::vector<std::filesystem::path> dirs;
    ~Registry() {
      if (std::getenv("AWEFARM_KEEP_TEST_FILES")) return;
      for (const auto& d : dirs) {
        std::error_code ec;
        std::filesystem::remove_all(d, ec);
      }
    }
  };
  static Registry registry;
  auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  registry.dirs.push_back(dir);
  return dir;
}

}  // namespace awefarm::testing
