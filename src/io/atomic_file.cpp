#include "awefarm/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <random>

#include "awefarm/core/error.hpp"

namespace awefarm::io {
namespace fs = std::filesystem;

namespace {
std::error_code errno_code(int e) { return {e, std::generic_category()}; }

// std::system_error appends ": <ec.message()>".
std::string what_text(const fs::path& path, const std::string& what) {
  return fmt::format("cannot write {}{}", path.string(), what.empty() ? "" : " (" + what + ")");
}

/// Closes the descriptor and removes the temporary file unless released.
struct TempFile {
  fs::path path;
  int fd = -1;
  bool keep = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!keep) ::unlink(path.c_str());
  }
};

void fsync_and_rename(TempFile& t, const fs::path& path) {
  if (t.fd < 0) {
    t.fd = ::open(t.path.c_str(), O_RDONLY | O_CLOEXEC);
    if (t.fd < 0) throw WriteError(errno_code(errno), path, "reopen");
  }
  if (::fsync(t.fd) != 0 && errno != EINVAL && errno != EROFS)
    throw WriteError(errno_code(errno), path, "fsync");
  const int fd = t.fd;
  t.fd = -1;
  if (::close(fd) != 0) throw WriteError(errno_code(errno), path, "close");
  if (::rename(t.path.c_str(), path.c_str()) != 0)
    throw WriteError(errno_code(errno), path, "rename");
  t.keep = true;
  sync_directory(path.parent_path().empty() ? fs::path(".") : path.parent_path());
}
}  // namespace

WriteError::WriteError(std::error_code ec, const fs::path& path, const std::string& what)
    : std::system_error(ec, what_text(path, what)), path_(path) {}

fs::path temporary_name(const fs::path& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  return path.parent_path() / fmt::format(".{}.tmp-{}-{:08x}", path.filename().string(), ::getpid(),
                                          static_cast<unsigned>(rng()));
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

void write_file_atomic(const fs::path& path, std::string_view data) {
  TempFile t{temporary_name(path)};
  t.fd = ::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (t.fd < 0) {
    t.keep = true;  // nothing was created
    throw WriteError(errno_code(errno), path);
  }
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(t.fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw WriteError(errno_code(errno), path);
    }
    if (n == 0) throw WriteError(errno_code(EIO), path, "write returned 0");
    done += static_cast<std::size_t>(n);
  }
  fsync_and_rename(t, path);
}

void produce_file_atomic(const fs::path& path, const std::function<void(const fs::path&)>& produce,
                         const std::function<bool(const fs::path&)>& complete) {
  TempFile t{temporary_name(path)};
  errno = 0;
  produce(t.path);
  const int produce_errno = errno;
  struct stat st {};
  if (::stat(t.path.c_str(), &st) != 0) throw WriteError(errno_code(errno), path, "not produced");
  if (st.st_size == 0 || !complete(t.path)) {
    // The producer does not report its write errors: name the likeliest one it met.
    const int e = (produce_errno == ENOSPC || produce_errno == EFBIG || produce_errno == EDQUOT ||
                   produce_errno == EIO)
                      ? produce_errno
                      : EIO;
    throw WriteError(
        errno_code(e), path,
        fmt::format("incomplete file of {} bytes", static_cast<long long>(st.st_size)));
  }
  fsync_and_rename(t, path);
}

std::string read_input_file(const fs::path& path, const std::string& field,
                            std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(field, path.string(), "cannot be read: " + errno_code(errno).message());
  if (S_ISDIR(st.st_mode)) throw InputError(field, path.string(), "is a folder, not a file");
  if (!S_ISREG(st.st_mode))
    throw InputError(field, path.string(), "is not a regular file (a device, pipe or socket)");
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    throw InputError(field, path.string(),
                     fmt::format("is {} bytes; input files are limited to {} bytes",
                                 static_cast<long long>(st.st_size), max_bytes));
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw InputError(field, path.string(), "cannot be read: " + errno_code(errno).message());
  std::string out;
  out.resize(static_cast<std::size_t>(st.st_size));
  std::size_t done = 0;
  // Read at most max_bytes + 1: a file that grew since stat is still refused.
  while (true) {
    if (done == out.size()) {
      if (out.size() > max_bytes) break;
      out.resize(std::min<std::uintmax_t>(max_bytes + 1, out.size() + 65536));
    }
    const ssize_t n = ::read(fd, out.data() + done, out.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw InputError(field, path.string(), "cannot be read: " + errno_code(e).message());
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  out.resize(done);
  if (done > max_bytes)
    throw InputError(field, path.string(),
                     fmt::format("is larger than the input-file limit of {} bytes", max_bytes));
  return out;
}

}  // namespace awefarm::io
