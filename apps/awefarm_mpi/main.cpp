// awefarm-mpi: the launcher of the run engine's MPI backend (docs/runs.md "Backends"). The only
// program of the project that links MPI; it links neither IPOPT nor MUMPS nor any awefarm
// library (Debian's sequential MUMPS carries MPI stub symbols that clash with Open MPI).
//
//   mpirun -n N awefarm study STUDY.toml --out DIR --mpi   (awefarm execs awefarm-mpi)
//   mpirun -n N awefarm-mpi /path/to/awefarm study STUDY.toml --out DIR --mpi
//
// Rank 0 starts the awefarm command (its arguments) as a child, the driver, in its own process
// group, with a socket named by AWEFARM_MPI_FD (protocol: include/awefarm/runs/mpi_backend.hpp),
// and relays: runs to free worker ranks 1..N-1 (one run each), their wait statuses back, signals
// to them. A worker starts each run as its own child (PR_SET_PDEATHSIG = SIGKILL: a run never
// outlives its rank) with stdout and stderr into the run's log. Both sides send a heartbeat every
// second; a worker silent for AWEFARM_MPI_TIMEOUT seconds (default 20; only possible under
// `mpirun --enable-recovery`, otherwise mpirun ends the whole job when a rank dies) is lost: its
// run is reported ended by SIGKILL (outcome killed; --resume solves it again) and it gets no
// more runs. A worker that no longer hears rank 0 kills its run and exits. Rank 0 exits with the
// driver's exit code (128 + signal if the driver was killed).
#include <fcntl.h>
#include <mpi.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <list>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "awefarm/runs/spawn.hpp"

extern char** environ;

namespace {
using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr int kTag = 7;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double timeout_s() {
  const char* v = std::getenv("AWEFARM_MPI_TIMEOUT");
  const double t = v ? std::atof(v) : 20.0;
  return t > 0 ? t : 20.0;
}

/// Non-blocking sends whose buffers live until they complete (a send to a rank that died must
/// not block the relay).
class Sender {
 public:
  void send(int rank, const json& m) {
    out_.push_back({m.dump(), MPI_REQUEST_NULL});
    auto& b = out_.back();
    MPI_Isend(b.text.data(), static_cast<int>(b.text.size()), MPI_CHAR, rank, kTag, MPI_COMM_WORLD,
              &b.req);
    progress();
  }
  void progress() {
    for (auto it = out_.begin(); it != out_.end();) {
      int done = 0;
      MPI_Test(&it->req, &done, MPI_STATUS_IGNORE);
      it = done ? out_.erase(it) : std::next(it);
    }
  }
  /// Waits up to `s` seconds for the pending sends (to live ranks) to complete.
  void drain(double s) {
    const auto t0 = Clock::now();
    while (!out_.empty() && seconds_since(t0) < s) {
      progress();
      ::usleep(1000);
    }
  }

 private:
  struct Buffer {
    std::string text;
    MPI_Request req;
  };
  std::list<Buffer> out_;
};

/// Messages that have arrived (source rank, object).
std::vector<std::pair<int, json>> receive_pending() {
  std::vector<std::pair<int, json>> out;
  while (true) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &flag, &st);
    if (!flag) break;
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string s(static_cast<std::size_t>(n), '\0');
    MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, kTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    json m = json::parse(s, nullptr, false);
    if (m.is_object()) out.emplace_back(st.MPI_SOURCE, std::move(m));
  }
  return out;
}

void handle_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

// ---------------------------------------------------------------------------------------------
// Worker ranks.

struct Child {
  pid_t pid;
  int pidfd;
};

