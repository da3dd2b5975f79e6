#include "awefarm/runs/mpi_backend.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "awefarm/core/error.hpp"

namespace awefarm::runs {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// The engine's side of the socket to awefarm-mpi's rank 0. When rank 0 goes away (mpirun tore
/// the job down: a rank died, or mpirun was signalled) the launcher reports itself stopped, the
/// engine stops as on SIGTERM, and the runs still out are reported ended by SIGKILL.
class RelayLauncher final : public RunLauncher {
 public:
  explicit RelayLauncher(int fd) : fd_(fd) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (slots_ <= 0) {
      if (eof_ || std::chrono::steady_clock::now() > until)
        throw InputError(kMpiFdVariable, std::to_string(fd),
                         "does not answer (awefarm-mpi's rank 0 sends no hello)");
      for (const json& m : receive(1000))
        if (m.value("op", "") == "hello") slots_ = m.value("slots", 0);
    }
  }
  ~RelayLauncher() override { ::close(fd_); }
  int slots() const override { return slots_; }
  long start(const std::vector<std::string>& argv, const fs::path& log) override {
    const long h = next_++;
    running_.insert(h);
    send({{"op", "start"}, {"id", h}, {"argv", argv}, {"log", log.string()}});
    return h;
  }
  std::vector<std::pair<long, int>> wait(int timeout_ms) override {
    std::vector<std::pair<long, int>> out;
    if (stopped_ != 0 && reported_stop_) {
      // Rank 0 is gone: whatever was still running there is lost.
      for (long h : running_) out.emplace_back(h, SIGKILL);
      running_.clear();
      return out;
    }
    for (const json& m : receive(timeout_ms)) {
      if (m.value("op", "") != "ended") continue;
      const long h = m.value("id", -1L);
      if (running_.erase(h) != 0) out.emplace_back(h, m.value("status", SIGKILL));
    }
    if (eof_ && stopped_ == 0) stopped_ = SIGTERM;
    if (stopped_ != 0) reported_stop_ = true;
    return out;
  }
  void signal(long handle, int sig) override {
    if (running_.contains(handle)) send({{"op", "signal"}, {"id", handle}, {"sig", sig}});
  }
  int stopped() const override { return stopped_; }

 private:
  void send(const json& m) {
    if (eof_) return;
    const std::string line = m.dump() + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::send(fd_, line.data() + done, line.size() - done, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        eof_ = true;
        return;
      }
      done += static_cast<std::size_t>(n);
    }
  }
  /// Complete lines that arrive within `timeout_ms` (returns early on the first, or a signal).
  std::vector<json> receive(int timeout_ms) {
    std::vector<json> out;
    auto take_lines = [&] {
      std::size_t pos;
      while ((pos = buf_.find('\n')) != std::string::npos) {
        const std::string line = buf_.substr(0, pos);
        buf_.erase(0, pos + 1);
        json m = json::parse(line, nullptr, false);
        if (m.is_object()) out.push_back(std::move(m));
      }
    };
    take_lines();
    if (!out.empty() || eof_) return out;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return out;
    char chunk[65536];
    while (true) {
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) {
        buf_.append(chunk, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) eof_ = true;
      if (n < 0 && errno == EINTR) continue;
      break;
    }
    take_lines();
    return out;
  }

  int fd_;
  int slots_ = 0;
  long next_ = 1;
  std::set<long> running_;
  std::string buf_;
  bool eof_ = false;
  int stopped_ = 0;
  bool reported_stop_ = false;
};

}  // namespace

std::shared_ptr<RunLauncher> relay_launcher(int fd) { return std::make_shared<RelayLauncher>(fd); }

std::shared_ptr<RunLauncher> mpi_launcher(const std::vector<std::string>& argv) {
  if (const char* v = std::getenv(kMpiFdVariable)) {
    char* end = nullptr;
    const long fd = std::strtol(v, &end, 10);
    if (end == v || *end != '\0' || fd < 3 || fd > 1 << 20)
      throw InputError(kMpiFdVariable, v, "must be the number of an open socket");
    return relay_launcher(static_cast<int>(fd));
  }
  // Become awefarm-mpi (same process: mpirun's environment and process stay).
  std::string self = fs::read_symlink("/proc/self/exe").string();
  const std::string deleted = " (deleted)";
  if (self.ends_with(deleted)) self.resize(self.size() - deleted.size());
  const fs::path launcher = fs::path(self).parent_path() / "awefarm-mpi";
  std::error_code ec;
  if (!fs::is_regular_file(launcher, ec))
    throw InputError("mpi", launcher.string(),
                     "does not exist: this awefarm was built without the MPI backend (it needs "
                     "Open MPI at build time: libopenmpi-dev, docs/runs.md \"Backends\")");
  std::vector<std::string> a = {launcher.string(), self};
  a.insert(a.end(), argv.begin() + (argv.empty() ? 0 : 1), argv.end());
  std::vector<char*> cargv;
  for (auto& s : a) cargv.push_back(s.data());
  cargv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  ::execv(cargv[0], cargv.data());
  throw InputError("mpi", launcher.string(),
                   fmt::format("cannot be started: {}", std::strerror(errno)));
}

}  // namespace awefarm::runs
