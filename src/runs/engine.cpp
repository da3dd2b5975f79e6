#include "awefarm/runs/engine.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "awefarm/core/enum_names.hpp"
#include "awefarm/core/error.hpp"
#include "awefarm/core/exit_codes.hpp"
#include "awefarm/io/orbit_io.hpp"
#include "awefarm/io/output_dir.hpp"
#include "awefarm/runs/spawn.hpp"

namespace awefarm::runs {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {
constexpr EnumNames<RunOutcome, 7> kOutcomes{{{RunOutcome::kConverged, "converged"},
                                              {RunOutcome::kFailed, "failed"},
                                              {RunOutcome::kError, "error"},
                                              {RunOutcome::kCrashed, "crashed"},
                                              {RunOutcome::kKilled, "killed"},
                                              {RunOutcome::kSkipped, "skipped"},
                                              {RunOutcome::kInterrupted, "interrupted"}}};
}  // namespace

const char* to_string(RunOutcome o) { return enum_name(kOutcomes, o).data(); }

namespace {

/// A recorded outcome (an interrupted run is recorded as none of them).
std::optional<RunOutcome> outcome_from_string(const std::string& s) {
  for (const auto& [o, name] : kOutcomes)
    if (o != RunOutcome::kInterrupted && s == name) return o;
  return std::nullopt;
}

/// Outcomes a resumed engine keeps (deterministic results); the others are solved again.
bool is_final(RunOutcome o) {
  return o == RunOutcome::kConverged || o == RunOutcome::kFailed || o == RunOutcome::kError;
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) {
  if (g_signal == 0) g_signal = sig;
}

json identity_of(const RunSpec& s) {
  std::string text = s.scenario_text;
  if (!s.scenario_file.empty()) text = io::read_text(s.scenario_file);
  return json{
      {"scenario_file", s.scenario_file.empty() ? json(nullptr) : json(s.scenario_file.string())},
      {"scenario_text", text},
      {"overrides", s.overrides},
      {"args", s.args}};
}

/// The last non-empty line of a log (for an error's detail), at most 200 characters.
std::string last_line(const fs::path& log) {
  std::ifstream f(log);
  std::string line, last;
  while (std::getline(f, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 200) last = last.substr(0, 197) + "...";
  return last;
}

void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / (".tmp_" + path.filename().string());
  io::write_text(tmp, text);
  fs::rename(tmp, path);
}

}  // namespace

std::string signal_name(int sig) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 32))
  if (const char* abbrev = sigabbrev_np(sig)) return std::string("SIG") + abbrev;
#endif
  return fmt::format("signal {}", sig);
}

namespace {

/// The local backend: children of this process. A child never outlives the engine: it is
/// started with PR_SET_PDEATHSIG = SIGKILL, so even when the engine itself is SIGKILLed no
/// orphan keeps writing into a folder that a resumed engine is cleaning up.
class LocalLauncher final : public RunLauncher {
 public:
  explicit LocalLauncher(int jobs) : jobs_(jobs) {}
  ~LocalLauncher() override {
    for (const auto& [pid, fd] : children_)
      if (fd >= 0) ::close(fd);
  }
  int slots() const override { return jobs_; }
  long start(const std::vector<std::string>& args, const fs::path& log) override {
    const pid_t pid = spawn_logged(args, log.string());
    if (pid < 0) throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
    children_[pid] = open_pidfd(pid);
    return pid;
  }
  std::vector<std::pair<long, int>> wait(int timeout_ms) override {
    auto reap = [&] {
      std::vector<std::pair<long, int>> out;
      for (auto it = children_.begin(); it != children_.end();) {
        int status = 0;
        if (::waitpid(static_cast<pid_t>(it->first), &status, WNOHANG) == it->first) {
          out.emplace_back(it->first, status);
          if (it->second >= 0) ::close(it->second);
          it = children_.erase(it);
        } else {
          ++it;
        }
      }
      return out;
    };
    auto out = reap();
    if (!out.empty() || children_.empty()) return out;
    // poll() on the children's pidfds returns as soon as one exits, or when a signal arrives.
    std::vector<pollfd> fds;
    for (const auto& [pid, fd] : children_)
      if (fd >= 0) fds.push_back({fd, POLLIN, 0});
    if (fds.size() == children_.size())
      ::poll(fds.data(), fds.size(), timeout_ms);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 20)));
    return reap();
  }
  void signal(long handle, int sig) override { ::kill(static_cast<pid_t>(handle), sig); }

 private:
  int jobs_;
  std::map<long, int> children_;  // pid → pidfd
};

}  // namespace

