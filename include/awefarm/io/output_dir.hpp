#pragma once
/// @file output_dir.hpp
/// All-or-nothing output: files are written into a hidden staging folder inside the target
/// folder and moved into place by commit(); if commit() is never reached (an error), the
/// staging folder is removed and nothing half-written is left behind.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace awefarm::io {

class OutputDir {
 public:
  /// @throws InputError(field, dir, rule) if `dir` is empty, exists and is not a folder, or
  ///         cannot be created or written; `field` names the option that gave `dir`.
  explicit OutputDir(std::filesystem::path dir, const std::string& field = "--out");
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write `name` now (inside the staging folder); registers it for commit().
  std::filesystem::path stage(const std::string& name);
  /// Registers files written under the staging folder by other means (e.g. Figure::save).
  void add(const std::filesystem::path& staged_file);
  /// Moves every staged file into the target folder (replacing older files of the same name).
  /// Returns the final paths.
  std::vector<std::filesystem::path> commit();
  const std::filesystem::path& dir() const { return dir_; }
  const std::filesystem::path& staging() const { return staging_; }

 private:
  std::filesystem::path dir_, staging_;
  std::vector<std::string> names_;
  bool created_dir_ = false, committed_ = false;
};

/// Writes `text` to `path` (whole file) atomically (io/atomic_file.hpp).
/// @throws WriteError with the OS error if any write, the fsync, the close or the rename fails.
void write_text(const std::filesystem::path& path, const std::string& text);
/// The whole file at `path`; "" if it cannot be read.
std::string read_text(const std::filesystem::path& path);
/// The JSON document at `path`; a discarded (is_discarded()) value if it is missing or malformed.
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace awefarm::io
