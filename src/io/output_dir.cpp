#include "awefarm/io/output_dir.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "awefarm/core/error.hpp"
#include "awefarm/io/atomic_file.hpp"

namespace awefarm::io {
namespace fs = std::filesystem;

OutputDir::OutputDir(fs::path dir, const std::string& field) : dir_(std::move(dir)) {
  std::error_code ec;
  if (dir_.empty()) throw InputError(field, "\"\"", "must name a folder");
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec))
    throw InputError(field, dir_.string(), "exists and is not a folder");
  if (!fs::exists(dir_, ec)) {
    fs::create_directories(dir_, ec);
    if (ec) throw InputError(field, dir_.string(), "cannot be created: " + ec.message());
    created_dir_ = true;
  }
  std::random_device rd;
  staging_ = dir_ / fmt::format(".awefarm-staging-{}-{:08x}", ::getpid(), rd());
  fs::create_directory(staging_, ec);
  if (ec) throw InputError(field, dir_.string(), "is not writable: " + ec.message());
}

OutputDir::~OutputDir() {
  std::error_code ec;
  fs::remove_all(staging_, ec);
  if (!committed_ && created_dir_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

fs::path OutputDir::stage(const std::string& name) {
  names_.push_back(name);
  const auto p = staging_ / name;
  fs::create_directories(p.parent_path());
  return p;
}

void OutputDir::add(const fs::path& staged_file) {
  names_.push_back(fs::relative(staged_file, staging_).string());
}

std::vector<fs::path> OutputDir::commit() {
  std::vector<fs::path> out;
  for (const auto& n : names_) {
    const auto from = staging_ / n, to = dir_ / n;
    if (!fs::exists(from)) throw InternalError("staged file " + from.string() + " missing");
    fs::create_directories(to.parent_path());
    if (fs::is_directory(from) && fs::exists(to)) fs::remove_all(to);  // replace an older result
    // Same file system: atomic per file; a failure names the OS error.
    if (::rename(from.c_str(), to.c_str()) != 0)
      throw WriteError(std::error_code(errno, std::generic_category()), to, "rename");
    out.push_back(to);
  }
  sync_directory(dir_);
  committed_ = true;
  return out;
}

void write_text(const fs::path& path, const std::string& text) { write_file_atomic(path, text); }

std::string read_text(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream f(path);
  if (!f) return nlohmann::json::value_t::discarded;
  return nlohmann::json::parse(f, nullptr, false);
}

}  // namespace awefarm::io