struct RunEngine::Impl {
  fs::path root;
  EngineOptions opt;
  int jobs = 1;
  int lock_fd = -1;
  std::vector<RunRecord> records;            // in add order
  std::map<std::string, std::size_t> index;  // id → records
  std::deque<std::size_t> waiting;           // added, not started, not finished
  std::shared_ptr<RunLauncher> launcher;
  struct Running {
    std::size_t rec;
    long handle;
    fs::path tmp;
    Clock::time_point start;
    std::streamoff log_offset = 0;
    std::string partial;
    Clock::time_point last_iter_line;
  };
  std::map<long, Running> running;
  std::vector<std::size_t> resumed_now;  // reused at add(), reported by run()
  Clock::time_point t0 = Clock::now();
  double solved_time = 0;  // sum of wall times of the runs solved by this engine
  int solved = 0, done = 0;
  int interrupt = 0;
  std::string self;

  fs::path final_dir(const std::string& id) const { return root / id; }
  fs::path tmp_dir(const std::string& id) const {
    const fs::path d = root / id;
    return d.parent_path() / (".tmp_" + d.filename().string());
  }
  fs::path old_dir(const std::string& id) const {
    const fs::path d = root / id;
    return d.parent_path() / (".old_" + d.filename().string());
  }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }

  void progress(const std::string& line) const {
    if (!opt.quiet) fmt::print(stderr, "[{}] {}\n", opt.label, line);
  }

  /// "(3/5 done, 2 running, 41 s elapsed, ~60 s left)".
  std::string status_line() const {
    const std::size_t total = records.size();
    const std::size_t left = total - done;
    std::string eta = "?";
    if (solved > 0) {
      const double per = solved_time / solved;
      const double work = per * (static_cast<double>(waiting.size()) + 0.5 * running.size());
      eta = fmt::format("~{:.0f} s", work / jobs);
    } else if (left == 0) {
      eta = "0 s";
    }
    return fmt::format("({}/{} done, {} running, {:.0f} s elapsed, {} left)", done, total,
                       running.size(), elapsed(), eta);
  }

  void report_finished(const RunRecord& r) {
    ++done;
    if (opt.quiet) return;
    std::string what = opt.describe ? opt.describe(r) : "";
    if (what.empty()) {
      what = to_string(r.outcome);
      if (!r.detail.empty()) what += " (" + r.detail + ")";
    }
    progress(
        fmt::format("{} {}{} {}", r.spec.id, what, r.resumed ? " (resumed)" : "", status_line()));
  }

  RunRecord read_finished(const RunSpec& spec) const {
    RunRecord r;
    r.spec = spec;
    r.dir = final_dir(spec.id);
    const json meta = io::read_json(r.dir / "run.json");
    r.outcome = outcome_from_string(meta.value("outcome", "")).value_or(RunOutcome::kError);
    r.detail = meta.value("detail", "");
    r.exit_code = meta.value("exit_code", -1);
    r.signal = meta.value("signal", 0);
    r.wall_time = meta.value("wall_time_s", 0.0);
    r.warm_start_used = meta.value("warm_start_used", "");
    r.solution = io::read_json(r.dir / "solution.json");
    r.resumed = true;
    return r;
  }

  bool ready(const RunRecord& r) const {
    if (r.spec.warm_start.empty()) return true;
    const auto it = index.find(r.spec.warm_start);
    return it != index.end() && records[it->second].finished() &&
           records[it->second].outcome != RunOutcome::kInterrupted;
  }
  bool dep_finished(const RunRecord& r) const {
    if (r.spec.warm_start.empty()) return true;
    const auto it = index.find(r.spec.warm_start);
    return it != index.end() && records[it->second].finished();
  }

  void start(std::size_t i) {
    RunRecord& r = records[i];
    const RunSpec& s = r.spec;
    std::vector<std::string> args = {self, "solve"};
    const fs::path tmp = tmp_dir(s.id);
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    io::write_text(tmp / "solve.log", "");  // the engine's signature (the child truncates it)
    if (s.scenario_file.empty()) {
      io::write_text(tmp / "scenario.toml", s.scenario_text);
      args.push_back((tmp / "scenario.toml").string());
    } else {
      args.push_back(fs::absolute(s.scenario_file).string());
    }
    args.insert(args.end(), {"--out", tmp.string()});
    for (const auto& o : s.overrides) args.insert(args.end(), {"--set", o});
    args.insert(args.end(), s.args.begin(), s.args.end());
    r.warm_start_used.clear();
    if (!s.warm_start.empty()) {
      const RunRecord& dep = records[index.at(s.warm_start)];
      if (dep.outcome == RunOutcome::kConverged) {
        args.insert(args.end(), {"--start", (dep.dir / "nlp_point.json").string()});
        r.warm_start_used = s.warm_start;
      }
    } else if (!s.start_file.empty()) {
      args.insert(args.end(), {"--start", fs::absolute(s.start_file).string()});
      r.warm_start_used = s.start_file.string();
    }
    const fs::path log = tmp / "solve.log";
    const long h = launcher->start(args, log);
    Running run{i, h, tmp, Clock::now(), 0, {}, Clock::now() - std::chrono::hours(1)};
    running.emplace(h, std::move(run));
    std::string how =
        r.warm_start_used.empty()
            ? (s.warm_start.empty()
                   ? ""
                   : fmt::format(" (cold: warm start {} did not converge)", s.warm_start))
            : fmt::format(" (warm start from {})", r.warm_start_used);
    progress(fmt::format("{} started{} {}", s.id, how, status_line()));
  }

  /// Forwards new complete lines of a running child's log: stage changes always, IPOPT
  /// iteration lines at most every 10 s per run.
  void tail(Running& run) {
    if (opt.quiet || !opt.forward_progress) return;
    std::ifstream f(run.tmp / "solve.log", std::ios::binary);
    if (!f) return;
    f.seekg(run.log_offset);
    std::string chunk((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    run.log_offset += static_cast<std::streamoff>(chunk.size());
    run.partial += chunk;
    std::size_t pos;
    while ((pos = run.partial.find('\n')) != std::string::npos) {
      std::string line = run.partial.substr(0, pos);
      run.partial.erase(0, pos + 1);
      if (!line.starts_with("[solve]")) continue;
      std::string body = line.substr(7);
      const auto first = body.find_first_not_of(' ');
      body = first == std::string::npos ? "" : body.substr(first);
      const bool iteration = body.find(" iter ") != std::string::npos && !body.starts_with("stage");
      if (iteration) {
        if (Clock::now() - run.last_iter_line < std::chrono::seconds(10)) continue;
        run.last_iter_line = Clock::now();
      }
      if (body.size() > 160) body = body.substr(0, 157) + "...";
      fmt::print(stderr, "[{} {}] {}\n", opt.label, records[run.rec].spec.id, body);
    }
  }

  /// Classifies an exited child and moves its folder into place (or removes it when the engine
  /// was interrupted).
  void finish(Running& run, int status) {
    tail(run);
    RunRecord& r = records[run.rec];
    r.wall_time = std::chrono::duration<double>(Clock::now() - run.start).count();
    r.dir = final_dir(r.spec.id);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    const json sol = io::read_json(run.tmp / "solution.json");
    const fs::path log = run.tmp / "solve.log";
    if (interrupt != 0 && (r.signal != 0 || r.exit_code != 0)) {
      r.outcome = RunOutcome::kInterrupted;
      r.detail = "interrupted by " + signal_name(interrupt);
      std::error_code ec;
      fs::remove_all(run.tmp, ec);
      r.solution = json::value_t::discarded;
      return;
    }
    if (r.signal != 0) {
      const int s = r.signal;
      const bool killed = s == SIGKILL || s == SIGTERM || s == SIGINT || s == SIGHUP;
      r.outcome = killed ? RunOutcome::kKilled : RunOutcome::kCrashed;
      r.detail = (killed ? "killed by " : "crashed with ") + signal_name(s);
    } else if (r.exit_code == 0 && sol.is_object() && sol.value("succeeded", false)) {
      r.outcome = RunOutcome::kConverged;
    } else if (r.exit_code == 3 && sol.is_object()) {
      r.outcome = RunOutcome::kFailed;
      r.detail = io::solution_failure_text(sol, "solver failure");
    } else {
      r.outcome = RunOutcome::kError;
      r.detail = fmt::format("exit code {}: {}", r.exit_code, last_line(log));
    }
    // The child's own staging folders (left by a crash) are no part of a finished run.
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(run.tmp, ec))
      if (e.path().filename().string().starts_with(".awefarm-staging-"))
        fs::remove_all(e.path(), ec);
    const json meta{{"schema", "awefarm.run/1"},
                    {"id", r.spec.id},
                    {"identity", identity_of(r.spec)},
                    {"warm_start", r.spec.warm_start},
                    {"warm_start_used", r.warm_start_used},
                    {"outcome", to_string(r.outcome)},
                    {"detail", r.detail},
                    {"exit_code", r.exit_code},
                    {"signal", r.signal},
                    {"signal_name", r.signal ? json(signal_name(r.signal)) : json(nullptr)},
                    {"wall_time_s", r.wall_time},
                    {"tag", r.spec.tag}};
    write_atomically(run.tmp / "run.json", meta.dump(1) + "\n");
    // Into place: an older folder of the same run is moved aside first and removed last, so at
    // every instant one complete folder exists under the final name or under .old_.
    const fs::path fin = final_dir(r.spec.id), old = old_dir(r.spec.id);
    fs::remove_all(old);
    if (fs::exists(fin)) fs::rename(fin, old);
    fs::rename(run.tmp, fin);
    fs::remove_all(old);
    r.solution = io::read_json(fin / "solution.json");
    solved_time += r.wall_time;
    ++solved;
  }

  void finish_skipped(std::size_t i) {
    RunRecord& r = records[i];
    r.outcome = RunOutcome::kSkipped;
    const RunRecord& dep = records[index.at(r.spec.warm_start)];
    r.detail = fmt::format("its warm start {} is {}", dep.spec.id, to_string(dep.outcome));
    r.dir.clear();
    r.solution = json::value_t::discarded;
  }
};

