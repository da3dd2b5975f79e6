#pragma once
/// @file atomic_file.hpp
/// The one way awefarm writes a file: the bytes go to a temporary name in the destination's
/// folder, every write, the fsync and the close are checked, and only a complete file is
/// renamed into place. A reader therefore sees the old file or the whole new one, never a
/// truncated one, and a failed write (disk full, file-size limit, read-only folder) is an
/// error carrying the operating system's reason. Also the one way it reads an input file:
/// regular files only, of bounded size.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>

namespace awefarm::io {

/// A file that could not be written: `code()` is the OS error (errno), what() reads
/// "cannot write <path>: <OS error text>". The CLI reports it with exit code 4
/// (kExitWriteError).
class WriteError : public std::system_error {
 public:
  WriteError(std::error_code ec, const std::filesystem::path& path, const std::string& what = {});
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// A temporary name for `path` in the same folder (so that rename is atomic): a hidden file
/// `.<name>.tmp-<pid>-<random>`.
std::filesystem::path temporary_name(const std::filesystem::path& path);

/// Writes `data` to `path` atomically (temporary name, checked writes, fsync, checked close,
/// rename, fsync of the folder). On failure the temporary file is removed, `path` is untouched
/// and WriteError is thrown.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);

/// For files produced by other code that writes through its own FILE* (e.g. PLplot):
/// `produce(tmp)` writes the file at the temporary name `tmp`; then `complete(tmp)` must
/// confirm the file is whole (e.g. its format's trailer is present) before it is fsynced and
/// renamed to `path`. A missing, empty or incomplete file throws WriteError (ENOSPC-like
/// errors are reported as the errno seen when re-checking the file, else EIO).
void produce_file_atomic(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path& tmp)>& produce,
                         const std::function<bool(const std::filesystem::path& tmp)>& complete);

/// fsyncs a folder so that renames into it are durable; errors are ignored (not all file
/// systems support it).
void sync_directory(const std::filesystem::path& dir);

/// Largest input file awefarm reads (scenarios, aircraft data, JSON results) [bytes].
inline constexpr std::uintmax_t kMaxInputFileBytes = 16u << 20;

/// The whole regular file `path`, read with a size limit.
/// @throws InputError(field, path, rule) if it does not exist, is not a regular file (a
///         folder, /dev/zero, a FIFO), cannot be read, or is larger than `max_bytes`.
std::string read_input_file(const std::filesystem::path& path, const std::string& field,
                            std::uintmax_t max_bytes = kMaxInputFileBytes);

}  // namespace awefarm::io
