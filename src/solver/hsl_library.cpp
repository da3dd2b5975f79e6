// The shared library behind an HSL linear solver (docs/solver.md, "HSL linear solvers"): found
// and checked with dlopen + dlsym before a solve, so that a missing library or routine is an
// input error naming the library instead of IPOPT's exit(1) inside its loader's stubs. No IPOPT
// header here: loading the library into IPOPT's loader is the adapter's (ipopt_adapter.cpp).

#include <dlfcn.h>
#include <fmt/format.h>

#include <cctype>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "awefarm/core/error.hpp"
#include "awefarm/solver/ipopt_solver.hpp"

namespace awefarm::solver {

namespace {

/// The library names the standard search tries, in this order (HSL's own build and the COIN-OR
/// ThirdParty-HSL build).
constexpr std::string_view kStandardNames[] = {"libhsl.so", "libcoinhsl.so"};

/// The routines IPOPT 3.11.9 calls for a solver (its HSLLoader.c: LSL_isMA27available etc.;
/// HSL_MA86's interface also orders with HSL_MC68). A routine that is missing at call time makes
/// IPOPT's stub print a message and exit the process, so every one is checked.
std::vector<std::string_view> routines_of(LinearSolver s) {
  switch (s) {
    case LinearSolver::ma27:
      return {"ma27id", "ma27ad", "ma27bd", "ma27cd"};
    case LinearSolver::ma57:
      return {"ma57id", "ma57ad", "ma57bd", "ma57cd", "ma57ed"};
    case LinearSolver::ma86:
      return {"ma86_default_control_d", "ma86_analyse_d", "ma86_factor_d",
              "ma86_factor_solve_d",    "ma86_solve_d",   "ma86_finalise_d",
              "mc68_default_control_i", "mc68_order_i"};
    case LinearSolver::ma97:
      return {"ma97_default_control_d", "ma97_analyse_d", "ma97_factor_d",
              "ma97_factor_solve_d",    "ma97_solve_d",   "ma97_finalise_d",
              "ma97_free_akeep_d"};
    default:
      return {};
  }
}

/// dlsym with the name variants IPOPT's loader tries (LSL_loadSym: as given, lower case + '_',
/// upper case + '_', as given + '_', lower case, upper case).
bool has_symbol(void* handle, std::string_view name) {
  std::string lower(name), upper(name);
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (const std::string& v :
       {std::string(name), lower + "_", upper + "_", std::string(name) + "_", lower, upper}) {
    dlerror();
    void* p = dlsym(handle, v.c_str());
    if (dlerror() == nullptr && p != nullptr) return true;
  }
  return false;
}

/// Opened libraries by name, kept open for the process (IPOPT's loader opens the same file
/// again; the dynamic loader counts references).
struct OpenLibraries {
  std::mutex mutex;
  std::map<std::string, void*> handles;
};
OpenLibraries& open_libraries() {
  static OpenLibraries libs;
  return libs;
}

/// dlopen(name), remembered; nullptr with `error` set if it cannot be loaded.
void* open_library(const std::string& name, std::string& error) {
  auto& libs = open_libraries();
  std::lock_guard<std::mutex> lock(libs.mutex);
  if (auto it = libs.handles.find(name); it != libs.handles.end()) return it->second;
  dlerror();
  void* h = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (h == nullptr) {
    const char* e = dlerror();
    error = e != nullptr ? e : "unknown dlopen error";
    return nullptr;
  }
  libs.handles.emplace(name, h);
  return h;
}

std::string upper_name(LinearSolver s) {
  std::string n(to_string(s));
  for (auto& c : n) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return n;
}

}  // namespace

bool is_hsl_solver(LinearSolver s) {
  return s == LinearSolver::ma27 || s == LinearSolver::ma57 || s == LinearSolver::ma86 ||
         s == LinearSolver::ma97;
}

std::string hsl_library_for(LinearSolver solver, const std::string& hsl_library,
                            std::string_view solver_key, std::string_view library_key) {
  const std::string name(to_string(solver));
  if (solver == LinearSolver::mumps) return "";
  if (!is_hsl_solver(solver))
    throw InputError(std::string(solver_key), "\"" + name + "\"",
                     "not offered: must be one of mumps, ma27, ma57, ma86, ma97");
  const auto routines = routines_of(solver);
  std::string library, error;
  void* handle = nullptr;
  if (!hsl_library.empty()) {
    library = hsl_library;
    handle = open_library(library, error);
    if (handle == nullptr)
      throw InputError(std::string(library_key), "\"" + hsl_library + "\"",
                       fmt::format("cannot be loaded as the HSL library for {} ({})", name, error));
  } else {
    std::string errors;
    for (const auto n : kStandardNames) {
      std::string e;
      handle = open_library(std::string(n), e);
      if (handle != nullptr) {
        library = std::string(n);
        break;
      }
      errors += fmt::format("{}{}", errors.empty() ? "" : "; ", e);  // dlerror names the file
    }
    if (handle == nullptr)
      throw InputError(std::string(solver_key), "\"" + name + "\"",
                       fmt::format("needs HSL's {} from libhsl.so or libcoinhsl.so, and the "
                                   "dynamic loader found neither ({}); install HSL or set {} = "
                                   "PATH",
                                   upper_name(solver), errors, library_key));
  }
  for (const auto r : routines)
    if (!has_symbol(handle, r))
      throw InputError(std::string(solver_key), "\"" + name + "\"",
                       fmt::format("needs HSL's {}, but {} does not define its routine {}",
                                   upper_name(solver), library, r));
  return library;
}

}  // namespace awefarm::solver