RunEngine::RunEngine(fs::path root, EngineOptions options) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.root = std::move(root);
  m.opt = std::move(options);
  require(m.opt.jobs >= 0, "jobs", m.opt.jobs, "must be >= 0 (0: number of cores)");
  m.jobs = m.opt.jobs > 0 ? m.opt.jobs
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  m.launcher = m.opt.launcher ? m.opt.launcher : std::make_shared<LocalLauncher>(m.jobs);
  m.jobs = m.launcher->slots();
  m.self = m.opt.executable;
  if (m.self.empty()) {
    m.self = fs::read_symlink("/proc/self/exe").string();
    const std::string deleted = " (deleted)";  // the binary was rebuilt while running
    if (m.self.ends_with(deleted)) m.self.resize(m.self.size() - deleted.size());
  }
  std::error_code ec;
  if (fs::exists(m.root, ec) && !fs::is_directory(m.root, ec))
    throw InputError("out", m.root.string(), "exists and is not a folder");
  fs::create_directories(m.root, ec);
  if (ec) throw InputError("out", m.root.string(), "cannot be created: " + ec.message());
  m.lock_fd = ::open(m.root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (m.lock_fd < 0 || ::flock(m.lock_fd, LOCK_EX | LOCK_NB) != 0) {
    if (m.lock_fd >= 0) ::close(m.lock_fd);
    m.lock_fd = -1;
    throw InputError("out", m.root.string(), "is in use by another running awefarm command");
  }
  // Leftovers of an engine that died (we hold the lock, so nobody is using them): staging
  // folders of runs and of summary files are unfinished work; an .old_ folder whose replacement
  // never arrived is the last finished run and goes back under its name.
  std::vector<fs::path> dirs = {m.root};
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    std::vector<fs::path> sub;
    for (const auto& e : fs::directory_iterator(dirs[k], ec)) {
      if (!e.is_directory(ec) || e.is_symlink(ec)) continue;
      const std::string name = e.path().filename().string();
      // Only folders with the engine's signature (a child's solve.log, a run.json) are touched.
      if (name.starts_with(".awefarm-staging-") ||
          (name.starts_with(".tmp_") && fs::exists(e.path() / "solve.log", ec))) {
        fs::remove_all(e.path(), ec);
      } else if (name.starts_with(".old_") && fs::exists(e.path() / "run.json", ec)) {
        const fs::path fin = e.path().parent_path() / name.substr(5);
        if (!fs::exists(fin, ec))
          fs::rename(e.path(), fin, ec);
        else
          fs::remove_all(e.path(), ec);
      } else if (k == 0 || dirs[k].parent_path() == m.root) {
        sub.push_back(e.path());  // run ids are at most three levels deep
      }
    }
    if (dirs.size() < 10000) dirs.insert(dirs.end(), sub.begin(), sub.end());
  }
}