int worker(int rank) {
  // SIGTERM from mpirun reaches the runs too (the rank's process group): the worker stays to
  // report how they ended until mpirun's SIGKILL.
  handle_signals();
  Sender tx;
  std::map<long, Child> children;
  const double timeout = timeout_s();
  auto heard = Clock::now();
  auto beat = Clock::now() - std::chrono::hours(1);
  char host[MPI_MAX_PROCESSOR_NAME] = {};
  int len = 0;
  MPI_Get_processor_name(host, &len);
  bool quit = false, finalize = true;
  const pid_t launcher = ::getppid();  // mpirun's daemon: if it goes, so does this rank
  auto kill_all = [&] {
    for (auto& [h, c] : children) ::kill(c.pid, SIGKILL);
    for (auto& [h, c] : children) {
      ::waitpid(c.pid, nullptr, 0);
      if (c.pidfd >= 0) ::close(c.pidfd);
    }
    children.clear();
  };
  while (!quit) {
    if (seconds_since(beat) >= 1.0) {
      tx.send(0, {{"op", "alive"}, {"host", host}, {"pid", ::getpid()}});
      beat = Clock::now();
    }
    std::vector<pollfd> fds;
    for (const auto& [h, c] : children)
      if (c.pidfd >= 0) fds.push_back({c.pidfd, POLLIN, 0});
    if (!fds.empty())
      ::poll(fds.data(), fds.size(), 2);
    else
      ::usleep(2000);
    for (auto it = children.begin(); it != children.end();) {
      int status = 0;
      if (::waitpid(it->second.pid, &status, WNOHANG) == it->second.pid) {
        tx.send(0, {{"op", "ended"}, {"id", it->first}, {"status", status}});
        if (it->second.pidfd >= 0) ::close(it->second.pidfd);
        it = children.erase(it);
      } else {
        ++it;
      }
    }
    for (auto& [src, m] : receive_pending()) {
      if (src != 0) continue;
      heard = Clock::now();
      const std::string op = m.value("op", "");
      if (op == "start") {
        const long h = m.value("id", -1L);
        const pid_t pid = awefarm::runs::spawn_logged(m["argv"].get<std::vector<std::string>>(),
                                                      m.value("log", ""));
        if (pid < 0) {
          tx.send(0, {{"op", "ended"}, {"id", h}, {"status", 127 << 8}});
          continue;
        }
        children[h] = {pid, awefarm::runs::open_pidfd(pid)};
      } else if (op == "signal") {
        const auto it = children.find(m.value("id", -1L));
        if (it != children.end()) ::kill(it->second.pid, m.value("sig", SIGTERM));
      } else if (op == "quit") {
        quit = true;
        finalize = m.value("finalize", true);
      }
    }
    tx.progress();
    if (::getppid() != launcher) {
      std::fprintf(stderr, "awefarm-mpi: rank %d (%s): mpirun is gone; stopping my run\n", rank,
                   host);
      kill_all();
      std::_Exit(1);
    }
    if (seconds_since(heard) > timeout) {
      std::fprintf(stderr,
                   "awefarm-mpi: rank %d (%s): no message from rank 0 for %.0f s; stopping my "
                   "run\n",
                   rank, host, timeout);
      kill_all();
      std::_Exit(1);
    }
  }
  kill_all();
  tx.drain(5);
  // After a lost rank MPI_Finalize can wait for it forever (Open MPI 4.1, --enable-recovery).
  if (finalize) MPI_Finalize();
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Rank 0: the relay between the driver and the workers.

struct Worker {
  int rank;
  std::string host;
  long run = 0;  // the handle it runs (0: free)
  std::string log;
  Clock::time_point heard = Clock::now();
  bool lost = false;
};

bool send_line(int fd, const json& m) {
  const std::string line = m.dump() + "\n";
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::send(fd, line.data() + done, line.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

int rank0(int argc, char** argv, int size) {
  if (argc < 2 || size < 2) {
    std::fprintf(
        stderr,
        "awefarm-mpi: error: %s\nUsage: mpirun -n N awefarm-mpi AWEFARM COMMAND ... "
        "(N >= 2: rank 0 schedules, ranks 1..N-1 solve one run each; docs/runs.md)\n",
        argc < 2 ? "no awefarm command given" : "needs at least 2 MPI ranks (mpirun -n N, N >= 2)");
    Sender tx;
    for (int r = 1; r < size; ++r) tx.send(r, {{"op", "quit"}});
    tx.drain(5);
    MPI_Finalize();
    return 2;
  }
  handle_signals();
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    std::perror("awefarm-mpi: socketpair");
    return 1;
  }
  // The driver's arguments, socket and environment are prepared before fork(): MPI runs threads,
  // so the child only makes async-signal-safe calls.
  std::vector<char*> dargv(argv + 1, argv + argc);
  dargv.push_back(nullptr);
  const int driver_fd = ::dup(sv[1]);  // without FD_CLOEXEC: the driver inherits it
  std::vector<std::string> env_s = {"AWEFARM_MPI_FD=" + std::to_string(driver_fd)};
  for (char** e = environ; *e; ++e)
    if (!std::string(*e).starts_with("AWEFARM_MPI_FD=")) env_s.emplace_back(*e);
  std::vector<char*> denv;
  for (auto& e : env_s) denv.push_back(e.data());
  denv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t driver = ::fork();
  if (driver < 0) {
    std::perror("awefarm-mpi: fork");
    return 1;
  }
  if (driver == 0) {
    // Its own process group: mpirun's SIGKILL of rank 0's group must not cut the driver's
    // cleanup short; rank 0 forwards the signals it gets, and its death (EOF, SIGTERM) stops it.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::signal(s, SIG_DFL);
    ::execve(dargv[0], dargv.data(), denv.data());
    const char msg[] = "awefarm-mpi: cannot start the awefarm command (give its full path)\n";
    [[maybe_unused]] const auto n = ::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  ::close(driver_fd);
  ::close(sv[1]);
  const int sock = sv[0];
  Sender tx;
  std::vector<Worker> workers;
  for (int r = 1; r < size; ++r) workers.push_back({r, "", 0, "", Clock::now(), false});
  std::deque<json> queued;    // starts waiting for a free worker
  std::map<long, int> where;  // handle → index into workers
  const double timeout = timeout_s();
  auto beat = Clock::now() - std::chrono::hours(1);
  bool driver_gone = false, told_no_workers = false;
  std::string buf;
  send_line(sock, {{"op", "hello"}, {"slots", size - 1}});

  auto ended = [&](long h, int status) {
    send_line(sock, {{"op", "ended"}, {"id", h}, {"status", status}});
  };
  auto assign = [&] {
    while (!queued.empty()) {
      auto w = std::find_if(workers.begin(), workers.end(),
                            [](const Worker& x) { return !x.lost && x.run == 0; });
      if (w == workers.end()) return;
      json m = std::move(queued.front());
      queued.pop_front();
      w->run = m.value("id", -1L);
      w->log = m.value("log", "");
      where[w->run] = static_cast<int>(w - workers.begin());
      tx.send(w->rank, m);
    }
  };
  const pid_t launcher = ::getppid();
  while (!driver_gone) {
    if (::getppid() != launcher) {  // mpirun is gone: stop the driver (it cleans up)
      ::kill(driver, SIGTERM);
      std::_Exit(1);
    }
    if (g_signal != 0) {
      ::kill(driver, g_signal);
      g_signal = 0;
    }
    pollfd p{sock, POLLIN, 0};
    if (::poll(&p, 1, 2) > 0) {
      char chunk[65536];
      const ssize_t n = ::recv(sock, chunk, sizeof chunk, MSG_DONTWAIT);
      if (n > 0) buf.append(chunk, static_cast<std::size_t>(n));
      if (n == 0) driver_gone = true;
    }
    std::size_t pos;
    while ((pos = buf.find('\n')) != std::string::npos) {
      json m = json::parse(buf.substr(0, pos), nullptr, false);
      buf.erase(0, pos + 1);
      if (!m.is_object()) continue;
      const std::string op = m.value("op", "");
      const long h = m.value("id", -1L);
      if (op == "start") {
        queued.push_back(std::move(m));
      } else if (op == "signal") {
        if (const auto it = where.find(h); it != where.end()) {
          tx.send(workers[it->second].rank, m);
        } else {
          // Not started on a worker yet: it ends here, by that signal.
          const auto q = std::find_if(queued.begin(), queued.end(),
                                      [&](const json& x) { return x.value("id", -1L) == h; });
          if (q != queued.end()) {
            queued.erase(q);
            ended(h, m.value("sig", SIGTERM) & 0x7f);
          }
        }
      }
    }
    for (auto& [src, m] : receive_pending()) {
      if (src < 1 || src >= size) continue;
      Worker& w = workers[src - 1];
      if (w.lost) continue;  // a late message of a rank declared lost: its run was reported
      w.heard = Clock::now();
      const std::string op = m.value("op", "");
      if (op == "alive") {
        w.host = m.value("host", "");
      } else if (op == "ended") {
        const long h = m.value("id", -1L);
        if (h == w.run) {
          w.run = 0;
          where.erase(h);
          ended(h, m.value("status", SIGKILL));
        }
      }
    }
    if (seconds_since(beat) >= 1.0) {
      for (const auto& w : workers)
        if (!w.lost) tx.send(w.rank, {{"op", "alive"}});
      beat = Clock::now();
    }
    int live = 0;
    for (auto& w : workers) {
      if (!w.lost && seconds_since(w.heard) > timeout) {
        w.lost = true;
        std::fprintf(
            stderr, "awefarm-mpi: rank %d (%s) sent nothing for %.0f s: lost; %s\n", w.rank,
            w.host.empty() ? "?" : w.host.c_str(), timeout,
            w.run ? "its run is reported killed (--resume solves it again)" : "it had no run");
        if (w.run != 0) {
          std::ofstream(w.log, std::ios::app)
              << "awefarm-mpi: MPI rank " << w.rank << " (" << w.host
              << ") running this run stopped answering; the run is lost\n";
          where.erase(w.run);
          ended(w.run, SIGKILL);
          w.run = 0;
        }
      }
      live += w.lost ? 0 : 1;
    }
    if (live == 0 && !told_no_workers) {
      std::fprintf(stderr, "awefarm-mpi: no worker rank left: stopping the command\n");
      ::kill(driver, SIGTERM);
      told_no_workers = true;
    }
    assign();
    tx.progress();
  }
  int status = 0;
  while (::waitpid(driver, &status, 0) < 0 && errno == EINTR) {
  }
  const int exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  // After a lost rank MPI_Finalize can wait for it forever (Open MPI 4.1, --enable-recovery):
  // then every rank ends without it.
  const bool finalize =
      std::none_of(workers.begin(), workers.end(), [](const Worker& w) { return w.lost; });
  for (const auto& w : workers) tx.send(w.rank, {{"op", "quit"}, {"finalize", finalize}});
  tx.drain(5);
  if (finalize) MPI_Finalize();
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (rank != 0) return worker(rank);
  return rank0(argc, argv, size);
}