RunEngine::~RunEngine() {
  auto& m = *impl_;
  // Only after an exception inside run(): stop the children, remove their staging folders.
  for (auto& [h, run] : m.running) m.launcher->signal(h, SIGKILL);
  const auto until = Clock::now() + std::chrono::seconds(10);
  std::size_t ended = 0;
  while (ended < m.running.size() && Clock::now() < until) ended += m.launcher->wait(100).size();
  for (auto& [h, run] : m.running) {
    std::error_code ec;
    fs::remove_all(run.tmp, ec);
  }
  if (m.lock_fd >= 0) ::close(m.lock_fd);
}

int RunEngine::jobs() const { return impl_->jobs; }
const fs::path& RunEngine::root() const { return impl_->root; }
int RunEngine::interrupted() const { return impl_->interrupt; }

int RunEngine::free_slots() const {
  const auto& m = *impl_;
  return m.jobs - static_cast<int>(m.running.size() + m.waiting.size());
}

const RunRecord* RunEngine::find(const std::string& id) const {
  const auto it = impl_->index.find(id);
  return it == impl_->index.end() ? nullptr : &impl_->records[it->second];
}

void RunEngine::add(RunSpec spec) {
  auto& m = *impl_;
  if (spec.id.empty() || spec.id.starts_with(".") || spec.id.find("..") != std::string::npos ||
      fs::path(spec.id).is_absolute())
    throw InternalError("run id '" + spec.id + "' is not a plain relative folder name");
  if (m.index.contains(spec.id))
    throw InputError("run", spec.id, "is listed twice (every run needs its own folder)");
  if (!spec.warm_start.empty() && !m.index.contains(spec.warm_start))
    throw InternalError("run " + spec.id + ": warm start " + spec.warm_start +
                        " was not added before it");
  const fs::path fin = m.final_dir(spec.id), tmp = m.tmp_dir(spec.id), old = m.old_dir(spec.id);
  // Leftovers of an engine that died: a staging folder is unfinished work (removed); an .old_
  // folder without its replacement is the last finished run (put back).
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (fs::exists(old) && !fs::exists(fin)) fs::rename(old, fin);
  fs::remove_all(old, ec);

  RunRecord rec;
  rec.spec = std::move(spec);
  const json meta = io::read_json(fin / "run.json");
  const bool has_meta = meta.is_object();
  if (has_meta && !m.opt.resume && !m.opt.replace_existing)
    throw InputError("out", m.root.string(),
                     fmt::format("already holds run {} ({}): pass --resume to continue, or choose "
                                 "another folder",
                                 rec.spec.id, fin.string()));
  if (has_meta && m.opt.resume) {
    if (meta.value("identity", json()) != identity_of(rec.spec))
      throw InputError("resume", fin.string(),
                       "was solved with another scenario, overrides or options; resume with the "
                       "same settings, or choose another folder");
    const auto outcome = outcome_from_string(meta.value("outcome", ""));
    // A run whose output could not be written (a full disk) is solved again.
    if (outcome && is_final(*outcome) && meta.value("exit_code", -1) != kExitWriteError) {
      RunRecord done = m.read_finished(rec.spec);
      const std::size_t i = m.records.size();
      m.records.push_back(std::move(done));
      m.index[m.records.back().spec.id] = i;
      m.resumed_now.push_back(i);
      return;
    }
  }
  const std::size_t i = m.records.size();
  m.records.push_back(std::move(rec));
  m.index[m.records.back().spec.id] = i;
  m.waiting.push_back(i);
}

std::vector<RunRecord> RunEngine::run(const std::function<void(const RunRecord&)>& on_finished) {
  auto& m = *impl_;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  g_signal = 0;
  struct Restore {
    struct sigaction a, b;
    ~Restore() {
      sigaction(SIGINT, &a, nullptr);
      sigaction(SIGTERM, &b, nullptr);
    }
  } restore{old_int, old_term};

  auto notify = [&](std::size_t i) {
    m.report_finished(m.records[i]);
    if (on_finished) on_finished(m.records[i]);
  };
  Clock::time_point kill_deadline{};
  while (true) {
    // Resumed runs are reported first (their callbacks may add runs).
    while (!m.resumed_now.empty()) {
      const std::size_t i = m.resumed_now.front();
      m.resumed_now.erase(m.resumed_now.begin());
      notify(i);
    }
    if ((g_signal != 0 || m.launcher->stopped() != 0) && m.interrupt == 0) {
      m.interrupt = g_signal != 0 ? g_signal : m.launcher->stopped();
      if (!m.opt.quiet && g_signal == 0)
        fmt::print(stderr,
                   "[{}] the backend stopped (the MPI job was ended by mpirun: a rank died or "
                   "mpirun was signalled): {} running run(s) lost; --resume continues\n",
                   m.opt.label, m.running.size());
      else if (!m.opt.quiet)
        fmt::print(stderr, "[{}] {} received: stopping {} running run(s); --resume continues\n",
                   m.opt.label, signal_name(m.interrupt), m.running.size());
      for (auto& [h, run] : m.running) m.launcher->signal(h, m.interrupt);
      kill_deadline = Clock::now() + std::chrono::seconds(10);
    }
    if (m.interrupt != 0 && Clock::now() > kill_deadline)
      for (auto& [h, run] : m.running) m.launcher->signal(h, SIGKILL);
    // Skip runs whose warm start did not converge; start ready runs, costliest first.
    if (m.interrupt == 0) {
      bool changed = true;
      while (changed) {
        changed = false;
        for (auto it = m.waiting.begin(); it != m.waiting.end(); ++it) {
          RunRecord& r = m.records[*it];
          if (!r.spec.warm_start.empty() && !r.spec.cold_if_warm_start_failed &&
              m.dep_finished(r) &&
              m.records[m.index.at(r.spec.warm_start)].outcome != RunOutcome::kConverged) {
            const std::size_t i = *it;
            m.waiting.erase(it);
            m.finish_skipped(i);
            notify(i);
            changed = true;
            break;
          }
        }
      }
      while (static_cast<int>(m.running.size()) < m.jobs) {
        auto best = m.waiting.end();
        for (auto it = m.waiting.begin(); it != m.waiting.end(); ++it)
          if (m.ready(m.records[*it]) &&
              (best == m.waiting.end() || m.records[*it].spec.cost > m.records[*best].spec.cost))
            best = it;
        if (best == m.waiting.end()) break;
        const std::size_t i = *best;
        m.waiting.erase(best);
        m.start(i);
      }
    }
    if (m.running.empty()) {
      if (m.interrupt != 0 || m.waiting.empty()) break;
      if (m.resumed_now.empty())
        throw InternalError("run engine: runs wait for a warm start that never finishes");
      continue;
    }
    const auto ended = m.launcher->wait(100);
    for (const auto& [h, status] : ended) {
      auto it = m.running.find(h);
      if (it == m.running.end()) continue;
      Impl::Running run = std::move(it->second);
      m.running.erase(it);
      m.finish(run, status);
      if (m.records[run.rec].outcome != RunOutcome::kInterrupted) notify(run.rec);
    }
    if (ended.empty())
      for (auto& [h, run] : m.running) m.tail(run);
  }
  if (m.interrupt != 0 && !m.opt.quiet) {
    std::size_t finished = 0;
    for (const auto& r : m.records) finished += r.finished() ? 1 : 0;
    fmt::print(stderr,
               "[{}] interrupted by {}: {} of {} run(s) finished and kept in {}; run the "
               "same command with --resume to continue\n",
               m.opt.label, signal_name(m.interrupt), finished, m.records.size(), m.root.string());
  }
  return m.records;
}

void check_manifest(const fs::path& out, const DriverManifest& m, bool resume) {
  const fs::path file = out / m.file;
  if (fs::exists(file)) {
    if (!resume)
      throw InputError("out", out.string(),
                       fmt::format("already holds a {} ({}): pass --resume to continue it, or "
                                   "choose another folder",
                                   m.noun, m.file));
    const json old = io::read_json(file);
    bool same = old.is_object();
    for (const auto& k : m.compared)
      same = same && old.contains(k) && old[k] == m.doc.value(k, json());
    if (!same)
      throw InputError("resume", out.string(),
                       fmt::format("the folder's {} was started with {}; resume it with the same "
                                   "ones",
                                   m.noun, m.settings));
  } else if (fs::exists(out) && !fs::is_directory(out)) {
    throw InputError("out", out.string(), "exists and is not a folder");
  }
}

void write_manifest(const fs::path& out, const DriverManifest& m) {
  if (!fs::exists(out / m.file)) write_atomically(out / m.file, m.doc.dump(1) + "\n");
}

}  // namespace awefarm::runs
